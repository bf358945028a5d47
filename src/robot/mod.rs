//! The project's own model of the TX90: what the controller knows about the robot.
//!
//! Read from the URDF with urdf-rs. Forward kinematics, geometric Jacobians, recursive
//! Newton–Euler dynamics, the mass matrix and the inertial-parameter regressor. The
//! controller uses only this model and the measured q, q̇; it never reads rapier's state.

pub mod dynamics;
pub mod ik;
pub mod kinematics;
pub mod model;
pub mod regressor;
pub mod spatial;

pub use model::{Inertial, Joint, RobotModel, DOF};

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
