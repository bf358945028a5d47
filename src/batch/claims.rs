//! The paper's findings, evaluated against the runs' metrics: a scenario's `[[claims]]`
//! judged over the summary lines of the runs a batch made.

use serde::Serialize;

use super::metric_values::{metric_value, MetricValue};
use super::run_summary::RunSummary;
use crate::laws::registry::is_beyond_paper;
use crate::scenario::{ClaimSpec, RelativeSpec};
use crate::sim::RunId;

/// A claim's verdict, as `summary.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimVerdict {
    /// The finding.
    pub text: String,
    /// The law it concerns.
    pub law: String,
    /// The variant it concerns (None: every variant of the law).
    pub variant: Option<String>,
    /// What every run it concerns must satisfy, e.g. `status = converged` or
    /// `path_shift_mm < 1.5 × ibvs/consistent`.
    pub criterion: String,
    /// Whether every run it concerns satisfies it; None (`null`) when it was not evaluated
    /// because some of the runs it needs were not made (`run --laws`).
    pub reproduced: Option<bool>,
    /// The numbers behind the verdict, or the runs it lacks.
    pub evidence: String,
    /// The claim asks a law beyond the paper (e.g. g6dvs) what the paper claims of another:
    /// a finding of this project, not a reproduction.
    pub beyond_paper: bool,
}

fn show(v: &MetricValue) -> String {
    match v {
        MetricValue::Text(t) => t.clone(),
        MetricValue::Number(Some(x)) => format!("{x:.3}"),
        MetricValue::Number(None) => "none".into(),
    }
}

/// The run a relative criterion compares with, and whether the claim wants the metric above
/// (true) or below `factor` × that run's.
fn relative(claim: &ClaimSpec) -> Option<(&RelativeSpec, bool)> {
    match (&claim.above_factor_of, &claim.below_factor_of) {
        (Some(rel), _) => Some((rel, true)),
        (None, Some(rel)) => Some((rel, false)),
        (None, None) => None,
    }
}

/// Whether `x` is above (or below) `rel.factor` × the same metric of the run `rel` names.
fn against(
    claim: &ClaimSpec,
    x: f64,
    rel: &RelativeSpec,
    above: bool,
    runs: &[RunSummary],
) -> (bool, String) {
    let other = runs
        .iter()
        .find(|o| o.law == rel.law && o.variant == rel.variant)
        .map(|o| metric_value(o, &claim.metric));
    let Some(MetricValue::Number(Some(o))) = other else {
        return (false, format!("{}/{} has no value to compare", rel.law, rel.variant));
    };
    let bound = rel.factor * o;
    let (sign, holds) = if above { (">", x > bound) } else { ("<", x < bound) };
    (holds, format!("{sign} {} × {}/{} = {bound:.3}", rel.factor, rel.law, rel.variant))
}

/// Whether a run's value `v` meets the claim's criterion, and the criterion in words.
fn judge(claim: &ClaimSpec, v: &MetricValue, runs: &[RunSummary]) -> (bool, String) {
    match (v, claim) {
        (MetricValue::Text(t), ClaimSpec { equals: Some(e), .. }) => (t == e, format!("= {e}")),
        (MetricValue::Text(t), ClaimSpec { not_equals: Some(e), .. }) => (t != e, format!("≠ {e}")),
        (MetricValue::Number(Some(x)), ClaimSpec { below: Some(b), .. }) => (x < b, format!("< {b}")),
        (MetricValue::Number(Some(x)), ClaimSpec { above: Some(a), .. }) => (x > a, format!("> {a}")),
        (MetricValue::Number(Some(x)), _) => match relative(claim) {
            Some((rel, above)) => against(claim, *x, rel, above, runs),
            None => (false, "not measurable".into()),
        },
        _ => (false, "not measurable".into()),
    }
}

/// A claim's criterion in words: its metric and the bound it must meet.
pub fn criterion_of(claim: &ClaimSpec) -> String {
    let m = &claim.metric;
    let factor =
        |sign: &str, rel: &RelativeSpec| format!("{m} {sign} {} × {}/{}", rel.factor, rel.law, rel.variant);
    match claim {
        ClaimSpec { equals: Some(e), .. } => format!("{m} = {e}"),
        ClaimSpec { not_equals: Some(e), .. } => format!("{m} ≠ {e}"),
        ClaimSpec { below: Some(b), .. } => format!("{m} < {b}"),
        ClaimSpec { above: Some(a), .. } => format!("{m} > {a}"),
        ClaimSpec { above_factor_of: Some(rel), .. } => factor(">", rel),
        ClaimSpec { below_factor_of: Some(rel), .. } => factor("<", rel),
        _ => format!("{m}: no bound"),
    }
}

/// Evaluate one claim over the runs it concerns: those of `scenario_runs` (every run the
/// scenario file plans, whatever was selected to run) of its law (every paper law for `all`:
/// a law beyond the paper is asked by name) and
/// variant (every variant when it names none), with their results in `runs` (the runs made).
///
/// A claim is not evaluated (`reproduced` None) when a run it concerns, or the run its
/// factor criterion compares with, was not made: a finding about all laws is not reproduced
/// by the laws that happened to run, nor refuted by a law that did not.
pub fn evaluate_claim(claim: &ClaimSpec, scenario_runs: &[RunId], runs: &[RunSummary]) -> ClaimVerdict {
    let verdict = |reproduced, evidence| ClaimVerdict {
        text: claim.text.clone(),
        law: claim.law.clone(),
        variant: claim.variant.clone(),
        criterion: criterion_of(claim),
        reproduced,
        evidence,
        beyond_paper: is_beyond_paper(&claim.law),
    };
    let concerned: Vec<&RunId> = scenario_runs
        .iter()
        .filter(|id| (claim.law == "all" && !is_beyond_paper(&id.law)) || id.law == claim.law)
        .filter(|id| claim.variant.as_ref().is_none_or(|v| &id.variant == v))
        .collect();
    if concerned.is_empty() {
        let variant = claim.variant.as_ref().map_or(String::new(), |v| format!(" (variant {v})"));
        return verdict(None, format!("the scenario plans no run of law {}{variant}", claim.law));
    }
    let reference =
        relative(claim).map(|(rel, _)| RunId { law: rel.law.clone(), variant: rel.variant.clone() });
    let (mut not_made, mut not_planned) = (Vec::new(), Vec::new());
    for id in concerned.iter().copied().chain(reference.as_ref()) {
        let list = if scenario_runs.contains(id) { &mut not_made } else { &mut not_planned };
        let name = id.to_string();
        if !runs.iter().any(|r| r.is(id)) && !list.contains(&name) {
            list.push(name);
        }
    }
    if !(not_made.is_empty() && not_planned.is_empty()) {
        let mut why = Vec::new();
        if !not_made.is_empty() {
            why.push(format!("no run of {} was made", not_made.join(", ")));
        }
        if !not_planned.is_empty() {
            why.push(format!("the scenario plans no run of {}", not_planned.join(", ")));
        }
        return verdict(None, why.join("; "));
    }
    let mut ok = true;
    let mut parts = Vec::new();
    for id in concerned {
        let r = runs.iter().find(|r| r.is(id)).expect("every concerned run was made");
        let v = metric_value(r, &claim.metric);
        let (holds, criterion) = judge(claim, &v, runs);
        ok &= holds;
        parts.push(format!(
            "{id}: {} = {} ({criterion}{})",
            claim.metric,
            show(&v),
            if holds { "" } else { ", fails" }
        ));
    }
    verdict(Some(ok), parts.join("; "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::metrics::Metrics;
    use crate::sim::metrics::PathShift;
    use crate::sim::Status;

    fn id(law: &str, variant: &str) -> RunId {
        RunId { law: law.into(), variant: variant.into() }
    }

    fn run(law: &str, variant: &str, status: Status, path_shift_mm: Option<f64>) -> RunSummary {
        let mut metrics = Metrics::failed("test".into());
        metrics.status = status;
        let shift = PathShift { path_shift_mm, image_path_shift_px: None };
        RunSummary { law: law.into(), variant: variant.into(), metrics, shift }
    }

    fn claim(law: &str, variant: Option<&str>, metric: &str) -> ClaimSpec {
        ClaimSpec {
            text: "t".into(),
            law: law.into(),
            variant: variant.map(String::from),
            metric: metric.into(),
            equals: None,
            not_equals: None,
            below: None,
            above: None,
            above_factor_of: None,
            below_factor_of: None,
        }
    }

    fn converges(law: &str) -> ClaimSpec {
        ClaimSpec { equals: Some("converged".into()), ..claim(law, None, "status") }
    }

    const LAWS: [&str; 4] = ["6dvs", "ibvs", "pbvs", "2.5dvs"];

    #[test]
    fn a_claim_whose_runs_were_not_all_made_is_not_evaluated() {
        // Test 1 with `--laws pbvs`: only PBVS ran, and it converged.
        let planned: Vec<RunId> = LAWS.iter().map(|l| id(l, "nominal")).collect();
        let made = [run("pbvs", "nominal", Status::Converged, None)];
        let all = evaluate_claim(&converges("all"), &planned, &made);
        assert_eq!(all.reproduced, None, "{all:?}");
        for missing in ["6dvs/nominal", "ibvs/nominal", "2.5dvs/nominal"] {
            assert!(all.evidence.contains(missing), "{}", all.evidence);
        }
        assert!(!all.evidence.contains("pbvs/"), "{}", all.evidence);
        let sixdvs = evaluate_claim(&converges("6dvs"), &planned, &made);
        assert_eq!(sixdvs.reproduced, None);
        assert_eq!(sixdvs.evidence, "no run of 6dvs/nominal was made");
        let pbvs = evaluate_claim(&converges("pbvs"), &planned, &made);
        assert_eq!(pbvs.reproduced, Some(true), "{pbvs:?}");
        // Once every law has run, the same claim is judged, either way.
        let mut made: Vec<RunSummary> =
            LAWS.iter().map(|l| run(l, "nominal", Status::Converged, None)).collect();
        assert_eq!(evaluate_claim(&converges("all"), &planned, &made).reproduced, Some(true));
        made[1].metrics.status = Status::LocalMinimum;
        let all = evaluate_claim(&converges("all"), &planned, &made);
        assert_eq!(all.reproduced, Some(false));
        assert!(
            all.evidence.contains("ibvs/nominal: status = local_minimum (= converged, fails)"),
            "{}",
            all.evidence
        );
    }

    #[test]
    fn all_means_the_scenarios_laws_not_the_ones_that_ran() {
        // `--laws` may add a law the file does not list: "all" still means the file's laws.
        let planned = [id("6dvs", "nominal")];
        let made = [
            run("6dvs", "nominal", Status::Converged, None),
            run("2.5dvs", "nominal", Status::Diverged, None),
        ];
        let all = evaluate_claim(&converges("all"), &planned, &made);
        assert_eq!(all.reproduced, Some(true), "{all:?}");
        assert!(!all.evidence.contains("2.5dvs"), "{}", all.evidence);
        let unplanned = evaluate_claim(&converges("pbvs"), &planned, &made);
        assert_eq!(unplanned.reproduced, None);
        assert!(unplanned.evidence.contains("plans no run of law pbvs"), "{}", unplanned.evidence);
    }

    #[test]
    fn all_means_the_papers_laws_and_a_law_beyond_it_is_asked_by_name() {
        // G6DVS diverging neither refutes "all laws converge" nor is hidden: its own claim
        // fails, and says it is beyond the paper.
        let planned: Vec<RunId> = LAWS.iter().chain(&["g6dvs"]).map(|l| id(l, "nominal")).collect();
        let mut made: Vec<RunSummary> =
            LAWS.iter().map(|l| run(l, "nominal", Status::Converged, None)).collect();
        made.push(run("g6dvs", "nominal", Status::Diverged, None));
        let all = evaluate_claim(&converges("all"), &planned, &made);
        assert_eq!(all.reproduced, Some(true), "{all:?}");
        assert!(!all.evidence.contains("g6dvs") && !all.beyond_paper, "{all:?}");
        let g = evaluate_claim(&converges("g6dvs"), &planned, &made);
        assert_eq!(g.reproduced, Some(false), "{g:?}");
        assert!(g.beyond_paper, "{g:?}");
    }

    #[test]
    fn a_factor_criterion_needs_the_run_it_compares_with() {
        let planned: Vec<RunId> =
            ["6dvs", "ibvs"].iter().flat_map(|l| ["nominal", "consistent"].map(|v| id(l, v))).collect();
        let rel = RelativeSpec { law: "ibvs".into(), variant: "consistent".into(), factor: 1.5 };
        let robust = ClaimSpec {
            below_factor_of: Some(rel.clone()),
            ..claim("6dvs", Some("consistent"), "path_shift_mm")
        };
        let sixdvs = [
            run("6dvs", "nominal", Status::Converged, None),
            run("6dvs", "consistent", Status::Converged, Some(5.0)),
        ];
        let v = evaluate_claim(&robust, &planned, &sixdvs);
        assert_eq!(v.reproduced, None);
        assert_eq!(v.evidence, "no run of ibvs/consistent was made");

        let mut made = sixdvs.to_vec();
        made.push(run("ibvs", "nominal", Status::Converged, None));
        made.push(run("ibvs", "consistent", Status::Converged, Some(4.0)));
        let v = evaluate_claim(&robust, &planned, &made);
        assert_eq!(v.reproduced, Some(true), "{v:?}");
        assert_eq!(v.evidence, "6dvs/consistent: path_shift_mm = 5.000 (< 1.5 × ibvs/consistent = 6.000)");
        assert_eq!(v.criterion, "path_shift_mm < 1.5 × ibvs/consistent");
        assert_eq!(v.variant.as_deref(), Some("consistent"));
        made[1].shift.path_shift_mm = Some(6.5);
        assert_eq!(evaluate_claim(&robust, &planned, &made).reproduced, Some(false));
        let bends = ClaimSpec { below_factor_of: None, above_factor_of: Some(rel), ..robust.clone() };
        assert_eq!(evaluate_claim(&bends, &planned, &made).reproduced, Some(true));
        // The nominal run has no shift of its own: nothing to measure, so it fails.
        let nominal = ClaimSpec { variant: Some("nominal".into()), ..robust };
        let v = evaluate_claim(&nominal, &planned, &made);
        assert_eq!(v.reproduced, Some(false));
        assert!(v.evidence.contains("path_shift_mm = none (not measurable, fails)"), "{}", v.evidence);
    }

    #[test]
    fn the_verdict_of_a_claim_not_evaluated_serialises_as_null() {
        let v = evaluate_claim(&converges("all"), &[id("6dvs", "nominal")], &[]);
        let json = serde_json::to_value(&v).unwrap();
        assert!(json["reproduced"].is_null(), "{json}");
        assert_eq!(json["criterion"], "status = converged");
        assert!(json["variant"].is_null(), "{json}");
    }
}
