//! The joint torque controller and the feature Kalman filter.

pub mod feature_filter;
pub mod sliding_mode;

pub use sliding_mode::{ControllerMode, ControllerSpec, FrictionVelocity, JointController, SlidingReference};
