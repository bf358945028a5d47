//! The free-flying camera plant (`[plant] kind = "kinematic"`): no arm, no controller; the
//! body carrying the cameras or the marker moves exactly by the law's twist, as ViSP's
//! simulated camera does, so a law can be compared with ViSP's iteration by iteration.

mod exp_map;
mod record;
mod sim;
mod spec;
mod summary;

pub use crate::scenario::is_kinematic;
pub use exp_map::exp_twist;
pub use record::{encode_kinematic, recording_metadata, KinematicLawMsg, LAW_TOPIC, MARKER_POSE_TOPIC};
pub use sim::{simulate_kinematic, KinematicRun, KinematicSample, PINV_THRESHOLD};
pub use spec::{load_kinematic, pose_from_visp, KinematicScenario, Mount};
pub use summary::{summarize, KinematicRunSummary, KinematicSummary, NO_ARM};
