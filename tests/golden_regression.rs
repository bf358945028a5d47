//! Every run of the four paper scenarios still follows its golden trajectory
//! (tests/golden, written by `vs6d-sim golden --bless`).
//!
//! To stay within the suite's time budget the runs are cut to their first
//! `PREFIX_S` seconds and compared with the start of the golden files; the simulation is
//! causal (the duration only says when the loop stops), so a shortened run is exactly the
//! start of the full one. `vs6d-sim golden` compares the full runs.

use std::path::Path;

use rayon::prelude::*;
use vs6d_sim::record::golden::{compare_golden, golden_path, golden_table, parse_golden, Extent};
use vs6d_sim::record::Tolerances;
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve::solve;
use vs6d_sim::scenario::PAPER_SCENARIOS;
use vs6d_sim::sim::plan::{plan, run_stem};
use vs6d_sim::sim::simulate;

const PREFIX_S: f64 = 8.0;

#[test]
fn runs_follow_their_golden_trajectories() {
    let mut jobs = Vec::new();
    for file in PAPER_SCENARIOS {
        let mut scenario = load(Path::new(file)).expect("the scenario loads");
        scenario.spec.duration_s = scenario.spec.duration_s.min(PREFIX_S);
        let solved = solve(&scenario).expect("the scenario solves");
        for r in plan(&scenario, &solved).expect("the scenario plans") {
            let path = golden_path(Path::new("tests/golden"), Path::new(file), &run_stem(&r.law, &r.variant));
            jobs.push((scenario.spec.name.clone(), path, r));
        }
    }
    // Every run has a golden file and every golden file a run (a new law or variant is
    // blessed on purpose, a removed one deleted), whatever the number of laws registered.
    let mut planned: Vec<_> = jobs.iter().map(|(_, path, _)| path.clone()).collect();
    let mut dirs: Vec<_> = planned.iter().filter_map(|p| p.parent()).map(Path::to_path_buf).collect();
    dirs.dedup();
    let mut expected: Vec<_> = dirs
        .iter()
        .flat_map(|dir| std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())))
        .map(|e| e.expect("a directory entry").path())
        .collect();
    expected.sort();
    planned.sort();
    assert_eq!(planned, expected, "the runs of the four tests and the golden files differ");
    let failures: Vec<String> = jobs
        .par_iter()
        .filter_map(|(name, path, r)| {
            let text = std::fs::read_to_string(path)
                .unwrap_or_else(|e| panic!("{}: {e} (run `vs6d-sim golden --bless`)", path.display()));
            let expected = parse_golden(&text, path).expect("the golden file parses");
            let got = golden_table(&simulate(r).expect("the run starts"), name);
            assert!(
                got.rows.len() > 100 || got.rows.len() == expected.rows.len(),
                "{}: too short",
                path.display()
            );
            compare_golden(&expected, &got, &Tolerances::default(), Extent::Prefix)
                .map(|d| format!("{}: {d}", path.display()))
        })
        .collect();
    assert!(failures.is_empty(), "runs left their golden trajectories:\n{}", failures.join("\n"));
}
