//! Mutated and random scenario text never panics the loader, the validation or the solver:
//! every failure is an error value naming the file (and, for scenario errors, the field).

use std::path::Path;

use proptest::prelude::*;
use vs6d_sim::error::Error;
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve::solve;

const BASE: &str = include_str!("../scenarios/test4_decoupling.toml");

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Insert(usize, char),
    Number(usize, String),
    DuplicateLine(usize),
    DropLine(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let any_pos = 0usize..BASE.len();
    let chars = prop::sample::select(vec![
        '[', ']', '"', '=', ',', '.', '-', '#', '\n', 'x', '0', '9', ' ', '{', '}',
    ]);
    let numbers = prop::sample::select(vec![
        "0",
        "-1",
        "1e308",
        "-0.0",
        "nan",
        "inf",
        "1e-12",
        "\"text\"",
        "[]",
        "[1, 2]",
        "true",
        "99999999999999999999",
    ]);
    prop_oneof![
        any_pos.clone().prop_map(Mutation::Delete),
        (any_pos.clone(), chars).prop_map(|(p, c)| Mutation::Insert(p, c)),
        (any_pos.clone(), numbers).prop_map(|(p, n)| Mutation::Number(p, n.to_string())),
        (0usize..60).prop_map(Mutation::DuplicateLine),
        (0usize..60).prop_map(Mutation::DropLine),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let at = |p: usize| {
        let mut p = p.min(text.len());
        while !text.is_char_boundary(p) {
            p -= 1;
        }
        p
    };
    match m {
        Mutation::Delete(p) => {
            let p = at(*p);
            let mut s = text.to_string();
            if p < s.len() {
                s.remove(p);
            }
            s
        }
        Mutation::Insert(p, c) => {
            let mut s = text.to_string();
            s.insert(at(*p), *c);
            s
        }
        Mutation::Number(p, n) => {
            // Replace the number (or word) that starts at or after p.
            let p = at(*p);
            let rest = &text[p..];
            match rest.find(|c: char| c.is_ascii_digit()) {
                Some(i) => {
                    let start = p + i;
                    let end = start
                        + text[start..]
                            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                            .unwrap_or(text.len() - start);
                    format!("{}{}{}", &text[..start], n, &text[end..])
                }
                None => text.to_string(),
            }
        }
        Mutation::DuplicateLine(i) | Mutation::DropLine(i) => {
            let mut lines: Vec<&str> = text.lines().collect();
            let i = i % lines.len().max(1);
            if matches!(m, Mutation::DuplicateLine(_)) {
                lines.insert(i, lines[i]);
            } else {
                lines.remove(i);
            }
            lines.join("\n")
        }
    }
}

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
                if let Err(e) = solve(&s) {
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
    fn mutated_scenarios_fail_cleanly(m1 in mutation(), m2 in mutation(), solve_too in prop::bool::weighted(0.02)) {
        thread_local!(static DIR: tempfile::TempDir = setup());
        let text = apply(&apply(BASE, &m1), &m2);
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
