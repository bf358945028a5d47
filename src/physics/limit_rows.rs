//! Joint-limit rows of the direct step: rapier 0.36.1's multibody limit constraint
//! (`unit_joint_limit_constraint` and `GenericJointConstraint::solve`), written out for the
//! joints at or past a limit only.
//!
//! A row is the velocity constraint on one joint's generalized velocity q̇ᵢ with Jacobian eᵢ:
//! effective mass 1/(eᵢᵀM⁻¹eᵢ), a Baumgarte bias from the penetration past the limit and a
//! constraint-force mixing term from the joint's softness, an impulse bounded to one side. rapier
//! builds one row per limited axis every substep; a row whose joint is inside its limits has
//! both impulse bounds zero and changes nothing, so building only the others gives the same
//! velocities bit for bit while saving one M⁻¹eᵢ solve each. The arithmetic below is rapier's,
//! operation for operation, so the direct route stays bit-identical to the pipeline's.

use rapier3d_f64::dynamics::SpringCoefficients;

use crate::robot::JointVectorN;
#[cfg(test)]
use crate::robot::{JointVector, DOF};

/// rapier's `utils::inv`: 1/x, or 0 within 1e-20 of 0.
fn inv(x: f64) -> f64 {
    const INV_EPSILON: f64 = 1.0e-20;
    if (-INV_EPSILON..=INV_EPSILON).contains(&x) {
        0.0
    } else {
        1.0 / x
    }
}

/// eᵢ: 1 at generalized coordinate `i`, 0 elsewhere.
fn unit<const N: usize>(i: usize) -> JointVectorN<N> {
    let mut e = JointVectorN::<N>::zeros();
    e[i] = 1.0;
    e
}

/// One joint's position limit as rapier stores it, with its softness for the substep length.
#[derive(Debug, Clone, Copy)]
pub(super) struct JointLimit {
    /// The joint's index in the generalized vectors.
    pub dof: usize,
    /// Lower and upper limit (rad), rapier's copies.
    pub limits: [f64; 2],
    /// Baumgarte gain ω/(h ω + 2ζ) (1/s) of the joint's softness at substep length h.
    pub erp_inv_dt: f64,
    /// Constraint-force-mixing coefficient of the joint's softness at substep length h.
    pub cfm_coeff: f64,
}

impl JointLimit {
    /// The limit `[lower, upper]` on generalized coordinate `dof`, with `softness` (the joint's
    /// `GenericJoint::softness`) at substep length `substep_dt`.
    pub fn new(dof: usize, limits: [f64; 2], softness: &SpringCoefficients<f64>, substep_dt: f64) -> Self {
        JointLimit {
            dof,
            limits,
            erp_inv_dt: softness.erp_inv_dt(substep_dt),
            cfm_coeff: softness.cfm_coeff(substep_dt),
        }
    }
}

/// One active limit row.
#[derive(Debug, Clone, Copy)]
struct LimitRow<const N: usize> {
    dof: usize,
    /// M⁻¹eᵢ, the velocity change per unit impulse.
    m_inv_e: JointVectorN<N>,
    inv_lhs: f64,
    rhs: f64,
    rhs_wo_bias: f64,
    cfm_gain: f64,
    impulse: f64,
    impulse_bounds: [f64; 2],
}

impl<const N: usize> LimitRow<N> {
    /// An unused row.
    const EMPTY: Self = LimitRow {
        dof: 0,
        m_inv_e: JointVectorN::<N>::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1])),
        inv_lhs: 0.0,
        rhs: 0.0,
        rhs_wo_bias: 0.0,
        cfm_gain: 0.0,
        impulse: 0.0,
        impulse_bounds: [0.0; 2],
    };

    /// `GenericJointConstraint::solve` for an internal multibody row (body 1 absent).
    fn solve(&mut self, v: &mut JointVectorN<N>) {
        let vel1 = 0.0;
        let vel2 = unit::<N>(self.dof).dot(v);
        let dvel = self.rhs + (vel2 - vel1);
        let total_impulse = nalgebra::clamp(
            self.impulse + self.inv_lhs * (dvel - self.cfm_gain * self.impulse),
            self.impulse_bounds[0],
            self.impulse_bounds[1],
        );
        let delta_impulse = total_impulse - self.impulse;
        self.impulse = total_impulse;
        v.axpy(-delta_impulse, &self.m_inv_e, 1.0);
    }
}

/// The limit rows of one substep, in a fixed-size buffer (no allocation per step).
#[derive(Debug, Clone)]
pub(super) struct LimitRows<const N: usize> {
    rows: [LimitRow<N>; N],
    len: usize,
}

impl<const N: usize> Default for LimitRows<N> {
    fn default() -> Self {
        LimitRows { rows: [LimitRow::EMPTY; N], len: 0 }
    }
}

impl<const N: usize> LimitRows<N> {
    /// Rebuild the rows for coordinates `q` (generalized order): one for each joint of `limits`
    /// past its lower or upper limit, in the order of `limits` (the order rapier's solver builds
    /// and solves them in). `solve_unit(v)` overwrites `v = eᵢ` with M⁻¹eᵢ.
    pub fn build(
        &mut self,
        limits: &[JointLimit],
        q: &JointVectorN<N>,
        mut solve_unit: impl FnMut(&mut JointVectorN<N>),
    ) {
        self.len = 0;
        for limit in limits {
            let curr_pos = q[limit.dof];
            let min_enabled = curr_pos < limit.limits[0];
            let max_enabled = limit.limits[1] < curr_pos;
            if !(min_enabled || max_enabled) {
                continue;
            }
            let rhs_bias = ((curr_pos - limit.limits[1]).max(0.0) - (limit.limits[0] - curr_pos).max(0.0))
                * limit.erp_inv_dt;
            let rhs_wo_bias = 0.0;
            let mut m_inv_e = unit::<N>(limit.dof);
            solve_unit(&mut m_inv_e);
            let lhs = m_inv_e[limit.dof];
            let impulse_bounds =
                [min_enabled as u32 as f64 * -f64::MAX, max_enabled as u32 as f64 * f64::MAX];
            let cfm_gain = lhs * limit.cfm_coeff;
            self.rows[self.len] = LimitRow {
                dof: limit.dof,
                m_inv_e,
                inv_lhs: inv(lhs + cfm_gain),
                rhs: rhs_wo_bias + rhs_bias,
                rhs_wo_bias,
                cfm_gain,
                impulse: 0.0,
                impulse_bounds,
            };
            self.len += 1;
        }
    }

    /// Whether no joint is past a limit.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// One Gauss–Seidel sweep over the rows on the generalized velocity `v`; `without_bias`
    /// drops the position bias first (rapier's stabilisation pass).
    pub fn solve(&mut self, v: &mut JointVectorN<N>, without_bias: bool) {
        for row in &mut self.rows[..self.len] {
            if without_bias {
                row.rhs = row.rhs_wo_bias;
            }
            row.solve(v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limit(dof: usize) -> JointLimit {
        JointLimit::new(dof, [-1.0, 1.0], &SpringCoefficients::joint_defaults(), 0.001)
    }

    #[test]
    fn joints_inside_their_limits_get_no_row() {
        let mut rows = LimitRows::<DOF>::default();
        let q = JointVector::from([0.0, 0.99, -0.99, 1.0, -1.0, 0.5]);
        rows.build(&(0..DOF).map(limit).collect::<Vec<_>>(), &q, |_| panic!("no row needs M⁻¹"));
        assert!(rows.is_empty());
    }

    #[test]
    fn a_joint_past_its_upper_limit_is_stopped_and_not_pulled_back_past_it() {
        let mut rows = LimitRows::<DOF>::default();
        let q = JointVector::from([0.0, 1.01, 0.0, 0.0, 0.0, 0.0]);
        // A unit mass matrix: M⁻¹eᵢ = eᵢ.
        rows.build(&[limit(1)], &q, |_| {});
        assert!(!rows.is_empty());
        let mut v = JointVector::from([0.3, 2.0, 0.0, 0.0, 0.0, 0.0]);
        rows.solve(&mut v, false);
        // Moving on into the limit is cancelled and the bias pushes back (v < 0), but an impulse
        // may only push away from the limit: a row never pulls the joint towards it.
        assert!(v[1] < 0.0, "{v}");
        assert_eq!(v[0], 0.3);
        let mut away = JointVector::from([0.0, -2.0, 0.0, 0.0, 0.0, 0.0]);
        rows.build(&[limit(1)], &q, |_| {});
        rows.solve(&mut away, true);
        assert_eq!(away[1], -2.0);
    }
}
