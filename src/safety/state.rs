//! What one evaluation of the constraints reports.

use nalgebra::Point3;

use crate::robot::JointVector;

/// One constraint's closest pair of bodies (or q3 for the singularity).
#[derive(Debug, Clone, PartialEq)]
pub struct PairReading {
    /// Index of its constraint in [`SafetyState::readings`].
    pub constraint: usize,
    /// The two bodies: a link capsule's name and the other body (a capsule's name,
    /// `table`, the obstacle's name); `["q3", "q3 = 0"]` for the singularity.
    pub between: [&'static str; 2],
    /// Signed margin ρ = distance − clearance (m, or rad for the singularity).
    pub margin: f64,
    /// Witness points on the two bodies, base frame (none for the singularity).
    pub witness: Option<(Point3<f64>, Point3<f64>)>,
    /// ∇_q ρ: how the margin changes with each joint (m/rad, or 1 for the singularity).
    pub gradient: JointVector,
}

/// One named constraint: the minimum of its pairs' margins.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintReading {
    /// `singularity`, `table`, `self_collision` or the obstacle's name.
    pub name: String,
    /// The smallest margin over its pairs (m, or rad); below zero is a violation.
    pub margin: f64,
    /// Whether its field acts now (enabled and some pair inside the influence distance).
    pub active: bool,
    /// The two bodies of the closest pair (see [`PairReading::between`]).
    pub between: [&'static str; 2],
    /// Witness points of the closest pair, base frame (none for the singularity).
    pub witness: Option<(Point3<f64>, Point3<f64>)>,
}

/// The constraints at one instant and the joint velocity their fields ask for.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetyState {
    /// One reading per measured constraint, in the order singularity, table,
    /// self_collision, obstacles.
    pub readings: Vec<ConstraintReading>,
    /// q̇_apf = −Σ ∇_q U over every active pair (rad/s), to be added to the law's q̇_r.
    pub qd_apf: JointVector,
}
