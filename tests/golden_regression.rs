//! Every run of every scenario file in `scenarios/` (listed from the directory, so a new
//! scenario is covered the day it is added) still follows its golden trajectory in
//! tests/golden over its whole duration — the same comparison as `vs6d-sim golden`.

use std::path::{Path, PathBuf};

use vs6d_sim::batch::{compare_with_file, golden_jobs, golden_tables, orphan_files, GoldenOutcome};
use vs6d_sim::scenario::{scenario_files, SCENARIO_DIR};

const GOLDEN_DIR: &str = "tests/golden";

#[test]
fn every_run_of_every_scenario_follows_its_golden_trajectory() {
    let files = scenario_files(Path::new(SCENARIO_DIR)).expect("the scenario directory lists");
    assert!(files.len() >= 4, "scenarios/ lists only {files:?}");
    let (files, skipped) = with_their_urdf(files);
    let jobs = golden_jobs(&files, Path::new(GOLDEN_DIR)).expect("every scenario loads, solves and plans");
    // A golden file no run writes is a removed law, variant or scenario: delete it on purpose.
    let mut orphans = orphan_files(&jobs, Path::new(GOLDEN_DIR)).unwrap();
    orphans.retain(|o| !skipped.iter().any(|s| o.starts_with(Path::new(GOLDEN_DIR).join(s))));
    assert!(orphans.is_empty(), "golden files that no run writes: {orphans:?}");
    let tables = golden_tables(&jobs).expect("every run starts");
    let mut failures = Vec::new();
    for (job, table) in jobs.iter().zip(&tables) {
        let rows = table.rows.len();
        let duration_rows = (job.run.duration_s / vs6d_sim::record::GOLDEN_PERIOD_S).round() as usize;
        // A run with its safety fields off is made to break its constraint, which may end it
        // early (straightened at the elbow singularity, the arm overspeeds): its golden file
        // pins that end instead.
        let may_end_early = job.run.variant.ends_with("fields_off");
        assert!(
            rows > duration_rows / 2 || may_end_early,
            "{}: {rows} rows for a {} s run",
            job.path.display(),
            job.run.duration_s
        );
        match compare_with_file(job, table).expect("the golden file parses") {
            GoldenOutcome::Matches => {}
            GoldenOutcome::Diverged(d) => failures.push(format!("{}: {d}", job.path.display())),
            GoldenOutcome::Missing => failures.push(format!(
                "{}: no golden file; write it with `cargo run --release -- golden --bless {}`",
                job.path.display(),
                job.scenario_file.display()
            )),
        }
    }
    assert!(failures.is_empty(), "runs left their golden trajectories:\n{}", failures.join("\n"));
}

/// The scenarios whose URDF is there, and the stems of those left out: an arm from the cache
/// `scripts/robots.sh VENV` fills (`target/robots`, the UR5) is absent on a fresh machine, and
/// its scenario is then skipped with a note, unless `VS6D_REQUIRE_ROBOTS=1` (.ci/run sets it
/// after filling the cache), which makes a missing URDF fail.
fn with_their_urdf(files: Vec<PathBuf>) -> (Vec<PathBuf>, Vec<String>) {
    let required = std::env::var("VS6D_REQUIRE_ROBOTS").is_ok_and(|v| v == "1");
    let (mut kept, mut skipped) = (Vec::new(), Vec::new());
    for file in files {
        let scenario = vs6d_sim::scenario::load(&file).expect("every scenario loads");
        if scenario.urdf_path.exists() || required {
            kept.push(file);
        } else {
            eprintln!(
                "golden: {} skipped: {} is missing (scripts/robots.sh VENV fetches it)",
                file.display(),
                scenario.urdf_path.display()
            );
            skipped.push(file.file_stem().unwrap().to_string_lossy().into_owned());
        }
    }
    (kept, skipped)
}

/// A change that acts only after Test 4's setpoint change at 30 s is caught: the same
/// scenario with the orientation change a second later is identical up to 30 s, and the
/// whole-run comparison names the first sample after it.
#[test]
fn a_change_after_thirty_seconds_is_caught() {
    let file = PathBuf::from("scenarios/test4_decoupling.toml");
    let mut jobs = golden_jobs(std::slice::from_ref(&file), Path::new(GOLDEN_DIR)).unwrap();
    jobs.retain(|j| j.run.law == "6dvs");
    let job = &mut jobs[0];
    let change = job.run.goals.get_mut(1).expect("Test 4 changes its setpoint");
    assert_eq!(change.from_t, 30.0);
    change.from_t = 31.0;
    let table = &golden_tables(&jobs).unwrap()[0];
    match compare_with_file(&jobs[0], table).unwrap() {
        GoldenOutcome::Diverged(d) => assert!((30.0..31.5).contains(&d.t), "first divergence {d}"),
        other => panic!("a late change went unnoticed: {other:?}"),
    }
}
