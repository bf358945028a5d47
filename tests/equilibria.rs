//! The equilibria of the laws' kinematic flows: the flow's Jacobian against a central
//! difference, the flow moving toward the goal, the goal attractive for every law, a found
//! IBVS local minimum in view and reachable, and the `equilibria` command at the process
//! boundary.

mod common;

use std::path::Path;

use nalgebra::{Isometry3, Vector6};
use serde_json::Value;
use vs6d_sim::equilibria::{find, retract, Flow, Kind, Reach, SearchSettings};
use vs6d_sim::laws::registry::{self, LawSettings};
use vs6d_sim::scenario::{load, Scenario};
use vs6d_sim::scenario::{solve, Solved};

const FOUND: &str = "scenarios/test3_found_local_minimum.toml";
const TEST3: &str = "scenarios/test3_local_minima.toml";

fn solved(path: &str) -> (Scenario, Solved) {
    let scenario = load(Path::new(path)).expect("loads");
    let solved = solve(&scenario).expect("solves");
    (scenario, solved)
}

fn flow<'a>(s: &Scenario, solved: &'a Solved, law: &str, settings: &LawSettings) -> Flow<'a> {
    let goal = solved.endpoint("desired").unwrap().base_from_marker;
    let law = registry::build(law, settings).unwrap();
    Flow::new(law, &solved.rig, &solved.marker, &goal, s.spec.controller.pinv_damping).unwrap()
}

/// A pose 30 mm and 15° from the goal, off every axis.
fn near_goal(solved: &Solved) -> Isometry3<f64> {
    let goal = solved.endpoint("desired").unwrap().base_from_marker;
    retract(&goal, &Vector6::new(0.02, -0.015, 0.015, 0.15, 0.1, -0.15))
}

#[test]
fn the_flow_jacobian_matches_a_central_difference_for_every_law() {
    let (s, solved) = solved(TEST3);
    let x = near_goal(&solved);
    for name in registry::names() {
        let f = flow(&s, &solved, name, &s.spec.law_settings);
        let a = f.jacobian(&x).expect("defined near the goal");
        for j in 0..6 {
            let mut d = Vector6::zeros();
            d[j] = 1e-4;
            let fd = (f.velocity(&retract(&x, &d)).unwrap() - f.velocity(&retract(&x, &-d)).unwrap()) / 2e-4;
            let err = (fd - a.column(j)).norm();
            assert!(err < 1e-5 * (1.0 + fd.norm()), "{name} column {j}: {err} against {}", fd.norm());
        }
    }
}

#[test]
fn the_flow_moves_every_law_toward_its_goal() {
    let (s, solved) = solved(TEST3);
    let x = near_goal(&solved);
    let goal = solved.endpoint("desired").unwrap().base_from_marker;
    for name in registry::names() {
        let f = flow(&s, &solved, name, &s.spec.law_settings);
        let v = f.velocity(&x).unwrap();
        let after = retract(&x, &(v * 0.05));
        let dist = |p: &Isometry3<f64>| {
            (p.translation.vector - goal.translation.vector).norm()
                + p.rotation.angle_to(&goal.rotation) * 0.1
        };
        assert!(dist(&after) < dist(&x), "{name}: a step along V moved away from the goal");
    }
}

#[test]
fn the_goal_is_an_attractive_equilibrium_with_zero_residual_for_every_law() {
    let (s, solved) = solved(TEST3);
    let frame = solved.model.frame("marker").unwrap();
    let reach = Reach { model: &solved.model, frame };
    let goal = solved.endpoint("desired").unwrap().base_from_marker;
    for name in registry::names() {
        let f = flow(&s, &solved, name, &s.spec.law_settings);
        let found = find(&f, reach, &goal, SearchSettings { random_seeds: 0, rng_seed: 1 });
        let g = found.iter().find(|e| e.is_goal).unwrap_or_else(|| panic!("{name}: goal not found"));
        assert_eq!(g.kind, Kind::Attractive, "{name}: {:?}", g.eigenvalue_real_parts);
        assert!(g.residual_max_px < 1e-6, "{name}: {}", g.residual_max_px);
        // At the goal V = −J_img⁺ J_img δ: every eigenvalue is −1 for an exact inverse, and
        // a little above for IBVS's damped one (its weakest direction damped by a few %).
        let tol = if name == "ibvs" { 0.1 } else { 1e-4 };
        for r in g.eigenvalue_real_parts {
            assert!(r <= -1.0 + tol && r > -1.0 - 1e-4, "{name}: {:?}", g.eigenvalue_real_parts);
        }
        assert!(g.visible && g.reachable);
    }
}

#[test]
fn the_ibvs_flow_of_the_found_scenario_has_an_attractive_minimum_in_view_and_reachable() {
    let (s, solved) = solved(FOUND);
    let frame = solved.model.frame("marker").unwrap();
    let reach = Reach { model: &solved.model, frame };
    let goal = solved.endpoint("desired").unwrap().base_from_marker;
    let f = flow(&s, &solved, "ibvs", &s.spec.law_settings);
    let found = find(&f, reach, &goal, SearchSettings { random_seeds: 0, rng_seed: 1 });
    let start = solved.endpoint("initial").unwrap().base_from_marker;
    let minimum = found
        .iter()
        .find(|e| e.kind == Kind::Attractive && !e.is_goal && e.visible && e.reachable)
        .expect("an attractive IBVS minimum in view and reachable");
    assert!(minimum.residual_rms_px > 0.5 && minimum.residual_rms_px < 5.0, "{}", minimum.residual_rms_px);
    // The scenario starts 10 mm / 10° from it.
    let mm = (start.translation.vector - minimum.pose.translation.vector).norm() * 1e3;
    let deg = start.rotation.angle_to(&minimum.pose.rotation).to_degrees();
    assert!((mm - 10.0).abs() < 0.1 && (deg - 10.0).abs() < 0.1, "{mm} mm, {deg}°");
}

#[test]
fn the_command_prints_every_field_and_writes_a_scenario_that_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("minima");
    let out = common::vs6d(&[
        "equilibria",
        FOUND,
        "--json",
        "--seeds",
        "4",
        "--write-scenarios",
        out_dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["scenario", "law", "interaction", "equilibria", "summary", "written_scenarios"] {
        assert!(!v[key].is_null(), "{key} missing");
    }
    let eqs = v["equilibria"].as_array().unwrap();
    for key in [
        "kind",
        "is_goal",
        "base_from_marker",
        "eigenvalue_real_parts",
        "residual_max_px",
        "residual_rms_px",
        "offset_mm",
        "offset_deg",
        "visible",
        "margin_px",
        "facing_deg",
        "reachable",
        "ik_branches",
        "seeds",
    ] {
        assert!(eqs.iter().all(|e| !e[key].is_null()), "{key} missing");
    }
    assert_eq!(eqs[0]["is_goal"], true);
    assert_eq!(eqs[0]["kind"], "attractive");
    let written = v["written_scenarios"].as_array().unwrap();
    assert!(!written.is_empty(), "no scenario written");
    let file = written[0].as_str().unwrap();
    let run = common::vs6d(&[
        "run",
        file,
        "--laws",
        "ibvs",
        "--duration",
        "0.2",
        "--no-mcap",
        "--out",
        dir.path().join("run").to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{file}: {}", String::from_utf8_lossy(&run.stderr));
}

#[test]
fn an_unknown_law_is_a_one_line_error() {
    let out = common::vs6d(&["equilibria", TEST3, "--law", "nope"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("nope") && err.contains("ibvs"), "{err}");
}

#[test]
fn the_help_says_what_an_equilibrium_attractive_and_saddle_mean() {
    let out = common::vs6d(&["equilibria", "--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    for word in ["EQUILIBRIUM", "attractive", "saddle", "V(x) = -J_img(x)+ e(x)"] {
        assert!(help.contains(word), "{word} not in:\n{help}");
    }
}
