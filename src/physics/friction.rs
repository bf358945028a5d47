//! Joint friction: viscous plus smoothed Coulomb, and its linearisation for a stable step.

use crate::robot::smoothed_sign;

/// Friction coefficients of one joint, already multiplied by the configured scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointFriction {
    /// Viscous coefficient b (N·m·s/rad).
    pub viscous: f64,
    /// Coulomb level F_c (N·m).
    pub coulomb: f64,
    /// Smoothing velocity ε (rad/s).
    pub smoothing: f64,
}

impl JointFriction {
    /// No friction at all.
    pub const NONE: Self = Self { viscous: 0.0, coulomb: 0.0, smoothing: 1.0 };

    /// f(q̇) = b·q̇ + F_c·tanh(q̇/ε), the torque opposing motion, and its slope df/dq̇.
    pub fn torque_and_slope(&self, qd: f64) -> (f64, f64) {
        let t = smoothed_sign(qd, self.smoothing);
        (self.viscous * qd + self.coulomb * t, self.viscous + self.coulomb / self.smoothing * (1.0 - t * t))
    }

    /// The linearly implicit split of f around q̇₀: `(explicit, damping)` such that the step
    /// applies −explicit − damping·q̇₊ with q̇₊ the end-of-step velocity, which equals
    /// −f(q̇₀) − f′(q̇₀)·(q̇₊ − q̇₀).
    ///
    /// Explicit smoothed Coulomb friction is unstable when dt·F_c/(ε·I) > 2 (the wrist joints
    /// with the default ε = 0.01 rad/s): the velocity would flip sign every step. rapier's joint
    /// damping is integrated implicitly (dt·d is added to the mass-matrix diagonal), so handing
    /// it the slope makes the whole friction term unconditionally stable.
    pub fn linearised(&self, qd0: f64) -> (f64, f64) {
        let (f, slope) = self.torque_and_slope(qd0);
        (f - slope * qd0, slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const J: JointFriction = JointFriction { viscous: 0.5, coulomb: 2.0, smoothing: 0.01 };

    #[test]
    fn friction_is_odd_and_opposes_motion() {
        for qd in [1e-4, 0.003, 0.1, 2.0] {
            let (fp, _) = J.torque_and_slope(qd);
            let (fm, _) = J.torque_and_slope(-qd);
            assert!(fp > 0.0);
            assert!((fp + fm).abs() < 1e-12);
        }
        assert_eq!(J.torque_and_slope(0.0).0, 0.0);
    }

    #[test]
    fn slope_matches_finite_difference() {
        for qd in [-0.5, -0.004, 0.0, 0.007, 0.3] {
            let h = 1e-7;
            let fd = (J.torque_and_slope(qd + h).0 - J.torque_and_slope(qd - h).0) / (2.0 * h);
            let (_, slope) = J.torque_and_slope(qd);
            assert!((fd - slope).abs() < 1e-5 * slope.abs().max(1.0), "{qd}: {fd} vs {slope}");
        }
    }

    #[test]
    fn linearisation_is_exact_at_the_expansion_point() {
        let qd0 = 0.02;
        let (e, d) = J.linearised(qd0);
        assert!((e + d * qd0 - J.torque_and_slope(qd0).0).abs() < 1e-12);
    }
}
