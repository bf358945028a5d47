//! Log, the loop's last subsystem: the [`Trajectory`] so far. Every record period one sample
//! of the truth (state, true image, true twist) with the servo's and the drive's latest
//! outputs, and the truth-side samples of the run's effects: the online estimate against the
//! true rig, the safety constraints' margins, the moving target's intended and held poses,
//! each world effect's message (and, at the end, its metrics).

use std::sync::Arc;

use nalgebra::Vector6;

use super::camera_path::rms_error_px;
use super::drive::Drive;
use super::instant::Instant;
use super::markers::Markers;
use super::metrics::pixel_error;
use super::rates::Rates;
use super::sensing::Sensing;
use super::servo::Servo;
use super::setup::RunSetup;
use super::stop::Stop;
use super::trajectory::{ConstraintSample, Event, Sample, TargetSample, Trajectory};
use crate::effect::{Effect, EffectTrack, RunView};
use crate::physics::Plant;
use crate::robot::{frame_jacobian, frame_pose, link_poses};
use crate::safety::Safety;
use crate::vision::{observe, PixelNoise, StereoRig};

/// The log of one run in progress.
pub struct Log {
    traj: Trajectory,
    /// Start of a moving target's tracking-error window (s), when the run tracks one.
    track_from_s: Option<f64>,
    /// RMS error of the law's input pixels against the true pixels at the last law update.
    estimate_error_px: f64,
}

impl Log {
    /// An empty trajectory of `run`, with room for its samples.
    pub fn start(run: &RunSetup, rates: &Rates) -> Log {
        let constraint_names = run.safety.as_ref().map(Safety::constraint_names).unwrap_or_default();
        let capacity = rates.total / rates.record + 2;
        Log {
            traj: Trajectory {
                law: run.law.clone(),
                variant: run.variant.clone(),
                goals: run.goals.clone(),
                samples: Vec::with_capacity(capacity),
                mount: run.mount,
                events: Vec::new(),
                stop: None,
                hold_s: 0.0,
                theta_hat: Vec::new(),
                target: Vec::new(),
                constraint_names,
                constraints: Vec::new(),
                calibration: Vec::new(),
                effects: run.effects.iter().map(|f| EffectTrack::of(f.as_ref(), capacity)).collect(),
                frames: Vec::new(),
                detector: None,
            },
            track_from_s: run.target.as_ref().map(|t| t.spec.track_from()),
            estimate_error_px: 0.0,
        }
    }

    /// Take the events a subsystem gave (none, one or several), in their order.
    pub fn events(&mut self, events: impl IntoIterator<Item = Event>) {
        self.traj.events.extend(events);
    }

    /// At a law update at `now`: how far the pixels the law read (`law_pixels`) are from the
    /// true pixels the rig that makes the images (`true_rig`) would give (RMS, px), recorded
    /// with the samples until the next update.
    pub fn law_input(
        &mut self,
        run: &RunSetup,
        markers: &Markers,
        now: &Instant,
        law_pixels: &[f64],
        true_rig: &StereoRig,
    ) {
        let truth = observe(true_rig, &run.marker, &markers.true_pose(run, &now.q), &mut PixelNoise::none());
        self.estimate_error_px = rms_error_px(law_pixels, &truth);
    }

    /// The trajectory so far.
    pub fn trajectory(&self) -> &Trajectory {
        &self.traj
    }

    /// One sample at `now`: the true state and image, the law's and the controller's latest
    /// outputs, and each effect's truth-side sample.
    pub fn record(
        &mut self,
        run: &RunSetup,
        markers: &Markers,
        now: &Instant,
        parts: (&Plant, &Sensing, &Servo, &Drive),
    ) {
        let (plant, sensing, servo, drive) = parts;
        let (t, q, qd) = (now.t, now.q, now.qd);
        let model = &run.plant_model;
        let poses = link_poses(model, &q);
        let pose = frame_pose(&poses, &markers.plant);
        let seen = markers.mount.rig_from_marker(&pose);
        let clean = observe(sensing.true_rig(), &run.marker, &seen, &mut PixelNoise::none());
        if let Some(online) = sensing.online() {
            self.traj.calibration.push(online.sample(t, sensing.true_rig()));
        }
        let twist: Vector6<f64> = frame_jacobian(model, &poses, &markers.plant) * qd;
        let law = servo.latest();
        self.traj.samples.push(Sample {
            t,
            q,
            qd,
            tau: plant.applied_torque(),
            tau_command: drive.tau_command(),
            base_from_marker: pose,
            left_px: clean.left,
            right_px: clean.right,
            s: law.s.clone(),
            e: law.e.clone(),
            estimate_error_px: self.estimate_error_px,
            qd_r: servo.qd_r_at(t).0,
            xdot_r: law.xdot_r.clone(),
            twist,
            s_norm: law.s_norm,
            command_ratio: law.command_ratio,
            s_q_norm: drive.s_q_norm(),
            theta_drift: drive.theta_drift(),
            goal: servo.goal(),
        });
        let at = now.world(model);
        for (effect, track) in run.effects.iter().zip(&mut self.traj.effects) {
            track.messages.push(effect.message(&at));
        }
        if let Some(safety) = &run.safety {
            let state = safety.evaluate(model, &q, t);
            self.traj.constraints.push(ConstraintSample {
                margins: state.readings.iter().map(|r| r.margin).collect(),
                active: state.readings.iter().map(|r| r.active).collect(),
            });
        }
        if let (Some(stream), Some(track_from_s)) = (sensing.target(), self.track_from_s) {
            let path = stream.path();
            let intended = path.pose(t);
            let seen = observe(&run.true_rig, &run.marker, &intended, &mut PixelNoise::none());
            self.traj.target.push(TargetSample {
                intended,
                held: path.held_pose(t),
                intended_left_px: seen.left,
                intended_right_px: seen.right,
                desired_px: stream.desired_px(),
                detected: stream.detected(),
                in_window: t >= track_from_s,
            });
        }
    }

    /// The trajectory of the run ended by `stop` (None: it ran its course or was decided),
    /// with the servo's hold time, the drive's final θ̂ and the metrics of each of the run's
    /// world `effects`.
    pub fn finish(
        self,
        stop: Option<Stop>,
        hold_s: f64,
        theta_hat: Vec<f64>,
        effects: &[Arc<dyn Effect>],
    ) -> Trajectory {
        let mut traj = Trajectory { stop, hold_s, theta_hat, ..self.traj };
        if !effects.is_empty() {
            let t: Vec<f64> = traj.samples.iter().map(|s| s.t).collect();
            let errors: Vec<f64> =
                traj.samples.iter().enumerate().map(|(i, s)| pixel_error(&traj, i, s.goal)).collect();
            let run = RunView { t: &t, pixel_error_px: &errors };
            for (effect, track) in effects.iter().zip(&mut traj.effects) {
                track.metrics = effect.metrics(&run);
            }
        }
        traj
    }
}
