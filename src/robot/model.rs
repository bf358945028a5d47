//! The robot description: a serial chain of revolute joints (read from a URDF by `urdf.rs`):
//! six, as the TX90's and the UR5's, or seven, as the Panda's.

use nalgebra::{Isometry3, Matrix3, Unit, Vector3};

use crate::error::{Error, Result};

/// Number of actuated joints of the TX90, the default arm: the default N of
/// [`super::JointVector`] and of every type sized by the joints.
pub const DOF: usize = 6;

/// The joint counts the loader accepts. The kinematics, the dynamics and the plant are generic
/// over the joint count (`vs6d-sim robot` reads a seven-joint Panda); a run's controller and
/// laws are sized for [`DOF`] joints, so a scenario refuses any other count where it reads its
/// URDF ([`RobotModel::require_dof`]), not deep in a run.
pub const SUPPORTED_DOF: [usize; 2] = [DOF, 7];

/// Mass properties of one rigid body, in that body's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body-frame axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl Inertial {
    /// A body with no mass.
    pub fn zero() -> Self {
        Self { mass: 0.0, com: Vector3::zeros(), inertia: Matrix3::zeros() }
    }

    /// The same body seen from a frame in which the body frame sits at `frame_from_body`.
    pub fn transformed(&self, frame_from_body: &Isometry3<f64>) -> Self {
        let r = frame_from_body.rotation.to_rotation_matrix();
        Self {
            mass: self.mass,
            com: (frame_from_body * nalgebra::Point3::from(self.com)).coords,
            inertia: r.matrix() * self.inertia * r.matrix().transpose(),
        }
    }

    /// Combine two bodies expressed in the same frame into one.
    pub fn combined(&self, other: &Inertial) -> Self {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Self::zero();
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &Inertial| {
            let d = b.com - com;
            b.inertia + b.mass * (Matrix3::identity() * d.dot(&d) - d * d.transpose())
        };
        Self { mass, com, inertia: shift(self) + shift(other) }
    }

    /// The 10 standard inertial parameters [m, m·c, Ixx, Ixy, Ixz, Iyy, Iyz, Izz], the
    /// inertia taken about the body-frame origin, in which rigid-body dynamics is linear.
    pub fn parameters(&self) -> [f64; 10] {
        let c = self.com;
        let i_o = self.inertia + self.mass * (Matrix3::identity() * c.dot(&c) - c * c.transpose());
        [
            self.mass,
            self.mass * c.x,
            self.mass * c.y,
            self.mass * c.z,
            i_o[(0, 0)],
            i_o[(0, 1)],
            i_o[(0, 2)],
            i_o[(1, 1)],
            i_o[(1, 2)],
            i_o[(2, 2)],
        ]
    }
}

/// One revolute joint and the link it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name in the URDF.
    pub name: String,
    /// Name of the link it moves.
    pub child_link: String,
    /// Pose of the joint frame (at q = 0) in the parent link's frame.
    pub parent_from_joint: Isometry3<f64>,
    /// Rotation axis in the joint (= child link) frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower position limit (rad).
    pub lower: f64,
    /// Upper position limit (rad).
    pub upper: f64,
    /// Maximum speed (rad/s).
    pub max_speed: f64,
    /// Maximum torque (N·m).
    pub max_torque: f64,
    /// Viscous friction coefficient (N·m·s/rad), from `<dynamics damping>`.
    pub viscous: f64,
    /// Coulomb friction torque (N·m), from `<dynamics friction>`.
    pub coulomb: f64,
    /// Reflected rotor inertia of the joint's drive, J_m·N² (kg·m²), from its
    /// `<transmission>` ([`super::drives`]); 0 without one. It adds to M(q)'s diagonal.
    pub armature: f64,
    /// Mass properties of the child link, with every rigidly attached (fixed-joint) link
    /// merged in, in the child link's frame.
    pub inertial: Inertial,
    /// Which drive data the URDF gave for this joint (the rest are defaults of 0).
    pub sources: DriveSources,
}

/// Which of a joint's drive data its URDF gave: `<dynamics>` (viscous and Coulomb friction; urdf-rs
/// reads an absent attribute of it as 0) and a `<transmission>` (the armature, with or without a
/// `<rotorInertia>`). `<limit effort velocity>` is required, so always given.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DriveSources {
    /// The joint has `<dynamics>`.
    pub dynamics: bool,
    /// A `<transmission>` names the joint.
    pub transmission: bool,
    /// That transmission has a `<rotorInertia>`.
    pub rotor_inertia: bool,
}

/// A fixed frame rigidly attached to one of the moving links (flange, marker).
#[derive(Debug, Clone, PartialEq)]
pub struct FixedFrame {
    /// Link name in the URDF.
    pub name: String,
    /// Index of the moving link it is attached to (0-based joint index).
    pub link: usize,
    /// Pose of the frame in that link's frame.
    pub link_from_frame: Isometry3<f64>,
}

/// The whole robot: a fixed base and its revolute joints in series.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    /// Robot name in the URDF.
    pub name: String,
    /// Name of the fixed root link.
    pub base_link: String,
    /// The joints, base to tip.
    pub joints: Vec<Joint>,
    /// Fixed frames found on the chain (e.g. `flange`, `marker`).
    pub frames: Vec<FixedFrame>,
    /// Joints off the chain locked at q = 0 and merged into the link they hang from (a
    /// gripper's prismatic fingers); empty for the TX90.
    pub locked_joints: Vec<String>,
    /// Gravity in the base frame (m/s²).
    pub gravity: Vector3<f64>,
}

impl RobotModel {
    /// Number of actuated joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Each joint's armature (kg·m²).
    pub fn armature(&self) -> super::JointVector {
        self.per_joint(|j| j.armature)
    }

    /// One value per joint, base to tip, as an N-joint vector (`N` must be the arm's DOF).
    pub fn per_joint<const N: usize>(&self, value: impl Fn(&Joint) -> f64) -> super::JointVectorN<N> {
        assert_eq!(self.dof(), N, "{}: a {N}-joint vector of a {}-joint arm", self.name, self.dof());
        super::JointVectorN::<N>::from_iterator(self.joints.iter().map(value))
    }

    /// An error unless the arm has `n` joints; `what` names the reader that needs them.
    pub fn require_dof(&self, n: usize, what: &str) -> Result<()> {
        if self.dof() == n {
            return Ok(());
        }
        Err(Error::SizeMismatch {
            what: format!("{what}: the joints of {}", self.name),
            input: self.dof(),
            required: n,
        })
    }

    /// The fixed frame called `name`.
    pub fn frame(&self, name: &str) -> Option<&FixedFrame> {
        self.frames.iter().find(|f| f.name == name)
    }

    /// The frame called `name` on the chain: a fixed frame, or a moving link's own frame (the
    /// child link of a revolute joint, at that joint's origin).
    pub fn chain_frame(&self, name: &str) -> Option<FixedFrame> {
        self.frame(name).cloned().or_else(|| {
            self.joints.iter().position(|j| j.child_link == name).map(|link| FixedFrame {
                name: name.to_string(),
                link,
                link_from_frame: Isometry3::identity(),
            })
        })
    }

    /// The names of the chain's links that [`RobotModel::chain_frame`] finds: the moving links
    /// and the fixed frames on them, base to tip.
    pub fn chain_links(&self) -> Vec<&str> {
        let mut names = Vec::new();
        for (i, j) in self.joints.iter().enumerate() {
            names.push(j.child_link.as_str());
            names.extend(self.frames.iter().filter(|f| f.link == i).map(|f| f.name.as_str()));
        }
        names
    }

    /// The frame a tool hangs from by default: `flange` where the URDF has it, otherwise the
    /// chain's last moving link (its fixed frames, such as a UR's `tool0`, are named by hand).
    pub fn default_frame_name(&self) -> String {
        match self.frame("flange") {
            Some(f) => f.name.clone(),
            None => self.joints.last().map(|j| j.child_link.clone()).unwrap_or_default(),
        }
    }

    /// Lower and upper limits as joint vectors.
    pub fn limits(&self) -> (super::JointVector, super::JointVector) {
        (self.per_joint(|j| j.lower), self.per_joint(|j| j.upper))
    }

    /// Maximum torques as a joint vector.
    pub fn max_torques(&self) -> super::JointVector {
        self.per_joint(|j| j.max_torque)
    }

    /// Maximum speeds as a joint vector.
    pub fn max_speeds(&self) -> super::JointVector {
        self.per_joint(|j| j.max_speed)
    }

    /// Check a joint vector against the position limits; `what` names it in the error.
    pub fn check_limits<const N: usize>(&self, q: &super::JointVectorN<N>, what: &str) -> Result<()> {
        for (i, j) in self.joints.iter().enumerate() {
            if !q[i].is_finite() || q[i] < j.lower || q[i] > j.upper {
                return Err(Error::JointLimit {
                    what: what.to_string(),
                    joint: i + 1,
                    value: q[i],
                    lower: j.lower,
                    upper: j.upper,
                });
            }
        }
        Ok(())
    }

    /// The same robot carrying a point mass of `mass_kg` at the origin of the fixed frame
    /// `frame` (added to the link that frame is attached to). `None` if there is no such frame.
    pub fn with_payload(&self, frame: &str, mass_kg: f64) -> Option<Self> {
        let f = self.frame(frame)?;
        let mut out = self.clone();
        let payload =
            Inertial { mass: mass_kg, com: f.link_from_frame.translation.vector, inertia: Matrix3::zeros() };
        let link = &mut out.joints[f.link].inertial;
        *link = link.combined(&payload);
        Some(out)
    }

    /// The same robot with every link's mass × `mass_scale` (centre of mass kept), its
    /// inertia about the centre of mass × `inertia_scale`, and every armature ×
    /// `armature_scale`: a nominal model that is wrong the way an unidentified one is.
    pub fn with_scaled_dynamics(&self, mass_scale: f64, inertia_scale: f64, armature_scale: f64) -> Self {
        let mut out = self.clone();
        for j in &mut out.joints {
            j.inertial.mass *= mass_scale;
            j.inertial.inertia *= inertia_scale;
            j.armature *= armature_scale;
        }
        out
    }

    /// The dynamic parameters θ: the standard inertial parameters of the n links, stacked
    /// (10·n values), then the n armatures: the 11·n values of θ in τ = Y·θ (66 for the TX90).
    pub fn parameters(&self) -> nalgebra::DVector<f64> {
        let inertial = self.joints.iter().flat_map(|j| j.inertial.parameters());
        nalgebra::DVector::from_iterator(
            11 * self.dof(),
            inertial.chain(self.joints.iter().map(|j| j.armature)),
        )
    }
}
