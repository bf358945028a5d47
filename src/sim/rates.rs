//! The loop's clocks in whole physics steps, built once from the scenario's periods: the one
//! place a period (s) becomes a step count.

use crate::scenario::TimingSpec;

/// How often each part of the loop runs, in physics steps, and for how long.
///
/// Step `k` is at t = k·dt. The first camera frame is exposed before the loop (step 0 holds
/// it), so camera ticks are the multiples of `camera` from step `camera` on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// The physics step (s).
    pub dt_s: f64,
    /// Steps per torque-control update.
    pub control: usize,
    /// Steps per law update, from the scenario's `timing.estimate_dt_s` (the feature
    /// filter predicts every step; the law reads its estimate at this period).
    pub law: usize,
    /// Steps per camera frame.
    pub camera: usize,
    /// Steps from a frame's exposure to its delivery (0: the same step).
    pub latency: usize,
    /// Steps per recorded sample.
    pub record: usize,
    /// The last step: the run covers steps 0…`total`.
    pub total: usize,
    /// Steps per progress report (0.5 s).
    pub progress: usize,
}

/// Whole steps of `period_s`, at least one.
fn steps(period_s: f64, dt_s: f64) -> usize {
    ((period_s / dt_s).round() as usize).max(1)
}

impl Rates {
    /// The rates of a run of `duration_s` with the periods of `timing` (validation has made
    /// every period a whole number of physics steps; this rounds to the nearest).
    pub fn new(timing: &TimingSpec, duration_s: f64) -> Rates {
        let dt_s = timing.physics_dt_s;
        Rates {
            dt_s,
            control: steps(timing.control_dt_s, dt_s),
            law: steps(timing.estimate_dt_s, dt_s),
            camera: steps(timing.camera_dt_s, dt_s),
            latency: (timing.latency_s / dt_s).round() as usize,
            record: steps(timing.record_dt_s, dt_s),
            total: (duration_s / dt_s).round() as usize,
            progress: steps(0.5, dt_s),
        }
    }

    /// The time of step `k` (s).
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt_s
    }

    /// The period of the law (s).
    pub fn law_dt_s(&self) -> f64 {
        self.law as f64 * self.dt_s
    }

    /// The period of the torque controller (s).
    pub fn control_dt_s(&self) -> f64 {
        self.control as f64 * self.dt_s
    }

    /// Whole steps in `seconds` (rounded).
    pub fn steps_in(&self, seconds: f64) -> usize {
        (seconds / self.dt_s).round() as usize
    }

    /// A camera frame is exposed at step `k`.
    pub fn camera_tick(&self, k: usize) -> bool {
        k > 0 && k % self.camera == 0
    }

    /// The law updates at step `k`.
    pub fn law_tick(&self, k: usize) -> bool {
        k % self.law == 0
    }

    /// The controller computes a new torque at step `k`.
    pub fn control_tick(&self, k: usize) -> bool {
        k % self.control == 0
    }

    /// A sample is recorded at step `k`.
    pub fn record_tick(&self, k: usize) -> bool {
        k % self.record == 0
    }

    /// Progress is reported at step `k`.
    pub fn progress_tick(&self, k: usize) -> bool {
        k % self.progress == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_periods_are_the_papers_step_counts() {
        let r = Rates::new(&TimingSpec::default(), 40.0);
        assert_eq!((r.control, r.law, r.camera, r.latency, r.record), (1, 4, 30, 0, 10));
        assert_eq!(r.total, 40_000);
        assert!(!r.camera_tick(0) && r.camera_tick(30) && !r.camera_tick(31));
        assert!(r.law_tick(0) && r.law_tick(8) && !r.law_tick(9));
        assert_eq!(r.law_dt_s(), 0.004);
    }

    #[test]
    fn latency_may_be_zero_steps_but_no_period_is() {
        let timing = TimingSpec { latency_s: 0.03, record_dt_s: 0.0001, ..TimingSpec::default() };
        let r = Rates::new(&timing, 1.0);
        assert_eq!((r.latency, r.record), (30, 1));
    }
}
