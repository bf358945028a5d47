//! A moving desired pose (the paper's Sec. V): a scripted path of the target marker, the
//! hand's tremor on it, and the stream of desired features the stereo rig makes of it.

mod path;
mod spec;
mod stream;

pub use path::TargetPath;
pub use spec::{Reacquire, SegmentKind, TargetMode, TargetSegmentSpec, TargetSpec};
pub use stream::observation_of;
pub use stream::TargetStream;
