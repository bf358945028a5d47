//! The multi-rate loop of one run: physics and torque control every 1 ms, the feature
//! filter and the law every 4 ms, camera frames every 30 ms (scenario periods). A plain
//! function from a [`RunSpec`] to a [`Trajectory`]: no I/O, deterministic.

use std::collections::VecDeque;

use nalgebra::{DVector, Vector2, Vector6};

use super::trajectory::{Event, EventKind, Goal, Sample, Trajectory};
use crate::control::feature_filter::{FeatureFilter, FeatureFilterSpec};
use crate::control::{ControllerSpec, JointController, SlidingReference};
use crate::error::{Error, Result};
use crate::laws::joint_path::{joint_reference, limit_speed, visual_jacobian};
use crate::laws::registry::{build, LawSettings};
use crate::laws::{Law, LawContext};
use crate::physics::{Plant, PlantConfig};
use crate::rng::Rng;
use crate::robot::kinematics::{frame_jacobian, frame_pose, link_poses};
use crate::robot::{JointVector, RobotModel};
use crate::scenario::spec::{FaultSpec, NoiseSpec, TimingSpec};
use crate::vision::{observe, Marker, PixelNoise, StereoObservation, StereoRig};

/// Everything one run needs, owned, so runs can go to threads independently.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// Law name.
    pub law: String,
    /// Variant name.
    pub variant: String,
    /// Per-law settings.
    pub law_settings: LawSettings,
    /// The robot the plant simulates.
    pub plant_model: RobotModel,
    /// The controller's model of the robot (may differ, e.g. in masses).
    pub controller_model: RobotModel,
    /// Plant settings.
    pub plant: PlantConfig,
    /// The true rig that makes the images.
    pub true_rig: StereoRig,
    /// The controller's model of the rig.
    pub model_rig: StereoRig,
    /// The marker.
    pub marker: Marker,
    /// Start configuration (at rest).
    pub q0: JointVector,
    /// Goals in time order; the first from t = 0.
    pub goals: Vec<Goal>,
    /// Loop periods.
    pub timing: TimingSpec,
    /// Camera noise.
    pub noise: NoiseSpec,
    /// Camera faults.
    pub faults: FaultSpec,
    /// Feature filter.
    pub filter: FeatureFilterSpec,
    /// Controller gains.
    pub controller: ControllerSpec,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Sample period of the trajectory (s).
    pub record_dt_s: f64,
    /// Torque saturation lasting longer than this ends the run as diverged (s).
    pub saturation_limit_s: f64,
    /// Frames a corner may go uncorrected before the law stops using it.
    pub stale_frames: usize,
}

fn steps(period: f64, dt: f64) -> usize {
    ((period / dt).round() as usize).max(1)
}

fn filtered_observation(values: &[f64], stale: &[usize], limit: usize) -> StereoObservation {
    let pick = |cam: usize, i: usize| {
        let k = 4 * cam + i;
        (stale[k] <= limit).then(|| Vector2::new(values[2 * k], values[2 * k + 1]))
    };
    StereoObservation {
        left: std::array::from_fn(|i| pick(0, i)),
        right: std::array::from_fn(|i| pick(1, i)),
    }
}

fn flatten(obs: &StereoObservation) -> Vec<Option<f64>> {
    obs.left.iter().chain(obs.right.iter()).flat_map(|p| [p.map(|p| p.x), p.map(|p| p.y)]).collect()
}

/// Run one simulation with the law the spec names.
pub fn simulate(run: &RunSpec) -> Result<Trajectory> {
    simulate_observed(run, &|_| {})
}

/// Like [`simulate`], calling `progress(t)` with the simulated time about every 0.5 s
/// (for a progress display; the callback must not influence the run).
pub fn simulate_observed(run: &RunSpec, progress: &(dyn Fn(f64) + Sync)) -> Result<Trajectory> {
    let law = build(&run.law, &run.law_settings).ok_or_else(|| Error::Numerical {
        what: "law".into(),
        reason: format!("unknown law {:?}", run.law),
    })?;
    simulate_inner(run, law, progress)
}

/// Run one simulation with a given law object (a law outside the registry, or a modified one).
pub fn simulate_with(run: &RunSpec, law: Box<dyn Law>) -> Result<Trajectory> {
    simulate_inner(run, law, &|_| {})
}

fn simulate_inner(
    run: &RunSpec,
    mut law: Box<dyn Law>,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<Trajectory> {
    let dt = run.timing.physics_dt_s;
    let mut plant_cfg = run.plant;
    plant_cfg.dt = dt;
    let mut plant = Plant::new(&run.plant_model, &plant_cfg)?;
    plant.set_state(&run.q0, &JointVector::zeros())?;
    let model = &run.controller_model;
    let marker_frame = model.frame("marker").cloned().ok_or_else(|| Error::Numerical {
        what: "controller model".into(),
        reason: "no marker frame".into(),
    })?;
    let true_marker_frame =
        run.plant_model.frame("marker").cloned().expect("the plant model has a marker frame");
    let ctx = LawContext { rig: &run.model_rig, marker: &run.marker };
    let goal_obs = |g: &Goal| StereoObservation { left: g.left_px.map(Some), right: g.right_px.map(Some) };
    let mut goal_index = 0;
    law.set_goal(&ctx, &goal_obs(&run.goals[0]))?;
    let n = law.dim();
    let units = law.units();

    let (n_ctrl, n_est, n_cam) = (
        steps(run.timing.control_dt_s, dt),
        steps(run.timing.estimate_dt_s, dt),
        steps(run.timing.camera_dt_s, dt),
    );
    let latency = (run.timing.latency_s / dt).round() as usize;
    let n_rec = steps(run.record_dt_s, dt);
    let total = (run.duration_s / dt).round() as usize;
    let est_dt = n_est as f64 * dt;

    let mut noise = PixelNoise::new(run.noise.sigma_px, run.noise.round_to_pixel, run.noise.seed);
    let true_pose = |q: &JointVector| frame_pose(&link_poses(&run.plant_model, q), &true_marker_frame);
    let first = observe(&run.true_rig, &run.marker, &true_pose(&run.q0), &mut noise);
    let first_flat = flatten(&first);
    if first_flat.iter().any(Option::is_none) {
        return Err(Error::Numerical {
            what: "first camera frame".into(),
            reason: "a marker corner is not visible at the start".into(),
        });
    }
    let mut filter =
        FeatureFilter::new(run.filter, &first_flat.iter().map(|v| v.expect("checked")).collect::<Vec<_>>());
    let mut stale = vec![0usize; 8];
    let mut frames: VecDeque<(usize, StereoObservation)> = VecDeque::new();
    let mut drops = Rng::seeded(run.faults.seed);
    let mut drop_left = 0usize;

    let mut reference = SlidingReference::new(n);
    let mut controller = JointController::new(&run.controller, model);
    let theta0 = *controller.theta_hat();
    let (mut qd_r, mut qdd_r) = (JointVector::zeros(), JointVector::zeros());
    let mut tau_cmd = JointVector::zeros();
    let mut last = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n), 0.0, 0.0);
    let mut traj = Trajectory {
        law: run.law.clone(),
        variant: run.variant.clone(),
        goals: run.goals.clone(),
        samples: Vec::with_capacity(total / n_rec + 2),
        events: Vec::new(),
        diverged: None,
        hold_s: 0.0,
    };
    let mut saturated_since: Option<usize> = None;
    let mut hold_since: Option<usize> = None;
    let max_hold_steps = (run.faults.max_hold_s / dt).round() as usize;
    let mut last_seen = [true; 8];
    let max_speeds = model.max_speeds();
    let rated_speeds = run.plant_model.max_speeds();
    let pinv_damping = if n == 6 { 0.0 } else { run.controller.pinv_damping };

    let n_progress = steps(0.5, dt);
    for k in 0..=total {
        let t = k as f64 * dt;
        if k % n_progress == 0 {
            progress(t);
        }
        let q = plant.q();
        let qd = plant.qd();
        if q.iter().chain(qd.iter()).any(|x| !x.is_finite()) {
            traj.diverged = Some(format!("non-finite joint state at t = {t:.3} s"));
            break;
        }
        // A real drive trips above its rated speed; the plant does not limit speed itself.
        if let Some(j) = (0..6).find(|&j| qd[j].abs() > rated_speeds[j]) {
            traj.diverged = Some(format!(
                "joint {} at {:.2} rad/s exceeds its maximum speed {:.2} rad/s at t = {t:.3} s",
                j + 1,
                qd[j].abs(),
                rated_speeds[j]
            ));
            break;
        }
        if goal_index + 1 < run.goals.len() && t + 1e-12 >= run.goals[goal_index + 1].from_t {
            goal_index += 1;
            if let Err(e) = law.set_goal(&ctx, &goal_obs(&run.goals[goal_index])) {
                traj.diverged = Some(format!(
                    "the setpoint change at t = {t:.3} s to {} cannot be used: {e}",
                    run.goals[goal_index].name
                ));
                break;
            }
            reference.restart();
            traj.events.push(Event {
                t,
                kind: EventKind::SetpointChange,
                detail: format!("goal → {}", run.goals[goal_index].name),
            });
        }
        if k % n_cam == 0 && k > 0 {
            // The frame is exposed (and its noise drawn) whatever happens to it next, so a
            // fault never shifts the noise sequence of the frames that do arrive.
            let mut obs = observe(&run.true_rig, &run.marker, &true_pose(&q), &mut noise);
            if drop_left == 0
                && run.faults.frame_drop_probability > 0.0
                && drops.uniform() < run.faults.frame_drop_probability
            {
                drop_left = run.faults.drop_burst_frames;
            }
            if drop_left > 0 {
                drop_left -= 1;
                for s in stale.iter_mut() {
                    *s += 1;
                }
                traj.events.push(Event { t, kind: EventKind::FrameLost, detail: "camera frame lost".into() });
            } else {
                if run.faults.occlusions_s.iter().any(|[a, b]| t >= *a && t < *b) {
                    obs = StereoObservation { left: [None; 4], right: [None; 4] };
                }
                frames.push_back((k + latency, obs));
            }
        }
        while frames.front().is_some_and(|(at, _)| *at <= k) {
            let (_, obs) = frames.pop_front().expect("front exists");
            let flat = flatten(&obs);
            filter.correct(&flat);
            for (c, s) in stale.iter_mut().enumerate() {
                let seen = flat[2 * c].is_some();
                *s = if seen { 0 } else { *s + 1 };
                if seen != last_seen[c] {
                    let cam = if c < 4 { "left" } else { "right" };
                    traj.events.push(Event {
                        t,
                        kind: EventKind::CornerVisibility,
                        detail: format!(
                            "corner {} {} the {cam} image",
                            c % 4 + 1,
                            if seen { "back in" } else { "left" }
                        ),
                    });
                    last_seen[c] = seen;
                }
            }
        }
        if k % n_est == 0 {
            if k > 0 {
                filter.predict(est_dt);
            }
            let current = filtered_observation(&filter.values(), &stale, run.stale_frames);
            controller.update_gains(model, &q);
            let poses = link_poses(model, &q);
            let j_q = frame_jacobian(model, &poses, &marker_frame);
            let step = law.evaluate(&ctx, &current).and_then(|ev| {
                let j_s = visual_jacobian(&ev.j_img, &j_q);
                let dx_dot = &j_s * DVector::from_column_slice(qd.as_slice());
                // A non-finite law output must not reach the sliding reference: its integral
                // would carry the NaN into every later step.
                usable_law_output(&ev.s, &ev.e, &j_s, &dx_dot)?;
                // Nor may a held step (J_s singular) advance its integral: update a copy.
                let mut next = reference.clone();
                let r = next.update(&run.controller, t, est_dt, &ev.e, &dx_dot, &units);
                let qd_new = joint_reference(&j_s, &r.xdot_r, pinv_damping)?;
                Ok((ev, r, qd_new, next))
            });
            match step {
                Ok((ev, r, qd_new, next)) => {
                    reference = next;
                    let qd_new = limit_speed(&qd_new, &max_speeds, run.controller.max_speed_fraction);
                    qdd_r = (qd_new - qd_r) / est_dt;
                    qd_r = qd_new;
                    last = (ev.s, ev.e, r.xdot_r, r.s_norm, last.4);
                    hold_since = None;
                }
                Err(e) => {
                    let since = *hold_since.get_or_insert_with(|| {
                        traj.events.push(Event { t, kind: EventKind::LawHold, detail: e.to_string() });
                        k
                    });
                    qdd_r = -qd_r / est_dt;
                    qd_r = JointVector::zeros();
                    if k - since > max_hold_steps {
                        traj.diverged = Some(format!(
                            "no usable law output for more than {} s (since t = {:.3} s): {e}",
                            run.faults.max_hold_s,
                            since as f64 * dt
                        ));
                        break;
                    }
                    traj.hold_s += est_dt;
                }
            }
        }
        if k % n_ctrl == 0 {
            let out = controller.torque(model, &q, &qd, &qd_r, &qdd_r, n_ctrl as f64 * dt);
            if out.tau.iter().any(|x| !x.is_finite()) {
                traj.diverged = Some(format!("non-finite torque command at t = {t:.3} s"));
                break;
            }
            tau_cmd = out.tau;
            last.4 = out.s_q_norm;
        }
        if k % n_rec == 0 {
            let poses = link_poses(&run.plant_model, &q);
            let pose = frame_pose(&poses, &true_marker_frame);
            let clean = observe(&run.true_rig, &run.marker, &pose, &mut PixelNoise::none());
            let twist: Vector6<f64> = frame_jacobian(&run.plant_model, &poses, &true_marker_frame) * qd;
            traj.samples.push(Sample {
                t,
                q,
                qd,
                tau: plant.applied_torque(),
                tau_command: tau_cmd,
                base_from_marker: pose,
                left_px: clean.left,
                right_px: clean.right,
                s: last.0.clone(),
                e: last.1.clone(),
                qd_r,
                xdot_r: last.2.clone(),
                twist,
                s_norm: last.3,
                s_q_norm: last.4,
                theta_drift: (controller.theta_hat() - theta0).norm() / theta0.norm(),
                goal: goal_index,
            });
        }
        if k == total {
            break;
        }
        let report = plant.step(&tau_cmd);
        if report.any_saturated() {
            let since = *saturated_since.get_or_insert_with(|| {
                traj.events.push(Event {
                    t,
                    kind: EventKind::Saturation,
                    detail: format!("torque saturated on joints {:?}", joints(&report.saturated)),
                });
                k
            });
            if (k - since) as f64 * dt > run.saturation_limit_s {
                traj.diverged = Some(format!(
                    "torque saturated for more than {} s (joints {:?})",
                    run.saturation_limit_s,
                    joints(&report.saturated)
                ));
                break;
            }
        } else {
            saturated_since = None;
        }
        if report.any_at_limit() {
            let hit = joints(&report.at_limit);
            traj.events.push(Event {
                t,
                kind: EventKind::LimitHit,
                detail: format!("joints {hit:?} at a position limit"),
            });
            traj.diverged = Some(format!("joint position limit reached (joints {hit:?}) at t = {t:.3} s"));
            break;
        }
    }
    Ok(traj)
}

/// An error unless the law's features, error, J_s and Δẋ are all finite.
fn usable_law_output(
    s: &DVector<f64>,
    e: &DVector<f64>,
    j_s: &nalgebra::DMatrix<f64>,
    dx_dot: &DVector<f64>,
) -> Result<()> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if finite(s.as_slice()) && finite(e.as_slice()) && finite(j_s.as_slice()) && finite(dx_dot.as_slice()) {
        Ok(())
    } else {
        Err(Error::Numerical {
            what: "law output".into(),
            reason: "not finite (features, error or J_s)".into(),
        })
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
