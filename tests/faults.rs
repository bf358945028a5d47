//! Faults as outcomes: a non-finite or singular law output, a law that never recovers, a
//! corner driven out of the image, sustained torque saturation and a crossed joint limit.
//! Each run either survives (bounded, then reconverges) or ends as `diverged` with a reason
//! that the recording carries too.

mod common;

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{DMatrix, DVector};
use vs6d_sim::error::Result;
use vs6d_sim::laws::registry::build;
use vs6d_sim::laws::Interaction;
use vs6d_sim::laws::{Law, LawContext, LawEval};
use vs6d_sim::record::{encode_run, read_run_bytes};
use vs6d_sim::scenario::ConvergenceSpec;
use vs6d_sim::sim::metrics::{evaluate, Metrics};
use vs6d_sim::sim::{simulate, simulate_with, EventKind, RunSetup, Status, Trajectory};
use vs6d_sim::vision::StereoObservation;

/// What a [`Faulty`] law does to its inner law's output on a given call.
#[derive(Clone, Copy)]
enum Fault {
    /// J_img full of NaN.
    NanJacobian,
    /// J_img all zero (J_s singular).
    SingularJacobian,
    /// Feature `.0` of the error shifted by `.1` (the law aims somewhere else).
    Bias(usize, f64),
    /// Corner `.0` (0-based) hidden from the right camera's observation (the left still sees it).
    RightCornerLost(usize),
}

/// A law that corrupts its inner law's output on the calls in `[from, to)` (4 ms apart).
struct Faulty {
    inner: Box<dyn Law>,
    fault: Fault,
    from: usize,
    to: usize,
    calls: AtomicUsize,
}

impl Clone for Faulty {
    fn clone(&self) -> Self {
        Faulty {
            inner: self.inner.clone(),
            fault: self.fault,
            from: self.from,
            to: self.to,
            calls: AtomicUsize::new(self.calls.load(std::sync::atomic::Ordering::Relaxed)),
        }
    }
}

impl Faulty {
    fn boxed(law: &str, run: &RunSetup, fault: Fault, from_s: f64, to_s: f64) -> Box<dyn Law> {
        let per_call = run.timing.estimate_dt_s;
        Box::new(Self {
            inner: build(law, &run.law_settings).expect("a registry law"),
            fault,
            from: (from_s / per_call).round() as usize,
            to: (to_s / per_call).round() as usize,
            calls: AtomicUsize::new(0),
        })
    }
}

impl Law for Faulty {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()> {
        self.inner.set_goal(ctx, desired)
    }
    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        let call = self.calls.fetch_add(1, Ordering::Relaxed);
        let active = (self.from..self.to).contains(&call);
        let mut seen = *current;
        if let (true, Fault::RightCornerLost(k)) = (active, self.fault) {
            seen.right[k] = None;
        }
        let mut ev = self.inner.evaluate(ctx, &seen)?;
        if active {
            match self.fault {
                Fault::NanJacobian => ev.j_img[(0, 0)] = f64::NAN,
                Fault::SingularJacobian => ev.j_img = DMatrix::zeros(ev.j_img.nrows(), ev.j_img.ncols()),
                Fault::Bias(i, b) => ev.e[i] += b,
                Fault::RightCornerLost(_) => {}
            }
        }
        Ok(ev)
    }
    fn units(&self) -> DVector<f64> {
        self.inner.units()
    }
}

fn metrics(traj: &Trajectory) -> Metrics {
    evaluate(traj, &ConvergenceSpec::default(), 640.0, 480.0)
}

fn holds(traj: &Trajectory) -> Vec<&str> {
    traj.events.iter().filter(|e| e.kind == EventKind::LawHold).map(|e| e.detail.as_str()).collect()
}

fn assert_bounded(traj: &Trajectory, max_speed: f64) {
    for s in &traj.samples {
        assert!(s.tau.iter().chain(s.tau_command.iter()).all(|x| x.is_finite()), "t = {}: {:?}", s.t, s.tau);
        assert!(s.qd.iter().all(|v| v.is_finite() && v.abs() < max_speed), "t = {}: q̇ = {:?}", s.t, s.qd);
    }
}

/// The recording of `traj` read back: its events as (kind, detail).
fn recorded_events(run: &RunSetup, traj: &Trajectory) -> Vec<(String, String)> {
    let urdf = std::fs::read_to_string("urdf/tx90.urdf").unwrap();
    let input = common::record_input(traj, run, &urdf, "");
    let bytes = encode_run(&input).expect("the recording encodes");
    let rec = read_run_bytes(&bytes, Path::new("faults.mcap")).expect("the recording reads back");
    rec.trajectory.events.into_iter().map(|e| (e.kind.as_str().to_string(), e.detail)).collect()
}

#[test]
fn a_transient_nan_or_singular_law_matrix_is_held_then_the_loop_reconverges() {
    let spec = common::run_spec("6dvs", 15.0);
    let mut runs = Vec::new();
    for fault in [Fault::NanJacobian, Fault::SingularJacobian] {
        let traj = simulate_with(&spec, Faulty::boxed("6dvs", &spec, fault, 1.0, 1.6)).expect("runs");
        runs.push(traj.clone());
        let hold = holds(&traj);
        assert_eq!(hold.len(), 1, "one hold episode: {hold:?}");
        assert!(hold[0].contains("not finite") || hold[0].contains("singular"), "{hold:?}");
        assert!((traj.hold_s - 0.6).abs() < 0.01, "held {} s", traj.hold_s);
        // The NaN never reached the sliding reference or the torques: the run carries on.
        let m = metrics(&traj);
        assert_eq!(m.status, Status::Converged, "{m:?}");
        assert_bounded(&traj, 1.0);
        assert!(traj.samples.iter().all(|s| s.e.iter().chain(s.xdot_r.iter()).all(|x| x.is_finite())));
    }
    // Neither kind of hold touches the sliding reference, so the two runs are the same run.
    let (nan, singular) = (&runs[0], &runs[1]);
    assert_eq!(nan.samples.len(), singular.samples.len());
    for (a, b) in nan.samples.iter().zip(&singular.samples) {
        assert_eq!(a.q, b.q, "t = {}", a.t);
    }
}

#[test]
fn ibvs_carries_on_without_a_corner_one_camera_lost_whatever_its_interaction_matrix() {
    // Corner 3 missing from the right image for 2 s: its two rows are dropped and the other
    // 14 keep the law going, with no hold, for the current and mean matrices as for L*.
    for interaction in [Interaction::Current, Interaction::Desired, Interaction::Mean] {
        let mut spec = common::run_spec("ibvs", 15.0);
        spec.law_settings.ibvs_interaction = interaction;
        let traj = simulate_with(&spec, Faulty::boxed("ibvs", &spec, Fault::RightCornerLost(2), 1.0, 3.0))
            .expect("runs");
        assert_eq!(holds(&traj), Vec::<&str>::new(), "{interaction:?}");
        assert_eq!(traj.hold_s, 0.0, "{interaction:?}");
        let during = traj.samples.iter().find(|s| s.t >= 2.0).expect("a sample at 2 s");
        assert_eq!((during.e[8 + 4], during.e[8 + 5]), (0.0, 0.0), "{interaction:?}: rows dropped");
        assert!(during.qd_r.norm() > 0.0, "{interaction:?}: still commanding at 2 s");
        let m = metrics(&traj);
        assert_eq!(m.status, Status::Converged, "{interaction:?}: {m:?}");
        assert_bounded(&traj, 1.0);
    }
}

#[test]
fn a_law_that_stays_non_finite_ends_diverged_and_the_recording_says_why() {
    let mut spec = common::run_spec("6dvs", 10.0);
    spec.faults.max_hold_s = 2.0;
    let traj =
        simulate_with(&spec, Faulty::boxed("6dvs", &spec, Fault::NanJacobian, 1.0, 1e9)).expect("runs");
    let why = traj.stop.as_ref().expect("diverged").to_string();
    assert!(why.contains("no usable law output for more than 2 s") && why.contains("not finite"), "{why}");
    // The run stops at the first law update after more than 2 s of holding: 2.004 s.
    let est_dt = spec.timing.estimate_dt_s;
    let start = traj.events.iter().find(|e| e.kind == EventKind::LawHold).expect("a hold").t;
    assert!((start - 1.0).abs() < 1e-9, "the hold starts with the fault, not at {start} s");
    assert!(traj.hold_s > 2.0 && traj.hold_s < 2.0 + est_dt + 1e-9, "held {} s", traj.hold_s);
    let end = traj.samples.last().unwrap().t;
    assert!(
        end <= start + 2.0 + est_dt + 1e-9 && end > start + 2.0 - spec.timing.record_dt_s,
        "ended at {end} s"
    );
    let m = metrics(&traj);
    assert_eq!(m.status, Status::Diverged, "{m:?}");
    assert_eq!(m.reason, why);
    assert_bounded(&traj, 1.0);
    let events = recorded_events(&spec, &traj);
    assert!(events.iter().any(|(k, d)| k == "law_hold" && d.contains("not finite")), "{events:?}");
    let (kind, detail) = events.last().expect("a closing event");
    assert_eq!(kind, "status");
    assert!(detail.starts_with("diverged: no usable law output"), "{detail}");
}

#[test]
fn a_corner_driven_out_of_the_image_is_recorded_and_the_run_ends_diverged() {
    // A 6DVS that aims 300 virtual px (≈ 0.5 m) to the side drives the marker, slowly, out
    // of the left image; the law then has no corners to use and the run is given up.
    let mut spec = common::run_spec("6dvs", 12.0);
    spec.faults.max_hold_s = 1.0;
    spec.controller.max_speed_fraction = 0.05;
    let traj =
        simulate_with(&spec, Faulty::boxed("6dvs", &spec, Fault::Bias(0, 300.0), 0.0, 1e9)).expect("runs");
    let left: Vec<&str> = traj
        .events
        .iter()
        .filter(|e| e.kind == EventKind::CornerVisibility && e.detail.contains("left the"))
        .map(|e| e.detail.as_str())
        .collect();
    assert!(!left.is_empty(), "a corner leaves an image: {:?}", traj.events);
    let why = traj.stop.as_ref().expect("diverged").to_string();
    assert!(why.contains("no usable law output"), "{why}");
    assert_eq!(metrics(&traj).status, Status::Diverged);
    // The clean (true) image of the last sample has a corner outside the image.
    let last = traj.samples.last().unwrap();
    assert!(last.left_px.iter().chain(last.right_px.iter()).any(Option::is_none), "{last:?}");
    assert_bounded(&traj, 1.0);
}

#[test]
fn a_payload_beyond_the_torque_limits_ends_diverged_by_sustained_saturation() {
    let mut spec = common::run_spec("pbvs", 10.0);
    spec.plant_model = spec.plant_model.with_payload("marker", 150.0).expect("marker frame");
    // Short enough to act before the sagging arm reaches a joint limit (≈ 0.5 s).
    spec.plant.saturation_limit_s = 0.2;
    let traj = simulate(&spec).expect("runs");
    let why = traj.stop.as_ref().expect("diverged").to_string();
    assert!(why.contains("torque saturated for more than 0.2 s"), "{why}");
    let end = traj.samples.last().unwrap().t;
    assert!(end < 0.3, "ended at {end} s");
    assert!(traj.events.iter().any(|e| e.kind == EventKind::Saturation));
    let m = metrics(&traj);
    assert_eq!(m.status, Status::Diverged, "{m:?}");
    // The recorded torque is the motor's (at most its limit) net of joint friction.
    for s in &traj.samples {
        for (j, joint) in spec.plant_model.joints.iter().enumerate() {
            // Friction is evaluated linearly implicitly about the step's starting velocity, so
            // near q̇ = 0 the smoothed Coulomb term can exceed c by its slope c/ε times the
            // step's velocity change: allow one more c (the unsaturated command is ≫ this).
            let bound = joint.max_torque + 2.0 * joint.coulomb + joint.viscous * s.qd[j].abs();
            assert!(
                s.tau[j].abs() <= bound * (1.0 + 1e-9),
                "joint {}: {} > {bound} at t = {} s, q̇ = {}",
                j + 1,
                s.tau[j],
                s.t,
                s.qd[j]
            );
        }
    }
    let events = recorded_events(&spec, &traj);
    assert!(events.iter().any(|(k, _)| k == "saturation"), "{events:?}");
    assert!(
        events.last().is_some_and(|(k, d)| k == "status" && d.contains("torque saturated")),
        "{events:?}"
    );
}

#[test]
fn a_payload_the_model_lacks_is_carried_by_the_adaptation_and_not_without_it() {
    // 2 kg at the marker: the adaptive law converges (0.28 mm); with θ̂ frozen the unmodelled
    // weight leaves ≈ 49 mm (5 kg: 0.28 mm against 127 mm).
    let mut spec = common::run_spec("pbvs", 15.0);
    spec.plant_model = spec.plant_model.with_payload("marker", 2.0).expect("marker frame");
    let traj = simulate(&spec).expect("runs");
    let m = metrics(&traj);
    assert_eq!(m.status, Status::Converged, "{m:?}");
    assert!(m.final_position_error_mm < 2.0, "{m:?}");
    assert_bounded(&traj, 1.0);
    assert!(traj.samples.last().unwrap().theta_drift > 0.0);
    spec.controller.adaptation_gain = 0.0;
    let frozen = metrics(&simulate(&spec).expect("runs"));
    assert_ne!(frozen.status, Status::Converged, "{frozen:?}");
    assert!(frozen.final_position_error_mm > 10.0, "{frozen:?}");
}

#[test]
fn a_crossed_joint_limit_ends_diverged_with_the_joint_named() {
    // Joint 6 must turn −0.2 rad to the goal; the plant's limit stops it after 0.05 rad.
    let mut spec = common::run_spec("pbvs", 10.0);
    spec.plant_model.joints[5].lower = spec.q0[5] - 0.05;
    let traj = simulate(&spec).expect("runs");
    let why = traj.stop.as_ref().expect("diverged").to_string();
    assert!(why.contains("joint position limit reached (joints [6])"), "{why}");
    assert!(traj.events.iter().any(|e| e.kind == EventKind::LimitHit && e.detail.contains("[6]")));
    assert_eq!(metrics(&traj).status, Status::Diverged);
    assert_bounded(&traj, 1.0);
    let events = recorded_events(&spec, &traj);
    assert!(events.iter().any(|(k, _)| k == "limit_hit"), "{events:?}");
}

/// Test 1 with the 6DVS virtual cameras at λ = 0.3 m (far inside Remark 2's margin): 6DVS's
/// distorted map whips joint 3 past its rated speed within 0.8 s (with the controller's
/// friction adaptation, issue 25; without it the arm, slowed by friction it did not know, ran
/// into joint 5's limit within 1.3 s first); PBVS does not use λ.
fn small_lambda_scenario(dir: &Path) -> std::path::PathBuf {
    let common = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/common.toml");
    let text = std::fs::read_to_string("scenarios/test1_large_motion.toml")
        .unwrap()
        .replace("include = \"common.toml\"", &format!("include = {:?}", common.display().to_string()));
    let path = dir.join("small_lambda.toml");
    std::fs::write(
        &path,
        format!(
            "{text}\n[law_settings.virtual_cameras]\nf_beta_px = 2400.0\nlambda_m = 0.3\no1_m = [0.0, 0.0]\n\
             o2_m = [0.0, 0.0]\nc_px = [320.0, 240.0]\nv_from_left_rpy_deg = [0.0, 0.0, 0.0]\n"
        ),
    )
    .unwrap();
    path
}

fn batch(scenario: &Path, laws: &str, out: &Path) -> serde_json::Value {
    common::run_summary(&[scenario.to_str().unwrap(), "--laws", laws, "--duration", "3", "-j", "2"], out).1
}

#[test]
fn a_diverging_run_is_recorded_as_such_and_leaves_the_other_runs_of_the_batch_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = small_lambda_scenario(dir.path());
    let both = batch(&scenario, "6dvs,pbvs", &dir.path().join("both"));
    let alone = batch(&scenario, "pbvs", &dir.path().join("alone"));
    let runs = both["runs"].as_array().unwrap();
    assert_eq!(runs[0]["law"], "6dvs");
    assert_eq!(runs[0]["status"], "diverged", "{}", runs[0]);
    let why = runs[0]["reason"].as_str().unwrap();
    assert!(why.contains("joint 3 at") && why.contains("exceeds its maximum speed"), "{why}");
    assert_eq!(runs[1], alone["runs"][0], "PBVS is the same with or without a diverging neighbour");
    // The failed run's recording is complete, reads back, and ends with its status.
    let rec = vs6d_sim::record::read_run(&dir.path().join("both/6dvs.mcap")).expect("reads back").trajectory;
    assert!(rec.events.iter().any(|e| e.kind.as_str() == "saturation"), "{:?}", rec.events);
    let (kind, detail) = rec.events.last().map(|e| (e.kind.as_str(), &e.detail)).unwrap();
    assert_eq!((kind, detail.as_str()), ("status", format!("diverged: {why}").as_str()));
    assert!(rec.samples.last().unwrap().t < 3.0, "the recording stops where the run did");
}

#[test]
fn a_joint_above_its_rated_speed_ends_diverged_with_the_joint_named() {
    // The wrist's rated speed lowered below what the run asks of it: the loop stops the run.
    let mut spec = common::run_spec("pbvs", 10.0);
    spec.plant_model.joints[5].max_speed = 0.01;
    spec.controller_model.joints[5].max_speed = 10.0;
    let traj = simulate(&spec).expect("runs");
    let why = traj.stop.as_ref().expect("diverged").to_string();
    assert!(why.starts_with("joint 6 at") && why.contains("exceeds its maximum speed 0.01 rad/s"), "{why}");
    assert_eq!(metrics(&traj).status, Status::Diverged);
}
