//! The plant's settings: solver effort, which real-robot effects are on, what it carries
//! and when its drives trip. The one definition: a scenario's `[plant]` table is this struct.
//! The time step is not here: it is the loop's `timing.physics_dt_s`, passed to
//! [`Plant::new`](super::Plant::new).

use serde::{Deserialize, Serialize};

/// The default physics step (s): 1 ms, the paper's torque-control period. A scenario's
/// `timing.physics_dt_s` defaults to it.
pub const DEFAULT_DT_S: f64 = 0.001;

/// Settings of the simulated plant. Plain `Copy` data; every field documents its default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantConfig {
    /// rapier's `num_solver_iterations` (default: `1`; rapier's own default is 4).
    ///
    /// For a multibody these are substeps: each one re-assembles and re-factorises the joint-space
    /// mass matrix and takes a semi-implicit Euler step of `dt / solver_iterations`, so the cost
    /// grows about linearly with it. `1` costs about a third as much per step (≈ 15 µs against
    /// ≈ 46 µs here) and gives the same one-step accelerations to 1e-3 (see
    /// `tests/plant_matches_model.rs`), but integrates the whole `dt` in one Euler step: a 2 s
    /// free swing loses 0.6 % of its peak kinetic energy instead of 0.2 %, and a joint hitting
    /// its limit at 2.6 rad/s overshoots it by ≈ 2 mrad instead of ≈ 2e-7 rad. Under the
    /// closed loop this does not show: all 22 runs of the paper batch give the same status and
    /// metrics at 1 and 4 (convergence times within 0.01 s, line deviations within 0.03 mm),
    /// and `tests/solver_iterations.rs` checks Test 1's 6DVS run point by point (marker paths
    /// within 0.1 mm: 0.055 mm measured; convergence within 0.01 s).
    pub solver_iterations: usize,
    /// Joint friction on or off (default: `true`).
    pub friction: bool,
    /// Multiplies every joint's viscous and Coulomb coefficient from the URDF (default: `1.0`).
    pub friction_scale: f64,
    /// Velocity scale ε (rad/s) of the smoothed Coulomb friction F_c·tanh(q̇/ε) (default: `0.01`).
    pub coulomb_smoothing_rad_s: f64,
    /// Clip the commanded torque at each joint's ±`max_torque` (default: `true`).
    pub torque_saturation: bool,
    /// Enforce the joints' position limits with rapier limit constraints (default: `true`).
    pub joint_limits: bool,
    /// A payload (kg) at the marker origin that the plant carries and the controller's model
    /// does not know (default: `0.0`, none).
    pub payload_kg: f64,
    /// Torque saturation lasting longer than this without a break trips the drives and ends
    /// the run as diverged (s) (default: `1.0`). The plant only reports saturation; the loop
    /// applies this limit.
    pub saturation_limit_s: f64,
    /// How the Coriolis, centrifugal and gyroscopic terms enter the step (default:
    /// `"explicit"`, the model's RNEA; `"implicit"` is rapier's own). See [`Coriolis`].
    pub coriolis: Coriolis,
    /// Which code advances the multibody (default: `"direct"`). See [`PlantRoute`].
    pub route: PlantRoute,
}

/// How the plant's step treats the velocity-product terms C(q, q̇)q̇ (Coriolis, centrifugal,
/// gyroscopic).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coriolis {
    /// rapier's linearised-implicit term: the step solves with M + armature + h·damping plus
    /// the derivative of the gyroscopic and Coriolis forces times h (a second matrix and a
    /// second LU per substep), with a fall-back to the plain matrix when that would inject
    /// energy. Bit-identical to rapier's pipeline; the only choice on the pipeline route.
    Implicit,
    /// An explicit term, as MuJoCo's Euler integrator: q̈ = (M + armature + h·damping)⁻¹
    /// (τ − C(q, q̇)q̇ − g(q) − damping·q̇) with M, C q̇ and g from the plant model's RNEA
    /// and one LU. Only on the direct route. The default since issue 22: its q̈ is the model's
    /// (to 4e-15, against 3–4e-4 for the implicit term at q̇ ≈ 1 rad/s), it costs about a third
    /// of the implicit step and allocates nothing, and its closed-loop runs stay closer to the
    /// implicit ones than 1 and 4 implicit iterations do to each other
    /// (`tests/plant_coriolis.rs`).
    #[default]
    Explicit,
}

/// Which code advances the multibody each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlantRoute {
    /// The plant drives rapier's multibody stages itself: forward kinematics once per substep,
    /// limit rows only for joints past a limit, no colliders, CCD, islands or events. With
    /// `coriolis = "implicit"` its q and q̇ are bit-identical to the pipeline's.
    #[default]
    Direct,
    /// rapier's whole `PhysicsWorld::step` (the route before issue 22), kept to measure the
    /// direct route against, and for a future table that needs colliders (contact with the table
    /// top): contacts go through the pipeline.
    Pipeline,
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            solver_iterations: 1,
            friction: true,
            friction_scale: 1.0,
            coulomb_smoothing_rad_s: 0.01,
            torque_saturation: true,
            joint_limits: true,
            payload_kg: 0.0,
            saturation_limit_s: 1.0,
            coriolis: Coriolis::Explicit,
            route: PlantRoute::Direct,
        }
    }
}
