//! Images mode's channels: each kept camera frame as a PNG (foxglove.CompressedImage) and
//! the corners the detector found in it (foxglove.ImageAnnotations), so Foxglove's Image
//! panel shows what the detector saw. Frames are kept every `[record] image_every`th
//! exposure (`Trajectory::frames`); each message is stamped with its exposure's instant and
//! written with the first sample at or after it.

use nalgebra::Vector2;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::channel::{nanoseconds, ChannelDef, Frame};
use super::foxglove::{
    point2, Color, ImageAnnotations, PointsAnnotation, Time, FOXGLOVE_SUBSET, LEFT_CAMERA_FRAME,
    RIGHT_CAMERA_FRAME,
};
use super::recorder::{record_error, Out, MEMORY};
use crate::error::Result;
use crate::imaging::GrayImage;
use crate::sim::RecordedFrame;

/// `/camera/left/image`: the left camera's kept frames, PNG.
pub const LEFT_IMAGE: ChannelDef =
    ChannelDef { topic: "/camera/left/image", schema: "foxglove.CompressedImage" };
/// `/camera/right/image`.
pub const RIGHT_IMAGE: ChannelDef =
    ChannelDef { topic: "/camera/right/image", schema: "foxglove.CompressedImage" };
/// `/camera/left/detections`: the detected corners of each kept left frame, in its pixels
/// (through the lens, as the image shows them; `/camera/left/annotations` draws the ideal
/// image's).
pub const LEFT_DETECTIONS: ChannelDef =
    ChannelDef { topic: "/camera/left/detections", schema: "foxglove.ImageAnnotations" };
/// `/camera/right/detections`.
pub const RIGHT_DETECTIONS: ChannelDef =
    ChannelDef { topic: "/camera/right/detections", schema: "foxglove.ImageAnnotations" };

/// Colour of the detected corners and their outline.
pub const DETECTED_COLOR: Color = Color { r: 1.0, g: 0.75, b: 0.0, a: 1.0 };

/// A compressed image (foxglove.CompressedImage).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.CompressedImage", extend("$comment" = FOXGLOVE_SUBSET))]
pub struct CompressedImage {
    /// The exposure's instant.
    pub timestamp: Time,
    /// The camera's optical frame.
    pub frame_id: String,
    /// The image file's bytes.
    #[schemars(extend("contentEncoding" = "base64"))]
    pub data: String,
    /// The file's format (`png`).
    pub format: String,
}

/// `image` as an 8-bit grayscale PNG (fast deflate; the same image always gives the same bytes).
pub fn png_bytes(image: &GrayImage) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, image.width, image.height);
    encoder.set_color(png::ColorType::Grayscale);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header().map_err(|e| record_error(std::path::Path::new(MEMORY), e))?;
    writer.write_image_data(&image.pixels).map_err(|e| record_error(std::path::Path::new(MEMORY), e))?;
    writer.finish().map_err(|e| record_error(std::path::Path::new(MEMORY), e))?;
    Ok(bytes)
}

/// The detector's corners 1–4 as points joined in corner order; no points when it found none.
pub fn detections(timestamp: Time, corners: Option<&[Vector2<f64>; 4]>) -> ImageAnnotations {
    let points = corners.map_or_else(Vec::new, |c| c.iter().map(point2).collect());
    let outline = PointsAnnotation {
        timestamp,
        kind: 2,
        points,
        outline_color: DETECTED_COLOR,
        outline_colors: Vec::new(),
        fill_color: Color { r: 0.0, g: 0.0, b: 0.0, a: 0.0 },
        thickness: 1.0,
    };
    let dots = PointsAnnotation { kind: 1, thickness: 4.0, ..outline.clone() };
    ImageAnnotations { circles: Vec::new(), points: vec![dots, outline], texts: Vec::new() }
}

/// The kept frames a sample's messages carry: those exposed after the previous sample and
/// up to this one (the last sample also takes any later ones).
fn frames_of<'a>(f: &Frame<'a>) -> impl Iterator<Item = &'a RecordedFrame> {
    let traj = f.input.trajectory;
    let after = f.i.checked_sub(1).map_or(f64::NEG_INFINITY, |i| traj.samples[i].t);
    let last = f.i + 1 == traj.samples.len();
    let until = if last { f64::INFINITY } else { f.sample.t };
    traj.frames.iter().filter(move |r| r.t > after && r.t <= until)
}

fn write_image(out: &mut Out, f: &Frame, left: bool) -> Result<()> {
    for kept in frames_of(f) {
        let (image, frame_id) = match left {
            true => (&kept.frame.left, LEFT_CAMERA_FRAME),
            false => (&kept.frame.right, RIGHT_CAMERA_FRAME),
        };
        let message = CompressedImage {
            timestamp: Time::from_ns(nanoseconds(kept.t)),
            frame_id: frame_id.to_string(),
            data: crate::base64::encode(&png_bytes(image)?),
            format: "png".to_string(),
        };
        out.put(nanoseconds(kept.t), &message)?;
    }
    Ok(())
}

fn write_detections(out: &mut Out, f: &Frame, left: bool) -> Result<()> {
    for kept in frames_of(f) {
        let corners = match left {
            true => kept.frame.left_corners.as_ref(),
            false => kept.frame.right_corners.as_ref(),
        };
        out.put(nanoseconds(kept.t), &detections(Time::from_ns(nanoseconds(kept.t)), corners))?;
    }
    Ok(())
}

/// `/camera/left/image` at a sample.
pub fn write_left_image(out: &mut Out, f: &Frame) -> Result<()> {
    write_image(out, f, true)
}

/// `/camera/right/image` at a sample.
pub fn write_right_image(out: &mut Out, f: &Frame) -> Result<()> {
    write_image(out, f, false)
}

/// `/camera/left/detections` at a sample.
pub fn write_left_detections(out: &mut Out, f: &Frame) -> Result<()> {
    write_detections(out, f, true)
}

/// `/camera/right/detections` at a sample.
pub fn write_right_detections(out: &mut Out, f: &Frame) -> Result<()> {
    write_detections(out, f, false)
}
