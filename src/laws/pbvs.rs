//! PBVS: the marker pose from stereo triangulation, error in the base frame
//! e = [X_b − X_b*; θu(R R*ᵀ)], so the marker centre moves along a straight line.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Vector3};

use super::euler::zyx_angles;
use super::layout::{FeatureBlock, DEG};
use super::{Law, LawContext, LawEval};
use crate::error::Result;
use crate::vision::{marker_pose_from_stereo, StereoObservation};

/// The PBVS law.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Pbvs {
    goal: Option<Isometry3<f64>>,
}

/// Inverse of the left Jacobian of SO(3): maps ω to the rate of the rotation vector θu.
pub fn rotation_vector_rate(theta_u: &Vector3<f64>) -> Matrix3<f64> {
    let angle = theta_u.norm();
    let k = theta_u.cross_matrix();
    if angle < 1e-6 {
        return Matrix3::identity() - 0.5 * k;
    }
    let c = 1.0 / (angle * angle) - (1.0 + angle.cos()) / (2.0 * angle * angle.sin());
    Matrix3::identity() - 0.5 * k + c * k * k
}

impl Pbvs {
    /// A PBVS law.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Law for Pbvs {
    fn name(&self) -> &'static str {
        "pbvs"
    }

    fn dim(&self) -> usize {
        6
    }

    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()> {
        self.goal = Some(marker_pose_from_stereo(ctx.rig, ctx.marker, desired)?);
        Ok(())
    }

    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        let goal = self.goal.as_ref().expect("set_goal before evaluate");
        let pose = marker_pose_from_stereo(ctx.rig, ctx.marker, current)?;
        let e_p = pose.translation.vector - goal.translation.vector;
        let e_w = (pose.rotation * goal.rotation.inverse()).scaled_axis();
        let theta = zyx_angles(&pose.rotation.to_rotation_matrix());
        let s = DVector::from_iterator(6, pose.translation.vector.iter().chain(theta.iter()).copied());
        let e = DVector::from_iterator(6, e_p.iter().chain(e_w.iter()).copied());
        let mut j_img = DMatrix::zeros(6, 6);
        j_img.view_mut((0, 0), (3, 3)).copy_from(&Matrix3::identity());
        j_img.view_mut((3, 3), (3, 3)).copy_from(&rotation_vector_rate(&e_w));
        Ok(LawEval { s, e, j_img, unused_corners: Vec::new() })
    }

    fn units(&self) -> DVector<f64> {
        DVector::from_vec(vec![0.01, 0.01, 0.01, 0.05, 0.05, 0.05])
    }
    /// θu's components, each within ±π, wrap like angles (a goal turning through θ = π flips
    /// the axis, which wrapping undoes only in part).
    fn feature_layout(&self) -> Vec<FeatureBlock> {
        vec![
            FeatureBlock::new("X_b error (mm)", 0, &["x", "y", "z"], 1000.0),
            FeatureBlock::new("θu error (deg)", 3, &["θu_x", "θu_y", "θu_z"], DEG).angles(),
        ]
    }
}
