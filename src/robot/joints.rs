//! Joint-space value types and the angle arithmetic on joint coordinates.

/// A vector of one value per joint.
pub type JointVector = nalgebra::Vector6<f64>;
/// A 6×6 joint-space matrix.
pub type JointMatrix = nalgebra::Matrix6<f64>;

/// An angle (or angle difference) wrapped to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if w <= -std::f64::consts::PI {
        w + std::f64::consts::TAU
    } else {
        w
    }
}
