//! The instant of one physics step, as every subsystem of the loop reads it.

use crate::robot::JointVector;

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
