//! A disturbance force on the marker (scenario `[disturbance]`), a world effect
//! ([`crate::effect`]): a constant push in the base frame at the marker's origin over a time
//! window, entering the plant as joint torques τ_ext = J_p(q)ᵀ F from the plant's own model
//! — a world input the controller does not know. Its channel is `/disturbance` and its
//! metric `disturbance_peak_error_px`.

mod force;
mod message;
mod metric;
mod spec;

pub use force::joint_torques;
pub use force::Disturbance;
pub use message::DisturbanceMsg;
pub use spec::DisturbanceSpec;
