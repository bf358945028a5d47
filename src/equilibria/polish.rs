//! Levenberg–Marquardt on the flow's 6-vector: from a seed pose, the nearby pose where the
//! commanded twist V(x) vanishes (an equilibrium of any type, not only a minimum).

use nalgebra::{Isometry3, Matrix6, Vector6};

use super::flow::{retract, Flow};

/// An equilibrium is accepted when ‖V‖ is below this (m/s and rad/s at unit gain: the
/// distance the next step would move, in m and rad).
pub const FLOW_TOLERANCE: f64 = 1e-10;

/// Largest step of one iteration: 50 mm and 0.3 rad.
const MAX_STEP_M: f64 = 0.05;
const MAX_STEP_RAD: f64 = 0.3;
const MAX_ITERATIONS: usize = 200;

/// A step no longer than [`MAX_STEP_M`] / [`MAX_STEP_RAD`] in each part.
fn clamp(mut d: Vector6<f64>) -> Vector6<f64> {
    let v = d.fixed_rows::<3>(0).norm();
    let w = d.fixed_rows::<3>(3).norm();
    if v > MAX_STEP_M {
        d.fixed_rows_mut::<3>(0).scale_mut(MAX_STEP_M / v);
    }
    if w > MAX_STEP_RAD {
        d.fixed_rows_mut::<3>(3).scale_mut(MAX_STEP_RAD / w);
    }
    d
}

/// The LM step (AᵀA + μ·diag(AᵀA))·δ = −AᵀV.
fn lm_step(a: &Matrix6<f64>, v: &Vector6<f64>, mu: f64) -> Option<Vector6<f64>> {
    let mut n = a.transpose() * a;
    for i in 0..6 {
        n[(i, i)] += mu * n[(i, i)].max(1e-12);
    }
    n.cholesky().map(|c| c.solve(&(-a.transpose() * v)))
}

/// The equilibrium LM reaches from `seed`, or None if it does not get ‖V‖ below
/// [`FLOW_TOLERANCE`] (the flow undefined on the way, or stuck).
pub fn polish(flow: &Flow, seed: &Isometry3<f64>) -> Option<Isometry3<f64>> {
    let mut x = *seed;
    let mut v = flow.velocity(&x)?;
    let mut mu = 1e-3;
    for _ in 0..MAX_ITERATIONS {
        if v.norm() < FLOW_TOLERANCE {
            return Some(x);
        }
        let a = flow.jacobian(&x)?;
        let Some(step) = lm_step(&a, &v, mu) else {
            mu *= 10.0;
            continue;
        };
        let candidate = retract(&x, &clamp(step));
        match flow.velocity(&candidate) {
            Some(vc) if vc.norm() < v.norm() => {
                x = candidate;
                v = vc;
                mu = (mu / 3.0).max(1e-12);
            }
            _ => mu *= 4.0,
        }
        if mu > 1e12 {
            break;
        }
    }
    (v.norm() < FLOW_TOLERANCE).then_some(x)
}
