//! The goal of a moving target's runs: where its path ends, checked to stay in both images on
//! the way.

use nalgebra::Vector2;

use super::trajectory::Goal;
use crate::error::Result;
use crate::moving_target::{TargetPath, TargetSpec};
use crate::scenario::Scenario;
use crate::vision::{observe, Marker, PixelNoise, StereoRig};

/// How often the target's path is checked to stay in view (s).
const TARGET_CHECK_S: f64 = 0.05;

/// The goal of a target's runs: where `path` (the path of `target`) ends, as the true rig
/// sees it. An error naming the segment when the path leaves either image (sampled every
/// 50 ms).
pub fn target_goal(
    scenario: &Scenario,
    target: &TargetSpec,
    path: &TargetPath,
    rig: &StereoRig,
    marker: &Marker,
) -> Result<Goal> {
    let all = |px: [Option<Vector2<f64>>; 4]| -> Option<[Vector2<f64>; 4]> {
        Some([px[0]?, px[1]?, px[2]?, px[3]?])
    };
    let in_view = |t: f64| {
        let seen = observe(rig, marker, &path.held_pose(t), &mut PixelNoise::none());
        all(seen.left).zip(all(seen.right))
    };
    let mut seg_start = target.start_s;
    for (i, seg) in target.segments.iter().enumerate() {
        let steps = (seg.duration_s / TARGET_CHECK_S).ceil() as usize;
        for k in 0..=steps {
            let t = (seg_start + k as f64 * TARGET_CHECK_S).min(seg_start + seg.duration_s);
            if in_view(t).is_none() {
                return Err(scenario.error(
                    &format!("target.segment.{i}"),
                    format!("the target leaves an image at t = {t:.2} s (a corner is out of the left or right image)"),
                ));
            }
        }
        seg_start += seg.duration_s;
    }
    let end = path.end_pose();
    let (left_px, right_px) = in_view(target.end_s())
        .ok_or_else(|| scenario.error("target", "the end of the target's path is not in both images"))?;
    Ok(Goal { from_t: 0.0, name: "target_end".into(), base_from_marker: end, left_px, right_px })
}
