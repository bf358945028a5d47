//! Analytic inverse kinematics of the TX90 (shoulder offset, two equal links, spherical wrist).
//!
//! Up to eight branches (shoulder front/back, elbow up/down, wrist flip), each with the
//! 2π copies of joints 4 and 6 that the ±270° limits allow. Every branch is returned; callers
//! choose one deterministically with [`IkBranch`] or by nearness to a reference.

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::kinematics::{frame_pose, link_poses};
use super::model::{FixedFrame, RobotModel};
use super::{wrap_angle, JointVector};
use crate::error::{Error, Result};

/// The TX90's geometric constants, read from (and checked against) the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Shoulder height (joint 2 above the base), m.
    pub d1: f64,
    /// Shoulder forward offset (joint 2 along link-1 x), m.
    pub a1: f64,
    /// Lateral elbow offset (joint 3 along link-2 y), m.
    pub d3: f64,
    /// Upper-arm length (joint 2 to joint 3 along z), m.
    pub l2: f64,
    /// Forearm length (joint 3 to the wrist centre), m.
    pub l3: f64,
    /// Wrist centre to flange, m.
    pub d6: f64,
}

/// A named IK branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct IkBranch {
    /// Wrist centre in front of the shoulder (true) or reached over the back (false).
    pub shoulder_front: bool,
    /// Elbow above the shoulder–wrist line.
    pub elbow_up: bool,
    /// Wrist not flipped: q5 ≥ 0.
    pub wrist_positive: bool,
}

impl std::fmt::Display for IkBranch {
    /// The branch's short name: shoulder `F`ront or `B`ack, elbow `U`p or `D`own, wrist `+`
    /// (q5 ≥ 0) or `-`; e.g. `FU+`, the default.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}{}{}",
            if self.shoulder_front { 'F' } else { 'B' },
            if self.elbow_up { 'U' } else { 'D' },
            if self.wrist_positive { '+' } else { '-' }
        )
    }
}

impl Default for IkBranch {
    fn default() -> Self {
        Self { shoulder_front: true, elbow_up: true, wrist_positive: true }
    }
}

/// One IK solution with the branch it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint angles (rad), within the limits.
    pub q: JointVector,
    /// Its branch.
    pub branch: IkBranch,
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

impl Geometry {
    /// Read the constants from the model; an error if the chain is not TX90-shaped.
    pub fn from_model(model: &RobotModel) -> Result<Self> {
        if model.dof() != 6 {
            return Err(Error::Numerical {
                what: "analytic IK".into(),
                reason: format!("the chain has {} joints; the closed form is the TX90's six", model.dof()),
            });
        }
        let t = |i: usize| model.joints[i].parent_from_joint.translation.vector;
        let ax = |i: usize| model.joints[i].axis.into_inner();
        let rot_ok = model.joints.iter().all(|j| j.parent_from_joint.rotation.angle() < 1e-12);
        let axes_ok = [Vector3::z(), Vector3::y(), Vector3::y(), Vector3::z(), Vector3::y(), Vector3::z()]
            .iter()
            .enumerate()
            .all(|(i, a)| (ax(i) - a).norm() < 1e-12);
        let (t1, t2, t3, t4, t5, t6) = (t(0), t(1), t(2), t(3), t(4), t(5));
        let shape_ok = close(t1.x, 0.0)
            && close(t1.y, 0.0)
            && close(t2.y, 0.0)
            && close(t2.z, 0.0)
            && close(t3.x, 0.0)
            && t4.norm() < 1e-12
            && close(t5.x, 0.0)
            && close(t5.y, 0.0)
            && close(t6.x, 0.0)
            && close(t6.y, 0.0)
            && close(t3.z, t5.z);
        if !(rot_ok && axes_ok && shape_ok) {
            return Err(Error::Numerical {
                what: "analytic IK".into(),
                reason: "the URDF chain is not TX90-shaped (parallel frames, axes z y y z y z, equal links)"
                    .into(),
            });
        }
        Ok(Self { d1: t1.z, a1: t2.x, d3: t3.y, l2: t3.z, l3: t5.z, d6: t6.z })
    }
}

/// Whether the closed form applies: the chain is TX90-shaped (see [`Geometry::from_model`]).
pub fn has_closed_form(model: &RobotModel) -> bool {
    Geometry::from_model(model).is_ok()
}

/// All IK solutions within the joint limits that place `frame` at `base_from_frame`.
pub fn solve_all(
    model: &RobotModel,
    frame: &FixedFrame,
    base_from_frame: &Isometry3<f64>,
) -> Result<Vec<IkSolution>> {
    let g = Geometry::from_model(model)?;
    if frame.link != 5 {
        return Err(Error::Numerical {
            what: "analytic IK".into(),
            reason: "target frame must be on link 6".into(),
        });
    }
    let base_from_flange = base_from_frame * frame.link_from_frame.inverse();
    let r = base_from_flange.rotation.to_rotation_matrix().into_inner();
    let w = base_from_flange.translation.vector - r * Vector3::new(0.0, 0.0, g.d6);
    let rho2 = w.x * w.x + w.y * w.y;
    let mut out = Vec::new();
    if rho2 < g.d3 * g.d3 {
        return Ok(out);
    }
    let reach = (rho2 - g.d3 * g.d3).sqrt();
    for shoulder_front in [true, false] {
        for (q1, q2, q3) in arm_angles(&g, &w, reach, shoulder_front).into_iter().flatten() {
            let r3 = rot_z(q1) * rot_y(q2 + q3);
            let rw = r3.transpose() * r;
            let s5 = (rw[(0, 2)].powi(2) + rw[(1, 2)].powi(2)).sqrt();
            for wrist_positive in [true, false] {
                let (q4, q5, q6) = wrist_angles(&rw, s5, wrist_positive);
                let elbow_up = if shoulder_front { q3 >= 0.0 } else { q3 <= 0.0 };
                let branch = IkBranch { shoulder_front, elbow_up, wrist_positive };
                push_within_limits(model, [q1, q2, q3, q4, q5, q6], branch, &mut out);
                if s5 < 1e-12 {
                    break;
                }
            }
        }
    }
    // Keep only true solutions (guards the branch algebra against rounding at the edges).
    out.retain(|s| {
        let p = frame_pose(&link_poses(model, &s.q), frame);
        (p.translation.vector - base_from_frame.translation.vector).norm() < 1e-9
            && p.rotation.angle_to(&base_from_frame.rotation) < 1e-9
    });
    Ok(out)
}

/// Joints 1–3 placing the wrist centre `w` (`reach` from the base axis in the horizontal
/// plane, past the lateral offset): elbow sign + then −, or None when `w` is out of reach.
fn arm_angles(
    g: &Geometry,
    w: &Vector3<f64>,
    reach: f64,
    shoulder_front: bool,
) -> Option<[(f64, f64, f64); 2]> {
    let rr = if shoulder_front { reach } else { -reach };
    let q1 = w.y.atan2(w.x) - g.d3.atan2(rr);
    let x = rr - g.a1;
    let z = w.z - g.d1;
    let c3 = (x * x + z * z - g.l2 * g.l2 - g.l3 * g.l3) / (2.0 * g.l2 * g.l3);
    if c3.abs() > 1.0 {
        return None;
    }
    Some([1.0, -1.0].map(|elbow_sign: f64| {
        let q3 = elbow_sign * c3.acos();
        // x = l2 sin q2 + l3 sin(q2+q3), z = l2 cos q2 + l3 cos(q2+q3).
        let k1 = g.l2 + g.l3 * q3.cos();
        let k2 = g.l3 * q3.sin();
        let q2 = x.atan2(z) - k2.atan2(k1);
        (q1, q2, q3)
    }))
}

/// Joints 4–6 of the wrist rotation `rw` (`s5` = |sin q5|) on the wrist branch asked for.
fn wrist_angles(rw: &Matrix3<f64>, s5: f64, wrist_positive: bool) -> (f64, f64, f64) {
    if s5 < 1e-12 {
        // Wrist singular: only q4 + q6 is determined; split it evenly.
        let sum = rw[(1, 0)].atan2(rw[(0, 0)]);
        (sum / 2.0, 0.0, sum / 2.0)
    } else if wrist_positive {
        (rw[(1, 2)].atan2(rw[(0, 2)]), s5.atan2(rw[(2, 2)]), rw[(2, 1)].atan2(-rw[(2, 0)]))
    } else {
        ((-rw[(1, 2)]).atan2(-rw[(0, 2)]), (-s5).atan2(rw[(2, 2)]), (-rw[(2, 1)]).atan2(rw[(2, 0)]))
    }
}

/// Push each 2π copy of joints 4 and 6 of the angles `q` that is within the limits.
fn push_within_limits(model: &RobotModel, q: [f64; 6], branch: IkBranch, out: &mut Vec<IkSolution>) {
    let [q1, q2, q3, q4, q5, q6] = q;
    for k4 in [-1.0, 0.0, 1.0] {
        for k6 in [-1.0, 0.0, 1.0] {
            let tau = std::f64::consts::TAU;
            let q = JointVector::new(wrap_angle(q1), wrap_angle(q2), q3, q4 + k4 * tau, q5, q6 + k6 * tau);
            if model.check_limits(&q, "IK").is_ok() {
                out.push(IkSolution { q, branch });
            }
        }
    }
}

/// The solution of `branch` nearest `reference` (joints 4 and 6 pick their 2π copy by it);
/// an error naming the reason when the pose is unreachable or that branch is out of limits.
pub fn solve_branch(
    model: &RobotModel,
    frame: &FixedFrame,
    base_from_frame: &Isometry3<f64>,
    branch: IkBranch,
    reference: &JointVector,
) -> Result<JointVector> {
    let all = solve_all(model, frame, base_from_frame)?;
    if all.is_empty() {
        return Err(Error::Numerical {
            what: "inverse kinematics".into(),
            reason: format!(
                "the pose at {:?} is out of reach or every solution is outside the joint limits",
                base_from_frame.translation.vector.as_slice()
            ),
        });
    }
    all.iter()
        .filter(|s| s.branch == branch)
        .min_by(|a, b| (a.q - reference).norm().total_cmp(&(b.q - reference).norm()))
        .map(|s| s.q)
        .ok_or_else(|| Error::Numerical {
            what: "inverse kinematics".into(),
            reason: format!(
                "no solution in branch {branch:?} within the joint limits; branches available: {:?}",
                all.iter().map(|s| s.branch).collect::<std::collections::BTreeSet<_>>()
            ),
        })
}

impl PartialOrd for IkBranch {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for IkBranch {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        (self.shoulder_front, self.elbow_up, self.wrist_positive).cmp(&(
            other.shoulder_front,
            other.elbow_up,
            other.wrist_positive,
        ))
    }
}

fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::path::Path;

    fn model() -> RobotModel {
        RobotModel::from_urdf_file(Path::new("urdf/tx90.urdf")).expect("URDF")
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn fk_of_ik_is_the_pose_and_the_original_is_among_the_solutions(
            q in proptest::array::uniform6(-2.0f64..2.0).prop_map(JointVector::from)
        ) {
            let m = model();
            prop_assume!(m.check_limits(&q, "q").is_ok());
            let frame = m.frame("marker").unwrap().clone();
            let target = frame_pose(&link_poses(&m, &q), &frame);
            let sols = solve_all(&m, &frame, &target).unwrap();
            prop_assert!(!sols.is_empty());
            for s in &sols {
                let p = frame_pose(&link_poses(&m, &s.q), &frame);
                prop_assert!((p.translation.vector - target.translation.vector).norm() < 1e-9);
                prop_assert!(p.rotation.angle_to(&target.rotation) < 1e-9);
            }
            // Away from the wrist singularity, the original configuration is recovered.
            if q[4].abs() > 1e-3 {
                let nearest = sols.iter().map(|s| (s.q - q).norm()).fold(f64::INFINITY, f64::min);
                prop_assert!(nearest < 1e-8, "nearest solution {} away", nearest);
            }
        }
    }

    #[test]
    fn unreachable_pose_is_an_error_naming_the_reason() {
        let m = model();
        let frame = m.frame("marker").unwrap().clone();
        let far = Isometry3::translation(3.0, 0.0, 1.0);
        let err = solve_branch(&m, &frame, &far, IkBranch::default(), &JointVector::zeros()).unwrap_err();
        assert!(err.to_string().contains("out of reach"), "{err}");
    }

    #[test]
    fn default_branch_is_elbow_up_front_wrist_positive() {
        let m = model();
        let frame = m.frame("marker").unwrap().clone();
        let q = JointVector::new(0.2, 0.4, 1.2, 0.3, 0.8, -0.4);
        let target = frame_pose(&link_poses(&m, &q), &frame);
        let got = solve_branch(&m, &frame, &target, IkBranch::default(), &JointVector::zeros()).unwrap();
        assert!((got - q).norm() < 1e-9, "{got} vs {q}");
    }
}
