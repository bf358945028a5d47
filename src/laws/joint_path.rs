//! The path every law shares: J_s = J_img·J(q) and q̇_r = J_s⁻¹ ẋ_r (square laws) or the
//! damped pseudo-inverse (IBVS's 16×6).

use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

use crate::error::{Error, Result};
use crate::robot::JointVector;

/// J_s = J_img · J(q) (eq. 20).
pub fn visual_jacobian(j_img: &DMatrix<f64>, robot_jacobian: &Matrix6<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(j_img.nrows(), 6);
    visual_jacobian_into(j_img, robot_jacobian, &mut out);
    out
}

/// [`visual_jacobian`] into `out`, resized to n × 6 only when its shape differs (no heap
/// allocation at the law's rate). The same product, so the same bits.
pub fn visual_jacobian_into(j_img: &DMatrix<f64>, robot_jacobian: &Matrix6<f64>, out: &mut DMatrix<f64>) {
    if out.shape() != (j_img.nrows(), 6) {
        *out = DMatrix::zeros(j_img.nrows(), 6);
    }
    j_img.mul_to(robot_jacobian, out);
}

/// The buffers of the damped inverse, kept between law updates so that it allocates nothing
/// at the law's rate.
#[derive(Debug, Clone, Default)]
pub struct InverseScratch {
    jt: DMatrix<f64>,
    jtj: DMatrix<f64>,
    rhs: DVector<f64>,
}

/// q̇_r solving J_s q̇_r = ẋ_r: exact inverse when J_s is square (eq. 21), damped least
/// squares otherwise; `damping` is relative to the largest singular value. An error when
/// the result is not finite or J_s is singular.
pub fn joint_reference(j_s: &DMatrix<f64>, xdot_r: &DVector<f64>, damping: f64) -> Result<JointVector> {
    joint_reference_with(j_s, xdot_r, damping, &mut InverseScratch::default())
}

/// [`joint_reference`] with its buffers in `scratch`.
pub fn joint_reference_with(
    j_s: &DMatrix<f64>,
    xdot_r: &DVector<f64>,
    damping: f64,
    scratch: &mut InverseScratch,
) -> Result<JointVector> {
    if j_s.ncols() != 6 || xdot_r.len() != j_s.nrows() {
        return Err(Error::Numerical {
            what: "q̇_r".into(),
            reason: format!("J_s is {}×{} and ẋ_r has {} rows", j_s.nrows(), j_s.ncols(), xdot_r.len()),
        });
    }
    let qd: Vector6<f64> = if j_s.nrows() == 6 && damping == 0.0 {
        Matrix6::from_column_slice(j_s.as_slice())
            .lu()
            .solve(&Vector6::from_column_slice(xdot_r.as_slice()))
            .ok_or_else(|| Error::Singular { what: "J_s".into(), detail: String::new() })?
    } else {
        let n = j_s.nrows();
        if scratch.jt.shape() != (6, n) {
            scratch.jt = DMatrix::zeros(6, n);
            scratch.jtj = DMatrix::zeros(6, 6);
            scratch.rhs = DVector::zeros(6);
        }
        j_s.transpose_to(&mut scratch.jt);
        scratch.jt.mul_to(j_s, &mut scratch.jtj);
        let jtj = &mut scratch.jtj;
        let scale = jtj.diagonal_max();
        for i in 0..jtj.nrows() {
            jtj[(i, i)] += damping * damping * scale;
        }
        scratch.jt.mul_to(xdot_r, &mut scratch.rhs);
        Matrix6::from_column_slice(scratch.jtj.as_slice())
            .cholesky()
            .ok_or_else(|| Error::Singular { what: "J_sᵀJ_s".into(), detail: String::new() })?
            .solve(&Vector6::from_column_slice(scratch.rhs.as_slice()))
    };
    if qd.iter().any(|x| !x.is_finite()) {
        return Err(Error::Numerical { what: "q̇_r".into(), reason: "not finite (singular J_s)".into() });
    }
    Ok(qd)
}

/// The largest diagonal entry of a square matrix, floored at 1e-300 (the damping's scale).
trait DiagonalMax {
    fn diagonal_max(&self) -> f64;
}

impl DiagonalMax for DMatrix<f64> {
    fn diagonal_max(&self) -> f64 {
        (0..self.nrows().min(self.ncols()))
            .map(|i| self[(i, i)])
            .fold(f64::NEG_INFINITY, f64::max)
            .max(1e-300)
    }
}

/// Scale q̇_r down uniformly so no joint exceeds `fraction` of its maximum speed.
pub fn limit_speed(qd_r: &JointVector, max_speeds: &JointVector, fraction: f64) -> JointVector {
    let worst = qd_r.iter().zip(max_speeds.iter()).map(|(q, m)| q.abs() / (m * fraction)).fold(0.0, f64::max);
    if worst > 1.0 {
        qd_r / worst
    } else {
        *qd_r
    }
}
