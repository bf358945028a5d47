//! The simulation core: one run as a plain function returning a [`Trajectory`], and the
//! metrics computed from it.
//!
//! The loop ([`simulate`]) is four subsystems stepped in the order ARCHITECTURE.md draws: sensing,
//! servo, drive and log; [`plan`] builds every run's [`RunSetup`] once. The modules are private:
//! what the rest of the crate uses is re-exported here.

mod camera_path;
mod detector_tally;
mod drive;
mod early_stop;
mod instant;
mod joint_ramp;
mod law_step;
mod log;
mod markers;
pub mod metrics;
mod plan;
mod rates;
mod run;
mod sensing;
mod sensor;
mod servo;
mod setup;
mod stop;
mod target_goal;
mod target_servo;
mod trajectory;
mod turned_goal;

pub use detector_tally::{DetectorMetrics, DetectorTally};
pub use law_step::{command_ratio, law_step, LawScratch, LawStep, LawStepInput};
pub use markers::{eye_in_hand_jacobian, Markers};
pub use plan::{camera_error_references, plan, plan_laws, run_stem, RunId};
pub use rates::Rates;
pub use run::{simulate, simulate_cancellable, simulate_observed, simulate_with};
pub use setup::{EarlyStop, RunSetup, TargetSetup};
pub use stop::Stop;
pub use target_servo::{goal_rate, GOAL_RATE_STEP_S};
pub use trajectory::{
    ConstraintSample, Event, EventKind, Goal, RecordedFrame, Sample, Status, TargetSample, Trajectory,
};
pub use turned_goal::turn_about_normal;
