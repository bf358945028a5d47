//! One law update, the same in the loop and in `bench`: law → J_s → sliding reference →
//! (damped) inverse → speed limit.

use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

use crate::control::ReferenceOutput;
use crate::control::{ControllerSpec, SlidingReference};
use crate::error::{Error, Result};
use crate::laws::{joint_reference_with, limit_speed, visual_jacobian_into, InverseScratch};
use crate::laws::{Inverse, Law, LawContext, LawEval};
use crate::robot::JointVector;
use crate::vision::StereoObservation;

/// What one law update gives the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct LawStep {
    /// The law's features, error and image Jacobian.
    pub eval: LawEval,
    /// ẋ_r and the sliding-surface norms.
    pub reference: ReferenceOutput,
    /// q̇_r, scaled down to the speed limit (rad/s).
    pub qd_r: JointVector,
    /// ρ = ‖J_s J_s⁺ e‖ / ‖e‖ (unit-scaled e): the share of the error the law's own command
    /// would remove at unit gain. 1 for a square law with an exact inverse; near 0 when the
    /// law has stopped commanding motion although e ≠ 0 (a local minimum: J_s⁺ e ≈ 0).
    pub command_ratio: f64,
}

/// The inputs of one law update that come from the robot and the controller.
#[derive(Debug, Clone, Copy)]
pub struct LawStepInput<'a> {
    /// The marker Jacobian J(q) of the controller's model, [v; ω] in the base frame.
    pub robot_jacobian: &'a Matrix6<f64>,
    /// Measured joint velocities (rad/s), for Δẋ = J_s q̇.
    pub qd: &'a JointVector,
    /// The controller's gains and limits.
    pub controller: &'a ControllerSpec,
    /// Each joint's maximum speed (rad/s) in the controller's model.
    pub max_speeds: &'a JointVector,
    /// The time of the update (s).
    pub t: f64,
    /// The law period (s).
    pub dt: f64,
    /// The law's feature units ([`Law::units`], taken once per run).
    pub units: &'a DVector<f64>,
    /// ∂e/∂t, the error's rate due to a moving goal (feed-forward); None for a fixed goal.
    pub goal_rate: Option<&'a DVector<f64>>,
    /// Joint velocities the safety fields add to J_s⁺ ẋ_r before the speed limit (rad/s).
    pub qd_field: Option<&'a JointVector>,
}

/// The buffers of one law update, kept by the loop between updates so that the update
/// allocates nothing beyond its outputs (the law's s, e and J_img, and ẋ_r).
#[derive(Debug, Clone)]
pub struct LawScratch {
    /// The sliding reference after the last update (the loop swaps it in only if the step is
    /// used: a held step must not advance the integral).
    pub next_reference: SlidingReference,
    j_s: DMatrix<f64>,
    qd: DVector<f64>,
    dx_dot: DVector<f64>,
    /// ẋ_r's buffer: handed out in [`LawStep::reference`], handed back by [`LawScratch::recycle`].
    xdot_r: DVector<f64>,
    inverse: InverseScratch,
}

impl LawScratch {
    /// Buffers for a law of `n` features.
    pub fn new(n: usize) -> Self {
        Self {
            next_reference: SlidingReference::new(n),
            j_s: DMatrix::zeros(n, 6),
            qd: DVector::zeros(6),
            dx_dot: DVector::zeros(n),
            xdot_r: DVector::zeros(n),
            inverse: InverseScratch::default(),
        }
    }

    /// Take back a vector of ẋ_r's length (the previous step's ẋ_r, no longer needed) as the
    /// next update's buffer.
    pub fn recycle(&mut self, xdot_r: DVector<f64>) {
        self.xdot_r = xdot_r;
    }
}

/// Evaluate `law` at `current` and turn its error into q̇_r (eqs. 20–21 with the sliding
/// reference of §7). `reference` is not changed: a held step (an error) must not advance
/// its integral, so the update goes to `scratch.next_reference`, which the caller swaps in
/// when it uses the step.
pub fn law_step(
    law: &dyn Law,
    ctx: &LawContext,
    current: &StereoObservation,
    reference: &SlidingReference,
    input: &LawStepInput,
    scratch: &mut LawScratch,
) -> Result<LawStep> {
    let eval = law.evaluate(ctx, current)?;
    visual_jacobian_into(&eval.j_img, input.robot_jacobian, &mut scratch.j_s);
    let j_s = &scratch.j_s;
    scratch.qd.copy_from_slice(input.qd.as_slice());
    if scratch.dx_dot.len() != j_s.nrows() {
        scratch.dx_dot = DVector::zeros(j_s.nrows());
    }
    j_s.mul_to(&scratch.qd, &mut scratch.dx_dot);
    let dx_dot = &scratch.dx_dot;
    // A non-finite law output must not reach the sliding reference: its integral would
    // carry the NaN into every later step.
    usable_law_output(&eval.s, &eval.e, j_s, dx_dot)?;
    let next_reference = &mut scratch.next_reference;
    next_reference.copy_from(reference);
    let (s_norm, s_delta_norm) = next_reference.update_tracking_into(
        input.controller,
        input.t,
        input.dt,
        &eval.e,
        dx_dot,
        input.units,
        input.goal_rate,
        &mut scratch.xdot_r,
    );
    let out = ReferenceOutput { xdot_r: std::mem::take(&mut scratch.xdot_r), s_norm, s_delta_norm };
    let damping = match law.inverse() {
        Inverse::Exact => 0.0,
        Inverse::Damped => input.controller.pinv_damping,
    };
    let mut qd = joint_reference_with(j_s, &out.xdot_r, damping, &mut scratch.inverse)?;
    if let Some(field) = input.qd_field {
        qd += field;
    }
    let qd_r = limit_speed(&qd, input.max_speeds, input.controller.max_speed_fraction);
    let command_ratio = command_ratio(j_s, &eval.e, input.units, damping);
    Ok(LawStep { eval, reference: out, qd_r, command_ratio })
}

/// ρ = ‖Ĵ Ĵ⁺ ê‖ / ‖ê‖ with ê = e/units and Ĵ = J_s/units (rows), Ĵ⁺ the same damped inverse
/// the loop uses ([`joint_reference`]). An exact inverse gives 1; an error of zero gives 1
/// (nothing is left to command); a singular J_s gives 0 (nothing can be commanded). Built
/// from 6 × 6 sums over the rows, so it allocates nothing at the law's rate.
pub fn command_ratio(j_s: &DMatrix<f64>, e: &DVector<f64>, units: &DVector<f64>, damping: f64) -> f64 {
    if damping == 0.0 && j_s.nrows() == 6 {
        return 1.0;
    }
    let mut jtj = Matrix6::<f64>::zeros();
    let mut jte = Vector6::<f64>::zeros();
    let mut e_norm2 = 0.0;
    for i in 0..j_s.nrows() {
        let row: Vector6<f64> = Vector6::from_fn(|k, _| j_s[(i, k)] / units[i]);
        let e_i = e[i] / units[i];
        jtj += row * row.transpose();
        jte += row * e_i;
        e_norm2 += e_i * e_i;
    }
    if e_norm2 == 0.0 {
        return 1.0;
    }
    let scale = jtj.diagonal().max().max(1e-300);
    for k in 0..6 {
        jtj[(k, k)] += damping * damping * scale;
    }
    let Some(q) = jtj.cholesky().map(|c| c.solve(&jte)) else { return 0.0 };
    // ‖Ĵ q‖² = qᵀ (ĴᵀĴ) q, with the undamped ĴᵀĴ.
    let mut fitted2 = 0.0;
    for i in 0..j_s.nrows() {
        let row: Vector6<f64> = Vector6::from_fn(|k, _| j_s[(i, k)] / units[i]);
        fitted2 += row.dot(&q).powi(2);
    }
    (fitted2 / e_norm2).sqrt()
}

/// An error unless the law's features, error, J_s and Δẋ are all finite.
fn usable_law_output(
    s: &DVector<f64>,
    e: &DVector<f64>,
    j_s: &DMatrix<f64>,
    dx_dot: &DVector<f64>,
) -> Result<()> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if finite(s.as_slice()) && finite(e.as_slice()) && finite(j_s.as_slice()) && finite(dx_dot.as_slice()) {
        Ok(())
    } else {
        Err(Error::Numerical {
            what: "law output".into(),
            reason: "not finite (features, error or J_s)".into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_ratio_is_the_share_of_the_error_in_the_range_of_j_s() {
        // A 3 × 6 J_s cannot be square; a 16 × 6 one is redundant: its range is 6 of 16 axes.
        let j = DMatrix::from_fn(16, 6, |i, k| if i == k { 1.0 + k as f64 } else { 0.0 });
        let units = DVector::from_element(16, 2.0);
        let in_range = DVector::from_fn(16, |i, _| if i < 6 { 1.0 } else { 0.0 });
        let out_of_range = DVector::from_fn(16, |i, _| if i >= 6 { 1.0 } else { 0.0 });
        let rho_in = command_ratio(&j, &in_range, &units, 1e-3);
        let rho_out = command_ratio(&j, &out_of_range, &units, 1e-3);
        assert!((rho_in - 1.0).abs() < 1e-4, "{rho_in}");
        assert!(rho_out < 1e-12, "an error J_s⁺ maps to zero is not commanded: {rho_out}");
        let half = &in_range + &out_of_range;
        let rho_half = command_ratio(&j, &half, &units, 1e-3);
        assert!((rho_half - (6.0f64 / 16.0).sqrt()).abs() < 1e-4, "{rho_half}");
        let square = DMatrix::<f64>::identity(6, 6);
        assert_eq!(
            command_ratio(&square, &DVector::from_element(6, 1.0), &DVector::from_element(6, 1.0), 0.0),
            1.0
        );
        assert_eq!(command_ratio(&j, &DVector::zeros(16), &units, 1e-3), 1.0, "nothing left to command");
    }
}
