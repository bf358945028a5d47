//! The kinematic flow of a law in marker-pose space: ẋ = V(x) = −J_img(x)⁺ e(x), the twist
//! [v; ω] of the marker centre (base frame) that the law commands at unit gain when the
//! marker sits at pose x and the robot follows exactly.
//!
//! The pose is perturbed by a twist δ = [δv; δω] of the marker centre in the base frame,
//! x ⊕ δ = (t + δv, exp(δω)·R): the same twist the laws' J_img is the derivative against,
//! so V is a tangent vector in these coordinates and its Jacobian at a zero (an
//! equilibrium) is intrinsic: its eigenvalues do not depend on the chart.

use nalgebra::{DVector, Isometry3, Matrix6, Translation3, UnitQuaternion, Vector2, Vector3, Vector6};

use crate::error::{Error, Result};
use crate::laws::joint_reference;
use crate::laws::{Inverse, Law, LawContext};
use crate::vision::{Marker, StereoObservation, StereoRig};

/// Central-difference step of the flow's Jacobian (m and rad).
pub const JACOBIAN_STEP: f64 = 1e-6;

/// One law's flow toward one goal, seen by a noise-free rig.
#[derive(Clone)]
pub struct Flow<'a> {
    law: Box<dyn Law>,
    rig: &'a StereoRig,
    marker: &'a Marker,
    /// The pseudo-inverse's damping (relative to the largest singular value): 0 for a
    /// 6-feature law, the controller's `pinv_damping` for IBVS.
    damping: f64,
    goal_pixels: DVector<f64>,
}

/// x ⊕ δ: the pose moved by the twist δ = [δv; δω] of the marker centre (base frame).
pub fn retract(x: &Isometry3<f64>, delta: &Vector6<f64>) -> Isometry3<f64> {
    let v = Vector3::new(delta[0], delta[1], delta[2]);
    let w = Vector3::new(delta[3], delta[4], delta[5]);
    Isometry3::from_parts(
        Translation3::from(x.translation.vector + v),
        UnitQuaternion::from_scaled_axis(w) * x.rotation,
    )
}

/// The δ with b = a ⊕ δ (rotation part as the rotation vector of b·a⁻¹).
pub fn twist_between(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Vector6<f64> {
    let v = b.translation.vector - a.translation.vector;
    let w = (b.rotation * a.rotation.inverse()).scaled_axis();
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// The 16 pixel coordinates (left u1 v1 … v4, right u1 … v4) the rig would see of the marker
/// at `x` on an unbounded sensor; None if a corner is behind a camera.
pub fn unbounded_pixels(rig: &StereoRig, marker: &Marker, x: &Isometry3<f64>) -> Option<StereoObservation> {
    let corners = marker.corners_in_base(x);
    let side = |cam: &crate::vision::Camera| -> Option<[Option<Vector2<f64>>; 4]> {
        let mut out = [None; 4];
        for (o, p) in out.iter_mut().zip(&corners) {
            *o = Some(cam.project_unchecked(p)?.0);
        }
        Some(out)
    };
    Some(StereoObservation { left: side(&rig.left)?, right: side(&rig.right)? })
}

/// The 16 stacked pixel coordinates of a complete observation.
pub fn stacked(obs: &StereoObservation) -> DVector<f64> {
    crate::laws::stacked_pixels(obs).0
}

impl<'a> Flow<'a> {
    /// The flow of `law` toward the marker pose `goal` (the law's goal is set from the
    /// goal's noise-free pixels, as a run sets it). `pinv_damping` is the controller's; it
    /// is used only by laws the loop inverts with damping.
    pub fn new(
        mut law: Box<dyn Law>,
        rig: &'a StereoRig,
        marker: &'a Marker,
        goal: &Isometry3<f64>,
        pinv_damping: f64,
    ) -> Result<Self> {
        let desired = unbounded_pixels(rig, marker, goal).ok_or_else(|| Error::Numerical {
            what: "equilibria".into(),
            reason: "the goal's marker is behind a camera".into(),
        })?;
        law.set_goal(&LawContext { rig, marker }, &desired)?;
        let damping = match law.inverse() {
            Inverse::Exact => 0.0,
            Inverse::Damped => pinv_damping,
        };
        Ok(Self { law, rig, marker, damping, goal_pixels: stacked(&desired) })
    }

    /// The rig the flow is seen by.
    pub fn rig(&self) -> &StereoRig {
        self.rig
    }

    /// The marker.
    pub fn marker(&self) -> &Marker {
        self.marker
    }

    /// The goal's 16 pixel coordinates.
    pub fn goal_pixels(&self) -> &DVector<f64> {
        &self.goal_pixels
    }

    /// V(x) = −J_img⁺ e at unit gain, by the pseudo-inverse the loop uses for this law;
    /// None where the law cannot be evaluated (a corner behind a camera, a singular J_img).
    pub fn velocity(&self, x: &Isometry3<f64>) -> Option<Vector6<f64>> {
        let obs = unbounded_pixels(self.rig, self.marker, x)?;
        let eval = self.law.evaluate(&LawContext { rig: self.rig, marker: self.marker }, &obs).ok()?;
        let v = joint_reference(&eval.j_img, &(-&eval.e), self.damping).ok()?;
        Some(Vector6::from_iterator(v.iter().copied()))
    }

    /// ∂V/∂δ at x: central differences on the pose manifold (x ⊕ ±h·e_j).
    pub fn jacobian(&self, x: &Isometry3<f64>) -> Option<Matrix6<f64>> {
        let h = JACOBIAN_STEP;
        let mut a = Matrix6::zeros();
        for j in 0..6 {
            let mut d = Vector6::zeros();
            d[j] = h;
            let plus = self.velocity(&retract(x, &d))?;
            let minus = self.velocity(&retract(x, &-d))?;
            a.set_column(j, &((plus - minus) / (2.0 * h)));
        }
        Some(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laws::{Ibvs, Interaction};
    use crate::vision::tests::test_rig;

    fn goal() -> Isometry3<f64> {
        // 0.1 m square at the rig's target, turned to face both cameras (+x).
        let r = UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::x()).unwrap();
        Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.0), r)
    }

    #[test]
    fn retract_and_twist_between_are_inverse() {
        let x = goal();
        let d = Vector6::new(0.01, -0.02, 0.03, 0.2, -0.1, 0.3);
        let back = twist_between(&x, &retract(&x, &d));
        assert!((back - d).norm() < 1e-12, "{back}");
    }

    #[test]
    fn ibvs_flow_vanishes_at_the_goal_and_its_jacobian_there_is_minus_identity() {
        let rig = test_rig();
        let marker = Marker::square(0.1);
        let flow = Flow::new(Box::new(Ibvs::new(Interaction::Current)), &rig, &marker, &goal(), 0.0).unwrap();
        assert!(flow.velocity(&goal()).unwrap().norm() < 1e-12);
        let a = flow.jacobian(&goal()).unwrap();
        assert!((a + Matrix6::identity()).norm() < 1e-6, "{a}");
        // Off the goal the flow is the law's own command: J_img V = −e in the least-squares
        // sense, so the error's first-order change along V is −(projected) e.
        let x = retract(&goal(), &Vector6::new(0.01, 0.0, -0.01, 0.05, 0.0, 0.02));
        let v = flow.velocity(&x).unwrap();
        let e =
            |p: &Isometry3<f64>| stacked(&unbounded_pixels(&rig, &marker, p).unwrap()) - flow.goal_pixels();
        let h = 1e-6;
        let de = (e(&retract(&x, &(v * h))) - e(&x)) / h;
        assert!(de.dot(&e(&x)) < 0.0, "the error grows along V");
    }
}
