//! Mutated and random scenario text never panics the loader, the validation or the solver:
//! every failure is an error value naming the file (and, for scenario errors, the field).

mod common;

use std::path::Path;

use common::mutate::{apply, mutation};
use proptest::prelude::*;
use vs6d_sim::error::Error;
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve::solve;
use vs6d_sim::sim::plan::plan;

const BASE: &str = include_str!("../scenarios/test4_decoupling.toml");
/// A tracking scenario: its `[target]` and segments get mutated too.
const TRACKING: &str = include_str!("../scenarios/exp1_teach_execute.toml");
/// A scenario with a safety field and an obstacle: `[safety]` gets mutated too.
const SAFETY: &str = include_str!("../scenarios/exp2_obstacle.toml");

fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let urdf = std::fs::canonicalize("urdf/tx90.urdf").unwrap();
    let common = std::fs::read_to_string("scenarios/common.toml")
        .unwrap()
        .replace("urdf = \"../urdf/tx90.urdf\"", &format!("urdf = {:?}", urdf.display().to_string()));
    std::fs::write(dir.path().join("common.toml"), common).unwrap();
    dir
}

fn check_one(dir: &Path, text: &str, solve_too: bool) -> Result<(), TestCaseError> {
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    match load(&path) {
        Ok(s) => {
            if solve_too {
                let planned = solve(&s).and_then(|solved| plan(&s, &solved));
                if let Err(e) = planned {
                    prop_assert!(
                        e.to_string().contains("case.toml") || e.to_string().contains("common.toml"),
                        "{e}"
                    );
                }
            }
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.contains('\n'), "one line: {msg}");
            match e {
                Error::Scenario { file, field, .. } => {
                    prop_assert!(file.ends_with("case.toml") || file.ends_with("common.toml"));
                    prop_assert!(!field.is_empty());
                }
                other => prop_assert!(other.to_string().contains("case.toml"), "{other}"),
            }
        }
    }
    Ok(())
}

/// The suite's case count, or `VS6D_FUZZ_CASES` for a longer campaign outside it.
fn cases(suite: u32) -> u32 {
    std::env::var("VS6D_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(suite)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(10_000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenarios_fail_cleanly(m1 in mutation(BASE.len()), m2 in mutation(BASE.len()), solve_too in prop::bool::weighted(0.02)) {
        thread_local!(static DIR: tempfile::TempDir = setup());
        let text = apply(&apply(BASE, &m1), &m2);
        DIR.with(|d| check_one(d.path(), &text, solve_too))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(3_000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_tracking_scenarios_fail_cleanly(m1 in mutation(TRACKING.len()), m2 in mutation(TRACKING.len()), solve_too in prop::bool::weighted(0.05)) {
        thread_local!(static DIR: tempfile::TempDir = setup());
        let text = apply(&apply(TRACKING, &m1), &m2);
        DIR.with(|d| check_one(d.path(), &text, solve_too))?;
    }

    #[test]
    fn mutated_safety_scenarios_fail_cleanly(m1 in mutation(SAFETY.len()), m2 in mutation(SAFETY.len()), solve_too in prop::bool::weighted(0.05)) {
        thread_local!(static DIR: tempfile::TempDir = setup());
        let text = apply(&apply(SAFETY, &m1), &m2);
        DIR.with(|d| check_one(d.path(), &text, solve_too))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(2_000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_text_fails_cleanly(text in "[a-z_\\[\\]=\"0-9., \\n{}#-]{0,200}") {
        thread_local!(static DIR: tempfile::TempDir = setup());
        DIR.with(|d| check_one(d.path(), &text, false))?;
    }
}
