//! The simulation core: one run as a plain function returning a [`Trajectory`], and the
//! metrics computed from it.
//!
//! The loop ([`run`]) is four subsystems stepped in DESIGN §1's order: [`sensing`], [`servo`],
//! [`drive`] and [`log`]; [`plan`] builds every run's [`RunSetup`] once.

pub mod camera_path;
pub mod drive;
pub mod early_stop;
pub mod instant;
pub mod joint_ramp;
pub mod law_step;
pub mod log;
pub mod markers;
pub mod metrics;
pub mod plan;
pub mod rates;
pub mod run;
pub mod sensing;
pub mod servo;
pub mod setup;
pub mod stop;
pub mod target_goal;
pub mod target_servo;
pub mod trajectory;
pub mod turned_goal;

pub use rates::Rates;
pub use run::{simulate, simulate_cancellable, simulate_observed, simulate_with};
pub use setup::{EarlyStop, RunSetup};
pub use stop::Stop;
pub use trajectory::{Event, EventKind, Goal, Sample, Status, Trajectory};
