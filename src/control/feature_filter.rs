//! A Kalman filter on the image features: predicts between camera frames and corrects on
//! each frame (Sec. V-A: "an extended Kalman filter is used to estimate the visual position
//! (sampling period 4 ms), whereas the reference is updated each 30 ms with the real visual
//! data"). The loop predicts at every physics step (1 ms), so that a frame, exposed on a
//! physics step, is dated exactly; the law reads the estimate every 4 ms.
//!
//! Each pixel coordinate s carries a state [s, b] driven by white acceleration noise on b;
//! coordinates are independent, so the filter is 16 small 2×2 filters. Filtering pixels
//! rather than a pose keeps every law's own path from pixels to features intact (IBVS's
//! image-space behaviour, 6DVS's triangulation). One prediction step over dt is
//!
//! ```text
//! s ← s + Δs + b·dt,   b ← b,   P ← F P Fᵀ + Q,   F = [[1, dt], [0, 1]]
//! ```
//!
//! where Δs is the motion the robot itself is known to have made over the step: with
//! [`FilterMode::RobotMotion`] the caller passes Δs = J_pix·J(q)·Δq (the pixels' image
//! Jacobian, the marker Jacobian and the measured joint motion), and b is only the rate the
//! model leaves unexplained (a wrong camera model, say); with
//! [`FilterMode::ConstantVelocity`] Δs is ignored and b is the whole pixel rate.
//!
//! A frame exposed at t_e and delivered later is a measurement of the state at t_e: the
//! filter keeps the state after each of its last prediction steps, corrects the one at t_e,
//! and propagates it again to now with the steps' own Δs and dt (exact for this linear
//! model, so latency costs nothing but the extra uncertainty of the older measurement).

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

/// What the filter does between frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterMode {
    /// Each coordinate moves by the robot's own motion mapped into the image (J_pix·J(q)·Δq)
    /// plus a constant residual rate.
    #[default]
    RobotMotion,
    /// Each coordinate is predicted at its estimated rate (a constant-velocity model).
    ConstantVelocity,
    /// No filter: the law sees the latest delivered frame, held until the next one.
    Off,
}

/// Tuning of the feature filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FeatureFilterSpec {
    /// What the filter does between frames (default `robot_motion`; `constant_velocity`
    /// predicts with each coordinate's own rate; `off` hands the law the raw latest frame).
    pub mode: FilterMode,
    /// Standard deviation of a measured pixel (px); at least the camera noise (default 0.5).
    pub measurement_sigma_px: f64,
    /// Spectral density of the white acceleration driving each coordinate's rate b (px²/s³):
    /// the residual rate with `robot_motion` (default 40), the whole rate with
    /// `constant_velocity` (default 4e4). See [`FeatureFilterSpec::psd`].
    pub acceleration_psd: Option<f64>,
}

impl Default for FeatureFilterSpec {
    fn default() -> Self {
        Self { mode: FilterMode::default(), measurement_sigma_px: 0.5, acceleration_psd: None }
    }
}

impl FeatureFilterSpec {
    /// The acceleration spectral density in force (px²/s³): the file's, or the mode's
    /// default. The robot's motion explains nearly all of the pixels' motion, so its residual
    /// needs a far smaller density than a constant-velocity model of the whole motion;
    /// measured on `test1_realistic_camera` (0.3 px noise, 30 ms latency), the RMS error of
    /// the estimate is 0.64 / 0.26 / 0.18 / 0.13 px at 4e4 / 4e2 / 40 / 4, and with Test 2's
    /// 10 % camera-model error (no noise) 0.002 / 0.015 / 0.038 / 0.085 px.
    pub fn psd(&self) -> f64 {
        self.acceleration_psd.unwrap_or(match self.mode {
            FilterMode::RobotMotion => 40.0,
            FilterMode::ConstantVelocity | FilterMode::Off => 4.0e4,
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Coordinate {
    s: f64,
    rate: f64,
    p: [[f64; 2]; 2],
}

impl Coordinate {
    /// A coordinate first seen at `s`: at rest, with the measurement's variance `r` and a
    /// rate uncertainty of 100·r per s².
    fn first_seen(s: f64, r: f64) -> Self {
        Coordinate { s, rate: 0.0, p: [[r, 0.0], [0.0, 100.0 * r]] }
    }

    /// One prediction step over `dt` with the known motion `ds` (already zero when the mode
    /// ignores it), white acceleration of spectral density `q`.
    fn propagate(&mut self, dt: f64, ds: f64, q: f64) {
        self.s += ds + self.rate * dt;
        let [[p00, p01], [_, p11]] = self.p;
        // P ← F P Fᵀ + Q with F = [[1, dt], [0, 1]] and the white-acceleration Q.
        let n00 = p00 + 2.0 * dt * p01 + dt * dt * p11 + q * dt.powi(3) / 3.0;
        let n01 = p01 + dt * p11 + q * dt * dt / 2.0;
        let n11 = p11 + q * dt;
        self.p = [[n00, n01], [n01, n11]];
    }

    /// The Kalman update with a measurement `z` of s with variance `r`.
    fn correct(&mut self, z: f64, r: f64) {
        let [[p00, p01], [_, p11]] = self.p;
        let s_inv = 1.0 / (p00 + r);
        let (k0, k1) = (p00 * s_inv, p01 * s_inv);
        let innovation = z - self.s;
        self.s += k0 * innovation;
        self.rate += k1 * innovation;
        self.p = [[(1.0 - k0) * p00, (1.0 - k0) * p01], [(1.0 - k0) * p01, p11 - k1 * p01]];
    }
}

/// The filter's state at one instant, and the prediction step that led to it.
#[derive(Debug, Clone, PartialEq)]
struct Snapshot {
    t: f64,
    dt: f64,
    /// Δs of the step (px), as used (zero where the mode ignores it).
    ds: Vec<f64>,
    coords: Vec<Coordinate>,
}

/// The filter over a fixed number of pixel coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureFilter {
    spec: FeatureFilterSpec,
    /// The state after each of the last prediction steps, oldest first; the last is now.
    history: VecDeque<Snapshot>,
    capacity: usize,
}

/// Two exposure and step times closer than this are the same instant (s).
const SAME_INSTANT_S: f64 = 1e-9;

impl FeatureFilter {
    /// Start at time `t0` at the first measurement, at rest, with the measurement's
    /// uncertainty, keeping enough history for a frame delivered up to `max_lag_steps`
    /// prediction steps after its exposure.
    pub fn new(spec: FeatureFilterSpec, first: &[f64], t0: f64, max_lag_steps: usize) -> Self {
        let r = spec.measurement_sigma_px.powi(2);
        let coords = first.iter().map(|&s| Coordinate::first_seen(s, r)).collect();
        // The states from the exposure to now, and one spare that the next step reuses.
        let capacity = max_lag_steps + 2;
        let mut history = VecDeque::with_capacity(capacity);
        history.push_back(Snapshot { t: t0, dt: 0.0, ds: vec![0.0; first.len()], coords });
        Self { spec, history, capacity }
    }

    fn now(&self) -> &Snapshot {
        self.history.back().expect("the history holds at least the current state")
    }

    /// The time of the current estimate (s).
    pub fn time(&self) -> f64 {
        self.now().t
    }

    /// Propagate every coordinate to time `t`, with `ds` the change of each coordinate the
    /// robot's own motion explains over the step (px; used by [`FilterMode::RobotMotion`]).
    pub fn predict(&mut self, t: f64, ds: &[f64]) {
        if self.spec.mode == FilterMode::Off {
            return;
        }
        let use_ds = self.spec.mode == FilterMode::RobotMotion;
        let q = self.spec.psd();
        // A full history reuses its oldest snapshot's buffers: no allocation per step.
        let mut next = if self.history.len() == self.capacity {
            self.history.pop_front().expect("a full history is not empty")
        } else {
            self.now().clone()
        };
        let now = self.now();
        let dt = t - now.t;
        next.coords.copy_from_slice(&now.coords);
        next.t = t;
        next.dt = dt;
        for ((c, out), d) in next.coords.iter_mut().zip(next.ds.iter_mut()).zip(ds) {
            *out = if use_ds { *d } else { 0.0 };
            c.propagate(dt, *out, q);
        }
        self.history.push_back(next);
    }

    /// Correct with a frame exposed at `exposed_t` (at most the lag given to [`Self::new`]
    /// back): the state at that instant is corrected and propagated again to now. `None` (a
    /// lost point) leaves that coordinate predicted only. With [`FilterMode::Off`] the frame
    /// replaces the estimate of each coordinate it has.
    pub fn correct(&mut self, measured: &[Option<f64>], exposed_t: f64) {
        let r = self.spec.measurement_sigma_px.powi(2);
        if self.spec.mode == FilterMode::Off {
            let now = self.history.back_mut().expect("the history is not empty");
            for (c, m) in now.coords.iter_mut().zip(measured) {
                if let Some(z) = m {
                    c.s = *z;
                }
            }
            return;
        }
        let at = self
            .history
            .iter()
            .rposition(|h| h.t <= exposed_t + SAME_INSTANT_S)
            .expect("a frame is no older than the filter's history");
        let history = self.history.make_contiguous();
        for (c, m) in history[at].coords.iter_mut().zip(measured) {
            if let Some(z) = m {
                c.correct(*z, r);
            }
        }
        self.repropagate(at);
    }

    /// Restart the filter from a frame exposed at `exposed_t` (at most the lag given to
    /// [`Self::new`] back), as [`Self::new`] starts it: every coordinate the frame has is set
    /// to its value, at rest, with the first measurement's uncertainty, then propagated again
    /// to now. For a detection that jumps after a loss: corrected like any other frame, the
    /// jump would become a burst of estimated rate.
    pub fn restart_at(&mut self, measured: &[Option<f64>], exposed_t: f64) {
        let r = self.spec.measurement_sigma_px.powi(2);
        let at = self
            .history
            .iter()
            .rposition(|h| h.t <= exposed_t + SAME_INSTANT_S)
            .expect("a frame is no older than the filter's history");
        for (c, m) in self.history.make_contiguous()[at].coords.iter_mut().zip(measured) {
            if let Some(z) = m {
                *c = Coordinate::first_seen(*z, r);
            }
        }
        if self.spec.mode != FilterMode::Off {
            self.repropagate(at);
        }
    }

    /// Propagate every snapshot after `at` again from its predecessor, with its own Δs and dt.
    fn repropagate(&mut self, at: usize) {
        let history = self.history.make_contiguous();
        let q = self.spec.psd();
        for j in at + 1..history.len() {
            let (before, after) = history.split_at_mut(j);
            let (prev, step) = (&before[j - 1], &mut after[0]);
            step.coords.copy_from_slice(&prev.coords);
            for (c, d) in step.coords.iter_mut().zip(&step.ds) {
                c.propagate(step.dt, *d, q);
            }
        }
    }

    /// Current estimates (px).
    pub fn values(&self) -> Vec<f64> {
        self.now().coords.iter().map(|c| c.s).collect()
    }

    /// [`FeatureFilter::values`] into `out` (its allocation reused: the loop reads the
    /// estimates at every law update).
    pub fn values_into(&self, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.now().coords.iter().map(|c| c.s));
    }

    /// Current rate estimates (px/s): the residual rate with [`FilterMode::RobotMotion`].
    pub fn rates(&self) -> Vec<f64> {
        self.now().coords.iter().map(|c| c.rate).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.001;
    const FRAME_STEPS: usize = 30;

    fn spec(mode: FilterMode) -> FeatureFilterSpec {
        FeatureFilterSpec { mode, ..FeatureFilterSpec::default() }
    }

    /// Run a filter on one coordinate following `truth(t)` for `steps` 1 ms steps, frames
    /// every 30 ms delivered `lag` steps after exposure (dated at `dating(exposure step,
    /// delivery step)`), with the known motion `ds(t0, t1)` per step; the estimate error at
    /// every step after `settle` steps, worst.
    fn worst_error(
        f: &mut FeatureFilter,
        truth: impl Fn(f64) -> f64,
        ds: impl Fn(f64, f64) -> f64,
        lag: usize,
        dating: impl Fn(usize, usize) -> usize,
        steps: usize,
        settle: usize,
    ) -> f64 {
        let mut in_flight = VecDeque::new();
        let mut worst: f64 = 0.0;
        for k in 1..=steps {
            let (t0, t1) = ((k - 1) as f64 * DT, k as f64 * DT);
            f.predict(t1, &[ds(t0, t1)]);
            if k % FRAME_STEPS == 0 {
                in_flight.push_back((k, truth(t1)));
            }
            while in_flight.front().is_some_and(|(e, _)| e + lag <= k) {
                let (e, z) = in_flight.pop_front().unwrap();
                f.correct(&[Some(z)], dating(e, k) as f64 * DT);
            }
            if k > settle {
                worst = worst.max((f.values()[0] - truth(t1)).abs());
            }
        }
        worst
    }

    #[test]
    fn a_ramp_seen_late_is_tracked_without_lag() {
        let rate = 50.0; // px/s
        let ramp = |t: f64| rate * t;
        let at_exposure = |e: usize, _: usize| e;
        // With the robot's motion the estimate is on the ramp from the start.
        let mut f = FeatureFilter::new(spec(FilterMode::RobotMotion), &[0.0], 0.0, 30);
        let worst = worst_error(&mut f, ramp, |a, b| rate * (b - a), 30, at_exposure, 3000, 0);
        assert!(worst < 1e-9, "robot motion: {worst} px");
        // The constant-velocity model learns the rate, then also tracks without lag.
        let mut f = FeatureFilter::new(spec(FilterMode::ConstantVelocity), &[0.0], 0.0, 30);
        let worst = worst_error(&mut f, ramp, |_, _| 0.0, 30, at_exposure, 6000, 3000);
        assert!(worst < 0.01, "constant velocity: {worst} px");
        assert!((f.rates()[0] - rate).abs() < 0.01);
        // Dated at delivery instead, the late frame pulls the estimate a latency behind.
        let mut f = FeatureFilter::new(spec(FilterMode::RobotMotion), &[0.0], 0.0, 30);
        let worst = worst_error(&mut f, ramp, |a, b| rate * (b - a), 30, |_, k| k, 6000, 3000);
        assert!(worst > 0.5 * rate * 0.030, "dated at delivery: {worst} px");
    }

    #[test]
    fn exact_motion_and_exact_frames_reproduce_the_truth() {
        let truth = |t: f64| 300.0 + 40.0 * (3.0 * t).sin() + 25.0 * t * t;
        for lag in [0, 7, 30] {
            let mut f = FeatureFilter::new(spec(FilterMode::RobotMotion), &[truth(0.0)], 0.0, lag);
            let worst = worst_error(&mut f, truth, |a, b| truth(b) - truth(a), lag, |e, _| e, 4000, 0);
            assert!(worst < 1e-9, "lag {lag}: {worst} px");
        }
    }

    #[test]
    fn a_wrong_motion_model_is_absorbed_by_the_residual_rate() {
        let rate = 50.0;
        let mut f = FeatureFilter::new(spec(FilterMode::RobotMotion), &[0.0], 0.0, 30);
        // The model explains only 90 % of the motion (Test 2's 10 % camera error, say).
        let worst = worst_error(&mut f, |t| rate * t, |a, b| 0.9 * rate * (b - a), 30, |e, _| e, 6000, 3000);
        assert!(worst < 0.01, "{worst} px");
        assert!((f.rates()[0] - 0.1 * rate).abs() < 0.01, "residual {}", f.rates()[0]);
    }

    #[test]
    fn the_history_does_not_grow_past_the_lag() {
        let mut f = FeatureFilter::new(spec(FilterMode::RobotMotion), &[0.0, 1.0], 0.0, 5);
        for k in 1..=100 {
            f.predict(k as f64 * DT, &[0.0, 0.0]);
        }
        assert_eq!(f.history.len(), 7);
        assert!((f.time() - 0.1).abs() < 1e-12);
        f.correct(&[Some(1.0), None], 0.095);
        assert!(f.values()[0] > 0.0 && f.values()[1] == 1.0);
    }

    #[test]
    fn off_hands_on_the_latest_frame() {
        let mut f = FeatureFilter::new(spec(FilterMode::Off), &[10.0, 20.0], 0.0, 0);
        f.predict(0.004, &[5.0, 5.0]);
        assert_eq!(f.values(), [10.0, 20.0]);
        f.correct(&[Some(12.0), None], 0.004);
        assert_eq!(f.values(), [12.0, 20.0]);
    }

    #[test]
    fn a_restart_takes_the_new_detection_at_rest_where_a_correction_bursts() {
        // Held at 100 px while lost, the target is found again at 140 px: a correction turns
        // the jump into a rate; a restart sits at the detection, propagated over the latency.
        let held = |mode| {
            let mut f = FeatureFilter::new(spec(mode), &[100.0], 0.0, 10);
            for k in 1..=300 {
                f.predict(k as f64 * DT, &[0.0]);
                if k % FRAME_STEPS == 0 {
                    f.correct(&[Some(100.0)], k as f64 * DT);
                }
            }
            f
        };
        let mut corrected = held(FilterMode::ConstantVelocity);
        corrected.correct(&[Some(140.0)], 0.295);
        assert!(corrected.rates()[0] > 100.0, "burst {} px/s", corrected.rates()[0]);
        let mut restarted = held(FilterMode::ConstantVelocity);
        restarted.restart_at(&[Some(140.0)], 0.295);
        assert_eq!(restarted.rates(), [0.0]);
        assert!((restarted.values()[0] - 140.0).abs() < 1e-12);
        // The restarted state is the first detection's: the next frame moves it as the first
        // frames of a new filter would.
        let mut fresh = FeatureFilter::new(spec(FilterMode::ConstantVelocity), &[140.0], 0.295, 10);
        fresh.predict(0.3, &[0.0]);
        restarted.correct(&[Some(141.0)], 0.3);
        fresh.correct(&[Some(141.0)], 0.3);
        assert!((restarted.values()[0] - fresh.values()[0]).abs() < 1e-12);
        assert!((restarted.rates()[0] - fresh.rates()[0]).abs() < 1e-9);
    }

    #[test]
    fn a_lost_point_is_predicted_not_corrected() {
        let mut f = FeatureFilter::new(spec(FilterMode::ConstantVelocity), &[10.0, 20.0], 0.0, 0);
        f.correct(&[None, Some(25.0)], 0.0);
        assert_eq!(f.values()[0], 10.0);
        assert!(f.values()[1] > 20.0);
    }
}
