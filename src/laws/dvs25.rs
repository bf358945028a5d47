//! Classical 2.5D visual servoing (Malis et al.) with Euler angles, as the paper compares
//! it: h = [u, v, ln z, θ] of a reference point in the left image; upper block-triangular
//! J (eq. 1). The coupling block J_vω is zero when the twist is referenced at the
//! reference point itself, and appears when the reference point is another point
//! (the classical choice: an image feature point, here corner 1).

use nalgebra::{DMatrix, DVector, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::euler::{j_omega, wrap_angle, zyx_angles};
use super::layout::{FeatureBlock, DEG};
use super::{Law, LawContext, LawEval};
use crate::error::{Error, Result};
use crate::vision::{corners_from_stereo, marker_pose_from_points, triangulate_corners, StereoObservation};

/// Which point of the marker is the 2.5D reference point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferencePoint {
    /// Corner 1, an observed image point (Malis's choice): J_vω ≠ 0.
    Corner1,
    /// The marker centre (the image diagonals' intersection): J_vω = 0 here.
    Centre,
}

/// The 2.5DVS law.
#[derive(Debug, Clone, PartialEq)]
pub struct Dvs25 {
    /// The reference point.
    pub reference: ReferencePoint,
    goal: Option<DVector<f64>>,
}

struct Measured {
    h: DVector<f64>,
    x_cam: Vector3<f64>,
    lever: Vector3<f64>,
    theta: Vector3<f64>,
}

fn diagonal_intersection(p: &[Vector2<f64>; 4]) -> Option<Vector2<f64>> {
    let (a, b) = (p[2] - p[0], p[3] - p[1]);
    let m = nalgebra::Matrix2::from_columns(&[a, -b]);
    let st = m.try_inverse()? * (p[1] - p[0]);
    Some(p[0] + a * st.x)
}

impl Dvs25 {
    /// A 2.5DVS law with this reference point.
    pub fn new(reference: ReferencePoint) -> Self {
        Self { reference, goal: None }
    }

    fn measure(&self, ctx: &LawContext, obs: &StereoObservation) -> Result<Measured> {
        let points = if ctx.rig.mono {
            corners_from_stereo(ctx.rig, ctx.marker, obs)?
        } else {
            triangulate_corners(ctx.rig, obs)?
        };
        let pose = marker_pose_from_points(ctx.marker, &points)?;
        let centre = pose.translation.vector;
        let left: Vec<Vector2<f64>> = obs.left.iter().flatten().copied().collect();
        let left: [Vector2<f64>; 4] = left.try_into().map_err(|_| Error::NotVisible {
            what: "2.5dvs reference point".into(),
            corner: obs.left.iter().position(Option::is_none).map_or(0, |i| i + 1),
        })?;
        let (uv, p_ref) = match self.reference {
            ReferencePoint::Corner1 => (left[0], points[0]),
            ReferencePoint::Centre => (
                diagonal_intersection(&left).ok_or_else(|| Error::Numerical {
                    what: "2.5dvs".into(),
                    reason: "the image diagonals are parallel".into(),
                })?,
                centre,
            ),
        };
        let x_cam = ctx.rig.left.to_camera(&p_ref);
        if x_cam.z <= 0.0 {
            return Err(Error::Numerical {
                what: "2.5dvs".into(),
                reason: "reference point behind the camera".into(),
            });
        }
        let theta = zyx_angles(&pose.rotation.to_rotation_matrix());
        let h = DVector::from_vec(vec![uv.x, uv.y, x_cam.z.ln(), theta.x, theta.y, theta.z]);
        Ok(Measured { h, x_cam, lever: p_ref - centre, theta })
    }
}

impl Law for Dvs25 {
    fn name(&self) -> &'static str {
        "2.5dvs"
    }

    fn dim(&self) -> usize {
        6
    }

    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()> {
        self.goal = Some(self.measure(ctx, desired)?.h);
        Ok(())
    }

    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        let goal = self.goal.as_ref().expect("set_goal before evaluate");
        let m = self.measure(ctx, current)?;
        let mut e = &m.h - goal;
        for i in 3..6 {
            e[i] = wrap_angle(e[i]);
        }
        let cam = &ctx.rig.left;
        let (x, y, z) = (m.x_cam.x, m.x_cam.y, m.x_cam.z);
        // ∂[u, v, ln z]/∂X_c, then X_c = R̂ X_b + t̂, then the point's velocity v + ω × r.
        let a = Matrix3::new(
            cam.fx / z,
            0.0,
            -cam.fx * x / (z * z),
            0.0,
            cam.fy / z,
            -cam.fy * y / (z * z),
            0.0,
            0.0,
            1.0 / z,
        );
        let ar = a * cam.rotation;
        let j_vw = -ar * m.lever.cross_matrix();
        let j_w = j_omega(&m.theta).ok_or_else(|| Error::Singular {
            what: "J_ω = T(θ)⁻¹".into(),
            detail: format!(" (β = {:.1}°)", m.theta.y.to_degrees()),
        })?;
        let mut j_img = DMatrix::zeros(6, 6);
        j_img.view_mut((0, 0), (3, 3)).copy_from(&ar);
        j_img.view_mut((0, 3), (3, 3)).copy_from(&j_vw);
        j_img.view_mut((3, 3), (3, 3)).copy_from(&j_w);
        Ok(LawEval { s: m.h, e, j_img, unused_corners: Vec::new() })
    }

    fn units(&self) -> DVector<f64> {
        DVector::from_vec(vec![10.0, 10.0, 0.01, 0.05, 0.05, 0.05])
    }
    fn euler_pitch_index(&self) -> Option<usize> {
        Some(4)
    }

    fn feature_layout(&self) -> Vec<FeatureBlock> {
        vec![
            FeatureBlock::new("image error (px)", 0, &["u", "v"], 1.0),
            FeatureBlock::new("ln z error (−)", 2, &["ln z"], 1.0),
            FeatureBlock::new("θ error (deg)", 3, &["α", "β", "γ"], DEG).angles(),
        ]
    }
}
