//! The `[table_px]` table: Table I's left-camera pixels of the four marker corners, and the
//! checks that they make a marker the left camera can see from its front.

use serde::{Deserialize, Serialize};

use super::camera_spec::CameraSpec;
use super::field_check::{fail, FieldCheck};

/// Four (u, v) pixel positions, points 1–4 of Table I.
pub type Quad = [[f64; 2]; 4];

/// Table I: left-camera pixels of the four marker corners.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TablePxSpec {
    /// Initial configuration, points 1–4.
    pub initial: Quad,
    /// Desired configuration, points 1–4.
    pub desired: Quad,
    /// Which of the PnP poses that fit the desired pixels equally well (within 0.5 px of the
    /// best) becomes the goal: the one nearest the initial pose in rotation (default), or the
    /// farthest (the other branch of the planar-PnP ambiguity).
    #[serde(default)]
    pub desired_pose: DesiredPoseChoice,
}

/// How to resolve the planar-PnP ambiguity of the desired pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DesiredPoseChoice {
    /// Nearest the initial pose in rotation.
    #[default]
    NearestToInitial,
    /// Farthest from the initial pose in rotation (the other fit).
    Alternative,
}

impl TablePxSpec {
    /// Both quadrilaterals (`table_px.initial`, then `table_px.desired`) in the image of
    /// the left camera `left`.
    pub fn check(&self, left: &CameraSpec) -> FieldCheck {
        quad("table_px.initial", &self.initial, left)?;
        quad("table_px.desired", &self.desired, left)
    }
}

/// Twice the signed area (shoelace, v axis down: positive = clockwise on screen).
pub fn signed_area2(q: &Quad) -> f64 {
    (0..4).map(|i| q[i][0] * q[(i + 1) % 4][1] - q[(i + 1) % 4][0] * q[i][1]).sum()
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let orient =
        |p: [f64; 2], q: [f64; 2], r: [f64; 2]| (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
    let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
    o1 * o2 < 0.0 && o3 * o4 < 0.0
}

/// Every corner inside the image, the quadrilateral simple, not degenerate, and clockwise.
fn quad(field: &str, q: &Quad, cam: &CameraSpec) -> FieldCheck {
    for (i, p) in q.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite())
            || p[0] < 0.0
            || p[1] < 0.0
            || p[0] >= cam.width_px as f64
            || p[1] >= cam.height_px as f64
        {
            return fail(
                field,
                format!(
                    "point {} ({}, {}) lies outside the {}×{} left image",
                    i + 1,
                    p[0],
                    p[1],
                    cam.width_px,
                    cam.height_px
                ),
            );
        }
    }
    if segments_cross(q[0], q[1], q[2], q[3]) || segments_cross(q[1], q[2], q[3], q[0]) {
        return fail(
            field,
            "the quadrilateral 1-2-3-4 intersects itself; list the corners in order around it",
        );
    }
    let area = signed_area2(q) / 2.0;
    if area.abs() < 4.0 {
        return fail(field, format!("the quadrilateral is degenerate (area {area:.2} px²)"));
    }
    if area < 0.0 {
        return fail(
            field,
            "corners 1→4 run counter-clockwise in the image, which shows the marker's back; \
             the marker's corners run clockwise seen from its front",
        );
    }
    Ok(())
}
