//! 6DVS, the paper's law: W_s = [X_s; θ] through the virtual orthogonal cameras
//! (eqs. 4–21). J_img = diag(J_v, J_ω) is block diagonal: position and orientation decouple.

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

use super::euler::{j_omega, wrap_angle, zyx_angles};
use super::layout::{FeatureBlock, DEG};
use super::virtual_cameras::VirtualCameras;
use super::{Law, LawContext, LawEval};
use crate::error::{Error, Result};
use crate::vision::{marker_pose_from_points, triangulate_corners, StereoObservation};

/// The 6DVS law.
#[derive(Debug, Clone, PartialEq)]
pub struct SixDvs {
    /// The virtual cameras.
    pub cameras: VirtualCameras,
    goal: Option<DVector<f64>>,
}

/// The pieces of W_s at one observation.
#[derive(Debug, Clone, PartialEq)]
pub struct VisualPose {
    /// X_s (px).
    pub x_s: Vector3<f64>,
    /// θ (rad).
    pub theta: Vector3<f64>,
    /// The marker's orientation in the base frame, R (from Kabsch; θ are its ZYX angles).
    pub rotation: UnitQuaternion<f64>,
    /// X_Cl, the marker centre in the (model's) left camera frame (m).
    pub x_left: Vector3<f64>,
    /// X_V = R_V^Cl X_Cl (m).
    pub x_v: Vector3<f64>,
}

impl SixDvs {
    /// A 6DVS law with these virtual cameras.
    pub fn new(cameras: VirtualCameras) -> Self {
        Self { cameras, goal: None }
    }

    /// W_s's pieces from stereo pixels: triangulate the corners, centre → X_Cl (eq. 3)
    /// → X_V (eq. 4) → X_s (eq. 11); rotation by Kabsch → θ.
    pub fn visual_pose(&self, ctx: &LawContext, obs: &StereoObservation) -> Result<VisualPose> {
        let points = triangulate_corners(ctx.rig, obs)?;
        let pose = marker_pose_from_points(ctx.marker, &points)?;
        let x_b = pose.translation.vector;
        let x_left = ctx.rig.left.to_camera(&x_b);
        let x_v = self.cameras.v_from_left() * x_left;
        let (d1, d2) = self.cameras.depths(&x_v);
        if d1 <= 0.0 || d2 <= 0.0 {
            return Err(Error::Numerical {
                what: "6dvs".into(),
                reason: format!(
                    "the marker is behind a virtual camera (λ − y_V = {d1:.3}, x_V + λ = {d2:.3})"
                ),
            });
        }
        Ok(VisualPose {
            x_s: self.cameras.visual_position(&x_v),
            theta: zyx_angles(&pose.rotation.to_rotation_matrix()),
            rotation: pose.rotation,
            x_left,
            x_v,
        })
    }
}

impl Law for SixDvs {
    fn name(&self) -> &'static str {
        "6dvs"
    }

    fn dim(&self) -> usize {
        6
    }

    fn needs_stereo(&self) -> bool {
        true
    }

    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()> {
        if ctx.rig.mono {
            return Err(super::mono_refusal(self.name()));
        }
        let p = self.visual_pose(ctx, desired)?;
        self.goal = Some(DVector::from_iterator(6, p.x_s.iter().chain(p.theta.iter()).copied()));
        Ok(())
    }

    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        let goal = self.goal.as_ref().expect("set_goal before evaluate");
        let p = self.visual_pose(ctx, current)?;
        let s = DVector::from_iterator(6, p.x_s.iter().chain(p.theta.iter()).copied());
        let mut e = &s - goal;
        for i in 3..6 {
            e[i] = wrap_angle(e[i]);
        }
        let j_v = self.cameras.j_v(&p.x_left, &ctx.rig.left.rotation);
        let j_w = j_omega(&p.theta).ok_or_else(|| Error::Singular {
            what: "J_ω = T(θ)⁻¹".into(),
            detail: format!(" (β = {:.1}°)", p.theta.y.to_degrees()),
        })?;
        let mut j_img = DMatrix::zeros(6, 6);
        j_img.view_mut((0, 0), (3, 3)).copy_from(&j_v);
        j_img.view_mut((3, 3), (3, 3)).copy_from(&j_w);
        Ok(LawEval { s, e, j_img, unused_corners: Vec::new() })
    }

    fn units(&self) -> DVector<f64> {
        DVector::from_vec(vec![10.0, 10.0, 10.0, 0.05, 0.05, 0.05])
    }
    fn euler_pitch_index(&self) -> Option<usize> {
        Some(4)
    }

    fn feature_layout(&self) -> Vec<FeatureBlock> {
        vec![
            FeatureBlock::new("X_s error (px)", 0, &["u_v1", "u_v2", "v_v2"], 1.0),
            FeatureBlock::new("θ error (deg)", 3, &["α", "β", "γ"], DEG).angles(),
        ]
    }
}
