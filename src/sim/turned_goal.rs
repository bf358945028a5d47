//! A run whose goal is its own start turned about the marker normal: the large rotations
//! where the Euler-angle laws fail (issue 21), as one call for probes and tests.

use nalgebra::{Isometry3, Unit, UnitQuaternion, Vector2, Vector3};

use super::setup::RunSetup;
use super::trajectory::Goal;
use crate::error::{Error, Result};
use crate::robot::JointVector;
use crate::vision::{observe, PixelNoise};

fn all_seen(px: &[Option<Vector2<f64>>; 4]) -> Option<[Vector2<f64>; 4]> {
    Some([px[0]?, px[1]?, px[2]?, px[3]?])
}

/// `run` started at `q_start` (whose marker pose is `start`), its one goal `start` turned
/// `angle_deg` about the start's marker normal (right-handed), with the true rig's pixels of
/// that pose. An error when the turned marker leaves either image.
pub fn turn_about_normal(
    run: &mut RunSetup,
    q_start: JointVector,
    start: &Isometry3<f64>,
    angle_deg: f64,
) -> Result<()> {
    let normal = Unit::new_normalize(start.rotation * Vector3::z());
    let rotation = UnitQuaternion::from_axis_angle(&normal, angle_deg.to_radians()) * start.rotation;
    let pose = Isometry3::from_parts(start.translation, rotation);
    let obs = observe(&run.true_rig, &run.marker, &pose, &mut PixelNoise::none());
    let (Some(left_px), Some(right_px)) = (all_seen(&obs.left), all_seen(&obs.right)) else {
        return Err(Error::Numerical {
            what: format!("the goal turned {angle_deg}° about the marker normal"),
            reason: "a corner is outside an image".into(),
        });
    };
    run.q0 = q_start;
    run.goals = vec![Goal {
        from_t: 0.0,
        name: format!("turned {angle_deg}°"),
        base_from_marker: pose,
        left_px,
        right_px,
    }];
    Ok(())
}
