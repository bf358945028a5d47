//! The path every law shares: J_s = J_img·J(q) and q̇_r = J_s⁻¹ ẋ_r (square laws) or the
//! damped pseudo-inverse (IBVS's 16×6).

use nalgebra::{DMatrix, DVector, Matrix6};

use crate::error::{Error, Result};
use crate::robot::JointVector;

/// J_s = J_img · J(q) (eq. 20).
pub fn visual_jacobian(j_img: &DMatrix<f64>, robot_jacobian: &Matrix6<f64>) -> DMatrix<f64> {
    let out = j_img * robot_jacobian;
    DMatrix::from_column_slice(out.nrows(), 6, out.as_slice())
}

/// q̇_r solving J_s q̇_r = ẋ_r: exact inverse when J_s is square (eq. 21), damped least
/// squares otherwise; `damping` is relative to the largest singular value. An error when
/// the result is not finite or J_s is singular.
pub fn joint_reference(j_s: &DMatrix<f64>, xdot_r: &DVector<f64>, damping: f64) -> Result<JointVector> {
    let qd = if j_s.nrows() == 6 && damping == 0.0 {
        j_s.clone()
            .lu()
            .solve(xdot_r)
            .ok_or_else(|| Error::Singular { what: "J_s".into(), detail: String::new() })?
    } else {
        let jt = j_s.transpose();
        let mut jtj = &jt * j_s;
        let scale = jtj.diagonal().max().max(1e-300);
        for i in 0..jtj.nrows() {
            jtj[(i, i)] += damping * damping * scale;
        }
        jtj.cholesky()
            .ok_or_else(|| Error::Singular { what: "J_sᵀJ_s".into(), detail: String::new() })?
            .solve(&(jt * xdot_r))
    };
    if qd.len() != 6 || qd.iter().any(|x| !x.is_finite()) {
        return Err(Error::Numerical { what: "q̇_r".into(), reason: "not finite (singular J_s)".into() });
    }
    Ok(JointVector::from_iterator(qd.iter().copied()))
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
