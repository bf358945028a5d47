//! Sensing, the loop's first subsystem: what the controller knows of the world and when
//! (ARCHITECTURE.md's "sensing"). The true rig's frames go
//! through the camera path into the feature filter, which predicts every step with the pixel
//! motion the joints explain; a moving target's stream, the online camera estimate and a move
//! of the true rig live here too.

use nalgebra::Matrix6;

use super::camera_path::{pixel_motion, pixel_motion_with, CameraPath, PixelMotion, PixelMotionScratch};
use super::detector_tally::DetectorTally;
use super::instant::Instant;
use super::markers::Markers;
use super::rates::Rates;
use super::sensor::Sensor;
use super::setup::RunSetup;
use super::target_servo::TargetFeed;
use super::trajectory::{Event, RecordedFrame};
use crate::calibration::OnlineCalibration;
use crate::control::FeatureFilter;
use crate::error::Result;
use crate::moving_target::TargetStream;
use crate::robot::JointVector;
use crate::vision::{StereoObservation, StereoRig};

/// What sensing hands the servo at a law update (its output port).
#[derive(Debug, Clone, PartialEq)]
pub struct LawInput {
    /// The filtered corner pixels as the law sees them (None: stale or never seen).
    pub observation: StereoObservation,
    /// A moving target's desired features and their rate, when the run tracks one.
    pub feed: Option<TargetFeed>,
    /// The rig the law sees (the model rig, or the online estimate).
    pub rig: StereoRig,
}

/// The sensing side of one run in progress.
pub struct Sensing {
    camera: CameraPath,
    filter: FeatureFilter,
    /// ∂(pixels)/∂q at the last law update, for the filter's prediction, and the joint
    /// angles of the last physics step (the filter predicts with J_pix·J(q)·Δq).
    pixel_motion: PixelMotion,
    pixel_scratch: PixelMotionScratch,
    q_prev: JointVector,
    /// The filtered pixels at the last law update (a buffer kept between updates).
    pixels: Vec<f64>,
    /// The rig the law sees (`run.model_rig`, or the online estimate) and the rig that makes
    /// the images (`run.true_rig`, until a rig move).
    model_rig: StereoRig,
    true_rig: StereoRig,
    online: Option<OnlineCalibration>,
    /// A moving target's detections, when the run tracks one.
    target: Option<TargetStream>,
    /// Images mode's frames kept for the recording: every `image_every`th exposure (0: none),
    /// counted by `exposures`.
    frames: Vec<RecordedFrame>,
    image_every: usize,
    exposures: usize,
    /// In images mode, the detector's corners against the truth at every exposure.
    detector: Option<DetectorTally>,
}

impl Sensing {
    /// The online estimator of `run` (None when off) and the rig the law sees at the start:
    /// the estimator's guess, or the run's model rig.
    pub fn starting_rig(run: &RunSetup) -> (Option<OnlineCalibration>, StereoRig) {
        let online = run.calibration.as_ref().map(|c| OnlineCalibration::new(c, &run.model_rig));
        let model_rig = online.as_ref().map_or(run.model_rig, |o| *o.rig());
        (online, model_rig)
    }

    /// The first frame exposed at rest at q0 and in the filter; the target's first detection.
    /// `start` is [`Sensing::starting_rig`]'s.
    pub fn start(
        run: &RunSetup,
        rates: &Rates,
        markers: &Markers,
        start: (Option<OnlineCalibration>, StereoRig),
    ) -> Result<Sensing> {
        let (online, model_rig) = start;
        let start_pose = markers.true_pose(run, &run.q0);
        let sensor = Sensor::new(&run.sensing, &run.noise, &run.marker, &run.model_rig, rates.dt_s)?;
        let (camera, first) = CameraPath::start(
            &run.true_rig,
            &run.marker,
            sensor,
            &run.faults,
            rates.latency,
            run.stale_frames,
            &start_pose,
        )?;
        let filter = FeatureFilter::new(run.filter, &first, 0.0, rates.latency);
        let start_jacobian = markers.model_jacobian(run, &run.q0);
        // Without triangulated corners the filter predicts with its residual rate alone.
        let pixel_motion = pixel_motion(&model_rig, &first, &start_jacobian).unwrap_or_default();
        let target = match &run.target {
            Some(t) => {
                Some(TargetStream::start(&t.spec, t.path.clone(), &run.true_rig, &run.marker, rates.latency)?)
            }
            None => None,
        };
        let mut sensing = Sensing {
            camera,
            filter,
            pixel_motion,
            pixel_scratch: PixelMotionScratch::default(),
            q_prev: run.q0,
            pixels: Vec::new(),
            model_rig,
            true_rig: run.true_rig,
            online,
            target,
            frames: Vec::new(),
            image_every: run.image_every,
            exposures: 0,
            detector: (!run.sensing.is_points()).then(DetectorTally::default),
        };
        sensing.exposed(run, 0.0, &start_pose);
        Ok(sensing)
    }

    /// Count an exposure at `t` of the marker at `pose` (images mode): its detections against
    /// the truth, and its images kept when the count says so.
    fn exposed(&mut self, run: &RunSetup, t: f64, pose: &nalgebra::Isometry3<f64>) {
        let Some(frame) = self.camera.frame() else { return };
        if let Some(tally) = &mut self.detector {
            tally.add(&self.true_rig, &run.marker, pose, frame);
        }
        if self.image_every > 0 && self.exposures % self.image_every == 0 {
            let whole = self.camera.whole_frame().expect("images mode has frames");
            self.frames.push(RecordedFrame { t, frame: whole });
        }
        self.exposures += 1;
    }

    /// The frames kept for the recording, in time order (see [`crate::sim::Trajectory::frames`]),
    /// and the detector's tally (images mode).
    pub fn take_images(&mut self) -> (Vec<RecordedFrame>, Option<DetectorTally>) {
        (std::mem::take(&mut self.frames), self.detector)
    }

    /// The filters to this step's time, with the pixels' motion explained by the joints'
    /// motion since the last step (nothing to predict at step 0).
    pub fn predict(&mut self, now: &Instant) {
        if now.k == 0 {
            return;
        }
        let ds = self.pixel_motion * (now.q - self.q_prev);
        self.filter.predict(now.t, ds.as_slice());
        self.q_prev = now.q;
        if let Some(target) = &mut self.target {
            target.predict(now.t);
        }
    }

    /// The true rig moved when its time has come; a frame exposed when `camera_tick`; the
    /// frames due delivered to the filters. Gives the events of the frames (lost corners,
    /// dropped or stale frames).
    pub fn sense(
        &mut self,
        run: &RunSetup,
        markers: &Markers,
        now: &Instant,
        camera_tick: bool,
    ) -> Vec<Event> {
        let (k, t) = (now.k, now.t);
        let mut events = Vec::new();
        self.move_rig(run, t);
        if self.camera.wants_every_pose() {
            self.camera.remember(&markers.true_pose(run, &now.q));
        }
        if camera_tick {
            let pose = markers.true_pose(run, &now.q);
            self.camera.expose(k, t, &pose, &mut events);
            self.exposed(run, t, &pose);
            if let Some(target) = &mut self.target {
                target.expose(k, t);
            }
            if let Some(online) = &mut self.online {
                online.exposed(t, &now.q);
            }
        }
        self.camera.deliver(k, t, &mut self.filter, &mut events);
        if let Some(target) = &mut self.target {
            target.deliver(k);
        }
        events
    }

    /// The true rig moves when the scenario's time for it has come (the controller is not told).
    fn move_rig(&mut self, run: &RunSetup, t: f64) {
        if let Some(m) = &run.rig_move {
            if t + 1e-12 >= m.at_s && self.true_rig != m.rig {
                self.true_rig = m.rig;
                self.camera.move_rig(&m.rig);
            }
        }
    }

    /// The online estimate refitted with the frames just delivered: its rig when it changed
    /// (for the servo to try), None otherwise or without online calibration.
    pub fn refit(&mut self, run: &RunSetup, markers: &Markers) -> Option<StereoRig> {
        let online = self.online.as_mut()?;
        let frames = self.camera.delivered();
        online.delivered(frames, &run.controller_model, &markers.model, &run.marker).then(|| *online.rig())
    }

    /// From now on the law sees `rig` (a refit the servo could use); whether it is the first
    /// fit, which ends the initial guess.
    pub fn adopt(&mut self, rig: StereoRig) -> bool {
        self.model_rig = rig;
        self.online.as_mut().is_some_and(OnlineCalibration::take_first_fit)
    }

    /// Sensing's output at a law update: the filtered pixels as the law sees them (stale
    /// corners left out), a moving target's feed (which takes its restart flag) and the rig the
    /// law sees. Also refreshes the pixel motion at the controller's marker Jacobian
    /// `robot_jacobian`, for the filter's predictions until the next update.
    pub fn law_input(&mut self, robot_jacobian: &Matrix6<f64>) -> LawInput {
        let mut values = std::mem::take(&mut self.pixels);
        self.filter.values_into(&mut values);
        let observation = self.camera.observation(&values);
        if let Ok(m) = pixel_motion_with(&self.model_rig, &values, robot_jacobian, &mut self.pixel_scratch) {
            self.pixel_motion = m;
        }
        self.pixels = values;
        LawInput { observation, feed: self.target_feed(), rig: self.model_rig }
    }

    /// The target's desired features and their rate now, and whether a re-acquisition
    /// restarted its filter since the last call; None without a target.
    fn target_feed(&mut self) -> Option<TargetFeed> {
        let target = self.target.as_mut()?;
        let restarted = target.take_restart();
        let (desired, rate) = target.desired();
        Some(TargetFeed { restarted, desired, rate })
    }

    /// The filtered pixels the law read at its last update (16 coordinates, left then right;
    /// empty before the first).
    pub fn law_pixels(&self) -> &[f64] {
        &self.pixels
    }

    /// The rig the law sees.
    pub fn model_rig(&self) -> &StereoRig {
        &self.model_rig
    }

    /// The rig that makes the images now.
    pub fn true_rig(&self) -> &StereoRig {
        &self.true_rig
    }

    /// The online estimator, when the run has one.
    pub fn online(&self) -> Option<&OnlineCalibration> {
        self.online.as_ref()
    }

    /// The moving target's stream, when the run tracks one.
    pub fn target(&self) -> Option<&TargetStream> {
        self.target.as_ref()
    }
}
