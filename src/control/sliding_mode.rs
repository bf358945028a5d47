//! The adaptive second-order sliding-mode controller (docs/laws.md, the paper's ref. [27]),
//! split in its two halves: the task-space reference ẋ_r built from the feature error, and
//! the joint torque law that tracks q̇_r = J_s⁺ ẋ_r.
//!
//! ```text
//! S    = Δẋ + αΔx
//! S_d  = S(t0)·exp(−κ(t − t0))
//! S_δ  = S − S_d
//! ẋ_r  = ẋ_d − αΔx + S_d − γ ∫ tanh(β_s S_δ) dt
//! S_q  = q̇ − q̇_r
//! τ    = −K_d S_q + Y_r θ̂ ,   θ̂̇ = −Γ Y_rᵀ S_q
//! ```
//!
//! with Y_r θ = M(q) q̈_r + C(q, q̇) q̇_r + g(q) and, with `friction_adaptation`, also the
//! joints' friction F(q̇_r) = B q̇_r + F_c tanh(q̇_r/ε) (per-joint viscous and Coulomb columns,
//! [`crate::robot::friction_regressor`]). The friction columns take the reference velocity
//! q̇_r by default: friction is monotone in velocity, so the left-over S_qᵀ(F(q̇) − F(q̇_r)) is
//! ≥ 0 and only adds damping to V̇ = −S_qᵀ K_d S_q, whereas F̂(q̇) at the measured velocity
//! feeds back −F̂ and an over-estimate F̂_c > F_c is a negative damper of (F̂_c − F_c)/ε near
//! rest. Features of mixed units (px, rad) are
//! divided by a per-component unit inside tanh and multiplied back outside, so γ and β_s
//! read the same for every law.

use nalgebra::{DVector, SVector};
use serde::{Deserialize, Serialize};

use crate::field_check::{non_negative, positive};
use crate::robot::{friction_products, FrictionParameters};
use crate::robot::{gravity_torque, mass_matrix_diagonal};
use crate::robot::{regressor_products, N_PARAMS};
use crate::robot::{JointVector, RobotModel};

/// Which joint torque law closes the inner loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerMode {
    /// τ = −K_d S_q + Y_r θ̂ with online adaptation of θ̂ (the paper's controller).
    AdaptiveSlidingMode,
    /// τ = −K_d (q̇ − q̇_r) + g(q): velocity tracking with gravity compensation only.
    PdGravity,
}

/// Which joint velocity the friction columns of the regressor are evaluated at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionVelocity {
    /// The reference q̇_r (Slotine–Li's form, and what the adaptation law's V̇ ≤ 0 needs
    /// nothing more for).
    #[default]
    Reference,
    /// The measured q̇: exact cancellation when θ̂_f is right, anti-damping when too large.
    Measured,
}

/// Gains of the controller (scenario `[controller]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSpec {
    /// Joint torque law.
    pub mode: ControllerMode,
    /// α: decay rate of the feature error on the sliding surface (1/s).
    pub alpha_per_s: f64,
    /// κ: decay rate of the desired surface S_d (1/s).
    pub kappa_per_s: f64,
    /// γ: gain of the integral of tanh(β_s S_δ), in feature units per s² (scaled by unit).
    pub gamma_per_s2: f64,
    /// β_s: sharpness of tanh, per (feature unit per s).
    pub beta_s: f64,
    /// K_d: fixed joint damping gains (N·m·s/rad). When absent, K_d = bandwidth · diag M(q),
    /// refreshed at every law update, so every joint tracks q̇_r at the same bandwidth
    /// whatever its inertia (the TX90's wrist links are 10⁴ times lighter than its arm).
    pub kd: Option<[f64; 6]>,
    /// Velocity-tracking bandwidth used when `kd` is absent (1/s); keep it well below
    /// 1/control period.
    pub bandwidth_per_s: f64,
    /// Γ: adaptation gain (scalar times identity; 0 disables adaptation).
    pub adaptation_gain: f64,
    /// Damping of the pseudo-inverse J_s⁺ (relative to the largest singular value).
    pub pinv_damping: f64,
    /// q̇_r is scaled down uniformly to stay below this fraction of each joint's max speed.
    pub max_speed_fraction: f64,
    /// Add per-joint viscous and smoothed-Coulomb friction parameters θ̂_f to the adaptive
    /// controller's θ̂, starting from zero, and adapt them (default: `true`). On, the paper
    /// batch keeps every verdict and gains one (Test 2's literal PBVS bend, whose nominal line
    /// deviation was mostly friction), and Test 4's 6DVS disturbance falls by an order of
    /// magnitude (docs/findings.md has today's figures).
    pub friction_adaptation: bool,
    /// Γ_f: adaptation gain of the friction parameters (default: `500`, chosen on Test 4:
    /// a larger gain learns the friction faster and leaves less of 6DVS's position
    /// disturbance; run `test4_decoupling.toml` with another gain to see by how much).
    pub friction_adaptation_gain: f64,
    /// ε of the friction columns' tanh(v/ε) (rad/s) (default: `0.01`, the plant's default
    /// `coulomb_smoothing_rad_s`).
    pub friction_smoothing_rad_s: f64,
    /// The velocity the friction columns take (default: `"reference"`). See
    /// [`FrictionVelocity`].
    pub friction_velocity: FrictionVelocity,
    /// Each joint's rated acceleration (rad/s²): q̇_r then changes by at most this per second
    /// ([`super::rate_limit`]). Absent (the default): q̇_r reaches each law output within one
    /// law period.
    pub max_accel_rad_s2: Option<[f64; 6]>,
}

impl Default for ControllerSpec {
    fn default() -> Self {
        Self {
            mode: ControllerMode::AdaptiveSlidingMode,
            alpha_per_s: 0.4,
            kappa_per_s: 2.0,
            gamma_per_s2: 0.02,
            beta_s: 1.0,
            kd: None,
            bandwidth_per_s: 300.0,
            adaptation_gain: 20.0,
            pinv_damping: 1e-3,
            max_speed_fraction: 0.5,
            friction_adaptation: true,
            friction_adaptation_gain: 500.0,
            friction_smoothing_rad_s: 0.01,
            friction_velocity: FrictionVelocity::Reference,
            max_accel_rad_s2: None,
        }
    }
}

impl ControllerSpec {
    /// Check every gain; the error names the field.
    pub fn check(&self) -> Result<(), (String, String)> {
        let (pos, nonneg) = (positive, non_negative);
        pos("controller.alpha_per_s", self.alpha_per_s)?;
        pos("controller.kappa_per_s", self.kappa_per_s)?;
        nonneg("controller.gamma_per_s2", self.gamma_per_s2)?;
        pos("controller.beta_s", self.beta_s)?;
        for (i, k) in self.kd.iter().flatten().enumerate() {
            pos(&format!("controller.kd.{i}"), *k)?;
        }
        pos("controller.bandwidth_per_s", self.bandwidth_per_s)?;
        for (i, a) in self.max_accel_rad_s2.iter().flatten().enumerate() {
            pos(&format!("controller.max_accel_rad_s2.{i}"), *a)?;
        }
        nonneg("controller.adaptation_gain", self.adaptation_gain)?;
        nonneg("controller.pinv_damping", self.pinv_damping)?;
        nonneg("controller.friction_adaptation_gain", self.friction_adaptation_gain)?;
        pos("controller.friction_smoothing_rad_s", self.friction_smoothing_rad_s)?;
        if !(self.max_speed_fraction > 0.0 && self.max_speed_fraction <= 1.0) {
            return Err((
                "controller.max_speed_fraction".into(),
                format!("must lie in (0, 1], got {}", self.max_speed_fraction),
            ));
        }
        Ok(())
    }
}

/// The task-space half: builds ẋ_r from Δx and Δẋ; reset at t0 and at a setpoint change.
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingReference {
    t0: f64,
    s0: DVector<f64>,
    integral: DVector<f64>,
    started: bool,
    /// Buffers of one update (S, S_d, the unit-scaled S_δ), kept so that an update allocates
    /// only its output ẋ_r.
    scratch: [DVector<f64>; 3],
}

/// One evaluation of the sliding reference, for recording.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceOutput {
    /// ẋ_r (feature units per s).
    pub xdot_r: DVector<f64>,
    /// ‖S‖ of the sliding surface, unit-scaled.
    pub s_norm: f64,
    /// ‖S_δ‖, unit-scaled.
    pub s_delta_norm: f64,
}

impl SlidingReference {
    /// A reference for `n` features, started on the first call.
    pub fn new(n: usize) -> Self {
        Self {
            t0: 0.0,
            s0: DVector::zeros(n),
            integral: DVector::zeros(n),
            started: false,
            scratch: std::array::from_fn(|_| DVector::zeros(n)),
        }
    }

    /// Restart S_d and the integral at the next call (a new setpoint).
    pub fn restart(&mut self) {
        self.started = false;
    }

    /// Become a copy of `other`, reusing this one's buffers when the sizes agree (the loop
    /// copies the reference at every law update).
    pub fn copy_from(&mut self, other: &SlidingReference) {
        self.t0 = other.t0;
        self.started = other.started;
        for (mine, theirs) in [(&mut self.s0, &other.s0), (&mut self.integral, &other.integral)] {
            if mine.len() == theirs.len() {
                mine.copy_from(theirs);
            } else {
                *mine = theirs.clone();
            }
        }
    }

    /// ẋ_r at time `t` from the error Δx and its rate Δẋ (ẋ_d = 0: a fixed goal).
    pub fn update(
        &mut self,
        spec: &ControllerSpec,
        t: f64,
        dt: f64,
        dx: &DVector<f64>,
        dx_dot: &DVector<f64>,
        units: &DVector<f64>,
    ) -> ReferenceOutput {
        self.update_tracking(spec, t, dt, dx, dx_dot, units, None)
    }

    /// ẋ_r for a moving goal: with `goal_rate` = ∂e/∂t, the part of the error's rate due to
    /// the goal's own motion, Δẋ = J_s q̇ + ∂e/∂t and ẋ_d = −∂e/∂t, so that J_s q̇ = ẋ_r gives
    /// the error the surface's dynamics whatever the goal does. `dx_dot` is J_s q̇.
    ///
    /// Element by element in place (the same arithmetic, in the same order, as the vector
    /// expressions in the comments).
    #[allow(clippy::too_many_arguments)]
    pub fn update_tracking(
        &mut self,
        spec: &ControllerSpec,
        t: f64,
        dt: f64,
        dx: &DVector<f64>,
        dx_dot: &DVector<f64>,
        units: &DVector<f64>,
        goal_rate: Option<&DVector<f64>>,
    ) -> ReferenceOutput {
        let mut xdot_r = DVector::zeros(dx.len());
        let (s_norm, s_delta_norm) =
            self.update_tracking_into(spec, t, dt, dx, dx_dot, units, goal_rate, &mut xdot_r);
        ReferenceOutput { xdot_r, s_norm, s_delta_norm }
    }

    /// [`SlidingReference::update_tracking`] with ẋ_r written into `xdot_r` (resized only if
    /// its length differs), returning ‖S‖ and ‖S_δ‖: the loop recycles ẋ_r's buffer, so an
    /// update allocates nothing.
    #[allow(clippy::too_many_arguments)]
    pub fn update_tracking_into(
        &mut self,
        spec: &ControllerSpec,
        t: f64,
        dt: f64,
        dx: &DVector<f64>,
        dx_dot: &DVector<f64>,
        units: &DVector<f64>,
        goal_rate: Option<&DVector<f64>>,
        xdot_r: &mut DVector<f64>,
    ) -> (f64, f64) {
        let n = dx.len();
        if xdot_r.len() != n {
            *xdot_r = DVector::zeros(n);
        }
        if self.scratch.iter().any(|b| b.len() != n) {
            self.scratch = std::array::from_fn(|_| DVector::zeros(n));
        }
        let [s, s_d, scaled_delta] = &mut self.scratch;
        // S = Δẋ + α Δx, with Δẋ = J_s q̇ + ∂e/∂t.
        for i in 0..n {
            let rate = match goal_rate {
                Some(r) => dx_dot[i] + r[i],
                None => dx_dot[i],
            };
            s[i] = rate + dx[i] * spec.alpha_per_s;
        }
        if !self.started || self.s0.len() != n {
            self.t0 = t;
            self.s0 = s.clone();
            self.integral = DVector::zeros(n);
            self.started = true;
        }
        // S_d = S(t0) e^(−κ(t − t0)); S_δ = S − S_d; ∫ += tanh(β S_δ/units)·units·dt.
        let decay = (-spec.kappa_per_s * (t - self.t0)).exp();
        for i in 0..n {
            s_d[i] = self.s0[i] * decay;
            scaled_delta[i] = (s[i] - s_d[i]) / units[i];
            self.integral[i] += (spec.beta_s * scaled_delta[i]).tanh() * units[i] * dt;
        }
        // ẋ_r = −α Δx + S_d − γ ∫ (− ∂e/∂t).
        for i in 0..n {
            let x = -dx[i] * spec.alpha_per_s + s_d[i] - self.integral[i] * spec.gamma_per_s2;
            xdot_r[i] = match goal_rate {
                Some(r) => x - r[i],
                None => x,
            };
        }
        let s_delta_norm = scaled_delta.norm();
        for i in 0..n {
            scaled_delta[i] = s[i] / units[i];
        }
        (scaled_delta.norm(), s_delta_norm)
    }
}

/// The joint half: tracks q̇_r with −K_d S_q + Y_r θ̂ (or PD + gravity).
#[derive(Debug, Clone, PartialEq)]
pub struct JointController {
    spec: ControllerSpec,
    theta_hat: SVector<f64, N_PARAMS>,
    /// θ̂_f: the joints' viscous coefficients then Coulomb levels; zero and unused unless
    /// `friction_adaptation`.
    friction_hat: FrictionParameters,
    kd: JointVector,
}

/// One evaluation of the joint controller, for recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueOutput {
    /// Commanded torque (before the plant's saturation), N·m.
    pub tau: JointVector,
    /// ‖S_q‖ = ‖q̇ − q̇_r‖ (rad/s).
    pub s_q_norm: f64,
}

impl JointController {
    /// A controller whose initial parameter estimate θ̂ is that of `model`.
    pub fn new(spec: &ControllerSpec, model: &RobotModel) -> Self {
        let kd = spec.kd.map(JointVector::from).unwrap_or_else(|| JointVector::repeat(spec.bandwidth_per_s));
        Self {
            spec: spec.clone(),
            theta_hat: SVector::from_iterator(model.parameters().iter().copied()),
            friction_hat: FrictionParameters::zeros(),
            kd,
        }
    }

    /// Refresh the configuration-dependent gains K_d = bandwidth · diag M(q) (no-op with fixed
    /// gains). A positive diagonal K_d(q) keeps V̇ = −S_qᵀ K_d S_q ≤ 0.
    pub fn update_gains(&mut self, model: &RobotModel, q: &JointVector) {
        if self.spec.kd.is_none() {
            self.kd = mass_matrix_diagonal(model, q) * self.spec.bandwidth_per_s;
        }
    }

    /// The damping gains in force.
    pub fn kd(&self) -> &JointVector {
        &self.kd
    }

    /// The current parameter estimate θ̂.
    pub fn theta_hat(&self) -> &SVector<f64, N_PARAMS> {
        &self.theta_hat
    }

    /// The current friction estimate θ̂_f (viscous coefficients, then Coulomb levels; all zero
    /// without `friction_adaptation`).
    pub fn friction_hat(&self) -> &FrictionParameters {
        &self.friction_hat
    }

    /// Torque for measured (q, q̇) and reference (q̇_r, q̈_r); adapts θ̂ over `dt`.
    pub fn torque(
        &mut self,
        model: &RobotModel,
        q: &JointVector,
        qd: &JointVector,
        qd_r: &JointVector,
        qdd_r: &JointVector,
        dt: f64,
    ) -> TorqueOutput {
        let s_q = qd - qd_r;
        let damping = -self.kd.component_mul(&s_q);
        let tau = match self.spec.mode {
            ControllerMode::PdGravity => damping + gravity_torque(model, q),
            ControllerMode::AdaptiveSlidingMode => {
                // Y_r θ̂ and Y_rᵀ S_q in O(n); the 6×66 Y_r itself is never needed.
                let products = regressor_products(model, q, qd, qd_r, qdd_r, &self.theta_hat, &s_q);
                if self.spec.adaptation_gain > 0.0 {
                    self.theta_hat -= products.yt_s * (self.spec.adaptation_gain * dt);
                }
                let mut tau = damping + products.y_theta;
                if self.spec.friction_adaptation {
                    let v = match self.spec.friction_velocity {
                        FrictionVelocity::Reference => qd_r,
                        FrictionVelocity::Measured => qd,
                    };
                    let eps = self.spec.friction_smoothing_rad_s;
                    let (y_f_theta, y_f_t_s) = friction_products(v, eps, &self.friction_hat, &s_q);
                    tau += y_f_theta;
                    // θ̂_f stays physical (b, F_c ≥ 0): the projection onto the orthant only
                    // removes the part of the step that would leave it, which keeps V̇ ≤ 0
                    // since the true θ_f lies inside.
                    let gain = self.spec.friction_adaptation_gain * dt;
                    self.friction_hat = (self.friction_hat - y_f_t_s * gain).map(|p| p.max(0.0));
                }
                tau
            }
        };
        TorqueOutput { tau, s_q_norm: s_q.norm() }
    }
}
