//! Every law closes the loop on the rapier plant from a moderate offset, and fails with the
//! eye-to-hand sign reversed.

mod common;

use common::flipped::Flipped;
use vs6d_sim::laws::registry::{build, LAWS};
use vs6d_sim::scenario::ConvergenceSpec;
use vs6d_sim::scenario::FaultSpec;
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::{simulate, simulate_with, EventKind, RunSetup, Status};

fn run_spec(law: &str, duration_s: f64) -> RunSetup {
    common::run_spec(law, duration_s)
}

fn converges(law: &str) {
    let spec = run_spec(law, 15.0);
    let traj = simulate(&spec).expect("runs");
    let m = evaluate(&traj, &ConvergenceSpec::default(), 640.0, 480.0);
    assert_eq!(m.status, Status::Converged, "{law}: {m:?}");
    assert!(m.final_position_error_mm < 1.0 && m.final_orientation_error_deg < 0.5, "{law}: {m:?}");
    // On the rapier plant the sliding surface S and the joint tracking error S_q decay too.
    let s_max = traj.samples.iter().map(|x| x.s_norm).fold(0.0, f64::max);
    let s_end = traj.samples.last().unwrap().s_norm;
    assert!(s_end < 0.05 * s_max, "{law}: ‖S‖ {s_end} at the end, {s_max} at most");
    let sq_max = traj.samples.iter().map(|x| x.s_q_norm).fold(0.0, f64::max);
    let sq_end = traj.samples.last().unwrap().s_q_norm;
    // Coulomb friction keeps a small residual (IBVS: 0.9 mrad/s against 7.7 mrad/s at most).
    assert!(sq_end < 0.2 * sq_max, "{law}: ‖S_q‖ {sq_end} at the end, {sq_max} at most");
    let flipped =
        simulate_with(&spec, Box::new(Flipped(build(law, &spec.law_settings).unwrap()))).expect("runs");
    let f = evaluate(&flipped, &ConvergenceSpec::default(), 640.0, 480.0);
    assert_ne!(f.status, Status::Converged, "{law} with the sign reversed must not converge: {f:?}");
}

/// Every registered law, so that a new one is checked as soon as it is in the registry.
#[test]
fn every_registered_law_converges_and_fails_flipped() {
    for law in LAWS {
        converges(law.name);
    }
}

#[test]
fn dropped_frames_are_recorded_and_the_loop_still_converges() {
    let mut spec = run_spec("6dvs", 15.0);
    spec.faults = FaultSpec {
        frame_drop_probability: 0.3,
        drop_burst_frames: 2,
        occlusions_s: vec![],
        seed: 3,
        ..FaultSpec::default()
    };
    let traj = simulate(&spec).expect("runs");
    let lost = traj.events.iter().filter(|e| e.kind == EventKind::FrameLost).count();
    assert!(lost > 100, "{lost} frames lost");
    let m = evaluate(&traj, &ConvergenceSpec::default(), 640.0, 480.0);
    assert_eq!(m.status, Status::Converged, "{m:?}");
}

#[test]
fn an_occlusion_holds_the_law_then_the_loop_recovers() {
    for law in ["6dvs", "ibvs"] {
        let mut spec = run_spec(law, 20.0);
        spec.faults = FaultSpec { occlusions_s: vec![[2.0, 3.5]], ..FaultSpec::default() };
        let traj = simulate(&spec).expect("runs");
        assert!(traj.events.iter().any(|e| e.kind == EventKind::CornerVisibility), "{law}: corners lost");
        assert!(traj.events.iter().any(|e| e.kind == EventKind::LawHold), "{law}: hold");
        assert!(traj.hold_s > 0.5, "{law}: held {} s", traj.hold_s);
        let m = evaluate(&traj, &ConvergenceSpec::default(), 640.0, 480.0);
        assert_eq!(m.status, Status::Converged, "{law}: {m:?}");
        // While occluded the arm is not driven anywhere wild.
        assert!(m.peak_joint_speed_rad_s.iter().all(|v| *v < 1.0), "{law}: {m:?}");
    }
}

#[test]
fn a_marker_hidden_for_good_ends_unconverged_not_in_a_panic() {
    let mut spec = run_spec("pbvs", 6.0);
    spec.faults = FaultSpec { occlusions_s: vec![[1.0, 100.0]], ..FaultSpec::default() };
    let traj = simulate(&spec).expect("runs");
    let m = evaluate(&traj, &ConvergenceSpec::default(), 640.0, 480.0);
    assert_ne!(m.status, Status::Converged, "{m:?}");
    assert!(traj.hold_s > 4.0, "held {} s", traj.hold_s);
    assert!(m.peak_joint_speed_rad_s.iter().all(|v| v.is_finite() && *v < 1.0));
}
