//! The desired features a moving target gives the law: the rig's detections of the hand-held
//! marker (noisy; the last one held while the target is lost), dated at their exposure,
//! through a constant-velocity filter that gives both the desired pixels and their rate.

use std::collections::VecDeque;

use nalgebra::Vector2;

use super::path::TargetPath;
use super::spec::{Reacquire, TargetMode, TargetSpec};
use crate::control::{FeatureFilter, FeatureFilterSpec, FilterMode};
use crate::error::{Error, Result};
use crate::vision::{observe, Marker, PixelNoise, StereoObservation, StereoRig};

/// A seed offset so the target's detection noise never repeats the robot marker's.
const NOISE_SEED_OFFSET: u64 = 0x7a26_e7d3_5f0c_91b1;

/// What the rig made of the target at one exposure.
#[derive(Debug, Clone)]
struct Detection {
    due: usize,
    exposed_t: f64,
    px: Vec<Option<f64>>,
    /// The first detection after a lost stretch.
    reacquired: bool,
}

/// The target's features on their way to the law.
#[derive(Debug, Clone)]
pub struct TargetStream {
    path: TargetPath,
    rig: StereoRig,
    marker: Marker,
    noise: PixelNoise,
    lost_s: Vec<[f64; 2]>,
    latency_steps: usize,
    /// The last detection (16 pixel coordinates, left then right), held while lost.
    held: Vec<f64>,
    in_flight: VecDeque<Detection>,
    filter: FeatureFilter,
    detected: bool,
    reacquire: Reacquire,
    /// A re-acquisition restarted the filter since the last [`TargetStream::take_restart`].
    restarted: bool,
}

fn flat(obs: &StereoObservation) -> Option<Vec<f64>> {
    obs.left.iter().chain(obs.right.iter()).try_fold(Vec::with_capacity(16), |mut v, p| {
        let p = (*p)?;
        v.extend([p.x, p.y]);
        Some(v)
    })
}

/// 16 pixel coordinates as a stereo observation (every corner seen).
pub fn observation_of(values: &[f64]) -> StereoObservation {
    let px = |k: usize| Some(Vector2::new(values[2 * k], values[2 * k + 1]));
    StereoObservation { left: std::array::from_fn(px), right: std::array::from_fn(|i| px(4 + i)) }
}

impl TargetStream {
    /// The stream of `spec`'s target along `path`, seen by the true `rig`, its frames
    /// reaching the law `camera_latency_steps` physics steps after exposure when it is live.
    /// The first detection (t = 0) must see every corner.
    pub fn start(
        spec: &TargetSpec,
        path: TargetPath,
        rig: &StereoRig,
        marker: &Marker,
        camera_latency_steps: usize,
    ) -> Result<TargetStream> {
        let mut noise = PixelNoise::new(spec.noise_px, false, spec.seed.wrapping_add(NOISE_SEED_OFFSET));
        let first = flat(&observe(rig, marker, &path.held_pose(0.0), &mut noise)).ok_or_else(|| {
            Error::Numerical {
                what: "target".into(),
                reason: "a corner of the target is not in both images at the start".into(),
            }
        })?;
        let latency_steps = match spec.mode {
            TargetMode::Taught => 0,
            TargetMode::Live => camera_latency_steps,
        };
        let filter_spec = FeatureFilterSpec {
            mode: FilterMode::ConstantVelocity,
            measurement_sigma_px: spec.filter_sigma_px,
            acceleration_psd: Some(spec.filter_psd),
        };
        let filter = FeatureFilter::new(filter_spec, &first, 0.0, latency_steps);
        Ok(TargetStream {
            path,
            rig: *rig,
            marker: *marker,
            noise,
            lost_s: spec.lost_s.clone(),
            latency_steps,
            held: first,
            in_flight: VecDeque::new(),
            filter,
            detected: true,
            reacquire: spec.reacquire,
            restarted: false,
        })
    }

    /// The target's scripted path.
    pub fn path(&self) -> &TargetPath {
        &self.path
    }

    /// Whether the target is detected at `t` (not in a lost stretch).
    pub fn is_lost(&self, t: f64) -> bool {
        self.lost_s.iter().any(|[a, b]| t >= *a && t < *b)
    }

    /// Whether the last exposure detected the target (false: the last detection is held).
    pub fn detected(&self) -> bool {
        self.detected
    }

    /// Propagate the filter to `t` (every physics step).
    pub fn predict(&mut self, t: f64) {
        self.filter.predict(t, &[0.0; 16]);
    }

    /// A frame at step `k` (time `t`): the target detected where the hand holds it, or —
    /// lost, or a corner out of an image — the last detection again.
    pub fn expose(&mut self, k: usize, t: f64) {
        // The noise is drawn whether or not the frame is used, so a loss never shifts it.
        let seen = flat(&observe(&self.rig, &self.marker, &self.path.held_pose(t), &mut self.noise));
        let was_detected = self.detected;
        self.detected = false;
        if let (Some(px), false) = (seen, self.is_lost(t)) {
            self.held = px;
            self.detected = true;
        }
        let px = self.held.iter().copied().map(Some).collect();
        let reacquired = self.detected && !was_detected;
        self.in_flight.push_back(Detection { due: k + self.latency_steps, exposed_t: t, px, reacquired });
    }

    /// Hand the detections due by step `k` to the filter, each dated at its exposure.
    pub fn deliver(&mut self, k: usize) {
        while self.in_flight.front().is_some_and(|d| d.due <= k) {
            let d = self.in_flight.pop_front().expect("front exists");
            if d.reacquired && self.reacquire == Reacquire::Restart {
                self.filter.restart_at(&d.px, d.exposed_t);
                self.restarted = true;
            } else {
                self.filter.correct(&d.px, d.exposed_t);
            }
        }
    }

    /// Whether a re-acquisition restarted the filter since the last call (and clear it).
    pub fn take_restart(&mut self) -> bool {
        std::mem::take(&mut self.restarted)
    }

    /// The desired pixels now (16 coordinates, left then right).
    pub fn desired_px(&self) -> Vec<f64> {
        self.filter.values()
    }

    /// The desired pixels now (16 coordinates, left then right) and their rate (px/s).
    pub fn desired(&self) -> (Vec<f64>, Vec<f64>) {
        (self.filter.values(), self.filter.rates())
    }
}
