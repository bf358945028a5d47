//! PBVS: the marker pose from stereo triangulation (or PnP on a mono rig). The paper's error
//! is in the law's frame, e = [X_b − X_b*; θu(R R*ᵀ)], so the marker centre moves along a
//! straight line; ViSP's (servoSimu3D_cdMc_CamVelocity) is the camera's pose in the desired
//! camera frame, e = [c*t_c; θu(c*R_c)], so the camera moves along a straight line.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::euler::zyx_angles;
use super::layout::{FeatureBlock, DEG};
use super::twist::camera_twist_map;
use super::{Law, LawContext, LawEval};
use crate::error::Result;
use crate::vision::{marker_pose_from_stereo, Camera, StereoObservation};

/// Which pose error PBVS regulates (scenario `[law_settings] pbvs_error`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PbvsError {
    /// The marker's pose in the law's frame (the paper's PBVS).
    #[default]
    Marker,
    /// The left camera's pose in the desired camera frame, c*M_c (ViSP's PBVS example).
    Camera,
}

/// The PBVS law.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Pbvs {
    /// The error regulated.
    pub error: PbvsError,
    goal: Option<Isometry3<f64>>,
}

/// The marker pose in `camera`'s frame from its pose in the law's frame (the rotation made
/// proper when the model's R is not orthonormal).
fn in_camera(camera: &Camera, base_from_marker: &Isometry3<f64>) -> Isometry3<f64> {
    let r = camera.rotation * base_from_marker.rotation.to_rotation_matrix().into_inner();
    let t = camera.to_camera(&base_from_marker.translation.vector);
    let orthonormal = (r.transpose() * r - Matrix3::identity()).amax() < 1e-12 && r.determinant() > 0.0;
    let rotation = if orthonormal {
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r))
    } else {
        UnitQuaternion::from_matrix(&r)
    };
    Isometry3::from_parts(Translation3::from(t), rotation)
}

/// ViSP's interaction of θu(c*R_c) with the camera's angular velocity (vpFeatureThetaU,
/// cdRc): L_ω = I + (θ/2)[u]× + (1 − sinc θ / sinc²(θ/2))[u]×².
pub fn theta_u_interaction(theta_u: &Vector3<f64>) -> Matrix3<f64> {
    let theta = theta_u.norm();
    let k = theta_u.cross_matrix();
    if theta < 1e-8 {
        return Matrix3::identity() + 0.5 * k;
    }
    let sinc = |x: f64| x.sin() / x;
    let c = (1.0 - sinc(theta) / sinc(theta / 2.0).powi(2)) / (theta * theta);
    Matrix3::identity() + 0.5 * k + c * k * k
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
    /// A PBVS law regulating `error`.
    pub fn with_error(error: PbvsError) -> Self {
        Self { error, goal: None }
    }

    /// ViSP's PBVS at the marker pose `pose` (law frame): e = [c*t_c; θu(c*R_c)] and
    /// J_img = [c*R_c, 0; 0, L_ω]·B, B the map from V to the left camera's twist.
    fn evaluate_camera(&self, ctx: &LawContext, pose: &Isometry3<f64>, goal: &Isometry3<f64>) -> LawEval {
        let c_m_o = in_camera(&ctx.rig.left, pose);
        let cd_m_o = in_camera(&ctx.rig.left, goal);
        let cd_m_c = cd_m_o * c_m_o.inverse();
        let t = cd_m_c.translation.vector;
        let tu = cd_m_c.rotation.scaled_axis();
        let s = DVector::from_iterator(6, t.iter().chain(tu.iter()).copied());
        let mut l = DMatrix::<f64>::zeros(6, 6);
        l.view_mut((0, 0), (3, 3)).copy_from(&cd_m_c.rotation.to_rotation_matrix().into_inner());
        l.view_mut((3, 3), (3, 3)).copy_from(&theta_u_interaction(&tu));
        let b = camera_twist_map(&ctx.rig.left, &pose.translation.vector);
        let j_img = l * DMatrix::from_column_slice(6, 6, b.as_slice());
        LawEval { e: s.clone(), s, j_img, unused_corners: Vec::new() }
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
        if self.error == PbvsError::Camera {
            return Ok(self.evaluate_camera(ctx, &pose, goal));
        }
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
        if self.error == PbvsError::Camera {
            return vec![
                FeatureBlock::new("c*t_c (mm)", 0, &["x", "y", "z"], 1000.0),
                FeatureBlock::new("θu(c*R_c) (deg)", 3, &["θu_x", "θu_y", "θu_z"], DEG).angles(),
            ];
        }
        vec![
            FeatureBlock::new("X_b error (mm)", 0, &["x", "y", "z"], 1000.0),
            FeatureBlock::new("θu error (deg)", 3, &["θu_x", "θu_y", "θu_z"], DEG).angles(),
        ]
    }
}
