//! The multi-rate loop of one run (DESIGN §1): every physics step the plant's state is
//! checked, the feature filter predicts with the joints' motion over the step, camera frames
//! are exposed and delivered (each dated at its exposure), the law updates every estimate
//! period, the controller every control period (tracking q̇_r ramped over the law period), a
//! sample is recorded, and the plant steps. A plain function from a [`RunSetup`] to a
//! [`Trajectory`]: no I/O, deterministic.

use nalgebra::{DVector, Isometry3, Vector6};

use super::camera_path::{
    pixel_motion, pixel_motion_with, rms_error_px, CameraPath, PixelMotion, PixelMotionScratch,
};
use super::joint_ramp::JointRamp;
use super::law_step::{law_step, LawScratch, LawStep, LawStepInput};
use super::rates::Rates;
use super::setup::RunSetup;
use super::stop::Stop;
use super::target_servo::TargetServo;
use super::trajectory::{ConstraintSample, Event, EventKind, Goal, Sample, TargetSample, Trajectory};
use crate::calibration::OnlineCalibration;
use crate::control::feature_filter::FeatureFilter;
use crate::control::rate_limit::limit_change;
use crate::control::{JointController, SlidingReference};
use crate::error::{Error, Result};
use crate::laws::registry::build;
use crate::laws::{Law, LawContext};
use crate::physics::Plant;
use crate::robot::kinematics::{frame_jacobian, frame_pose, link_poses};
use crate::robot::model::FixedFrame;
use crate::robot::regressor::ParameterVector;
use crate::robot::{JointVector, RobotModel};
use crate::safety::Safety;
use crate::target::{TargetPath, TargetStream};
use crate::vision::{observe, PixelNoise, StereoObservation, StereoRig};

/// Run one simulation with the law the setup names.
pub fn simulate(run: &RunSetup) -> Result<Trajectory> {
    simulate_observed(run, &|_| {})
}

/// Like [`simulate`], calling `progress(t)` with the simulated time about every 0.5 s
/// (for a progress display; the callback must not influence the run).
pub fn simulate_observed(run: &RunSetup, progress: &(dyn Fn(f64) + Sync)) -> Result<Trajectory> {
    let law = build(&run.law, &run.law_settings).ok_or_else(|| Error::Numerical {
        what: "law".into(),
        reason: format!("unknown law {:?}", run.law),
    })?;
    simulate_inner(run, law, progress, &|| false)
}

/// Run one simulation with a given law object (a law outside the registry, or a modified one).
pub fn simulate_with(run: &RunSetup, law: Box<dyn Law>) -> Result<Trajectory> {
    simulate_inner(run, law, &|_| {}, &|| false)
}

/// Like [`simulate_with`], with `progress` as for [`simulate_observed`], ending in
/// [`Error::Interrupted`] at the first progress tick (about every 0.5 s simulated) at which
/// `cancelled()` holds.
pub fn simulate_cancellable(
    run: &RunSetup,
    law: Box<dyn Law>,
    progress: &(dyn Fn(f64) + Sync),
    cancelled: &(dyn Fn() -> bool + Sync),
) -> Result<Trajectory> {
    simulate_inner(run, law, progress, cancelled)
}

/// Whether a run's outcome is decided (for [`super::setup::EarlyStop`]): since
/// `since` (the first sample of the current streak) the error has stayed below the tolerance,
/// or the joints still with the error above it, for `settle_s`, after the last goal is in
/// force; a still arm also needs the window to show a stalled law ([`super::stall`]), so a
/// slow approach runs on.
fn decided(traj: &Trajectory, rule: &super::setup::EarlyStop, since: &mut Option<(f64, bool)>) -> bool {
    let (Some(s), Some(last_goal)) = (traj.samples.last(), traj.goals.len().checked_sub(1)) else {
        return false;
    };
    if s.t < traj.goals[last_goal].from_t {
        *since = None;
        return false;
    }
    let error = super::metrics::pixel_error(traj, traj.samples.len() - 1, last_goal);
    let state = if error < rule.tolerance_px {
        Some(true)
    } else if s.qd.amax() < rule.still_rad_s {
        Some(false)
    } else {
        None
    };
    match (state, *since) {
        (None, _) => *since = None,
        (Some(c), Some((_, prev))) if c == prev => {}
        (Some(c), _) => *since = Some((s.t, c)),
    }
    match *since {
        Some((t0, converged)) if s.t - t0 >= rule.settle_s => {
            converged
                || super::stall::stalled_under(
                    &super::stall::window_stats(traj, rule.settle_s),
                    rule.local_minimum_command_ratio,
                    rule.local_minimum_decay_per_s,
                )
        }
        _ => false,
    }
}

fn simulate_inner(
    run: &RunSetup,
    law: Box<dyn Law>,
    progress: &(dyn Fn(f64) + Sync),
    cancelled: &(dyn Fn() -> bool + Sync),
) -> Result<Trajectory> {
    let mut sim = Simulation::start(run, law)?;
    let mut settled_since = None;
    for k in 0..=sim.rates.total {
        if sim.rates.progress_tick(k) {
            if cancelled() {
                return Err(Error::Interrupted);
            }
            progress(sim.rates.time(k));
        }
        if let Err(stop) = sim.step(k) {
            sim.traj.stop = Some(stop);
            break;
        }
        if let Some(rule) = &run.early_stop {
            if sim.rates.record_tick(k) && decided(&sim.traj, rule, &mut settled_since) {
                break;
            }
        }
    }
    sim.traj.theta_hat = sim.drive.controller.theta_hat().as_slice().to_vec();
    Ok(sim.traj)
}

/// The law's side of the loop: the sliding reference, q̇_r and q̈_r, and the latest output.
struct Servo {
    reference: SlidingReference,
    /// The law update's buffers (and the updated reference, swapped in when a step is used).
    scratch: LawScratch,
    /// The filtered pixels at the last law update, and the buffers of the pixel motion.
    pixels: Vec<f64>,
    pixel_scratch: PixelMotionScratch,
    /// q̇_r between law updates, ramping to each new output over the law period.
    qd_r: JointRamp,
    /// Features, error and ẋ_r of the last usable update, and ‖S‖ (for recording).
    s: DVector<f64>,
    e: DVector<f64>,
    xdot_r: DVector<f64>,
    s_norm: f64,
    /// ρ of the last usable update ([`LawStep::command_ratio`]).
    command_ratio: f64,
    /// RMS error of the law's input pixels against the true pixels at the last update.
    estimate_error_px: f64,
    /// The step at which the current hold began.
    hold_since: Option<usize>,
    /// Each joint's rated acceleration when q̇_r's change is limited (`[controller]`).
    max_accel: Option<JointVector>,
}

impl Servo {
    fn new(n: usize, max_accel: Option<JointVector>) -> Servo {
        Servo {
            reference: SlidingReference::new(n),
            scratch: LawScratch::new(n),
            pixels: Vec::new(),
            pixel_scratch: PixelMotionScratch::default(),
            qd_r: JointRamp::at_rest(),
            s: DVector::zeros(n),
            e: DVector::zeros(n),
            xdot_r: DVector::zeros(n),
            s_norm: 0.0,
            command_ratio: 1.0,
            estimate_error_px: 0.0,
            hold_since: None,
            max_accel,
        }
    }

    /// Ramp q̇_r from where it is at `t` towards `target` over `dt`, no faster than the rated
    /// accelerations when they are set.
    fn ramp_to(&mut self, t: f64, target: JointVector, dt: f64) {
        let target = match &self.max_accel {
            Some(a) => limit_change(&self.qd_r.at(t).0, &target, a, dt),
            None => target,
        };
        self.qd_r.retarget(t, target, dt);
    }

    /// Take a usable law step at `t`: q̇_r ramps to its output over the law period `dt`.
    fn accept(&mut self, step: LawStep, t: f64, dt: f64) {
        std::mem::swap(&mut self.reference, &mut self.scratch.next_reference);
        self.ramp_to(t, step.qd_r, dt);
        self.s = step.eval.s;
        self.e = step.eval.e;
        let previous = std::mem::replace(&mut self.xdot_r, step.reference.xdot_r);
        self.scratch.recycle(previous);
        self.s_norm = step.reference.s_norm;
        self.command_ratio = step.command_ratio;
        self.hold_since = None;
    }

    /// No usable step: bring q̇_r to zero over the law period; the step the hold began (an
    /// event when it begins).
    fn hold(&mut self, k: usize, t: f64, why: &Error, dt: f64, events: &mut Vec<Event>) -> usize {
        let since = *self.hold_since.get_or_insert_with(|| {
            events.push(Event { t, kind: EventKind::LawHold, detail: why.to_string() });
            k
        });
        self.ramp_to(t, JointVector::zeros(), dt);
        since
    }
}

/// The joint torque controller's side of the loop.
struct Drive {
    controller: JointController,
    /// θ̂ at the start, to report how far adaptation moved it.
    theta0: ParameterVector,
    tau_command: JointVector,
    s_q_norm: f64,
    /// The step at which the current stretch of torque saturation began.
    saturated_since: Option<usize>,
}

/// One run in progress: the plant, the camera path, the filter, the law, the controller and
/// the trajectory so far.
struct Simulation<'a> {
    run: &'a RunSetup,
    rates: Rates,
    plant: Plant,
    camera: CameraPath,
    filter: FeatureFilter,
    /// ∂(pixels)/∂q at the last law update, for the filter's prediction, and the joint
    /// angles of the last physics step (the filter predicts with J_pix·J(q)·Δq).
    pixel_motion: PixelMotion,
    q_prev: JointVector,
    law: Box<dyn Law>,
    /// The rig the law sees (`run.model_rig`, or the online estimate) and the rig that makes
    /// the images (`run.true_rig`, until a rig move).
    model_rig: StereoRig,
    true_rig: StereoRig,
    online: Option<OnlineCalibration>,
    units: DVector<f64>,
    /// The marker frame in the controller's model and in the plant's.
    model_marker: FixedFrame,
    plant_marker: FixedFrame,
    max_speeds: JointVector,
    rated_speeds: JointVector,
    max_hold_steps: usize,
    goal: usize,
    servo: Servo,
    drive: Drive,
    /// A moving target, when the run tracks one.
    target: Option<TargetServo>,
    /// Safety fields, when the run has them.
    safety: Option<Safety>,
    traj: Trajectory,
}

fn goal_observation(g: &Goal) -> StereoObservation {
    StereoObservation { left: g.left_px.map(Some), right: g.right_px.map(Some) }
}

fn marker_frame(model: &RobotModel, whose: &str) -> Result<FixedFrame> {
    model
        .frame("marker")
        .cloned()
        .ok_or_else(|| Error::Numerical { what: whose.into(), reason: "no marker frame".into() })
}

impl<'a> Simulation<'a> {
    /// The plant at rest at q0, the first frame in the filter, the law on the first goal.
    fn start(run: &'a RunSetup, mut law: Box<dyn Law>) -> Result<Simulation<'a>> {
        let rates = Rates::new(&run.timing, run.duration_s);
        let mut plant = Plant::new(&run.plant_model, &run.plant, rates.dt_s)?;
        plant.set_state(&run.q0, &JointVector::zeros())?;
        let model_marker = marker_frame(&run.controller_model, "controller model")?;
        let plant_marker = marker_frame(&run.plant_model, "plant model")?;
        let online = run.calibration.as_ref().map(|c| OnlineCalibration::new(c, &run.model_rig));
        let model_rig = online.as_ref().map_or(run.model_rig, |o| *o.rig());
        law.set_goal(&LawContext { rig: &model_rig, marker: &run.marker }, &goal_observation(&run.goals[0]))?;
        let start_pose = frame_pose(&link_poses(&run.plant_model, &run.q0), &plant_marker);
        let (camera, first) = CameraPath::start(
            &run.true_rig,
            &run.marker,
            &run.noise,
            &run.faults,
            rates.latency,
            run.stale_frames,
            &start_pose,
        )?;
        let filter = FeatureFilter::new(run.filter, &first, 0.0, rates.latency);
        let model = &run.controller_model;
        let start_jacobian = frame_jacobian(model, &link_poses(model, &run.q0), &model_marker);
        // Without triangulated corners the filter predicts with its residual rate alone.
        let pixel_motion = pixel_motion(&model_rig, &first, &start_jacobian).unwrap_or_default();
        let target = match &run.target {
            Some(target) => {
                let spec = &target.spec;
                let path = TargetPath::new(spec, &target.base_from_start);
                let stream = TargetStream::start(spec, path, &run.true_rig, &run.marker, rates.latency)?;
                Some(TargetServo::new(spec, stream, law.as_ref()))
            }
            None => None,
        };
        let safety = run.safety.as_ref().map(|s| Safety::new(s, &run.controller_model)).transpose()?;
        let constraint_names = safety.as_ref().map(Safety::constraint_names).unwrap_or_default();
        let controller = JointController::new(&run.controller, &run.controller_model);
        let theta0 = *controller.theta_hat();
        let n = law.dim();
        Ok(Simulation {
            run,
            rates,
            plant,
            camera,
            filter,
            pixel_motion,
            q_prev: run.q0,
            units: law.units(),
            law,
            model_rig,
            true_rig: run.true_rig,
            online,
            model_marker,
            plant_marker,
            max_speeds: run.controller_model.max_speeds(),
            rated_speeds: run.plant_model.max_speeds(),
            max_hold_steps: rates.steps_in(run.faults.max_hold_s),
            goal: 0,
            servo: Servo::new(n, run.controller.max_accel_rad_s2.map(JointVector::from)),
            drive: Drive {
                theta0,
                controller,
                tau_command: JointVector::zeros(),
                s_q_norm: 0.0,
                saturated_since: None,
            },
            target,
            safety,
            traj: Trajectory {
                law: run.law.clone(),
                variant: run.variant.clone(),
                goals: run.goals.clone(),
                samples: Vec::with_capacity(rates.total / rates.record + 2),
                events: Vec::new(),
                stop: None,
                hold_s: 0.0,
                theta_hat: Vec::new(),
                target: Vec::new(),
                constraint_names,
                constraints: Vec::new(),
                calibration: Vec::new(),
            },
        })
    }

    /// Physics step `k`, in the order of DESIGN §1's diagram; a [`Stop`] ends the run.
    fn step(&mut self, k: usize) -> std::result::Result<(), Stop> {
        let t = self.rates.time(k);
        let (q, qd) = (self.plant.q(), self.plant.qd());
        check_joint_state(t, &q, &qd, &self.rated_speeds)?;
        if k > 0 {
            self.predict_features(t, &q);
            if let Some(target) = &mut self.target {
                target.stream.predict(t);
            }
        }
        self.change_setpoint(t)?;
        self.move_rig(t);
        if self.rates.camera_tick(k) {
            let pose = self.true_marker_pose(&q);
            self.camera.expose(k, t, &pose, &mut self.traj.events);
            if let Some(target) = &mut self.target {
                target.stream.expose(k, t);
            }
            if let Some(online) = &mut self.online {
                online.exposed(t, &q);
            }
        }
        self.camera.deliver(k, t, &mut self.filter, &mut self.traj.events);
        if let Some(target) = &mut self.target {
            target.stream.deliver(k);
        }
        self.update_calibration();
        if self.rates.estimate_tick(k) {
            self.update_law(k, t, &q, &qd)?;
        }
        if self.rates.control_tick(k) {
            self.update_torque(t, &q, &qd)?;
        }
        if self.rates.record_tick(k) {
            self.record(t, q, qd);
        }
        if k < self.rates.total {
            self.advance_plant(k, t)?;
        }
        Ok(())
    }

    /// The filter to time `t`, with the pixels' motion explained by the joints' motion since
    /// the last step.
    fn predict_features(&mut self, t: f64, q: &JointVector) {
        let ds = self.pixel_motion * (q - self.q_prev);
        self.filter.predict(t, ds.as_slice());
        self.q_prev = *q;
    }

    fn true_marker_pose(&self, q: &JointVector) -> Isometry3<f64> {
        frame_pose(&link_poses(&self.run.plant_model, q), &self.plant_marker)
    }

    /// The true rig moves when the scenario's time for it has come (the controller is not told).
    fn move_rig(&mut self, t: f64) {
        if let Some(m) = &self.run.rig_move {
            if t + 1e-12 >= m.at_s && self.true_rig != m.rig {
                self.true_rig = m.rig;
                self.camera.move_rig(&m.rig);
            }
        }
    }

    /// The online estimate refitted with the frames just delivered; when it changes, the law's
    /// goal is set afresh through it (its desired pixels are fixed, the features they give
    /// depend on the rig), and the law sees it from now on. A goal the new rig cannot express
    /// keeps the previous rig. The first fit also restarts the sliding reference, as a setpoint
    /// change does: S_d = S(t0)·e^(−κt) would otherwise carry the error measured through the
    /// guess (in the guess's frame) and steer the whole approach by it.
    fn update_calibration(&mut self) {
        let Some(online) = &mut self.online else { return };
        let model = &self.run.controller_model;
        if !online.delivered(self.camera.delivered(), model, &self.model_marker, &self.run.marker) {
            return;
        }
        let rig = *online.rig();
        let ctx = LawContext { rig: &rig, marker: &self.run.marker };
        if self.law.set_goal(&ctx, &goal_observation(&self.run.goals[self.goal])).is_ok() {
            self.model_rig = rig;
            if online.take_first_fit() {
                self.servo.reference.restart();
            }
        }
    }

    /// Move to the next goal when its time has come (Test 4's setpoint change).
    fn change_setpoint(&mut self, t: f64) -> std::result::Result<(), Stop> {
        let goals = &self.run.goals;
        if self.goal + 1 >= goals.len() || t + 1e-12 < goals[self.goal + 1].from_t {
            return Ok(());
        }
        self.goal += 1;
        let next = &goals[self.goal];
        let ctx = LawContext { rig: &self.model_rig, marker: &self.run.marker };
        self.law.set_goal(&ctx, &goal_observation(next)).map_err(|e| Stop::SetpointChange {
            t,
            goal: next.name.clone(),
            error: e.to_string(),
        })?;
        self.servo.reference.restart();
        self.traj.events.push(Event {
            t,
            kind: EventKind::SetpointChange,
            detail: format!("goal → {}", next.name),
        });
        Ok(())
    }

    /// One law step from the filtered pixels (the filter has been predicted to this step);
    /// a hold when the law has no usable output, a stop when the hold lasts too long.
    fn update_law(
        &mut self,
        k: usize,
        t: f64,
        q: &JointVector,
        qd: &JointVector,
    ) -> std::result::Result<(), Stop> {
        let mut values = std::mem::take(&mut self.servo.pixels);
        self.filter.values_into(&mut values);
        let result = self.update_law_at(k, t, q, qd, &values);
        self.servo.pixels = values;
        result
    }

    /// [`Simulation::update_law`] at the filtered pixels `values`.
    fn update_law_at(
        &mut self,
        k: usize,
        t: f64,
        q: &JointVector,
        qd: &JointVector,
        values: &[f64],
    ) -> std::result::Result<(), Stop> {
        let dt = self.rates.estimate_dt_s();
        let truth =
            observe(&self.true_rig, &self.run.marker, &self.true_marker_pose(q), &mut PixelNoise::none());
        self.servo.estimate_error_px = rms_error_px(values, &truth);
        let current = self.camera.observation(values);
        let model = &self.run.controller_model;
        self.drive.controller.update_gains(model, q);
        let robot_jacobian = frame_jacobian(model, &link_poses(model, q), &self.model_marker);
        if let Ok(m) =
            pixel_motion_with(&self.model_rig, values, &robot_jacobian, &mut self.servo.pixel_scratch)
        {
            self.pixel_motion = m;
        }
        let ctx = LawContext { rig: &self.model_rig, marker: &self.run.marker };
        let goal_rate = match &mut self.target {
            Some(target) => target.update_goal(self.law.as_mut(), &ctx, &current, t),
            None => Ok(None),
        };
        let qd_field = self.safety.as_ref().map(|s| s.field(model, q, t));
        let step = goal_rate.and_then(|goal_rate| {
            let input = LawStepInput {
                robot_jacobian: &robot_jacobian,
                qd,
                controller: &self.run.controller,
                max_speeds: &self.max_speeds,
                t,
                dt,
                units: &self.units,
                goal_rate: goal_rate.as_ref(),
                qd_field: qd_field.as_ref(),
            };
            law_step(
                self.law.as_ref(),
                &ctx,
                &current,
                &self.servo.reference,
                &input,
                &mut self.servo.scratch,
            )
        });
        match step {
            Ok(step) => self.servo.accept(step, t, dt),
            Err(e) => {
                let since = self.servo.hold(k, t, &e, dt, &mut self.traj.events);
                if k - since > self.max_hold_steps {
                    return Err(Stop::HoldTooLong {
                        max_hold_s: self.run.faults.max_hold_s,
                        since_s: self.rates.time(since),
                        error: e.to_string(),
                    });
                }
                self.traj.hold_s += dt;
            }
        }
        Ok(())
    }

    /// A new torque command tracking q̇_r.
    fn update_torque(&mut self, t: f64, q: &JointVector, qd: &JointVector) -> std::result::Result<(), Stop> {
        let (qd_r, qdd_r) = self.servo.qd_r.at(t);
        let out = self.drive.controller.torque(
            &self.run.controller_model,
            q,
            qd,
            &qd_r,
            &qdd_r,
            self.rates.control_dt_s(),
        );
        if out.tau.iter().any(|x| !x.is_finite()) {
            return Err(Stop::NonFiniteTorque { t });
        }
        self.drive.tau_command = out.tau;
        self.drive.s_q_norm = out.s_q_norm;
        Ok(())
    }

    /// One sample: the true state and image, the law's and the controller's latest outputs.
    fn record(&mut self, t: f64, q: JointVector, qd: JointVector) {
        let model = &self.run.plant_model;
        let poses = link_poses(model, &q);
        let pose = frame_pose(&poses, &self.plant_marker);
        let clean = observe(&self.true_rig, &self.run.marker, &pose, &mut PixelNoise::none());
        if let Some(online) = &self.online {
            self.traj.calibration.push(online.sample(t, &self.true_rig));
        }
        let twist: Vector6<f64> = frame_jacobian(model, &poses, &self.plant_marker) * qd;
        let theta0 = &self.drive.theta0;
        self.traj.samples.push(Sample {
            t,
            q,
            qd,
            tau: self.plant.applied_torque(),
            tau_command: self.drive.tau_command,
            base_from_marker: pose,
            left_px: clean.left,
            right_px: clean.right,
            s: self.servo.s.clone(),
            e: self.servo.e.clone(),
            estimate_error_px: self.servo.estimate_error_px,
            qd_r: self.servo.qd_r.at(t).0,
            xdot_r: self.servo.xdot_r.clone(),
            twist,
            s_norm: self.servo.s_norm,
            command_ratio: self.servo.command_ratio,
            s_q_norm: self.drive.s_q_norm,
            theta_drift: (self.drive.controller.theta_hat() - theta0).norm() / theta0.norm(),
            goal: self.goal,
        });
        if let Some(safety) = &self.safety {
            let state = safety.evaluate(model, &q, t);
            self.traj.constraints.push(ConstraintSample {
                margins: state.readings.iter().map(|r| r.margin).collect(),
                active: state.readings.iter().map(|r| r.active).collect(),
            });
        }
        if let Some(target) = &self.target {
            let path = target.stream.path();
            let intended = path.pose(t);
            let seen = observe(&self.run.true_rig, &self.run.marker, &intended, &mut PixelNoise::none());
            self.traj.target.push(TargetSample {
                intended,
                held: path.held_pose(t),
                intended_left_px: seen.left,
                intended_right_px: seen.right,
                desired_px: target.stream.desired_px(),
                detected: target.stream.detected(),
                in_window: t >= target.track_from_s,
            });
        }
    }

    /// Step the plant under the torque command; sustained saturation or a position limit
    /// ends the run.
    fn advance_plant(&mut self, k: usize, t: f64) -> std::result::Result<(), Stop> {
        let report = self.plant.step(&self.drive.tau_command);
        if report.any_saturated() {
            let events = &mut self.traj.events;
            let since = *self.drive.saturated_since.get_or_insert_with(|| {
                let detail = format!("torque saturated on joints {:?}", joints(&report.saturated));
                events.push(Event { t, kind: EventKind::Saturation, detail });
                k
            });
            if self.rates.time(k - since) > self.run.plant.saturation_limit_s {
                return Err(Stop::Saturation {
                    limit_s: self.run.plant.saturation_limit_s,
                    joints: joints(&report.saturated),
                });
            }
        } else {
            self.drive.saturated_since = None;
        }
        if report.any_at_limit() {
            let hit = joints(&report.at_limit);
            let detail = format!("joints {hit:?} at a position limit");
            self.traj.events.push(Event { t, kind: EventKind::LimitHit, detail });
            return Err(Stop::JointLimit { joints: hit, t });
        }
        Ok(())
    }
}

/// A finite state within every joint's rated speed (a real drive trips above it; the plant
/// does not limit speed itself).
fn check_joint_state(
    t: f64,
    q: &JointVector,
    qd: &JointVector,
    rated: &JointVector,
) -> std::result::Result<(), Stop> {
    if q.iter().chain(qd.iter()).any(|x| !x.is_finite()) {
        return Err(Stop::NonFiniteState { t });
    }
    match (0..6).find(|&j| qd[j].abs() > rated[j]) {
        Some(j) => Err(Stop::Overspeed { joint: j + 1, speed_rad_s: qd[j].abs(), max_rad_s: rated[j], t }),
        None => Ok(()),
    }
}

fn joints(flags: &[bool; 6]) -> Vec<usize> {
    flags.iter().enumerate().filter(|(_, f)| **f).map(|(i, _)| i + 1).collect()
}

/// Used by tests: the model's marker Jacobian at q.
pub fn marker_jacobian(model: &RobotModel, q: &JointVector) -> nalgebra::Matrix6<f64> {
    let frame = model.frame("marker").expect("marker frame");
    frame_jacobian(model, &link_poses(model, q), frame)
}
