//! The project's own model of the TX90: what the controller knows about the robot.
//!
//! Read from the URDF with urdf-rs. Forward kinematics, geometric Jacobians, recursive
//! Newton–Euler dynamics, the mass matrix, the inertial-parameter regressor and its friction columns. The
//! controller uses only this model and the measured q, q̇; it never reads rapier's state.

pub mod drives;
pub mod dynamics;
pub mod friction_regressor;
pub mod ik;
pub mod joints;
pub mod kinematics;
pub mod model;
pub mod regressor;
pub mod spatial;
mod urdf;

pub use joints::{wrap_angle, JointMatrix, JointVector};
pub use model::{Inertial, Joint, RobotModel, DOF};
