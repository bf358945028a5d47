//! Reading the robot from a URDF (urdf-rs): the chain from the root link through its revolute
//! joints, each fixed joint's link merged into the moving link it hangs from and kept as a
//! named frame (fixed links before the first revolute joint are the base's), a gripper's
//! prismatic fingers locked at zero, every inertial checked, and the drives' armatures from
//! `<transmission>`. Meshes (`package://…`) are never opened.

use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use super::model::{DriveSources, FixedFrame, Inertial, Joint, RobotModel, SUPPORTED_DOF};
use crate::error::{Error, Result};

/// How a URDF error names its element and reason.
type UrdfError<'a> = &'a dyn Fn(&str, String) -> Error;

impl RobotModel {
    /// Read and check a URDF file.
    pub fn from_urdf_file(path: &Path) -> Result<Self> {
        let text =
            std::fs::read_to_string(path).map_err(|cause| Error::Io { path: path.to_path_buf(), cause })?;
        Self::from_urdf_str(&text, path)
    }

    /// Parse URDF text; `path` names the source in error messages.
    pub fn from_urdf_str(text: &str, path: &Path) -> Result<Self> {
        let urdf_err = |element: &str, reason: String| Error::Urdf {
            path: path.to_path_buf(),
            element: element.to_string(),
            reason,
        };
        let robot = urdf_rs::read_from_string(text).map_err(|e| urdf_err("<robot>", e.to_string()))?;
        let mut model = build(&robot, &urdf_err)?;
        let drives = super::drives::read_drives(text).map_err(|r| urdf_err("<transmission>", r))?;
        for (name, drive) in &drives {
            let joint = model.joints.iter_mut().find(|j| &j.name == name).ok_or_else(|| {
                urdf_err("<transmission>", format!("joint {name} is not one of the chain's revolute joints"))
            })?;
            joint.armature = drive.armature_kg_m2();
            joint.sources.transmission = true;
            joint.sources.rotor_inertia = drive.rotor_inertia_given;
        }
        Ok(model)
    }
}

fn pose(o: &urdf_rs::Pose) -> Isometry3<f64> {
    let [r, p, y] = o.rpy.0;
    Isometry3::from_parts(
        Translation3::new(o.xyz.0[0], o.xyz.0[1], o.xyz.0[2]),
        UnitQuaternion::from_euler_angles(r, p, y),
    )
}

fn inertial_of(link: &urdf_rs::Link) -> Inertial {
    let i = &link.inertial;
    let m = &i.inertia;
    let body = Inertial {
        mass: i.mass.value,
        com: Vector3::zeros(),
        inertia: Matrix3::new(m.ixx, m.ixy, m.ixz, m.ixy, m.iyy, m.iyz, m.ixz, m.iyz, m.izz),
    };
    body.transformed(&pose(&i.origin))
}

fn check_inertial(name: &str, inertial: &Inertial) -> std::result::Result<(), String> {
    if !(inertial.mass.is_finite() && inertial.mass >= 0.0) {
        return Err(format!("mass {} must be finite and non-negative", inertial.mass));
    }
    let eig = inertial.inertia.symmetric_eigen().eigenvalues;
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    // Rounded URDF values of thin bodies sit on the triangle inequality's edge.
    let tol = 1e-9 + 1e-4 * (a.abs() + b.abs() + c.abs());
    if eig.iter().any(|e| !e.is_finite() || *e < -tol)
        || a + b < c - tol
        || b + c < a - tol
        || a + c < b - tol
    {
        return Err(format!(
            "inertia of {name} has principal moments ({a:.3e}, {b:.3e}, {c:.3e}), which no rigid body has"
        ));
    }
    Ok(())
}

fn build(robot: &urdf_rs::Robot, urdf_err: UrdfError) -> Result<RobotModel> {
    let root = root_link(robot, urdf_err)?;
    let mut chain = Chain {
        joints: Vec::new(),
        frames: Vec::new(),
        locked: Vec::new(),
        in_moving: Isometry3::identity(),
    };
    walk(robot, &root.name, &mut chain, urdf_err)?;
    if !SUPPORTED_DOF.contains(&chain.joints.len()) {
        return Err(urdf_err(
            "<joint>",
            format!(
                "the chain from {} has {} revolute joints; arms of {SUPPORTED_DOF:?} joints are supported",
                root.name,
                chain.joints.len()
            ),
        ));
    }
    Ok(RobotModel {
        name: robot.name.clone(),
        base_link: root.name.clone(),
        joints: chain.joints,
        frames: chain.frames,
        locked_joints: chain.locked,
        gravity: Vector3::new(0.0, 0.0, -9.81),
    })
}

/// Read the tree below link `current` into `chain`: the one child joint whose subtree holds a
/// revolute joint continues the chain; every other child subtree (fixed joints, and a
/// gripper's prismatic fingers, locked at q = 0) is rigid and merged into the moving link it
/// hangs from. Visited in the URDF's order, each link's inertial merged before its children's.
fn walk(robot: &urdf_rs::Robot, current: &str, chain: &mut Chain, urdf_err: UrdfError) -> Result<()> {
    // The rigid subtrees first: they hang from the moving link the chain has reached here.
    let (moving, rigid): (Vec<&urdf_rs::Joint>, Vec<&urdf_rs::Joint>) =
        robot.joints.iter().filter(|j| j.parent.link == current).partition(|j| has_revolute(robot, j));
    if moving.len() > 1 {
        let names: Vec<&str> = moving.iter().map(|j| j.name.as_str()).collect();
        return Err(urdf_err(
            &format!("link {current}"),
            format!("the arm branches into joints {}; a serial chain is required", names.join(", ")),
        ));
    }
    let here = chain.in_moving;
    for joint in rigid.into_iter().chain(moving) {
        let child = robot.links.iter().find(|l| l.name == joint.child.link).ok_or_else(|| {
            urdf_err(
                &format!("joint {}", joint.name),
                format!("child link {} does not exist", joint.child.link),
            )
        })?;
        let origin = pose(&joint.origin);
        let inertial = inertial_of(child);
        check_inertial(&child.name, &inertial).map_err(|r| urdf_err(&format!("link {}", child.name), r))?;
        chain.in_moving = here;
        match &joint.joint_type {
            urdf_rs::JointType::Revolute => chain.add_revolute(joint, child, &origin, inertial, urdf_err)?,
            urdf_rs::JointType::Fixed => chain.add_fixed(child, &origin, &inertial),
            urdf_rs::JointType::Prismatic if !has_revolute(robot, joint) => {
                chain.locked.push(joint.name.clone());
                chain.add_fixed(child, &origin, &inertial);
            }
            other => {
                return Err(urdf_err(
                    &format!("joint {}", joint.name),
                    format!("type {other:?} is not supported; only revolute and fixed joints"),
                ))
            }
        }
        walk(robot, &child.name, chain, urdf_err)?;
    }
    chain.in_moving = here;
    Ok(())
}

/// Whether `joint` or any joint below it is revolute.
fn has_revolute(robot: &urdf_rs::Robot, joint: &urdf_rs::Joint) -> bool {
    matches!(joint.joint_type, urdf_rs::JointType::Revolute)
        || robot.joints.iter().filter(|j| j.parent.link == joint.child.link).any(|j| has_revolute(robot, j))
}

/// The one link that is no joint's child.
fn root_link<'a>(robot: &'a urdf_rs::Robot, urdf_err: UrdfError) -> Result<&'a urdf_rs::Link> {
    let child_links: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let roots: Vec<&urdf_rs::Link> =
        robot.links.iter().filter(|l| !child_links.contains(&l.name.as_str())).collect();
    match roots.as_slice() {
        [one] => Ok(*one),
        [] => Err(urdf_err("<link>", "no root link: every link is some joint's child".into())),
        many => {
            let names: Vec<&str> = many.iter().map(|l| l.name.as_str()).collect();
            Err(urdf_err("<link>", format!("more than one root link: {}", names.join(", "))))
        }
    }
}

/// The chain read so far.
struct Chain {
    /// The revolute joints, base to tip.
    joints: Vec<Joint>,
    /// The fixed frames found so far.
    frames: Vec<FixedFrame>,
    /// Joints locked at q = 0 and merged (a gripper's fingers).
    locked: Vec<String>,
    /// Pose of the current link in the last moving link's frame (before the first revolute
    /// joint: in the root link's frame).
    in_moving: Isometry3<f64>,
}

impl Chain {
    /// A revolute joint at `origin` in its parent moving `child`, after checking its axis and
    /// limits.
    fn add_revolute(
        &mut self,
        joint: &urdf_rs::Joint,
        child: &urdf_rs::Link,
        origin: &Isometry3<f64>,
        inertial: Inertial,
        urdf_err: UrdfError,
    ) -> Result<()> {
        let axis = Vector3::new(joint.axis.xyz.0[0], joint.axis.xyz.0[1], joint.axis.xyz.0[2]);
        if axis.norm() < 1e-9 {
            return Err(urdf_err(&format!("joint {}", joint.name), "axis has zero length".into()));
        }
        let lim = &joint.limit;
        if lim.lower.partial_cmp(&lim.upper) != Some(std::cmp::Ordering::Less) {
            return Err(urdf_err(
                &format!("joint {}", joint.name),
                format!("limit lower {} must be below upper {}", lim.lower, lim.upper),
            ));
        }
        if !(lim.effort > 0.0 && lim.velocity > 0.0) {
            return Err(urdf_err(
                &format!("joint {}", joint.name),
                "limit effort and velocity must be positive".into(),
            ));
        }
        let (viscous, coulomb) =
            joint.dynamics.as_ref().map(|d| (d.damping, d.friction)).unwrap_or((0.0, 0.0));
        self.joints.push(Joint {
            name: joint.name.clone(),
            child_link: child.name.clone(),
            parent_from_joint: self.in_moving * origin,
            axis: Unit::new_normalize(axis),
            lower: lim.lower,
            upper: lim.upper,
            max_speed: lim.velocity,
            max_torque: lim.effort,
            viscous,
            coulomb,
            armature: 0.0,
            inertial,
            sources: DriveSources { dynamics: joint.dynamics.is_some(), ..DriveSources::default() },
        });
        self.in_moving = Isometry3::identity();
        Ok(())
    }

    /// A rigid joint at `origin`: `child`'s inertial merged into the last moving link, and
    /// `child` kept as a frame on it. Before the first revolute joint the link belongs to the
    /// fixed base: its pose carries into the first joint's frame and its mass is the base's.
    fn add_fixed(&mut self, child: &urdf_rs::Link, origin: &Isometry3<f64>, inertial: &Inertial) {
        self.in_moving *= origin;
        let Some(last) = self.joints.last_mut() else {
            return;
        };
        let merged = inertial.transformed(&self.in_moving);
        last.inertial = last.inertial.combined(&merged);
        self.frames.push(FixedFrame {
            name: child.name.clone(),
            link: self.joints.len() - 1,
            link_from_frame: self.in_moving,
        });
    }
}
