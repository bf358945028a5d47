//! Redundancy resolution for an arm with more joints than the task's six: the task-priority
//! mapping q̇ = J⁺ẋ + (I − J⁺J) q̇₀, with q̇₀ from a secondary task (a rest posture, or ViSP's
//! joint-limit avoidance) that the projector keeps out of the task space.
//!
//! J is the 6 × N frame Jacobian. For full row rank J⁺ = Jᵀ(JJᵀ)⁻¹ (the right pseudo-inverse,
//! one 6 × 6 Cholesky), so J(I − J⁺J) = 0: the secondary motion moves the joints and not the
//! frame. Everything is fixed-size: no allocation per call.

use nalgebra::{Matrix6, SMatrix, Vector6};

use super::joints::{JointMatrixN, JointVectorN};
use crate::error::{Error, Result};

/// The secondary task a redundant arm runs in the task's null space.
#[derive(Debug, Clone, PartialEq)]
pub enum SecondaryTask<const N: usize> {
    /// None: q̇₀ = 0, the minimum-norm q̇ = J⁺ẋ.
    None,
    /// Pull towards a rest posture: q̇₀ = −gain · (q − rest) (gain in 1/s).
    RestPosture {
        /// The posture (rad).
        rest: JointVectorN<N>,
        /// The gain (1/s).
        gain: f64,
    },
    /// ViSP's `vpServo::secondaryTaskJointLimitAvoidance` as released (3.5 to 3.7; Marey and
    /// Chaumette 2010): joint i within `rho` of its range from a limit gets a push that cancels
    /// (1 + `lambda_tune`) times its primary speed, with a sigmoid weight until it is
    /// `rho·rho1` further in; none where that speed is at least what the projected push gives
    /// per unit (b ≥ 1).
    JointLimitAvoidance {
        /// Lower limits (rad).
        lower: JointVectorN<N>,
        /// Upper limits (rad).
        upper: JointVectorN<N>,
        /// The activation band, a fraction of each joint's range (ViSP's ρ, e.g. 0.1).
        rho: f64,
        /// The full-correction band, a fraction of ρ (ViSP's ρ₁, e.g. 0.3).
        rho1: f64,
        /// ViSP's λ_tune (e.g. 0.7).
        lambda_tune: f64,
    },
}

/// JJᵀ's smallest eigenvalue below this fraction of its largest counts as singular: J's
/// condition number above 10⁵, where J⁺ amplifies rounding by as much.
pub const SINGULAR_EIGENVALUE_RATIO: f64 = 1e-10;

/// J⁺ = Jᵀ(JJᵀ)⁻¹ of a 6 × N Jacobian of full row rank; an error when JJᵀ is singular or
/// nearly so (eigenvalue ratio below [`SINGULAR_EIGENVALUE_RATIO`]).
pub fn right_pseudo_inverse<const N: usize>(j: &SMatrix<f64, 6, N>) -> Result<SMatrix<f64, N, 6>> {
    let jjt: Matrix6<f64> = j * j.transpose();
    let eigenvalues = jjt.symmetric_eigenvalues();
    let (min, max) = (eigenvalues.min(), eigenvalues.max());
    if !(max > 0.0 && min > SINGULAR_EIGENVALUE_RATIO * max) {
        return Err(Error::Singular {
            what: "J Jᵀ".into(),
            detail: format!(" (eigenvalues {min:.3e} to {max:.3e}: the arm is at a singularity of its task)"),
        });
    }
    let chol = jjt.cholesky().ok_or_else(|| Error::Singular {
        what: "J Jᵀ".into(),
        detail: " (the arm is at a singularity of its task)".into(),
    })?;
    Ok(j.transpose() * chol.inverse())
}

/// The null-space projector I − J⁺J.
pub fn null_space_projector<const N: usize>(
    j: &SMatrix<f64, 6, N>,
    j_pinv: &SMatrix<f64, N, 6>,
) -> JointMatrixN<N> {
    JointMatrixN::<N>::identity() - j_pinv * j
}

impl<const N: usize> SecondaryTask<N> {
    /// The secondary motion (I − J⁺J)q̇₀ at joints `q`, already in the null space: `projector`
    /// is I − J⁺J and `primary` the primary task's joint velocity J⁺ẋ (ViSP's `dq`, which sizes
    /// the joint-limit push, whose terms −b·P gᵢ are projected as ViSP forms them).
    pub fn velocity(
        &self,
        q: &JointVectorN<N>,
        primary: &JointVectorN<N>,
        projector: &JointMatrixN<N>,
    ) -> JointVectorN<N> {
        match self {
            SecondaryTask::None => JointVectorN::<N>::zeros(),
            SecondaryTask::RestPosture { rest, gain } => projector * (-*gain * (q - rest)),
            SecondaryTask::JointLimitAvoidance { lower, upper, rho, rho1, lambda_tune } => {
                joint_limit_avoidance(q, primary, lower, upper, (*rho, *rho1, *lambda_tune), projector)
            }
        }
    }
}

/// ViSP's released `secondaryTaskJointLimitAvoidance` (3.5, Debian's, to 3.7) with its
/// projection operator P given (here I − J⁺J, ViSP's operator when the task error is small):
/// per joint i outside its safe band, b = |q̇ᵢ| / |(P gᵢ)ᵢ| with gᵢ = ±eᵢ (the side of the
/// limit); if b < 1 the push −(1 + λ_tune)·b·P gᵢ, weighted by the sigmoid in the transition
/// band. (ViSP's development branch after 3.7 pushes for any b in the outer zone and clamps b
/// to 1 in the band; not followed here.)
fn joint_limit_avoidance<const N: usize>(
    q: &JointVectorN<N>,
    dq: &JointVectorN<N>,
    lower: &JointVectorN<N>,
    upper: &JointVectorN<N>,
    (rho, rho1, lambda_tune): (f64, f64, f64),
    p: &JointMatrixN<N>,
) -> JointVectorN<N> {
    let mut q2 = JointVectorN::<N>::zeros();
    for i in 0..N {
        let range = upper[i] - lower[i];
        let l0_min = lower[i] + rho * range;
        let l0_max = upper[i] - rho * range;
        let l1_min = l0_min - rho * rho1 * range;
        let l1_max = l0_max + rho * rho1 * range;
        let g = if q[i] < l0_min {
            -1.0
        } else if q[i] > l0_max {
            1.0
        } else {
            0.0
        };
        if q[i] > l0_min && q[i] < l0_max {
            continue;
        }
        let pg = p.column(i) * g;
        let b = dq[i].abs() / pg[i].abs();
        // "If the ratio b is big we don't activate the joint avoidance limit for the joint"
        // (and a NaN from 0/0 does not either).
        if b.is_nan() || b >= 1.0 {
            continue;
        }
        let push = if q[i] < l1_min || q[i] > l1_max {
            -(1.0 + lambda_tune) * b * pg
        } else {
            let sigmoid = |x: f64| 1.0 / (1.0 + (-12.0 * x + 6.0).exp());
            let lambda_l = if q[i] >= l0_max {
                sigmoid((q[i] - l0_max) / (l1_max - l0_max))
            } else {
                sigmoid((q[i] - l0_min) / (l1_min - l0_min))
            };
            -lambda_l * (1.0 + lambda_tune) * b * pg
        };
        q2 += push;
    }
    q2
}

/// The task-priority joint velocity q̇ = J⁺ẋ + (I − J⁺J) q̇₀ at joints `q`, q̇₀ from `task`.
pub fn task_priority<const N: usize>(
    j: &SMatrix<f64, 6, N>,
    xdot: &Vector6<f64>,
    q: &JointVectorN<N>,
    task: &SecondaryTask<N>,
) -> Result<JointVectorN<N>> {
    let j_pinv = right_pseudo_inverse(j)?;
    let primary = j_pinv * xdot;
    let projector = null_space_projector(j, &j_pinv);
    let qd = primary + task.velocity(q, &primary, &projector);
    if qd.iter().all(|x| x.is_finite()) {
        Ok(qd)
    } else {
        Err(Error::Numerical { what: "task-priority q̇".into(), reason: "not finite".into() })
    }
}
