//! The joint torque controller, the feature Kalman filter and the limit on q̇_r's change.

mod feature_filter;
mod rate_limit;
mod sliding_mode;

pub use feature_filter::{FeatureFilter, FeatureFilterSpec, FilterMode};
pub use rate_limit::limit_change;
pub use sliding_mode::ReferenceOutput;
pub use sliding_mode::{ControllerMode, ControllerSpec, FrictionVelocity, JointController, SlidingReference};
