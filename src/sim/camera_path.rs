//! The path from the real cameras to the law: exposure (with pixel noise), lost frames,
//! occlusions, the latency queue, and which corners are fresh enough to use.
//!
//! The loop calls [`CameraPath::expose`] at camera ticks and [`CameraPath::deliver`] every
//! step; the law reads [`CameraPath::observation`] of the feature filter's estimate.

use std::collections::VecDeque;

use nalgebra::{DMatrix, Isometry3, Matrix6, SMatrix, Vector2};

use super::sensor::Sensor;
use super::trajectory::{Event, EventKind};
use crate::control::FeatureFilter;
use crate::error::{Error, Result};
use crate::laws::interaction_into;
use crate::rng::Rng;
use crate::scenario::FaultSpec;
use crate::vision::{triangulate_corners, Marker, StereoObservation, StereoRig};

/// Corners in both images: left 1…4, then right 1…4.
const POINTS: usize = 8;

/// One frame on its way to the filter.
#[derive(Debug, Clone)]
struct InFlight {
    /// The step at which it arrives.
    due: usize,
    /// When it was exposed (s): the instant the filter dates it at.
    exposed_t: f64,
    /// What the cameras saw (None: a corner not in the image or hidden).
    observation: StereoObservation,
}

/// The real rig and what happens to its frames before the filter sees them.
#[derive(Debug, Clone)]
pub struct CameraPath {
    rig: StereoRig,
    marker: Marker,
    faults: FaultSpec,
    latency_steps: usize,
    stale_limit: usize,
    sensor: Sensor,
    drops: Rng,
    drops_left: usize,
    in_flight: VecDeque<InFlight>,
    /// Frames since each corner was last seen.
    stale: [usize; POINTS],
    /// Whether each corner was seen in the last delivered frame (for visibility events).
    seen: [bool; POINTS],
    /// The frames the last [`CameraPath::deliver`] handed on: exposure time and what the
    /// cameras saw (for the online calibration, which pairs raw frames with the joints).
    delivered: Vec<(f64, StereoObservation)>,
}

/// ∂s/∂q of the 16 corner pixel coordinates (laid out as [`flatten`] does): the rate the
/// robot's own motion gives the pixels, ṡ = J_pix·J(q)·q̇.
pub type PixelMotion = SMatrix<f64, 16, 6>;

/// [`PixelMotion`] at the pixel estimate `values` (`[u, v]` per corner, left then right):
/// IBVS's 16 × 6 image Jacobian of the points triangulated through the controller's `rig`,
/// times the marker Jacobian `robot_jacobian` ([v; ω] of the marker centre, base frame). An
/// error when the points do not triangulate.
pub fn pixel_motion(rig: &StereoRig, values: &[f64], robot_jacobian: &Matrix6<f64>) -> Result<PixelMotion> {
    pixel_motion_with(rig, values, robot_jacobian, &mut PixelMotionScratch::default())
}

/// The buffers of [`pixel_motion`], kept by the loop so that it allocates nothing at the
/// law's rate.
#[derive(Debug, Clone, Default)]
pub struct PixelMotionScratch {
    interaction: DMatrix<f64>,
    product: DMatrix<f64>,
}

/// [`pixel_motion`] with its buffers in `scratch` (the same products, so the same bits).
pub fn pixel_motion_with(
    rig: &StereoRig,
    values: &[f64],
    robot_jacobian: &Matrix6<f64>,
    scratch: &mut PixelMotionScratch,
) -> Result<PixelMotion> {
    let px = |cam: usize, i: usize| Some(Vector2::new(values[8 * cam + 2 * i], values[8 * cam + 2 * i + 1]));
    let obs = StereoObservation {
        left: std::array::from_fn(|i| px(0, i)),
        right: std::array::from_fn(|i| px(1, i)),
    };
    let points = triangulate_corners(rig, &obs)?;
    interaction_into(&rig.left, &rig.right, &points, &mut scratch.interaction);
    if scratch.product.shape() != (16, 6) {
        scratch.product = DMatrix::zeros(16, 6);
    }
    scratch.interaction.mul_to(robot_jacobian, &mut scratch.product);
    Ok(PixelMotion::from_column_slice(scratch.product.as_slice()))
}

/// RMS over the corner pixel coordinates of `estimate` (`[u, v]` per corner, left then
/// right, as [`flatten`] lays them out) against `truth`, counting the corners `truth` sees.
pub fn rms_error_px(estimate: &[f64], truth: &StereoObservation) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (k, p) in truth.left.iter().chain(truth.right.iter()).enumerate() {
        if let Some(p) = p {
            sum += (estimate[2 * k] - p.x).powi(2) + (estimate[2 * k + 1] - p.y).powi(2);
            n += 2;
        }
    }
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}

/// Pixel coordinates of a stereo observation, `[u, v]` per corner, left then right.
pub fn flatten(obs: &StereoObservation) -> Vec<Option<f64>> {
    obs.left.iter().chain(obs.right.iter()).flat_map(|p| [p.map(|p| p.x), p.map(|p| p.y)]).collect()
}

impl CameraPath {
    /// The path of the rig `rig` watching `marker` through `sensor`, and the first frame's
    /// pixel coordinates (exposed at t = 0, with noise, delivered at once: the filter starts
    /// from it). An error when a corner is not visible at the start.
    pub fn start(
        rig: &StereoRig,
        marker: &Marker,
        mut sensor: Sensor,
        faults: &FaultSpec,
        latency_steps: usize,
        stale_limit: usize,
        base_from_marker: &Isometry3<f64>,
    ) -> Result<(CameraPath, Vec<f64>)> {
        let first = flatten(&sensor.observe(rig, marker, base_from_marker));
        let first: Option<Vec<f64>> = first.into_iter().collect();
        let first = first.ok_or_else(|| Error::Numerical {
            what: "first camera frame".into(),
            reason: "a marker corner is not visible at the start".into(),
        })?;
        let path = CameraPath {
            rig: *rig,
            marker: *marker,
            faults: faults.clone(),
            latency_steps,
            stale_limit,
            sensor,
            drops: Rng::seeded(faults.seed),
            drops_left: 0,
            in_flight: VecDeque::new(),
            stale: [0; POINTS],
            seen: [true; POINTS],
            delivered: Vec::new(),
        };
        Ok((path, first))
    }

    /// Expose a frame at step `k` (time `t`) of the marker at `base_from_marker`: it is lost
    /// (a burst of drops), or hidden by an occlusion, or queued for delivery after the
    /// latency.
    pub fn expose(&mut self, k: usize, t: f64, base_from_marker: &Isometry3<f64>, events: &mut Vec<Event>) {
        // The frame is exposed (and its noise drawn) whatever happens to it next, so a
        // fault never shifts the noise sequence of the frames that do arrive.
        let mut observation = self.sensor.observe(&self.rig, &self.marker, base_from_marker);
        if self.drops_left == 0
            && self.faults.frame_drop_probability > 0.0
            && self.drops.uniform() < self.faults.frame_drop_probability
        {
            self.drops_left = self.faults.drop_burst_frames;
        }
        if self.drops_left > 0 {
            self.drops_left -= 1;
            for s in self.stale.iter_mut() {
                *s += 1;
            }
            events.push(Event { t, kind: EventKind::FrameLost, detail: "camera frame lost".into() });
            return;
        }
        if self.faults.occlusions_s.iter().any(|[a, b]| t >= *a && t < *b) {
            observation = StereoObservation { left: [None; 4], right: [None; 4] };
        }
        self.in_flight.push_back(InFlight { due: k + self.latency_steps, exposed_t: t, observation });
    }

    /// Hand the frames due by step `k` to the filter, in order, each dated at its exposure; a
    /// corner seen again is fresh, one not seen grows staler, and a change of visibility is
    /// an event.
    pub fn deliver(&mut self, k: usize, t: f64, filter: &mut FeatureFilter, events: &mut Vec<Event>) {
        self.delivered.clear();
        while self.in_flight.front().is_some_and(|f| f.due <= k) {
            let frame = self.in_flight.pop_front().expect("front exists");
            self.delivered.push((frame.exposed_t, frame.observation));
            let flat = flatten(&frame.observation);
            filter.correct(&flat, frame.exposed_t);
            for (c, stale) in self.stale.iter_mut().enumerate() {
                let seen = flat[2 * c].is_some();
                *stale = if seen { 0 } else { *stale + 1 };
                if seen != self.seen[c] {
                    events.push(visibility_event(t, c, seen));
                    self.seen[c] = seen;
                }
            }
        }
    }

    /// The frames the last [`CameraPath::deliver`] handed to the filter, in order: (exposure
    /// time, observation).
    pub fn delivered(&self) -> &[(f64, StereoObservation)] {
        &self.delivered
    }

    /// The marker's true pose at a physics step, when the sensor blurs over its exposure.
    pub fn remember(&mut self, base_from_marker: &Isometry3<f64>) {
        self.sensor.remember(base_from_marker);
    }

    /// The images and detections of the last exposure (lost or not), in images mode.
    pub fn frame(&self) -> Option<&crate::imaging::ImageFrame> {
        self.sensor.frame()
    }

    /// The last exposure's frame with each camera's whole image, in images mode.
    pub fn whole_frame(&self) -> Option<crate::imaging::ImageFrame> {
        self.sensor.whole_frame()
    }

    /// Whether [`CameraPath::remember`] wants every physics step's pose.
    pub fn wants_every_pose(&self) -> bool {
        self.sensor.wants_every_pose()
    }

    /// From now on `rig` makes the images (the real rig was moved; frames in flight keep what
    /// they saw).
    pub fn move_rig(&mut self, rig: &StereoRig) {
        self.rig = *rig;
    }

    /// The filtered pixels `values` (the filter's estimate, `[u, v]` per corner) as the law
    /// sees them: a corner not seen for more than the stale limit of frames is left out.
    pub fn observation(&self, values: &[f64]) -> StereoObservation {
        let pick = |cam: usize, i: usize| {
            let k = 4 * cam + i;
            (self.stale[k] <= self.stale_limit).then(|| Vector2::new(values[2 * k], values[2 * k + 1]))
        };
        StereoObservation {
            left: std::array::from_fn(|i| pick(0, i)),
            right: std::array::from_fn(|i| pick(1, i)),
        }
    }
}

fn visibility_event(t: f64, corner: usize, seen: bool) -> Event {
    let cam = if corner < 4 { "left" } else { "right" };
    Event {
        t,
        kind: EventKind::CornerVisibility,
        detail: format!(
            "corner {} {} the {cam} image",
            corner % 4 + 1,
            if seen { "back in" } else { "left" }
        ),
    }
}
