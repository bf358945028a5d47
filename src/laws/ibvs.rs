//! Stereo IBVS: the 16 pixel coordinates of the 4 corners in both cameras, with the
//! interaction matrix of each point from its stereo depth (16 × 6).
//!
//! Eye-to-hand: the points move with the end effector, so a pixel's rate is
//! ∂π/∂X_c · R̂_c · (v + ω × (P_i − c)) — the opposite sign of the eye-in-hand
//! L·(camera twist). Which interaction matrix is inverted is a scenario choice; whichever it
//! is, the rows of an image point that is not seen are dropped (zero in e and L), and the
//! current L takes the depth of a corner seen by one camera only from the other corners.

use nalgebra::{DMatrix, DVector, Matrix3x6, Vector3};
use serde::{Deserialize, Serialize};

use super::layout::FeatureBlock;
use super::{Law, LawContext, LawEval};
use crate::error::{Error, Result};
use crate::vision::{corners_from_stereo, triangulate_corners, Camera, StereoObservation};

/// Which interaction matrix IBVS inverts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interaction {
    /// L at the current features and depths.
    Current,
    /// L* at the desired features and depths (constant).
    Desired,
    /// ½(L + L*).
    Mean,
}

/// The twist in which the desired interaction L* is held constant (scenario
/// `[law_settings] ibvs_interaction_frame`; it matters only for `desired` and `mean`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InteractionFrame {
    /// The marker's twist about its own (moving) centre: J_img = L* as taken at the goal.
    #[default]
    Marker,
    /// The cameras' twist, ViSP's convention (`vpServo::DESIRED`, `MEAN`): L* is constant
    /// against v_c, so against the marker's twist about its current centre m it is
    /// L*·[I, [m − m*]×; 0, I], m* the goal's centre (both in the law frame).
    Camera,
}

/// The stereo IBVS law.
#[derive(Debug, Clone, PartialEq)]
pub struct Ibvs {
    /// The interaction matrix choice.
    pub interaction: Interaction,
    /// The twist in which L* is constant.
    pub frame: InteractionFrame,
    /// s*, L* and the goal's centre m*.
    goal: Option<(DVector<f64>, DMatrix<f64>, Vector3<f64>)>,
}

/// Fewer image points than this (of the 8: 4 corners × 2 cameras) cannot fix 6 DOF.
pub const MIN_IMAGE_POINTS: usize = 3;

/// The 16 features of an observation, in the order left u1 v1 … u4 v4, right u1 v1 … v4.
pub fn stacked_pixels(obs: &StereoObservation) -> (DVector<f64>, [bool; 8]) {
    let mut s = DVector::zeros(16);
    let mut seen = [false; 8];
    for (c, side) in [&obs.left, &obs.right].iter().enumerate() {
        for (i, p) in side.iter().enumerate() {
            if let Some(p) = p {
                s[8 * c + 2 * i] = p.x;
                s[8 * c + 2 * i + 1] = p.y;
                seen[4 * c + i] = true;
            }
        }
    }
    (s, seen)
}

/// The 16 × 6 image Jacobian at triangulated corner positions `points` (base frame).
pub fn interaction(left: &Camera, right: &Camera, points: &[Vector3<f64>; 4]) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(16, 6);
    interaction_into(left, right, points, &mut j);
    j
}

/// [`interaction`] into `j` (16 × 6; resized only if its shape differs).
pub fn interaction_into(left: &Camera, right: &Camera, points: &[Vector3<f64>; 4], j: &mut DMatrix<f64>) {
    if j.shape() != (16, 6) {
        *j = DMatrix::zeros(16, 6);
    }
    let centre = points.iter().sum::<Vector3<f64>>() / 4.0;
    for (c, cam) in [left, right].iter().enumerate() {
        for (i, p) in points.iter().enumerate() {
            let mut lever = Matrix3x6::zeros();
            lever.fixed_view_mut::<3, 3>(0, 0).copy_from(&nalgebra::Matrix3::identity());
            lever.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-(p - centre).cross_matrix()));
            let rows = cam.point_jacobian_cam(&cam.to_camera(p)) * cam.rotation * lever;
            j.view_mut((8 * c + 2 * i, 0), (2, 6)).copy_from(&rows);
        }
    }
}

impl Ibvs {
    /// An IBVS law with this interaction choice.
    pub fn new(interaction: Interaction) -> Self {
        Self::with_frame(interaction, InteractionFrame::Marker)
    }

    /// An IBVS law with this interaction choice, L* held constant in `frame`'s twist.
    pub fn with_frame(interaction: Interaction, frame: InteractionFrame) -> Self {
        Self { interaction, frame, goal: None }
    }
}

/// The centre of four points.
fn centre(points: &[Vector3<f64>; 4]) -> Vector3<f64> {
    points.iter().sum::<Vector3<f64>>() / 4.0
}

/// L* against the marker's twist about `m`, when it is constant against the twist about
/// `m_star`: L*·[I, [m − m*]×; 0, I] (the twist moved from m to m*).
fn moved_reference(l_star: &DMatrix<f64>, m: &Vector3<f64>, m_star: &Vector3<f64>) -> DMatrix<f64> {
    let mut shift = DMatrix::<f64>::identity(6, 6);
    shift.view_mut((0, 3), (3, 3)).copy_from(&(m - m_star).cross_matrix());
    l_star * shift
}

impl Law for Ibvs {
    fn name(&self) -> &'static str {
        "ibvs"
    }

    fn dim(&self) -> usize {
        16
    }

    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()> {
        let points = if ctx.rig.mono {
            corners_from_stereo(ctx.rig, ctx.marker, desired)?
        } else {
            triangulate_corners(ctx.rig, desired)?
        };
        let (s, _) = stacked_pixels(desired);
        self.goal = Some((s, interaction(&ctx.rig.left, &ctx.rig.right, &points), centre(&points)));
        Ok(())
    }

    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        let (goal, l_star, m_star) = self.goal.as_ref().expect("set_goal before evaluate");
        let (s, seen) = stacked_pixels(current);
        let visible = seen.iter().filter(|v| **v).count();
        if visible < MIN_IMAGE_POINTS {
            return Err(Error::Numerical {
                what: "ibvs".into(),
                reason: format!(
                    "only {visible} of 8 image points visible; a 6-DOF command needs {MIN_IMAGE_POINTS}"
                ),
            });
        }
        let mut e = &s - goal;
        let mut j_img = match (self.interaction, self.frame) {
            (Interaction::Desired, InteractionFrame::Marker) => l_star.clone(),
            (Interaction::Desired, InteractionFrame::Camera) => {
                let points = corners_from_stereo(ctx.rig, ctx.marker, current)?;
                moved_reference(l_star, &centre(&points), m_star)
            }
            (Interaction::Current | Interaction::Mean, _) => {
                // A corner one camera lost keeps the depth the marker's other corners give it,
                // for the rows of the camera that still sees it.
                let points = corners_from_stereo(ctx.rig, ctx.marker, current)?;
                let l = interaction(&ctx.rig.left, &ctx.rig.right, &points);
                match (self.interaction, self.frame) {
                    (Interaction::Mean, InteractionFrame::Marker) => (l + l_star) * 0.5,
                    (Interaction::Mean, InteractionFrame::Camera) => {
                        (l + moved_reference(l_star, &centre(&points), m_star)) * 0.5
                    }
                    _ => l,
                }
            }
        };
        let mut unused = Vec::new();
        for (k, ok) in seen.iter().enumerate() {
            if !ok {
                // A lost point: its rows are dropped from the law.
                unused.push(k % 4);
                for r in [2 * k, 2 * k + 1] {
                    e[r] = 0.0;
                    j_img.row_mut(r).fill(0.0);
                }
            }
        }
        unused.sort_unstable();
        unused.dedup();
        Ok(LawEval { s, e, j_img, unused_corners: unused })
    }

    fn units(&self) -> DVector<f64> {
        DVector::from_element(16, 10.0)
    }
    /// The left image only (the right one mirrors it), as corner (u, v) pairs.
    fn feature_layout(&self) -> Vec<FeatureBlock> {
        let names = ["u1", "v1", "u2", "v2", "u3", "v3", "u4", "v4"];
        vec![FeatureBlock::new("left-image error s − s_d (px)", 0, &names, 1.0).corner_pairs()]
    }
}
