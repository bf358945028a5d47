//! The generated pages (docs/performance.md, tests/README.md) are what their sources give, README.md stays a front door, and the Makefile's paper list is the code's.
//!
//! docs/performance.md is docs/templates/performance.md filled from the newest record in
//! docs/bench/ (`scripts/bench/record.sh` writes one); tests/README.md has one line per test
//! file, from its opening `//!` paragraph. After a deliberate change:
//! `VS6D_BLESS_DOCS=1 cargo test --release --test docs_pages` rewrites both.

mod common;

use std::path::Path;

use common::docs::{at_path, check_file, fill, Filled};
use serde_json::Value;
use vs6d_sim::report::{README_BEGIN, README_END};
use vs6d_sim::scenario::PAPER;

const BLESS: &str = "VS6D_BLESS_DOCS";
const TEST: &str = "docs_pages";

fn repo(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn read(path: &str) -> String {
    std::fs::read_to_string(repo(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The newest bench record (file names are UTC dates, so the last in order is the newest).
fn newest_bench_record() -> (String, Value) {
    let mut names: Vec<String> = std::fs::read_dir(repo("docs/bench"))
        .expect("docs/bench/")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json"))
        .collect();
    names.sort();
    let name = names.pop().expect("a bench record in docs/bench/ (scripts/bench/record.sh writes one)");
    let path = format!("docs/bench/{name}");
    let value = serde_json::from_str(&read(&path)).unwrap_or_else(|e| panic!("{path}: {e}"));
    (path, value)
}

#[test]
fn performance_is_the_newest_bench_record() {
    let (path, record) = newest_bench_record();
    let template = read("docs/templates/performance.md");
    let filled = fill(&template, &|key| match key {
        "record" => Ok(Filled::Text(path.clone())),
        _ => at_path(&record, key).map(|v| Filled::Json(v.clone())),
    })
    .unwrap_or_else(|e| panic!("docs/templates/performance.md: {e}"));
    check_file(
        "docs/performance.md",
        &filled,
        BLESS,
        TEST,
        &format!("docs/templates/performance.md filled from {path}"),
    );
}

/// The opening `//!` paragraph of a Rust file, on one line (None if it has none).
fn opening_doc(text: &str) -> Option<String> {
    let lines: Vec<&str> = text
        .lines()
        .map_while(|l| l.strip_prefix("//!"))
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .collect();
    (!lines.is_empty()).then(|| lines.join(" "))
}

fn tests_readme() -> String {
    let mut files: Vec<String> = std::fs::read_dir(repo("tests"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".rs"))
        .collect();
    files.sort();
    let mut out = String::from(
        "# Tests\n\n\
         One line per test file, from its opening `//!` paragraph (generated; \
         `VS6D_BLESS_DOCS=1 cargo test --release --test docs_pages` rewrites this page). \
         `cargo test --release` runs them all; `cargo test --release --test NAME` runs one. \
         Shared fixtures are in `common/`, the golden trajectories in `golden/`, the report's \
         fixture in `report_fixture/`, ViSP's oracle program in `visp/` (built by \
         `scripts/visp/build.sh`).\n\n",
    );
    for f in &files {
        let doc = opening_doc(&read(&format!("tests/{f}")))
            .unwrap_or_else(|| panic!("tests/{f} has no opening //! doc line saying what it checks"));
        out.push_str(&format!("- `{f}`: {doc}\n"));
    }
    out
}

#[test]
fn tests_readme_has_one_line_per_test_file() {
    check_file("tests/README.md", &tests_readme(), BLESS, TEST, "the test files' opening //! lines");
}

/// The Makefile's `PAPER` (what `make figures` and `make report` run) is `scenario::PAPER`.
#[test]
fn the_makefiles_paper_list_is_the_codes() {
    let makefile = read("Makefile");
    let line = makefile.lines().find_map(|l| l.strip_prefix("PAPER :=")).expect("the Makefile sets PAPER :=");
    let make: Vec<&str> = line.split_whitespace().collect();
    let code: Vec<&str> = PAPER.iter().map(|p| p.stem()).collect();
    assert_eq!(make, code, "the Makefile's PAPER differs from src/scenario/paper.rs's PAPER");
}

/// Words that make a number a measurement when they follow it.
const UNITS: [&str; 14] =
    ["mm", "px", "s", "ms", "µs", "us", "%", "°", "deg", "rad", "m", "N", "runs/s", "×"];

/// Numbers with a unit in `text` (a measured-looking figure: `3.3 mm`, `5.4 s`, `2×`).
fn measured_numbers(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts = chars[i].is_ascii_digit() && (i == 0 || !chars[i - 1].is_alphanumeric());
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.' || chars[j] == ',') {
            j += 1;
        }
        let number: String = chars[i..j].iter().collect::<String>().trim_end_matches(['.', ',']).to_string();
        let rest: String = chars[j..].iter().take(8).collect();
        let rest = rest.strip_prefix(' ').unwrap_or(&rest);
        let unit = UNITS
            .iter()
            .find(|u| rest.starts_with(**u) && !rest[u.len()..].starts_with(|c: char| c.is_alphanumeric()));
        if let Some(u) = unit {
            found.push(format!("{number} {u}"));
        }
        i = j;
    }
    found
}

/// README outside its generated block, with code (fenced, indented, inline) left out.
fn readme_prose(readme: &str) -> String {
    let before = readme.split(README_BEGIN).next().unwrap_or("");
    let after = readme.split(README_END).nth(1).unwrap_or("");
    let mut prose = String::new();
    let mut fenced = false;
    for line in before.lines().chain(after.lines()) {
        if line.starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced || line.starts_with("    ") {
            continue;
        }
        let mut inline = false;
        let kept: String = line
            .split('`')
            .filter(|_| {
                inline = !inline;
                inline
            })
            .collect::<Vec<_>>()
            .join(" ");
        prose.push_str(&kept);
        prose.push('\n');
    }
    prose
}

/// A date in the text: `2026-12-17`, or a month's name before or after a number.
fn dates(text: &str) -> Vec<String> {
    const MONTHS: [&str; 12] = [
        "January",
        "February",
        "March",
        "April",
        "May",
        "June",
        "July",
        "August",
        "September",
        "October",
        "November",
        "December",
    ];
    let words: Vec<&str> =
        text.split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')').collect();
    let mut found = Vec::new();
    for (k, w) in words.iter().enumerate() {
        let b = w.as_bytes();
        let iso = b.len() >= 10
            && b[..4].iter().all(u8::is_ascii_digit)
            && b[4] == b'-'
            && b[5..7].iter().all(u8::is_ascii_digit)
            && b[7] == b'-'
            && b[8..10].iter().all(u8::is_ascii_digit);
        let year =
            b.len() == 4 && (w.starts_with("19") || w.starts_with("20")) && b.iter().all(u8::is_ascii_digit);
        let month = MONTHS.contains(w)
            && [k.checked_sub(1), Some(k + 1)]
                .iter()
                .flatten()
                .any(|&n| words.get(n).is_some_and(|x| x.starts_with(|c: char| c.is_ascii_digit())));
        if iso || year || month {
            found.push(w.to_string());
        }
    }
    found
}

/// "issue 31", "Issue #22", "issues 22": a reference to the tracker.
fn issue_references(text: &str) -> Vec<String> {
    let lower = text.to_lowercase();
    lower
        .match_indices("issue")
        .filter_map(|(i, _)| {
            let rest = lower[i + "issue".len()..].trim_start_matches('s');
            let rest = rest.trim_start_matches([' ', '#']);
            rest.starts_with(|c: char| c.is_ascii_digit())
                .then(|| lower[i..(i + 12).min(lower.len())].to_string())
        })
        .collect()
}

#[test]
fn readme_is_a_front_door() {
    let readme = read("README.md");
    let lines = readme.lines().count();
    assert!(lines <= 150, "README.md has {lines} lines; the front door keeps to 150 (depth goes to docs/)");
    assert!(
        issue_references(&readme).is_empty(),
        "README.md cites the tracker: {:?}",
        issue_references(&readme)
    );
    assert!(
        dates(&readme).is_empty(),
        "README.md has dates (history goes to CHANGELOG.md): {:?}",
        dates(&readme)
    );
    let measured = measured_numbers(&readme_prose(&readme));
    assert!(
        measured.is_empty(),
        "README.md's prose quotes measured-looking numbers {measured:?}: numbers belong in the generated \
         block or in docs/findings.md's template"
    );
    for link in ["docs/", "ARCHITECTURE.md", "CHANGELOG.md"] {
        assert!(readme.contains(link), "README.md does not point to {link}");
    }
}

/// The front-door checks catch what they are for (so a passing check means something).
#[test]
fn the_front_door_checks_catch_what_they_look_for() {
    assert_eq!(measured_numbers("moves 3.3 mm, then 2× more, in 5.4 s"), ["3.3 mm", "2 ×", "5.4 s"]);
    assert!(measured_numbers("Tests 1–4, Fig. 6, the four laws, x2 y3").is_empty());
    assert_eq!(dates("measured on 2026-12-17 (UTC)"), ["2026-12-17"]);
    assert_eq!(dates("in December 2026").len(), 2);
    assert!(dates("Table I, 4 laws, 150 lines").is_empty());
    assert_eq!(issue_references("as issue 22 said, and Issues #3").len(), 2);
    assert!(issue_references("an issue with 4 laws").is_empty());
    assert_eq!(readme_prose("a `3 mm` b\n    5 px\n```\n6 s\n```\nc"), "a   b\nc\n");
    assert_eq!(
        opening_doc("//! One line.\n//! Two.\n//!\n//! More.\nfn x() {}"),
        Some("One line. Two.".into())
    );
    assert_eq!(opening_doc("fn x() {}"), None);
}

/// The placeholders' rules: decimals, ratios, null as a dash, and an unknown key or an open
/// brace named with its line.
#[test]
fn placeholders_fill_from_the_lookup_or_name_what_is_missing() {
    let data = serde_json::json!({"a": {"x": 2.71234, "y": 2.0, "n": null, "k": 7}});
    let look = |key: &str| at_path(&data, key).map(|v| Filled::Json(v.clone()));
    assert_eq!(
        fill("x = {{a/x:2}}, k = {{a/k}}, r = {{a/x / a/y:1}}, n = {{a/n:1}}", &look).unwrap(),
        "x = 2.71, k = 7, r = 1.4, n = —"
    );
    assert!(fill("one\ntwo {{a/z:1}}", &look).unwrap_err().starts_with("line 2"));
    assert!(fill("{{a/x", &look).unwrap_err().contains("without"));
}
