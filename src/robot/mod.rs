//! The project's own model of the arm (the TX90 by default): what the controller knows about
//! the robot.
//!
//! Read from the URDF with urdf-rs. Forward kinematics, geometric Jacobians, recursive
//! Newton–Euler dynamics, the mass matrix, the inertial-parameter regressor and its friction
//! columns, and the redundancy resolution of an arm with more than six joints. The controller
//! uses only this model and the measured q, q̇; it never reads rapier's state.

mod cache;
mod drives;
mod dynamics;
mod friction_regressor;
mod ik;
mod ik_numeric;
mod joints;
mod kinematics;
mod model;
mod redundancy;
mod regressor;
mod spatial;
mod urdf;

pub use cache::{known_arms, robots_cache};
pub use dynamics::{
    backward_pass, bias_torque, coriolis_matrix, forward_dynamics, forward_pass_with, gravity_torque,
    inverse_dynamics, mass_matrix, mass_matrix_diagonal, rnea_reference,
};
pub use friction_regressor::{
    coulomb_index, friction_products, model_friction, smoothed_sign, viscous_index, FrictionParameters,
};
pub use ik::{has_closed_form, solve_all, solve_branch, IkBranch, IkSolution};
pub use ik_numeric::{solve_near, solve_nearest, solve_numeric, NumericIkOptions};
pub use joints::{wrap_angle, JointMatrix, JointMatrixN, JointVector, JointVectorN};
pub use kinematics::{frame_jacobian, frame_pose, jacobian_at, link_poses, parent_from_link, FrameJacobian};
pub use model::{DriveSources, FixedFrame};
pub use model::{Inertial, Joint, RobotModel, DOF, SUPPORTED_DOF};
pub use redundancy::{null_space_projector, right_pseudo_inverse, task_priority, SecondaryTask};
pub use regressor::{regressor, regressor_products, ParameterVector, N_PARAMS};
pub use spatial::{Motion, SpatialInertia};
