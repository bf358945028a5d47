//! README.md's claims table and every number of docs/findings.md come from the paper batch, recomputed here.
//!
//! README's block between `<!-- report:begin -->` and `<!-- report:end -->` must equal what
//! `vs6d-sim report --format markdown` writes for the paper's scenarios (what `make report`
//! shows on a fresh clone). docs/findings.md must equal docs/templates/findings.md with its
//! `{{…}}` placeholders filled from the same runs' summary.json values (and the report's
//! claims and runs tables), so neither page can quote a number no run produced.
//!
//! After a change that moves the numbers on purpose:
//! `VS6D_BLESS_README=1 cargo test --release --test readme_report` rewrites both.

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

use common::docs::{at_path, block, check_file, fill, Filled};
use serde_json::Value;
use vs6d_sim::batch::{self, Batch};
use vs6d_sim::report::{claims_table, README_BEGIN, README_END, RUNS_BEGIN, RUNS_END};

use vs6d_sim::report::{self, Format};
use vs6d_sim::scenario::{load, PAPER};

const BLESS: &str = "VS6D_BLESS_README";
const TEST: &str = "readme_report";

/// The scenarios beyond the paper's whose runs docs/findings.md quotes as well (the test's
/// time is the paper batch's plus these).
const FINDINGS_EXTRA: [&str; 8] = [
    "test1_realistic_camera",
    "exp1_teach_execute",
    "exp2_tracking",
    "exp2_target_lost",
    "uncalibrated_start",
    "uncalibrated_camera_moved",
    "test2_online_calibration",
    "exp3_disturbance",
];

/// The runs: each scenario's summary.json (as JSON), the report's Markdown page of the
/// paper's scenarios, and the report's input of every scenario run here.
struct Runs {
    summaries: BTreeMap<String, Value>,
    page: String,
    all: report::ReportInput,
}

fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let mut summaries = BTreeMap::new();
        let stems = PAPER.iter().map(|p| p.stem()).chain(FINDINGS_EXTRA);
        for stem in stems {
            let scenario = load(Path::new(&format!("scenarios/{stem}.toml"))).unwrap();
            let planned = Batch::plan(&scenario).unwrap();
            let json = batch::run(&planned, &()).unwrap().to_json().unwrap();
            let out = dir.path().join(stem);
            std::fs::create_dir_all(&out).unwrap();
            std::fs::write(out.join("summary.json"), &json).unwrap();
            summaries.insert(stem.to_string(), serde_json::from_str(&json).unwrap());
        }
        let all = report::load(dir.path()).unwrap();
        // The page of the paper's scenarios alone, as `make report` would give it.
        let mut paper = all.clone();
        paper.scenarios.retain(|s| PAPER.iter().any(|p| p.stem() == s.stem));
        let page = report::render(
            &report::build(&paper, &paper.results_dir.canonicalize().unwrap()),
            Format::Markdown,
        );
        Runs { summaries, page, all }
    })
}

fn page_block<'a>(page: &'a str, begin: &str, end: &str) -> &'a str {
    block(page, begin, end).unwrap_or_else(|| panic!("the report has no {begin} … {end} block")).1
}

#[test]
fn readme_holds_the_reports_claims_table_of_the_paper_tests() {
    let expected = page_block(&runs().page, README_BEGIN, README_END);
    let readme = std::fs::read_to_string("README.md").unwrap();
    let Some((start, found)) = block(&readme, README_BEGIN, README_END) else {
        panic!("README.md has no {README_BEGIN} … {README_END} block; the report's is:\n{expected}");
    };
    let rewritten = format!("{}{expected}{}", &readme[..start], &readme[start + found.len()..]);
    check_file("README.md", &rewritten, BLESS, TEST, "the report's claims block of the paper batch");
}

/// A key of docs/templates/findings.md: `report:claims` and `report:runs` are the report's
/// two tables of the paper's scenarios; `scenario/law/variant/metric` a run's summary.json
/// value; `scenario/claims/N/verdict` claim N's verdict in words; `scenario/claims-table` the
/// report's claims table of that scenario; `scenario/…` any other path into its summary.json.
fn lookup(runs: &Runs, key: &str) -> Result<Filled, String> {
    match key {
        "report:claims" => return Ok(Filled::Text(page_block(&runs.page, README_BEGIN, README_END).into())),
        "report:runs" => return Ok(Filled::Text(page_block(&runs.page, RUNS_BEGIN, RUNS_END).into())),
        _ => {}
    }
    let (stem, rest) = key.split_once('/').ok_or("a key is scenario/…")?;
    let summary = runs.summaries.get(stem).ok_or_else(|| {
        format!("{stem} is not among the runs (the paper's scenarios and FINDINGS_EXTRA in tests/{TEST}.rs)")
    })?;
    let parts: Vec<&str> = rest.split('/').collect();
    match parts.as_slice() {
        ["claims-table"] => {
            let s = runs
                .all
                .scenarios
                .iter()
                .find(|s| s.stem == stem)
                .expect("every run scenario is in the input");
            Ok(Filled::Text(
                vs6d_sim::report::markdown_table(&claims_table(std::slice::from_ref(s))).trim_end().into(),
            ))
        }
        ["claims", n, "verdict"] => {
            let claim = at_path(summary, &format!("claims/{n}"))?;
            Ok(Filled::Text(
                match claim["reproduced"].as_bool() {
                    Some(true) => "reproduced",
                    Some(false) => "not reproduced",
                    None => "not evaluated",
                }
                .into(),
            ))
        }
        [law, variant, metric] if !law.chars().all(|c| c.is_ascii_digit()) && *law != "claims" => {
            let run = summary["runs"]
                .as_array()
                .and_then(|rs| rs.iter().find(|r| r["law"] == *law && r["variant"] == *variant))
                .ok_or_else(|| format!("{stem} has no run {law}/{variant}"))?;
            Ok(Filled::Json(at_path(run, metric)?.clone()))
        }
        _ => Ok(Filled::Json(at_path(summary, rest)?.clone())),
    }
}

#[test]
fn findings_quote_only_what_the_runs_give() {
    let template = std::fs::read_to_string("docs/templates/findings.md").unwrap();
    let runs = runs();
    let filled = fill(&template, &|key| lookup(runs, key))
        .unwrap_or_else(|e| panic!("docs/templates/findings.md: {e}"));
    check_file(
        "docs/findings.md",
        &filled,
        BLESS,
        TEST,
        "docs/templates/findings.md filled from the paper batch's summaries",
    );
}

/// The lookup's keys fail loudly: a run, a metric or a scenario that is not there is an error
/// naming it, not an empty cell.
#[test]
fn a_key_no_run_has_is_an_error() {
    let runs = runs();
    let err = |t: &str| fill(t, &|key| lookup(runs, key)).unwrap_err();
    assert!(err("a\n{{test4_decoupling/ibvs/literal/final_error_px:2}}").contains("line 2"));
    assert!(err("{{test4_decoupling/6dvs/nominal/no_such_metric}}").contains("no_such_metric"));
    assert!(err("{{exp2_obstacle/6dvs/nominal/final_error_px}}").contains("FINDINGS_EXTRA"));
    let ok = fill("{{test4_decoupling/6dvs/nominal/status}}", &|key| lookup(runs, key)).unwrap();
    assert!(["converged", "not_converged", "local_minimum", "diverged"].contains(&ok.as_str()), "{ok}");
}
