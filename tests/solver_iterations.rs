//! The default of one rapier solver iteration per 1 ms step (a third of the cost of rapier's
//! four) changes nothing a user reads off a run: Test 1's 6DVS run gives the same status,
//! convergence time and marker path at 1 and at 4 iterations.

use std::path::Path;

use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::{simulate, Status};

#[test]
fn one_and_four_solver_iterations_give_the_same_closed_loop_run() {
    let mut scenario = load(Path::new("scenarios/test1_large_motion.toml")).expect("Test 1 loads");
    scenario.spec.duration_s = 25.0;
    assert_eq!(scenario.spec.plant.solver_iterations, 1, "the default");
    let solved = solve(&scenario).expect("Test 1 solves");
    let run = plan(&scenario, &solved).expect("plans").into_iter().find(|r| r.law == "6dvs").unwrap();
    let mut four = run.clone();
    four.plant.solver_iterations = 4;
    let (a, b) = (simulate(&run).expect("runs"), simulate(&four).expect("runs"));
    let spec = &scenario.spec.convergence;
    let (ma, mb) = (evaluate(&a, spec, 640.0, 480.0), evaluate(&b, spec, 640.0, 480.0));
    assert_eq!((ma.status, mb.status), (Status::Converged, Status::Converged), "{ma:?} {mb:?}");
    let (ta, tb) = (ma.convergence_time_s.unwrap(), mb.convergence_time_s.unwrap());
    assert!((ta - tb).abs() < 0.01, "convergence at {ta} s and {tb} s");
    assert_eq!(a.samples.len(), b.samples.len());
    let worst_mm = a
        .samples
        .iter()
        .zip(&b.samples)
        .map(|(x, y)| (x.base_from_marker.translation.vector - y.base_from_marker.translation.vector).norm())
        .fold(0.0, f64::max)
        * 1e3;
    assert!(worst_mm < 0.1, "marker paths differ by up to {worst_mm} mm");
    // The two are different integrations, not the same code path.
    assert!(worst_mm > 1e-6, "{worst_mm} mm");
    println!("1 vs 4 solver iterations: paths within {worst_mm:.4} mm, convergence {ta:.3} / {tb:.3} s");
}
