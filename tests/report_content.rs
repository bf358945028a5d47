//! `vs6d-sim report` at the process boundary: what the page says follows the summaries (a
//! claim changed shows changed), every scenario and run field appears, and bad input is one
//! line or a visible mark.

mod common;
mod report_fixture;

use std::path::Path;

use common::{run_summary, vs6d};
use report_fixture::{claims_in, write_results, LEFT_OUT};

fn report(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["report", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    vs6d(&args)
}

fn markdown(dir: &Path) -> String {
    let o = report(dir, &["--format", "markdown", "--out", "-"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// The claims table's row of the claim whose text is `text` (the claims table comes after the
/// verdict matrix, whose rows may hold the same text).
fn claim_row<'a>(md: &'a str, text: &str) -> &'a str {
    let claims = &md[md.find("## Claims and results at a glance").expect("the claims section")..];
    claims.lines().find(|l| l.starts_with("| ") && l.contains(&format!("| {text} |"))).unwrap_or_else(|| {
        panic!("no claim row for {text:?} in\n{md}");
    })
}

#[test]
fn a_claim_changed_in_a_summary_shows_changed_in_the_report() {
    let dir = tempfile::tempdir().unwrap();
    write_results(dir.path());
    let before = markdown(dir.path());
    let row = claim_row(&before, "6DVS converges");
    assert!(row.contains("| reproduced |") && row.contains("6dvs/nominal: status = converged"), "{row}");

    let path = dir.path().join("test1_large_motion/summary.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    v["claims"][1]["reproduced"] = false.into();
    v["claims"][1]["evidence"] = "6dvs/nominal: status = diverged (= converged, fails)".into();
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    let after = markdown(dir.path());
    let row = claim_row(&after, "6DVS converges");
    assert!(
        row.contains("| not reproduced |") && row.contains("status = diverged (= converged, fails)"),
        "{row}"
    );
    // Only that claim changed: the counts line, its cell in the verdict matrix and its row
    // (the page's own date aside).
    let changed: Vec<(&str, &str)> =
        before.lines().zip(after.lines()).filter(|(a, b)| a != b && !a.starts_with("This page:")).collect();
    assert_eq!(changed.len(), 3, "{changed:#?}");
    assert!(
        changed[0].1.contains("5 claims (2 reproduced, 2 not reproduced, 1 not evaluated)"),
        "{changed:#?}"
    );
    assert_eq!(changed[1].0, "| test1_large_motion | ‹law› converges | · | ✓ | ? |", "{changed:#?}");
    assert_eq!(changed[1].1, "| test1_large_motion | ‹law› converges | · | ✗ | ? |", "{changed:#?}");

    // The HTML page marks the row by its verdict.
    let out = dir.path().join("page.html");
    let o = report(dir.path(), &["--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(&out).unwrap();
    let row = html.lines().find(|l| l.contains("<td>6DVS converges</td>")).unwrap();
    assert!(row.starts_with("<tr class=\"claim not-reproduced\">"), "{row}");
}

#[test]
fn every_scenario_claim_and_run_field_appears() {
    let dir = tempfile::tempdir().unwrap();
    write_results(dir.path());
    let md = markdown(dir.path());
    let claims = claims_in(dir.path());
    assert_eq!(claims.len(), 5);
    for (stem, text, reproduced) in &claims {
        let row = claim_row(&md, text);
        assert!(row.starts_with(&format!("| {stem} |")), "{row}");
        let verdict = match reproduced.as_bool() {
            Some(true) => "| reproduced |",
            Some(false) => "| not reproduced |",
            None => "| not evaluated |",
        };
        assert!(row.contains(verdict), "{row}");
    }
    for section in [
        "## test1_large_motion (Fig. 3)",
        "## exp1_teach_execute (Fig. 8)",
        "## uncalibrated_rig",
        "## Sweeps",
        "### Sweep smoke",
        "## Provenance",
    ] {
        assert!(md.lines().any(|l| l == section), "no {section:?} in\n{md}");
    }
    // Fields added by other work show when some run has them; a null is a dash.
    for header in [
        "tracking RMS (px)",
        "tracking RMS (mm)",
        "tracking max (mm)",
        "constraints",
        "extrinsic error (deg)",
        "extrinsic error (mm)",
        "brand_new_metric_m",
    ] {
        assert!(md.contains(&format!("| {header} |")), "no column {header:?}");
    }
    assert!(!md.contains("| tracking RMS (deg) |"), "a column with no value anywhere is left out");
    assert!(md.contains("table (active_s: 1.500; min_distance_m: 0.050; violations: 0)"), "{md}");
    let ibvs = md
        .lines()
        .find(|l| l.starts_with("| ibvs | not_converged |") && l.contains("ibvs not_converged"))
        .unwrap();
    assert!(ibvs.contains("| — |"), "{ibvs}");
    // Figures: relative links, the paper's caption, the left-out panel marked, Fig. 8 by prefix.
    assert!(
        md.contains("![Fig. 3 (1) 3D marker trajectories, all laws](figures/fig3_1_cartesian_3d.png)"),
        "{md}"
    );
    assert!(md.contains(&format!("**missing: {LEFT_OUT}**")), "{md}");
    assert!(md.contains("(figures/fig8_1_visual_position.png)"), "{md}");
    assert!(
        md.contains("![Sweep smoke: success by scale](sweeps/smoke/figures/success_by_scale.png)"),
        "{md}"
    );
    assert!(
        md.contains("| 6dvs | 8 | 0.875 | [0.530, 0.980] | 7 | 1 | 0 | 0 | 14.500 | 16.000 | 12.000 | — |"),
        "{md}"
    );
    assert!(md.contains("git revision feedc0de; sweep file hash (fnv1a) 0123456789abcdef"), "{md}");
    // The sweep's coverage: a row per axis class, a column per 10° bin.
    assert!(md.contains("| axis class | 0–10° | 10–20° |") && md.contains("| 170–180° |"), "{md}");
    assert!(md.contains("| marker_normal | 3 | 0 | 0 |") && md.contains("| 0 | 5 |"), "{md}");
    // Summaries without provenance say so.
    assert!(md.contains("not recorded"), "{md}");
}

#[test]
fn markdown_links_are_relative_to_where_the_page_is_written() {
    let dir = tempfile::tempdir().unwrap();
    write_results(dir.path());
    let out = dir.path().join("supplement/report.md");
    let o = report(dir.path(), &["--format", "markdown", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(&out).unwrap();
    assert!(md.contains("(../figures/fig3_1_cartesian_3d.png)"), "{md}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("3 scenarios, 5 claims, 1 sweeps") && stdout.contains("1 figures missing"),
        "{stdout}"
    );
}

#[test]
fn a_missing_figure_is_a_visible_mark_in_the_html() {
    let dir = tempfile::tempdir().unwrap();
    write_results(dir.path());
    std::fs::write(dir.path().join("figures/fig3_2_image_ibvs.png"), "not a png").unwrap();
    let o = report(dir.path(), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert!(html.contains(&format!("<div class=\"missing\">missing: {LEFT_OUT}</div>")));
    assert!(html.contains("<div class=\"missing\">missing: fig3_2_image_ibvs.png (not a PNG file)</div>"));
    assert!(String::from_utf8_lossy(&o.stderr).contains("2 figure panels are missing"));
    // One panel less, and the headline figure (Fig. 3 (1)) once more.
    assert_eq!(html.matches("<img src=\"data:image/png;base64,").count(), report_fixture::DRAWN - 1 + 1);
}

#[test]
fn the_page_opens_on_the_verdict_matrix_and_the_headline_figure() {
    let dir = tempfile::tempdir().unwrap();
    write_results(dir.path());
    let o = report(dir.path(), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    let at = |what: &str| html.find(what).unwrap_or_else(|| panic!("no {what:?} in the page"));
    // Title, the counts, the matrix and the headline; then the contents and the long tables.
    let order = [
        "<h1 id=\"top\">",
        "<div class=\"first-screen\">",
        "<table class=\"verdicts\">",
        "<figure class=\"headline\">",
        "<nav>",
        "<table class=\"claims\">",
        "<table class=\"runs\">",
        "<table class=\"provenance\">",
    ];
    let places: Vec<usize> = order.iter().map(|w| at(w)).collect();
    assert!(
        places.windows(2).all(|w| w[0] < w[1]),
        "out of order: {:?}",
        order.iter().zip(&places).collect::<Vec<_>>()
    );
    assert!(html[at("<figure class=\"headline\">")..]
        .starts_with("<figure class=\"headline\"><img src=\"data:image/png;base64,"));
    assert!(html.contains("<figcaption>Headline: Fig. 3 (1) 3D marker trajectories, all laws — fig3_1_cartesian_3d.png</figcaption>"));
    // A row per claim (6DVS's and IBVS's "converges" share one, the law's name taken out),
    // under a line per scenario in the paper's figure order; a coloured cell per verdict with
    // the claim and its evidence in the tooltip; every claim in one cell.
    let matrix = &html[at("<table class=\"verdicts\">")..at("<nav>")];
    assert_eq!(matrix.matches("<tr class=\"verdict-row\">").count(), 4, "{matrix}");
    assert!(
        matrix.contains("<th>claim</th><th class=\"law\">all laws</th><th class=\"law\">6DVS</th><th class=\"law\">IBVS</th>"),
        "{matrix}"
    );
    assert!(
        matrix.contains(
            "<td class=\"claim\">‹law› converges</td><td class=\"v na\">·</td>\
             <td class=\"v reproduced\" title=\"6DVS converges: 6dvs/nominal: status = converged\">✓</td>\
             <td class=\"v not-evaluated\" title=\"IBVS converges: no run of ibvs/literal was made\">?</td>"
        ),
        "{matrix}"
    );
    assert!(
        matrix.contains("<td class=\"v not-reproduced\" title=\"All four laws converge on Test 1: "),
        "{matrix}"
    );
    let cells = ["v reproduced", "v not-reproduced", "v not-evaluated"]
        .map(|c| matrix.matches(&format!("<td class=\"{c}\"")).count());
    assert_eq!(cells, [3, 1, 1], "{matrix}");
    let scenarios: Vec<&str> = matrix
        .split("<tr class=\"scenario-row\"><th colspan=\"4\"><a href=\"#scenario-")
        .skip(1)
        .map(|r| &r[..r.find('"').unwrap()])
        .collect();
    assert_eq!(scenarios, ["test1_large_motion", "exp1_teach_execute", "uncalibrated_rig"], "{matrix}");
    // Markdown: the same matrix and headline, before the README's block.
    let md = markdown(dir.path());
    let matrix_at = md.find("| scenario | claim | all laws | 6DVS | IBVS |").expect("the matrix in markdown");
    assert!(md[matrix_at..].contains("| test1_large_motion | ‹law› converges | · | ✓ | ? |"), "{md}");
    assert!(matrix_at < md.find("![Headline: Fig. 3 (1)").unwrap());
    assert!(md.find("![Headline: Fig. 3 (1)").unwrap() < md.find("<!-- report:begin -->").unwrap());
}

fn one_line_error(o: &std::process::Output) -> String {
    assert!(!o.status.success());
    let err = String::from_utf8(o.stderr.clone()).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    err
}

#[test]
fn a_results_directory_without_summaries_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("figures")).unwrap();
    let err = one_line_error(&report(dir.path(), &[]));
    assert!(err.contains("no summary.json"), "{err}");
    assert!(!dir.path().join("report.html").exists());
    let err = one_line_error(&report(&dir.path().join("nowhere"), &[]));
    assert!(err.contains("not a directory"), "{err}");
}

#[test]
fn a_summary_of_an_older_format_is_a_one_line_error_naming_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    write_results(dir.path());
    let path = dir.path().join("exp1_teach_execute/summary.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    v["runs"][1].as_object_mut().unwrap().remove("status");
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    let err = one_line_error(&report(dir.path(), &[]));
    assert!(err.contains("exp1_teach_execute/summary.json: runs[1].status: missing"), "{err}");
    // A summary from before claims had a criterion still reads, with the gap shown.
    v["runs"][1]["status"] = "converged".into();
    v["claims"][0].as_object_mut().unwrap().remove("criterion");
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    let md = markdown(dir.path());
    assert!(claim_row(&md, "6DVS tracks the taught path within 5 mm").contains("— (not recorded)"), "{md}");
}

#[test]
fn run_records_provenance_and_the_report_shows_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("test1_large_motion");
    let scenario = "scenarios/test1_large_motion.toml";
    let (_, v) = run_summary(&[scenario, "--duration", "1", "--laws", "6dvs", "--no-mcap", "-j", "1"], &out);
    let p = &v["provenance"];
    assert_eq!(p["crate_version"], env!("CARGO_PKG_VERSION"));
    let revision = p["git_revision"].as_str().unwrap();
    assert!(
        revision == "unknown" || (revision.len() == 40 && revision.chars().all(|c| c.is_ascii_hexdigit())),
        "{p}"
    );
    assert!(p["git_dirty"].is_boolean() || p["git_dirty"].is_null(), "{p}");
    let files = p["scenario_files"].as_array().unwrap();
    assert_eq!(files[0]["path"], scenario);
    let text = std::fs::read(scenario).unwrap();
    assert_eq!(files[0]["fnv1a"], vs6d_sim::provenance::fnv1a_hex(&text));
    assert!(files.iter().any(|f| f["path"].as_str().unwrap().ends_with("common.toml")), "the include: {p}");
    let args: Vec<&str> = p["command_line"].as_array().unwrap().iter().map(|a| a.as_str().unwrap()).collect();
    assert_eq!(&args[1..3], ["run", scenario]);
    assert!(p["date_utc"].as_str().unwrap().ends_with('Z') && p["cores"].as_u64().unwrap() >= 1, "{p}");
    assert_eq!(p["threads"], 1);
    // Claims carry their criterion.
    assert!(v["claims"].as_array().unwrap().iter().all(|c| c["criterion"].is_string()), "{v}");

    let md = markdown(dir.path());
    let row = md
        .lines()
        .find(|l| l.starts_with("| test1_large_motion | 0.1.0 |"))
        .unwrap_or_else(|| panic!("{md}"));
    assert!(row.contains(revision) && row.contains(&format!("{scenario} (fnv1a ")), "{row}");
    assert!(row.contains(&format!("run {scenario} --duration 1")), "{row}");
}
