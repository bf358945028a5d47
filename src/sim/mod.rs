//! The simulation core: one run as a plain function returning a [`Trajectory`], and the
//! metrics computed from it.

pub mod claims;
pub mod metrics;
pub mod plan;
pub mod run;
pub mod stop;
pub mod trajectory;

pub use run::{simulate, simulate_observed, simulate_with, RunSpec};
pub use stop::Stop;
pub use trajectory::{Event, EventKind, Goal, Sample, Status, Trajectory};
