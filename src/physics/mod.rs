//! The rapier plant: the simulated TX90 under joint-torque control.
//!
//! [`Plant`] is built from the project's [`RobotModel`](crate::robot::RobotModel), takes a joint
//! torque command each step and exposes only q, q̇ and the applied torque.

mod assembly;
mod config;
mod crba;
mod friction;
mod limit_rows;
mod plant;
mod probe;

pub use config::{Coriolis, PlantConfig, PlantRoute, DEFAULT_DT_S};
pub use plant::{Plant, StepReport, LIMIT_BAND_RAD};
pub use probe::{acceleration_under, LibraryStep};
