//! The instant of one physics step, as every subsystem of the loop reads it.

use crate::effect;
use crate::robot::{JointVector, RobotModel};

/// Physics step `k` at time `t`, with the plant's joint state at its start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instant {
    /// The step.
    pub k: usize,
    /// Its time (s).
    pub t: f64,
    /// Joint angles (rad).
    pub q: JointVector,
    /// Joint velocities (rad/s).
    pub qd: JointVector,
}

impl Instant {
    /// This instant as a world effect sees it, on the plant's `model`.
    pub fn world<'a>(&'a self, model: &'a RobotModel) -> effect::WorldInstant<'a> {
        effect::WorldInstant { model, q: &self.q, t: self.t }
    }
}
