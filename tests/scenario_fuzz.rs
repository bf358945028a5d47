//! Mutated and random scenario text never panics the loader, the validation or the solver:
//! every failure is an error value naming the file (and, for scenario errors, the field).

mod common;

use std::path::Path;

use common::mutate::{apply, mutation};
use proptest::prelude::*;
use vs6d_sim::error::Error;
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::plan;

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

/// The paths of every array of tables under `table` (`claims`, `target.segment`,
/// `safety.obstacle`), with their lengths.
fn arrays_of_tables(table: &toml_edit::Table, prefix: &[String], out: &mut Vec<(Vec<String>, usize)>) {
    for (key, item) in table.iter() {
        let path: Vec<String> = prefix.iter().cloned().chain([key.to_string()]).collect();
        match item {
            toml_edit::Item::Table(t) => arrays_of_tables(t, &path, out),
            toml_edit::Item::ArrayOfTables(a) => out.push((path, a.len())),
            _ => {}
        }
    }
}

fn table_at<'a>(doc: &'a mut toml_edit::DocumentMut, path: &[String], i: usize) -> &'a mut toml_edit::Table {
    let (last, parents) = path.split_last().unwrap();
    let mut t = doc.as_table_mut();
    for k in parents {
        t = t[k.as_str()].as_table_mut().unwrap();
    }
    t[last.as_str()].as_array_of_tables_mut().unwrap().get_mut(i).unwrap()
}

/// A value of another type than `item`'s: a number for a string, a string for anything else.
fn wrong_type(item: &toml_edit::Item) -> toml_edit::Item {
    match item.as_str() {
        Some(_) => toml_edit::value(7),
        None => toml_edit::value("not a number"),
    }
}

/// The 1-based line of `pos` in `text`.
fn line_of(text: &str, pos: usize) -> usize {
    text[..pos].matches('\n').count() + 1
}

/// Every generic mutation inside an array of tables of every landed scenario (each field of
/// each table given a value of the wrong type, and each table given an unknown key) gets an
/// error naming `name[i].field` at the mutated line.
#[test]
fn errors_inside_arrays_of_tables_name_the_index_and_the_field() {
    let dir = setup();
    let mut checked = 0;
    let mut wrong = Vec::new();
    for file in vs6d_sim::scenario::scenario_files(Path::new(vs6d_sim::scenario::SCENARIO_DIR)).unwrap() {
        let text = std::fs::read_to_string(&file).unwrap();
        let doc: toml_edit::DocumentMut = text.parse().unwrap();
        let mut arrays = Vec::new();
        arrays_of_tables(doc.as_table(), &[], &mut arrays);
        for (path, len) in arrays {
            for i in 0..len {
                let keys: Vec<String> =
                    table_at(&mut doc.clone(), &path, i).iter().map(|(k, _)| k.to_string()).collect();
                let mut cases: Vec<(String, toml_edit::DocumentMut)> = Vec::new();
                for key in keys.iter().map(String::as_str).chain(["no_such_field"]) {
                    let mut d = doc.clone();
                    let t = table_at(&mut d, &path, i);
                    let item = if key == "no_such_field" { toml_edit::value(1) } else { wrong_type(&t[key]) };
                    t.insert(key, item);
                    cases.push((key.to_string(), d));
                }
                for (key, d) in cases {
                    let expected = format!("{}[{i}].{key}", path.join("."));
                    let mutated = d.to_string();
                    // The mutated value's line, from the mutated text's own spans.
                    let im = toml_edit::ImDocument::parse(mutated.as_str()).unwrap();
                    let mut t: &dyn toml_edit::TableLike = im.as_table();
                    for k in &path[..path.len() - 1] {
                        t = t.get(k).unwrap().as_table_like().unwrap();
                    }
                    let table =
                        t.get(path.last().unwrap()).unwrap().as_array_of_tables().unwrap().get(i).unwrap();
                    let line = line_of(&mutated, table.key(&key).unwrap().span().unwrap().start);
                    let case = dir.path().join("case.toml");
                    std::fs::write(&case, &mutated).unwrap();
                    checked += 1;
                    match load(&case) {
                        Err(Error::Scenario { field, line: Some(l), .. })
                            if field == expected && l == line => {}
                        other => wrong.push(format!(
                            "{}: {expected} (line {line}): {}",
                            file.display(),
                            other.map_or_else(|e| e.to_string(), |_| "loads".into())
                        )),
                    }
                }
            }
        }
    }
    assert!(checked > 100, "{checked} mutations");
    assert!(
        wrong.is_empty(),
        "{} of {checked} mutations not named by index and field:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}
