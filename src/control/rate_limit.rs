//! A limit on the change of the joint-velocity reference q̇_r, as a drive's trajectory
//! generator has: over one law period Δt, q̇_r moves from where it is towards the law's
//! output by at most a_i·Δt on every joint i (a_i the joint's rated acceleration). The whole
//! change is scaled by one factor, so its direction in joint space is the law's, as the speed
//! limit ([`crate::laws::limit_speed`]) keeps the direction of q̇_r itself.
//!
//! Without it, the first law update of a large turn asks for its whole q̇_r within one law
//! period (4 ms): a q̈_r of hundreds of rad/s² that the torque controller follows with an
//! overshoot. With it, q̇_r lags the law while the law asks for more than the arm can
//! accelerate, and catches up once it does not.

use crate::robot::JointVector;

/// Where q̇_r may go within `period` s from `from` towards `to` with every joint's
/// acceleration at most `max_accel` (rad/s², all positive): `from + s·(to − from)` with the
/// largest s ≤ 1 that keeps every |Δq̇_i| ≤ a_i·period.
pub fn limit_change(
    from: &JointVector,
    to: &JointVector,
    max_accel: &JointVector,
    period: f64,
) -> JointVector {
    let change = to - from;
    let scale = change
        .iter()
        .zip(max_accel.iter())
        .filter(|(d, _)| d.abs() > 0.0)
        .map(|(d, a)| a * period / d.abs())
        .fold(1.0, f64::min);
    // A change within the limit is the law's output itself, to the bit: the limit that does
    // not bind leaves a run exactly as it is without it.
    if scale >= 1.0 {
        *to
    } else {
        from + change * scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_small_change_passes_and_a_large_one_is_scaled_along_its_direction() {
        let a = JointVector::new(10.0, 10.0, 10.0, 20.0, 20.0, 40.0);
        let from = JointVector::zeros();
        let small = JointVector::repeat(0.01);
        assert_eq!(limit_change(&from, &small, &a, 0.004), small);
        let moving = JointVector::repeat(0.1);
        let near = JointVector::repeat(0.1 + 1e-3) * (1.0 + f64::EPSILON);
        assert_eq!(limit_change(&moving, &near, &a, 0.004), near, "bit for bit");
        // Joint 5 asks for 2 rad/s in 4 ms (500 rad/s²) against 20: the whole change shrinks 25×.
        let large = JointVector::new(0.1, 0.0, 0.0, 0.0, 2.0, -0.2);
        let got = limit_change(&from, &large, &a, 0.004);
        assert!((got - large / 25.0).norm() < 1e-12, "{got}");
        assert!((got[4] - 0.08).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn no_joint_accelerates_past_its_limit_and_the_direction_is_kept(
            from in proptest::array::uniform6(-3.0f64..3.0),
            to in proptest::array::uniform6(-3.0f64..3.0),
            a in proptest::array::uniform6(1.0f64..100.0),
        ) {
            let (from, to, a) = (JointVector::from(from), JointVector::from(to), JointVector::from(a));
            let dt = 0.004;
            let got = limit_change(&from, &to, &a, dt);
            for i in 0..6 {
                prop_assert!((got[i] - from[i]).abs() <= a[i] * dt * (1.0 + 1e-12));
            }
            let (asked, done) = (to - from, got - from);
            prop_assert!((asked.normalize().dot(&done.normalize()) - 1.0).abs() < 1e-9 || done.norm() < 1e-15);
            // It is not more timid than it must be: some joint is at its limit, or the change is whole.
            let at_limit = (0..6).any(|i| ((got[i] - from[i]).abs() - a[i] * dt).abs() < 1e-12);
            prop_assert!(at_limit || (got - to).norm() < 1e-12);
        }
    }
}
