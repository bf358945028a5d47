//! `[plant] coriolis`: the explicit term against rapier's implicit one, where a user would see
//! a difference. In closed loop (Tests 1–4, every law) and under a fast open-loop wrist motion
//! up to the rated speeds, explicit and implicit differ less than the default's own integration
//! error does: less than 1 against 4 solver iterations of the implicit step, the difference
//! `tests/solver_iterations.rs` already accepts.

mod common;

use std::path::Path;

use vs6d_sim::physics::{Coriolis, Plant, PlantConfig, DEFAULT_DT_S};
use vs6d_sim::robot::gravity_torque;
use vs6d_sim::robot::{JointVector, DOF};
use vs6d_sim::sim::{simulate, RunSetup};

fn worst_marker_mm(a: &RunSetup, b: &RunSetup) -> f64 {
    let (ta, tb) = (simulate(a).expect("runs"), simulate(b).expect("runs"));
    ta.samples
        .iter()
        .zip(&tb.samples)
        .map(|(x, y)| (x.base_from_marker.translation.vector - y.base_from_marker.translation.vector).norm())
        .fold(0.0, f64::max)
        * 1e3
}

#[test]
fn explicit_and_implicit_coriolis_give_closer_closed_loop_runs_than_one_and_four_iterations() {
    let (mut worst_coriolis, mut worst_iterations) = (0.0_f64, 0.0_f64);
    for path in vs6d_sim::scenario::PAPER_SCENARIOS {
        let scenario = vs6d_sim::scenario::load(Path::new(path)).unwrap();
        let solved = vs6d_sim::scenario::solve(&scenario).unwrap();
        for mut run in vs6d_sim::sim::plan(&scenario, &solved).unwrap() {
            run.duration_s = run.duration_s.min(12.0);
            let with = |coriolis, solver_iterations| RunSetup {
                plant: PlantConfig { coriolis, solver_iterations, ..run.plant },
                ..run.clone()
            };
            let implicit = with(Coriolis::Implicit, 1);
            let (coriolis_mm, iterations_mm) = (
                worst_marker_mm(&implicit, &with(Coriolis::Explicit, 1)),
                worst_marker_mm(&implicit, &with(Coriolis::Implicit, 4)),
            );
            println!(
                "{path} {} {}: marker paths explicit vs implicit within {coriolis_mm:.5} mm, 1 vs 4 iterations {iterations_mm:.5} mm",
                run.law, run.variant
            );
            worst_coriolis = worst_coriolis.max(coriolis_mm);
            worst_iterations = worst_iterations.max(iterations_mm);
        }
    }
    println!("worst over Tests 1–4: explicit vs implicit {worst_coriolis:.5} mm, 1 vs 4 iterations {worst_iterations:.5} mm");
    assert!(worst_coriolis < worst_iterations, "{worst_coriolis} mm vs {worst_iterations} mm");
}

#[test]
fn a_fast_wrist_motion_moves_alike_with_either_coriolis_term() {
    let model = common::tx90();
    let rated = model.max_speeds();
    let q0 = JointVector::from([0.3, -0.5, 1.2, 0.0, 0.9, 0.0]);
    // A bang-bang wrist torque that swings joints 4–6 to about their rated speeds; the arm
    // holds itself against gravity.
    let run = |config: PlantConfig| {
        let mut plant = Plant::new(&model, &config, DEFAULT_DT_S).unwrap();
        plant.set_state(&q0, &JointVector::zeros()).unwrap();
        let mut path = Vec::new();
        let mut peak = JointVector::zeros();
        for i in 0..3000 {
            let t = i as f64 * DEFAULT_DT_S;
            let sign = if (t * 1.5).fract() < 0.5 { 1.0 } else { -1.0 };
            let wrist = JointVector::from([0.0, 0.0, 0.0, 7.5, 7.0, 8.0]) * sign;
            plant.step(&(gravity_torque(&model, &plant.q()) + wrist));
            peak = peak.zip_map(&plant.qd(), |p, v| p.max(v.abs()));
            path.push(plant.q());
        }
        (path, peak)
    };
    let implicit_with = |solver_iterations| PlantConfig {
        coriolis: Coriolis::Implicit,
        solver_iterations,
        ..PlantConfig::default()
    };
    let (implicit, peak) = run(implicit_with(1));
    let (explicit, _) = run(PlantConfig { coriolis: Coriolis::Explicit, ..PlantConfig::default() });
    let (four, _) = run(implicit_with(4));
    for k in 3..DOF {
        println!("joint {}: peak {:.2} rad/s, rated {:.2} rad/s", k + 1, peak[k], rated[k]);
    }
    assert!(
        (3..DOF).all(|k| peak[k] > 0.5 * rated[k] && peak[k] < 1.5 * rated[k]),
        "not near the rated speeds: {peak}"
    );
    let worst = |a: &[JointVector], b: &[JointVector]| {
        a.iter().zip(b).map(|(x, y)| (x - y).amax()).fold(0.0, f64::max)
    };
    let (coriolis_rad, iterations_rad) = (worst(&implicit, &explicit), worst(&implicit, &four));
    println!("fast wrist, 3 s: q explicit vs implicit within {coriolis_rad:.3e} rad, 1 vs 4 iterations {iterations_rad:.3e} rad");
    assert!(coriolis_rad < iterations_rad, "{coriolis_rad} rad vs {iterations_rad} rad");
}
