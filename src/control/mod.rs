//! The joint torque controller, the feature Kalman filter and the limit on q̇_r's change.

pub mod feature_filter;
pub mod rate_limit;
pub mod sliding_mode;

pub use sliding_mode::{ControllerMode, ControllerSpec, FrictionVelocity, JointController, SlidingReference};
