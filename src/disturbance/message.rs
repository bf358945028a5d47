//! `/disturbance`: the force on the marker and the joint torques it exerts, at each recorded
//! sample of a run with a disturbance.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::wire::Vector3Msg;

/// The topic.
pub const TOPIC: &str = "/disturbance";
/// The schema name.
pub const SCHEMA: &str = "vs6d.Disturbance";

/// The disturbance at one sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.Disturbance")]
pub struct DisturbanceMsg {
    /// Simulated time (s).
    pub t: f64,
    /// Whether the force acts.
    pub active: bool,
    /// The force at the marker's origin, base frame (N; zero outside its window).
    pub force_n: Vector3Msg,
    /// τ_ext = J_p(q)ᵀ F, per joint (N·m).
    pub tau_ext_nm: [f64; 6],
}
