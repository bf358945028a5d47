//! vs6d-sim: a headless batch simulator for visual servoing of a torque-controlled
//! Stäubli TX90 observed by an eye-to-hand stereo rig.
//!
//! The flow runs one way: scenario → solve → simulate → record → plot. The simulation
//! core returns values and never prints or writes files; only the CLI does I/O.

pub mod base64;
pub mod batch;
pub mod calibration;
pub mod control;
pub mod disturbance;
pub mod effect;
pub mod equilibria;
pub mod error;
pub mod field_check;
pub mod imaging;
pub mod kinematic;
pub mod laws;
pub mod limits;
pub mod metric_names;
pub mod moving_target;
pub mod physics;
pub mod plot;
pub mod provenance;
pub mod record;
pub mod report;
pub mod rng;
pub mod robot;
pub mod safety;
pub mod scenario;
pub mod schema;
pub mod sim;
pub mod sweep;
pub mod vision;
pub mod wire;

pub use error::{Error, Result};
