//! Numerical inverse kinematics for any six-joint arm: damped least squares
//! (Levenberg–Marquardt) on the frame's pose error, from several seeds, each iterate clamped
//! to the joint limits less a margin. Distinct converged solutions are all returned. Where a
//! closed form exists (the TX90's, `ik.rs`) it is the one used; this one is tested against it.

use nalgebra::{Isometry3, Matrix6, Vector6};

use super::kinematics::{frame_jacobian, frame_pose, link_poses};
use super::model::{FixedFrame, RobotModel};
use super::JointVector;
use crate::error::{Error, Result};
use crate::rng::Rng;

/// How the numerical IK searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericIkOptions {
    /// Number of starts: the reference posture, then uniform draws within the limits and one
    /// turn of each joint around the reference.
    pub seeds: usize,
    /// Iterations per start.
    pub max_iterations: usize,
    /// Converged when the position error (m) and the rotation error (rad) are both below it.
    pub tolerance: f64,
    /// Distance (rad) kept from each joint limit.
    pub margin: f64,
    /// Seed of the draws (the search is deterministic).
    pub rng_seed: u64,
}

impl Default for NumericIkOptions {
    fn default() -> Self {
        Self { seeds: 128, max_iterations: 200, tolerance: 1e-12, margin: 0.0, rng_seed: 33 }
    }
}

/// Two solutions closer than this (rad, joint-space norm) are the same one.
const DISTINCT: f64 = 1e-6;

/// Pose error [Δp; Δθ] of `base_from_frame` relative to the target, in base axes (the
/// geometric Jacobian's twist convention): Δθ is the rotation vector of target·current⁻¹.
fn pose_error(target: &Isometry3<f64>, current: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Damped least squares from `start`: the solution, or None if it did not converge.
fn descend(
    model: &RobotModel,
    frame: &FixedFrame,
    target: &Isometry3<f64>,
    start: JointVector,
    (lower, upper): (&JointVector, &JointVector),
    options: &NumericIkOptions,
) -> Option<JointVector> {
    let mut q = start;
    for _ in 0..options.max_iterations {
        let poses = link_poses(model, &q);
        let e = pose_error(target, &frame_pose(&poses, frame));
        if e.fixed_rows::<3>(0).norm() < options.tolerance && e.fixed_rows::<3>(3).norm() < options.tolerance
        {
            return Some(q);
        }
        let jac = frame_jacobian(model, &poses, frame);
        // Sugihara's damping: the squared error plus a small floor, large far from the
        // target (a gradient step) and vanishing at it (Gauss–Newton, quadratic convergence).
        let damping = e.norm_squared() + 1e-9;
        let normal = jac.transpose() * jac + Matrix6::identity() * damping;
        let step = normal.cholesky()?.solve(&(jac.transpose() * e));
        q = (q + step).zip_zip_map(lower, upper, |x, lo, hi| x.clamp(lo, hi));
    }
    None
}

/// Every copy of `q` within `[lower, upper]` whose joints differ from it by whole turns (the
/// same pose): a joint with more than a turn of range (the TX90's wrist, a UR's ±2π) has
/// several.
fn turn_copies(q: &JointVector, (lower, upper): (&JointVector, &JointVector)) -> Vec<JointVector> {
    let tau = std::f64::consts::TAU;
    let mut copies = vec![*q];
    for i in 0..q.len() {
        let (lo, hi) = (lower[i], upper[i]);
        let ks = ((lo - q[i]) / tau).ceil() as i64..=((hi - q[i]) / tau).floor() as i64;
        copies = copies
            .iter()
            .flat_map(|c| {
                ks.clone().map(move |k| {
                    let mut c = *c;
                    c[i] += k as f64 * tau;
                    c
                })
            })
            .filter(|c| (lo..=hi).contains(&c[i]))
            .collect();
    }
    copies
}

/// Every distinct solution the search finds for `frame` at `base_from_frame`, within the
/// limits less the margin, nearest `reference` first. Empty when no start converged.
pub fn solve_numeric(
    model: &RobotModel,
    frame: &FixedFrame,
    base_from_frame: &Isometry3<f64>,
    reference: &JointVector,
    options: &NumericIkOptions,
) -> Vec<JointVector> {
    let (lower, upper) = model.limits();
    let (lower, upper) = (lower.add_scalar(options.margin), upper.add_scalar(-options.margin));
    let mut rng = Rng::seeded(options.rng_seed);
    let mut found: Vec<JointVector> = Vec::new();
    for k in 0..options.seeds {
        let start = if k == 0 {
            reference.zip_zip_map(&lower, &upper, |x, lo, hi| x.clamp(lo, hi))
        } else {
            // One turn of each joint around the reference (within the limits): every
            // configuration has a copy there, and a joint with more range (a UR's ±2π) would
            // otherwise spread the starts over copies of the same poses.
            let pi = std::f64::consts::PI;
            JointVector::from_fn(|i, _| {
                let (lo, hi) = (lower[i].max(reference[i] - pi), upper[i].min(reference[i] + pi));
                lo + (hi - lo) * rng.uniform()
            })
        };
        if let Some(q) = descend(model, frame, base_from_frame, start, (&lower, &upper), options) {
            for q in turn_copies(&q, (&lower, &upper)) {
                if found.iter().all(|f| (f - q).norm() > DISTINCT) {
                    found.push(q);
                }
            }
        }
    }
    found.sort_by(|a, b| (a - reference).norm().total_cmp(&(b - reference).norm()));
    found
}

/// The numerical solution nearest `reference`; an error naming the pose when none is found.
pub fn solve_nearest(
    model: &RobotModel,
    frame: &FixedFrame,
    base_from_frame: &Isometry3<f64>,
    reference: &JointVector,
    options: &NumericIkOptions,
) -> Result<JointVector> {
    solve_numeric(model, frame, base_from_frame, reference, options).into_iter().next().ok_or_else(|| {
        Error::Numerical {
            what: "numerical inverse kinematics".into(),
            reason: format!(
                "no start of {} converged to the pose at {:?} within the joint limits less {} rad",
                options.seeds,
                base_from_frame.translation.vector.as_slice(),
                options.margin
            ),
        }
    })
}

/// The IK solution nearest `reference` (joint-space norm): among the closed-form ones where
/// the arm has them ([`super::has_closed_form`] and `frame` on the last link), numerically
/// ([`solve_nearest`]) otherwise.
pub fn solve_near(
    model: &RobotModel,
    frame: &FixedFrame,
    base_from_frame: &Isometry3<f64>,
    reference: &JointVector,
    options: &NumericIkOptions,
) -> Result<JointVector> {
    let Ok(all) = super::solve_all(model, frame, base_from_frame) else {
        return solve_nearest(model, frame, base_from_frame, reference, options);
    };
    all.into_iter()
        .map(|s| s.q)
        .min_by(|a, b| (a - reference).norm().total_cmp(&(b - reference).norm()))
        .ok_or_else(|| Error::Numerical {
            what: "inverse kinematics".into(),
            reason: format!(
                "the pose at {:?} is out of reach or every solution is outside the joint limits",
                base_from_frame.translation.vector.as_slice()
            ),
        })
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::robot::ik::solve_all;

    fn model() -> RobotModel {
        RobotModel::from_urdf_file(Path::new("urdf/tx90.urdf")).expect("URDF")
    }

    /// Random postures within the limits, away from the wrist singularity (q5 = 0), where the
    /// closed form's solutions are isolated.
    fn postures(m: &RobotModel, n: usize) -> Vec<JointVector> {
        let (lower, upper) = m.limits();
        let mut rng = Rng::seeded(7);
        let mut out = Vec::new();
        while out.len() < n {
            let q = lower.zip_map(&upper, |lo, hi| lo + (hi - lo) * rng.uniform());
            if q[4].abs() > 0.2 {
                out.push(q);
            }
        }
        out
    }

    #[test]
    fn every_numerical_solution_is_a_closed_form_one_and_reaches_the_pose() {
        let m = model();
        let frame = m.frame("marker").unwrap().clone();
        let options = NumericIkOptions::default();
        let (mut numeric, mut closed) = (0, 0);
        for (case, q) in postures(&m, 20).iter().enumerate() {
            let target = frame_pose(&link_poses(&m, q), &frame);
            let exact: Vec<JointVector> =
                solve_all(&m, &frame, &target).unwrap().into_iter().map(|s| s.q).collect();
            // Far from the posture, so that finding it is the search's doing.
            let reference = JointVector::zeros();
            let sols = solve_numeric(&m, &frame, &target, &reference, &options);
            assert!(!sols.is_empty(), "case {case}: no solution for {q}");
            for s in &sols {
                let p = frame_pose(&link_poses(&m, s), &frame);
                let e = pose_error(&target, &p);
                assert!(e.norm() < 1e-10, "case {case}: pose error {e}");
                assert!(m.check_limits(s, "numerical IK").is_ok(), "case {case}: {s} outside the limits");
                let nearest = exact.iter().map(|x| (x - s).norm()).fold(f64::INFINITY, f64::min);
                assert!(nearest < 1e-7, "case {case}: {s} is {nearest} from every closed-form solution");
            }
            numeric += sols.len();
            closed += exact.len();
        }
        // Several branches, not one basin: at least half of the closed form's solutions.
        assert!(2 * numeric >= closed, "{numeric} numerical solutions of {closed} closed-form ones");
    }

    #[test]
    fn nearest_to_a_reference_near_the_posture_is_the_posture() {
        let m = model();
        let frame = m.frame("marker").unwrap().clone();
        for (case, q) in postures(&m, 20).iter().enumerate() {
            let target = frame_pose(&link_poses(&m, q), &frame);
            let reference = q.add_scalar(0.05);
            let got = solve_nearest(&m, &frame, &target, &reference, &NumericIkOptions::default()).unwrap();
            assert!((got - q).norm() < 1e-8, "case {case}: {got} vs {q}");
        }
    }

    #[test]
    fn every_turn_copy_within_the_limits_and_no_other() {
        let tau = std::f64::consts::TAU;
        // A UR's ±2π joints but the third (±π): 2 copies each of five joints, one of it.
        let upper = JointVector::from_column_slice(&[tau, tau, std::f64::consts::PI, tau, tau, tau]);
        let q = JointVector::from_column_slice(&[0.5, -0.5, 1.0, 3.0, -3.0, 0.25]);
        let copies = turn_copies(&q, (&-upper, &upper));
        assert_eq!(copies.len(), 32);
        for c in &copies {
            for i in 0..6 {
                let turns = (c[i] - q[i]) / tau;
                assert!((turns - turns.round()).abs() < 1e-12 && c[i].abs() <= upper[i], "{c}");
            }
        }
        let distinct =
            copies.iter().enumerate().all(|(i, a)| copies[..i].iter().all(|b| (a - b).norm() > 1.0));
        assert!(distinct && copies.contains(&q));
    }

    #[test]
    fn the_margin_is_kept_and_an_unreachable_pose_is_an_error() {
        let m = model();
        let frame = m.frame("marker").unwrap().clone();
        let options = NumericIkOptions { margin: 0.1, ..NumericIkOptions::default() };
        let (lower, upper) = m.limits();
        for q in postures(&m, 10) {
            let target = frame_pose(&link_poses(&m, &q), &frame);
            for s in solve_numeric(&m, &frame, &target, &q, &options) {
                for i in 0..6 {
                    assert!(s[i] >= lower[i] + 0.1 - 1e-15 && s[i] <= upper[i] - 0.1 + 1e-15, "{s}");
                }
            }
        }
        let far = Isometry3::translation(3.0, 0.0, 1.0);
        let err = solve_nearest(&m, &frame, &far, &JointVector::zeros(), &options).unwrap_err();
        assert!(err.to_string().contains(&format!("no start of {} converged", options.seeds)), "{err}");
    }
}
