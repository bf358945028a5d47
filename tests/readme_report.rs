//! README.md's table of claims and results is the report's: the block between
//! `<!-- report:begin -->` and `<!-- report:end -->` must equal what `vs6d-sim report
//! --format markdown` writes for the paper's scenarios (what `make report` shows on a
//! fresh clone), recomputed here, so README cannot drift from what the program computes.
//!
//! After a change that moves the numbers on purpose:
//! `VS6D_BLESS_README=1 cargo test --release --test readme_report` rewrites the block.

use std::path::Path;

use vs6d_sim::batch::{self, Batch};
use vs6d_sim::report::document::{README_BEGIN, README_END};
use vs6d_sim::report::{self, Format};
use vs6d_sim::scenario::load;

/// The paper's tests, as the Makefile's PAPER lists them (Test 3 twice: Table I's start, and
/// the start near a found IBVS minimum).
const PAPER: [&str; 5] = [
    "test1_large_motion",
    "test2_calibration_error",
    "test3_local_minima",
    "test3_found_local_minimum",
    "test4_decoupling",
];

/// The text from `README_BEGIN` to `README_END` (both included), and where it starts.
fn block(text: &str) -> Option<(usize, &str)> {
    let start = text.find(README_BEGIN)?;
    let end = text[start..].find(README_END)? + start + README_END.len();
    Some((start, &text[start..end]))
}

#[test]
fn readme_holds_the_reports_claims_and_results_of_the_paper_tests() {
    let dir = tempfile::tempdir().unwrap();
    for stem in PAPER {
        let scenario = load(Path::new(&format!("scenarios/{stem}.toml"))).unwrap();
        let planned = Batch::plan(&scenario).unwrap();
        let summary = batch::run(&planned, &()).unwrap();
        let out = dir.path().join(stem);
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("summary.json"), summary.to_json().unwrap()).unwrap();
    }
    let input = report::load(dir.path()).unwrap();
    let page =
        report::render(&report::build(&input, &input.results_dir.canonicalize().unwrap()), Format::Markdown);
    let (_, expected) = block(&page).expect("the report has the README block");

    let readme = std::fs::read_to_string("README.md").unwrap();
    let Some((start, found)) = block(&readme) else {
        panic!("README.md has no {README_BEGIN} … {README_END} block; the report's is:\n{expected}");
    };
    if found != expected && std::env::var("VS6D_BLESS_README").is_ok_and(|v| v == "1") {
        let rewritten = format!("{}{expected}{}", &readme[..start], &readme[start + found.len()..]);
        std::fs::write("README.md", rewritten).unwrap();
        eprintln!("README.md: the report block was rewritten");
        return;
    }
    if found != expected {
        let first = found.lines().zip(expected.lines()).position(|(a, b)| a != b);
        let at = first.unwrap_or(found.lines().count().min(expected.lines().count()));
        panic!(
            "README.md's report block differs from the report's at its line {} (README: {:?}, report: {:?}); \
             rewrite it with VS6D_BLESS_README=1 cargo test --release --test readme_report",
            at + 1,
            found.lines().nth(at),
            expected.lines().nth(at)
        );
    }
}
