//! The messages of a run with a moving target: `/target/pose` and `/target/intended_pose`
//! (foxglove.PoseInFrame, so Foxglove's 3-D panel shows the hand-held marker beside the
//! robot's) and `/target/features` (the desired pixels the law was given).
//!
//! A [`TargetSample`] is written as these three messages (the poses in Foxglove's schema,
//! the pixels in the project's) and read back from them.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use nalgebra::Isometry3;

use super::channel::{ChannelDef, Frame};
pub use super::foxglove::PoseInFrame;
use super::foxglove::{Color, LinePrimitive, SceneEntity, Time, BASE_FRAME};
use super::messages::{features, pixels, FeaturePointMsg, PoseMsg, Vector3Msg};
use super::recorder::Out;
use crate::error::Result;
use crate::sim::TargetSample;

/// `/target/pose`: the moving target's pose as the hand holds it (with tremor), base frame.
pub const TARGET_POSE: ChannelDef = ChannelDef { topic: "/target/pose", schema: "foxglove.PoseInFrame" };
/// `/target/intended_pose`: the pose the person means (the scripted path), base frame.
pub const TARGET_INTENDED_POSE: ChannelDef =
    ChannelDef { topic: "/target/intended_pose", schema: "foxglove.PoseInFrame" };
/// `/target/features`: the desired pixels the law was given, and the intended pose's.
pub const TARGET_FEATURES: ChannelDef =
    ChannelDef { topic: "/target/features", schema: "vs6d.TargetFeatures" };

/// `/target/features`: the target's pixels, corners 1–4 per camera.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.TargetFeatures")]
pub struct TargetFeaturesMsg {
    /// Simulated time (s).
    pub t: f64,
    /// The desired pixels the law was given (filtered detections), left camera.
    #[schemars(length(equal = 4))]
    pub desired_left: Vec<FeaturePointMsg>,
    /// The same, right camera.
    #[schemars(length(equal = 4))]
    pub desired_right: Vec<FeaturePointMsg>,
    /// True pixels of the intended (tremor-free) target pose, left camera.
    #[schemars(length(equal = 4))]
    pub intended_left: Vec<FeaturePointMsg>,
    /// The same, right camera.
    #[schemars(length(equal = 4))]
    pub intended_right: Vec<FeaturePointMsg>,
    /// Whether the last exposure detected the target (false: the last detection is held).
    pub detected: bool,
    /// Whether the sample is in the tracking-error window.
    pub in_window: bool,
}

/// `/target/pose` at a sample: the pose the hand holds (with tremor), base frame.
pub fn write_held(out: &mut Out, f: &Frame) -> Result<()> {
    match f.input.trajectory.target.get(f.i) {
        Some(s) => out.put(f.ns, &PoseInFrame::in_base(f.ns, &s.held)),
        None => Ok(()),
    }
}

/// `/target/intended_pose` at a sample: the pose the person means, base frame.
pub fn write_intended(out: &mut Out, f: &Frame) -> Result<()> {
    match f.input.trajectory.target.get(f.i) {
        Some(s) => out.put(f.ns, &PoseInFrame::in_base(f.ns, &s.intended)),
        None => Ok(()),
    }
}

/// `/target/features` at a sample.
pub fn write_features(out: &mut Out, f: &Frame) -> Result<()> {
    match f.input.trajectory.target.get(f.i) {
        Some(s) => out.put(f.ns, &target_features(f.sample.t, s)),
        None => Ok(()),
    }
}

/// `/target/features` of a sample at time `t`.
pub fn target_features(t: f64, s: &TargetSample) -> TargetFeaturesMsg {
    let px = |k: usize| Some(nalgebra::Vector2::new(s.desired_px[2 * k], s.desired_px[2 * k + 1]));
    TargetFeaturesMsg {
        t,
        desired_left: features(t, &std::array::from_fn(px)).points,
        desired_right: features(t, &std::array::from_fn(|i| px(4 + i))).points,
        intended_left: features(t, &s.intended_left_px).points,
        intended_right: features(t, &s.intended_right_px).points,
        detected: s.detected,
        in_window: s.in_window,
    }
}

/// The target sample its three messages were written from (an unseen desired corner reads
/// as NaN pixels).
pub fn target_sample(held: &PoseInFrame, intended: &PoseInFrame, f: &TargetFeaturesMsg) -> TargetSample {
    let (dl, dr) = (pixels(&f.desired_left), pixels(&f.desired_right));
    TargetSample {
        intended: intended.pose.to_isometry(),
        held: held.pose.to_isometry(),
        intended_left_px: pixels(&f.intended_left),
        intended_right_px: pixels(&f.intended_right),
        desired_px: dl.iter().chain(&dr).flat_map(|p| p.map_or([f64::NAN; 2], |p| [p.x, p.y])).collect(),
        detected: f.detected,
        in_window: f.in_window,
    }
}

/// The intended target path as a line strip in the base frame (`/scene` entity
/// `target_path`), one point every 0.1 s of samples.
pub fn taught_path(stamp: Time, target: &[TargetSample]) -> SceneEntity {
    let stride = (target.len() / 2000).max(1);
    let points = target
        .iter()
        .step_by(stride)
        .map(|s| {
            let p = s.intended.translation.vector;
            Vector3Msg { x: p.x, y: p.y, z: p.z }
        })
        .collect();
    SceneEntity {
        timestamp: stamp,
        frame_id: BASE_FRAME.into(),
        id: "target_path".into(),
        lifetime: super::foxglove::Duration { sec: 0, nsec: 0 },
        frame_locked: false,
        metadata: Vec::new(),
        arrows: Vec::new(),
        cubes: Vec::new(),
        spheres: Vec::new(),
        cylinders: Vec::new(),
        lines: vec![LinePrimitive {
            kind: 0,
            pose: PoseMsg::from_isometry(&Isometry3::identity()),
            thickness: 2.0,
            scale_invariant: true,
            points,
            color: Color { r: 0.8, g: 0.2, b: 0.8, a: 1.0 },
            colors: Vec::new(),
            indices: Vec::new(),
        }],
        triangles: Vec::new(),
        texts: Vec::new(),
        models: Vec::new(),
    }
}
