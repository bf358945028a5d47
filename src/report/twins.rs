//! An arm scenario's runs beside its kinematic twin's (`kinematic_twin`: the same task on a
//! free-flying camera that moves exactly as the law commands): per law, the status, the time
//! to converge, the moving frame's path and its peak speed and rate, and, in words, what the
//! torque-level loop changed, computed from those numbers.

use serde_json::Value;

use super::document::{run_name, Block, Table, TableRow};
use super::input::{ReportInput, RunRow, ScenarioResult};
use super::values::{cell, NONE};

/// The run fields compared, with their headers' names.
const COMPARED: [(&str, &str); 4] = [
    ("convergence_time_s", "t_conv (s)"),
    ("path_length_m", "path (m)"),
    ("peak_speed_m_s", "peak speed (m/s)"),
    ("peak_rate_deg_s", "peak rate (deg/s)"),
];

fn number(run: &RunRow, field: &str) -> Option<f64> {
    run.fields.get(field).and_then(Value::as_f64)
}

/// The twin's run of the same law and variant.
fn twin_run<'a>(twin: &'a ScenarioResult, run: &RunRow) -> Option<&'a RunRow> {
    twin.runs.iter().find(|r| r.law == run.law && r.variant == run.variant)
}

/// Every pair of runs: the arm's and its twin's.
fn pairs<'a>(arm: &'a ScenarioResult, twin: &'a ScenarioResult) -> Vec<(&'a RunRow, &'a RunRow)> {
    arm.runs.iter().filter_map(|r| twin_run(twin, r).map(|t| (r, t))).collect()
}

/// The comparison table: one row per law run by both.
pub fn twin_table(arm: &ScenarioResult, twin: &ScenarioResult) -> Table {
    let mut headers = vec!["run".to_string(), "status (arm)".into(), "status (free-flying)".into()];
    for (_, name) in COMPARED {
        headers.push(format!("{name} arm"));
        headers.push(format!("{name} free-flying"));
    }
    let rows = pairs(arm, twin)
        .into_iter()
        .map(|(a, t)| {
            let mut cells = vec![run_name(&a.fields), a.status.clone(), t.status.clone()];
            for (field, _) in COMPARED {
                for r in [a, t] {
                    cells.push(r.fields.get(field).map_or(NONE.to_string(), |v| cell(v, 3)));
                }
            }
            TableRow { class: "run".into(), cells }
        })
        .collect();
    Table { class: "twin", headers, rows }
}

/// The smallest and largest of `values` (None when empty).
fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, x| match acc {
        None => Some((x, x)),
        Some((lo, hi)) => Some((lo.min(x), hi.max(x))),
    })
}

/// What the numbers say, in words: how the statuses agree, and the ranges over the laws of
/// the arm's time, path and peak speed against the free-flying camera's.
pub fn twin_findings(arm: &ScenarioResult, twin: &ScenarioResult) -> String {
    let pairs = pairs(arm, twin);
    if pairs.is_empty() {
        return format!("{} and {} have no law in common.", arm.scenario, twin.scenario);
    }
    let same = pairs.iter().filter(|(a, t)| a.status == t.status).count();
    let mut text = format!(
        "{same} of {} laws end with the same status at the torque level as on the free-flying camera.",
        pairs.len()
    );
    let ratio = |field: &str| {
        range(
            pairs
                .iter()
                .filter_map(|(a, t)| Some(number(a, field)? / number(t, field)?))
                .filter(|x| x.is_finite()),
        )
    };
    let delay = range(
        pairs
            .iter()
            .filter_map(|(a, t)| Some(number(a, "convergence_time_s")? - number(t, "convergence_time_s")?)),
    );
    if let Some((lo, hi)) = delay {
        text += &format!(
            " Where both converge, the arm takes {lo:+.2} to {hi:+.2} s longer to converge (the pixel criterion)."
        );
    }
    if let Some((lo, hi)) = ratio("path_length_m") {
        text += &format!(
            " The moving frame's path is {:.1} % to {:.1} % of the free-flying one's length.",
            lo * 100.0,
            hi * 100.0
        );
    }
    if let Some((lo, hi)) = ratio("peak_speed_m_s") {
        text += &format!(" Its peak linear speed is {lo:.2}× to {hi:.2}× the free-flying one's");
        if let Some((lo, hi)) = ratio("peak_rate_deg_s") {
            text += &format!(", its peak angular rate {lo:.2}× to {hi:.2}×");
        }
        text += ".";
    }
    text
}

/// The section of every arm scenario that names a kinematic twin: its table and findings, or
/// a line saying the twin's results are not in the directory. Nothing when none names one.
pub fn twin_sections(input: &ReportInput) -> Vec<Block> {
    let mut blocks = Vec::new();
    for arm in input.scenarios.iter() {
        let Some(name) = &arm.kinematic_twin else { continue };
        blocks.push(Block::Heading {
            level: 2,
            text: format!("Torque level and free-flying: {} and {name}", arm.scenario),
            id: format!("twin-{}", arm.stem),
        });
        match input.scenarios.iter().find(|s| &s.scenario == name) {
            Some(twin) => {
                blocks.push(Block::Paragraph(format!(
                    "The same task run by the torque-driven arm ({}) and by a free-flying camera that \
                     moves exactly as the law commands ({name}), law by law. The moving frame is the one \
                     the rig sees the marker from (eye-in-hand: the left camera). {}",
                    arm.scenario,
                    twin_findings(arm, twin)
                )));
                blocks.push(Block::Table(twin_table(arm, twin)));
            }
            None => blocks.push(Block::Paragraph(format!(
                "Its kinematic twin {name} has no summary in the results directory: `vs6d-sim run` on {}'s \
                 file runs both.",
                arm.scenario
            ))),
        }
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::input::parse_summary;
    use std::path::Path;

    fn result(name: &str, runs: &str, twin: Option<&str>) -> ScenarioResult {
        let twin = twin.map_or(String::new(), |t| format!(r#""kinematic_twin": "{t}","#));
        let text = format!(r#"{{"scenario": "{name}", {twin} "runs": [{runs}], "claims": []}}"#);
        parse_summary(Path::new("summary.json"), name, &text).unwrap()
    }

    fn run(law: &str, status: &str, t: f64, path: f64, speed: f64) -> String {
        format!(
            r#"{{"law": "{law}", "variant": "nominal", "status": "{status}", "convergence_time_s": {t},
               "path_length_m": {path}, "peak_speed_m_s": {speed}, "peak_rate_deg_s": 10.0}}"#
        )
    }

    #[test]
    fn the_twins_are_paired_law_by_law_and_their_differences_said() {
        let arm_runs =
            [run("6dvs", "converged", 15.25, 0.44, 0.12), run("ibvs", "converged", 14.75, 0.45, 0.15)];
        let arm = result("arm", &arm_runs.join(","), Some("free"));
        let twin_runs = [
            run("ibvs", "converged", 14.25, 0.45, 0.30),
            run("6dvs", "not_converged", 14.25, 0.40, 0.20),
            run("pbvs", "converged", 1.0, 1.0, 1.0),
        ];
        let twin = result("free", &twin_runs.join(","), None);
        assert_eq!(arm.kinematic_twin.as_deref(), Some("free"));
        let table = twin_table(&arm, &twin);
        let names: Vec<&str> = table.rows.iter().map(|r| r.cells[0].as_str()).collect();
        assert_eq!(names, ["6dvs", "ibvs"], "the arm's laws, each with the twin's run of the same law");
        assert_eq!(table.rows[0].cells[1..5], ["converged", "not_converged", "15.250", "14.250"]);
        let text = twin_findings(&arm, &twin);
        assert!(text.starts_with("1 of 2 laws end with the same status"), "{text}");
        assert!(text.contains("+0.50 to +1.00 s longer"), "{text}");
        assert!(text.contains("100.0 % to 110.0 %"), "{text}");
        assert!(text.contains("0.50× to 0.60×"), "{text}");
        let input = ReportInput { scenarios: vec![arm.clone()], ..ReportInput::default() };
        let blocks = twin_sections(&input);
        assert!(matches!(&blocks[1], Block::Paragraph(p) if p.contains("has no summary")), "{blocks:?}");
    }
}
