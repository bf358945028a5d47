//! Images mode (`[sensing] kind = "images"`): each camera frame rendered as an 8-bit image
//! of a tag36h11 AprilTag on its plate, through the camera's lens, and the tag's corners
//! found by a real detector.
//!
//! The scene (`Scene`) prints the tag so that its outer black square's corners are the
//! marker's corners; `render` samples it over each pixel's area and the exposure's
//! sub-poses; `TagDetector` finds it and orders its corners as the marker's.

mod detect;
mod footprint;
mod imager;
mod noise;
mod refine;
mod render;
mod scene;
mod spec;
mod study;
mod tag;

pub use detect::TagDetector;
pub use imager::{search_window, ImageFrame, Imager};
pub use noise::frame_key;
pub use render::{render, render_window, GrayImage, Scene, Window};
pub use spec::{DetectorSearch, SensingKind, SensingSpec};
pub use study::{corner_study, fit_noise, study_pose, NoiseFit, StudyCell, StudyGrid};
pub use tag::{TagPattern, TAG_BLACK_CELLS, TAG_CELLS};
