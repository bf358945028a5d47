//! The simulation core: one run as a plain function returning a [`Trajectory`], and the
//! metrics computed from it.

pub mod camera_path;
pub mod constraint_metrics;
pub mod joint_ramp;
pub mod law_step;
pub mod mechanism;
pub mod metrics;
pub mod path_shift;
pub mod plan;
pub mod rates;
pub mod run;
pub mod setup;
pub mod stall;
pub mod stop;
pub mod target_servo;
pub mod tracking;
pub mod trajectory;
pub mod turned_goal;

pub use rates::Rates;
pub use run::{simulate, simulate_cancellable, simulate_observed, simulate_with};
pub use setup::{EarlyStop, RunSetup};
pub use stop::Stop;
pub use trajectory::{Event, EventKind, Goal, Sample, Status, Trajectory};
