//! Mutated sweep files never panic the sweep loader: every failure is an error value naming
//! the file (and, for a field it rejects, the field), on one line.

mod common;

use common::mutate::{apply, mutation};
use proptest::prelude::*;
use vs6d_sim::error::Error;
use vs6d_sim::sweep::load_sweep;

const BASE: &str = include_str!("../scenarios/sweeps/smoke.toml");

fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::canonicalize("scenarios/test1_large_motion.toml").unwrap();
    std::fs::write(dir.path().join("base_path"), base.display().to_string()).unwrap();
    dir
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_sweep_files_fail_cleanly(m1 in mutation(BASE.len()), m2 in mutation(BASE.len())) {
        thread_local!(static DIR: tempfile::TempDir = setup());
        DIR.with(|d| -> Result<(), TestCaseError> {
            let base = std::fs::read_to_string(d.path().join("base_path")).unwrap();
            let text = apply(&apply(BASE, &m1), &m2).replace("../test1_large_motion.toml", &base);
            let path = d.path().join("case.toml");
            std::fs::write(&path, &text).unwrap();
            if let Err(e) = load_sweep(&path) {
                let msg = e.to_string();
                prop_assert!(!msg.contains('\n'), "one line: {msg}");
                prop_assert!(msg.contains("case.toml"), "{msg}");
                if let Error::Scenario { field, .. } = e {
                    prop_assert!(!field.is_empty());
                }
            }
            Ok(())
        })?;
    }
}

/// A value of another type than `item`'s: a number for a string, a string for anything else.
fn wrong_type(item: &toml_edit::Item) -> toml_edit::Item {
    match item.as_str() {
        Some(_) => toml_edit::value(7),
        None => toml_edit::value("not a number"),
    }
}

/// The top-level table `name`, or the document's root for None.
fn table_mut<'a>(d: &'a mut toml_edit::DocumentMut, name: Option<&str>) -> &'a mut toml_edit::Table {
    match name {
        None => d.as_table_mut(),
        Some(t) => d[t].as_table_mut().unwrap(),
    }
}

/// Every generic mutation of every landed sweep file (each field of each table given a
/// value of the wrong type, each table given an unknown key) gets an error naming the
/// field's full path (`poses.tilt_deg`, `vary.noise_px`) at its line.
#[test]
fn errors_name_the_full_path_of_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let scenarios = std::fs::canonicalize("scenarios").unwrap();
    let mut checked = 0;
    let mut wrong = Vec::new();
    for entry in std::fs::read_dir("scenarios/sweeps").unwrap() {
        let file = entry.unwrap().path();
        let text =
            std::fs::read_to_string(&file).unwrap().replace("\"../", &format!("\"{}/", scenarios.display()));
        let mut doc: toml_edit::DocumentMut = text.parse().unwrap();
        let tables: Vec<Option<String>> = std::iter::once(None)
            .chain(doc.iter().filter(|(_, i)| i.is_table()).map(|(k, _)| Some(k.to_string())))
            .collect();
        for table in tables {
            let name = table.as_deref();
            let keys: Vec<String> = table_mut(&mut doc, name)
                .iter()
                .filter(|(_, i)| !i.is_table())
                .map(|(k, _)| k.to_string())
                .collect();
            for key in keys.iter().map(String::as_str).chain(["no_such_field"]) {
                let mut d = doc.clone();
                let t = table_mut(&mut d, name);
                let item = if key == "no_such_field" { toml_edit::value(1) } else { wrong_type(&t[key]) };
                t.insert(key, item);
                let expected = name.map_or(key.to_string(), |t| format!("{t}.{key}"));
                let mutated = d.to_string();
                let im = toml_edit::ImDocument::parse(mutated.as_str()).unwrap();
                let parent = match name {
                    None => im.as_table(),
                    Some(t) => im[t].as_table().unwrap(),
                };
                let pos = parent.key(key).unwrap().span().unwrap().start;
                let line = mutated[..pos].matches('\n').count() + 1;
                let case = tmp.path().join("case.toml");
                std::fs::write(&case, &mutated).unwrap();
                checked += 1;
                match load_sweep(&case) {
                    Err(Error::Scenario { field, line: Some(l), .. }) if field == expected && l == line => {}
                    other => wrong.push(format!(
                        "{}: {expected} (line {line}): {}",
                        file.display(),
                        other.map_or_else(|e| e.to_string(), |_| "loads".into())
                    )),
                }
            }
        }
    }
    assert!(checked > 30, "{checked} mutations");
    assert!(
        wrong.is_empty(),
        "{} of {checked} mutations not named by their path:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}
