//! Joint-space value types and the angle arithmetic on joint coordinates.

/// A vector of one value per joint of a six-joint arm (the TX90, the UR5).
pub type JointVector = nalgebra::Vector6<f64>;
/// A 6×6 joint-space matrix.
pub type JointMatrix = nalgebra::Matrix6<f64>;
/// A vector of one value per joint of an N-joint arm: the robot's functions are generic over
/// N and monomorphised per arm; `JointVectorN<6>` is [`JointVector`].
pub type JointVectorN<const N: usize> = nalgebra::SVector<f64, N>;
/// An N×N joint-space matrix; `JointMatrixN<6>` is [`JointMatrix`].
pub type JointMatrixN<const N: usize> = nalgebra::SMatrix<f64, N, N>;

/// An angle (or angle difference) wrapped to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if w <= -std::f64::consts::PI {
        w + std::f64::consts::TAU
    } else {
        w
    }
}
