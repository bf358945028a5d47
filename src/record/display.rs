//! The channels for looking at, in Foxglove's schemas: `/tf`, the camera calibrations, the
//! image annotations and `/scene`. They publish at the display rate or, for what does not
//! change, at the static rate (see [`Frame`]).

use super::channel::{ChannelDef, Frame};
use super::foxglove::{
    annotations, base_from_camera, calibration, camera_transforms, robot_transforms, scene, transform,
    FrameTransforms, PoseInFrame, SceneUpdate, Time, LEFT_CAMERA_FRAME, RIGHT_CAMERA_FRAME,
};
use super::recorder::Out;
use super::safety_messages::safety_scene;
use super::target_messages::taught_path;
use crate::error::Result;
use crate::vision::{Camera, RigMount};
use crate::wire::PoseMsg;

/// `/tf`: robot frames at the display rate, camera frames at the static rate.
pub const TF: ChannelDef = ChannelDef { topic: "/tf", schema: "foxglove.FrameTransforms" };
/// `/camera/left/calibration`, at the static rate.
pub const LEFT_CALIBRATION: ChannelDef =
    ChannelDef { topic: "/camera/left/calibration", schema: "foxglove.CameraCalibration" };
/// `/camera/right/calibration`, at the static rate.
pub const RIGHT_CALIBRATION: ChannelDef =
    ChannelDef { topic: "/camera/right/calibration", schema: "foxglove.CameraCalibration" };
/// `/camera/left/annotations`: current and desired corners, at the display rate.
pub const LEFT_ANNOTATIONS: ChannelDef =
    ChannelDef { topic: "/camera/left/annotations", schema: "foxglove.ImageAnnotations" };
/// `/camera/right/annotations`, at the display rate.
pub const RIGHT_ANNOTATIONS: ChannelDef =
    ChannelDef { topic: "/camera/right/annotations", schema: "foxglove.ImageAnnotations" };
/// `/scene`: marker plate and camera frusta (and a moving target's path) at the static
/// rate, the safety geometry at the display rate.
pub const SCENE: ChannelDef = ChannelDef { topic: "/scene", schema: "foxglove.SceneUpdate" };

/// `/camera/left/marker_pose`: the marker in the left camera's frame (cMo, as ViSP's and the
/// kinematic runs' channel of the same name), every sample of an eye-in-hand run.
pub const CAMERA_MARKER_POSE: ChannelDef =
    ChannelDef { topic: "/camera/left/marker_pose", schema: "foxglove.PoseInFrame" };

/// `/camera/left/marker_pose` at a sample.
pub fn write_camera_marker_pose(out: &mut Out, f: &Frame) -> Result<()> {
    let rig_from_marker = f.input.trajectory.mount.rig_from_marker(&f.sample.base_from_marker);
    let camera_from_marker = base_from_camera(&f.input.rig.left).inverse() * rig_from_marker;
    let msg = PoseInFrame {
        timestamp: Time::from_ns(f.ns),
        frame_id: LEFT_CAMERA_FRAME.to_string(),
        pose: PoseMsg::from_isometry(&camera_from_marker),
    };
    out.put(f.ns, &msg)
}

/// `/tf` at a sample: the robot's frames, and the cameras' at the static rate. Eye-in-hand,
/// the left camera is one of the robot's frames, the right one follows it at the display rate
/// and the fixed marker is published at the static rate.
pub fn write_tf(out: &mut Out, f: &Frame) -> Result<()> {
    if !f.display {
        return Ok(());
    }
    let stamp = Time::from_ns(f.ns);
    let mut transforms = robot_transforms(stamp, f.input.robot, &f.sample.q);
    match f.input.trajectory.mount {
        RigMount::EyeToHand if f.fixed => transforms.extend(camera_transforms(stamp, f.input.rig)),
        RigMount::EyeToHand => {}
        RigMount::EyeInHand { base_from_marker } => {
            let right = f.sample.base_from_marker * base_from_camera(&f.input.rig.right);
            transforms.push(transform(stamp, RIGHT_CAMERA_FRAME, &right));
            if f.fixed {
                transforms.push(transform(stamp, "marker", &base_from_marker));
            }
        }
    }
    out.put(f.ns, &FrameTransforms { transforms })
}

fn write_calibration(out: &mut Out, f: &Frame, cam: &Camera, frame_id: &str) -> Result<()> {
    match f.fixed {
        true => out.put(f.ns, &calibration(Time::from_ns(f.ns), cam, frame_id)),
        false => Ok(()),
    }
}

/// `/camera/left/calibration` at a sample.
pub fn write_left_calibration(out: &mut Out, f: &Frame) -> Result<()> {
    write_calibration(out, f, &f.input.rig.left, LEFT_CAMERA_FRAME)
}

/// `/camera/right/calibration` at a sample.
pub fn write_right_calibration(out: &mut Out, f: &Frame) -> Result<()> {
    write_calibration(out, f, &f.input.rig.right, RIGHT_CAMERA_FRAME)
}

/// `/camera/{left,right}/annotations` at a sample: the current corners against the goal's.
fn write_annotations(out: &mut Out, f: &Frame, left: bool) -> Result<()> {
    let Some(goal) = f.input.trajectory.goals.get(f.sample.goal).filter(|_| f.display) else {
        return Ok(());
    };
    let stamp = Time::from_ns(f.ns);
    match left {
        true => out.put(f.ns, &annotations(stamp, &f.sample.left_px, &goal.left_px)),
        false => out.put(f.ns, &annotations(stamp, &f.sample.right_px, &goal.right_px)),
    }
}

/// `/camera/left/annotations` at a sample.
pub fn write_left_annotations(out: &mut Out, f: &Frame) -> Result<()> {
    write_annotations(out, f, true)
}

/// `/camera/right/annotations` at a sample.
pub fn write_right_annotations(out: &mut Out, f: &Frame) -> Result<()> {
    write_annotations(out, f, false)
}

/// `/scene` at a sample: the static scene (with a moving target's path) at the static rate,
/// then the safety geometry where the run has it, at the display rate.
pub fn write_scene(out: &mut Out, f: &Frame) -> Result<()> {
    let stamp = Time::from_ns(f.ns);
    let traj = f.input.trajectory;
    if f.fixed {
        let mut update = scene(stamp, f.input.rig, f.input.marker);
        if !traj.target.is_empty() {
            update.entities.push(taught_path(stamp, &traj.target));
        }
        out.put(f.ns, &update)?;
    }
    if let Some(safety) = f.input.safety.filter(|_| f.display) {
        let primitives = safety.scene(f.input.robot, &f.sample.q, f.sample.t);
        let update = SceneUpdate { deletions: Vec::new(), entities: vec![safety_scene(stamp, &primitives)] };
        out.put(f.ns, &update)?;
    }
    Ok(())
}
