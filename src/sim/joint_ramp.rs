//! The joint-velocity reference between law updates: a first-order hold that ramps q̇_r
//! from where it is to the law's newest output over one law period, so that the q̈_r the
//! controller feeds forward (M q̈_r in Y_r θ̂) is the derivative of the q̇_r it tracks.
//!
//! Holding each output for a period and differencing it backwards gives a staircase q̇_r
//! whose q̈_r is the previous period's slope: the feed-forward lags one period behind the
//! reference, and d/dt q̇_r (impulses at each update) is not the q̈_r in Y_r, which the
//! sliding-mode law's S_q dynamics M Ṡ_q + (C + K_d) S_q = Y θ̃ assume. The ramp costs one
//! law period (4 ms) of delay of q̇_r against a visual loop whose time constants are seconds.

use crate::robot::JointVector;

/// q̇_r(t) on its way from `from` (at `t0`) to `to` (at `t0 + period`), then held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRamp {
    from: JointVector,
    to: JointVector,
    t0: f64,
    period: f64,
}

impl Default for JointRamp {
    fn default() -> Self {
        Self::at_rest()
    }
}

impl JointRamp {
    /// At rest: q̇_r = 0 from any time on.
    pub fn at_rest() -> Self {
        Self { from: JointVector::zeros(), to: JointVector::zeros(), t0: 0.0, period: 1.0 }
    }

    /// From time `t`, head from the current q̇_r(t) to `target`, reaching it `period` s later.
    pub fn retarget(&mut self, t: f64, target: JointVector, period: f64) {
        let (now, _) = self.at(t);
        *self = Self { from: now, to: target, t0: t, period };
    }

    /// q̇_r and q̈_r at time `t` (rad/s, rad/s²): on the ramp its slope, after it zero.
    pub fn at(&self, t: f64) -> (JointVector, JointVector) {
        let tau = (t - self.t0).max(0.0);
        // A step time a rounding short of the period's end is its end.
        if tau >= self.period - 1e-12 {
            return (self.to, JointVector::zeros());
        }
        let slope = (self.to - self.from) / self.period;
        (self.from + slope * tau, slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_is_continuous_and_its_slope_is_its_derivative() {
        let mut r = JointRamp::at_rest();
        let (a, b) = (JointVector::repeat(0.4), JointVector::new(-0.2, 0.1, 0.0, 0.3, 0.5, -0.6));
        r.retarget(0.0, a, 0.004);
        for k in 0..4 {
            let t = k as f64 * 0.001;
            let (v0, slope) = r.at(t);
            let (v1, _) = r.at(t + 1e-4);
            assert!(((v1 - v0) / 1e-4 - slope).norm() < 1e-9, "at {t}");
            assert!((slope - a / 0.004).norm() < 1e-9);
        }
        assert_eq!(r.at(0.004), (a, JointVector::zeros()));
        // Retargeted half-way, it starts from where it is, not from the old target.
        let (mid, _) = r.at(0.002);
        r.retarget(0.002, b, 0.004);
        assert_eq!(r.at(0.002).0, mid);
        assert!((r.at(0.004).0 - (mid + b) / 2.0).norm() < 1e-12);
        assert_eq!(r.at(0.006), (b, JointVector::zeros()));
        assert_eq!(r.at(1.0), (b, JointVector::zeros()));
    }

    #[test]
    fn integrating_the_slope_reproduces_the_ramp() {
        let mut r = JointRamp::at_rest();
        let (mut integral, target) = (JointVector::zeros(), JointVector::repeat(1.0));
        r.retarget(1.0, target, 0.004);
        for k in 0..8 {
            integral += r.at(1.0 + k as f64 * 0.001).1 * 0.001;
        }
        assert!((integral - target).norm() < 1e-12);
    }
}
