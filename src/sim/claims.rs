//! The paper's findings, evaluated against the runs' metrics.

use serde::Serialize;

use super::metrics::Metrics;
use crate::scenario::spec::ClaimSpec;

/// One run's identity and metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// Law.
    pub law: String,
    /// Variant.
    pub variant: String,
    /// Metrics.
    #[serde(flatten)]
    pub metrics: Metrics,
}

/// A claim's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimResult {
    /// The finding.
    pub text: String,
    /// The law it concerns.
    pub law: String,
    /// Whether every matching run satisfies it.
    pub reproduced: bool,
    /// The numbers behind the verdict.
    pub evidence: String,
}

enum Value {
    Text(String),
    Number(Option<f64>),
}

fn metric(m: &Metrics, name: &str) -> Value {
    use Value::Number as N;
    match name {
        "status" => Value::Text(m.status.as_str().to_string()),
        "convergence_time_s" => N(m.convergence_time_s),
        "final_error_px" => N(Some(m.final_error_px)),
        "final_position_error_mm" => N(Some(m.final_position_error_mm)),
        "final_orientation_error_deg" => N(Some(m.final_orientation_error_deg)),
        "path_length_m" => N(Some(m.path_length_m)),
        "max_line_deviation_mm" => N(Some(m.max_line_deviation_mm)),
        "line_deviation_ratio" => N(Some(m.max_line_deviation_mm / 1e3 / m.straight_line_m.max(1e-9))),
        "max_image_line_deviation_px" => N(Some(m.max_image_line_deviation_px)),
        "min_border_margin_px" => N(Some(m.min_border_margin_px)),
        "position_disturbance_mm" => N(m.position_disturbance_mm),
        _ => N(None),
    }
}

fn show(v: &Value) -> String {
    match v {
        Value::Text(t) => t.clone(),
        Value::Number(Some(x)) => format!("{x:.3}"),
        Value::Number(None) => "none".into(),
    }
}

/// Evaluate one claim over the runs it names.
pub fn evaluate_claim(claim: &ClaimSpec, runs: &[RunResult]) -> ClaimResult {
    let chosen: Vec<&RunResult> = runs
        .iter()
        .filter(|r| claim.law == "all" || r.law == claim.law)
        .filter(|r| claim.variant.as_ref().is_none_or(|v| &r.variant == v))
        .collect();
    let mut parts = Vec::new();
    let mut ok = !chosen.is_empty();
    for r in &chosen {
        let v = metric(&r.metrics, &claim.metric);
        let (holds, criterion) = match (&v, claim) {
            (Value::Text(t), ClaimSpec { equals: Some(e), .. }) => (t == e, format!("= {e}")),
            (Value::Text(t), ClaimSpec { not_equals: Some(e), .. }) => (t != e, format!("≠ {e}")),
            (Value::Number(Some(x)), ClaimSpec { below: Some(b), .. }) => (x < b, format!("< {b}")),
            (Value::Number(Some(x)), ClaimSpec { above: Some(a), .. }) => (x > a, format!("> {a}")),
            (Value::Number(Some(x)), ClaimSpec { above_factor_of: Some(rel), .. }) => {
                let other =
                    runs.iter().find(|o| o.law == rel.law && o.variant == rel.variant).and_then(|o| {
                        match metric(&o.metrics, &claim.metric) {
                            Value::Number(n) => n,
                            Value::Text(_) => None,
                        }
                    });
                match other {
                    Some(o) => (
                        *x > rel.factor * o,
                        format!("> {} × {}/{} = {:.3}", rel.factor, rel.law, rel.variant, rel.factor * o),
                    ),
                    None => (false, format!("{}/{} has no value to compare", rel.law, rel.variant)),
                }
            }
            _ => (false, "not measurable".into()),
        };
        ok &= holds;
        parts.push(format!(
            "{}/{}: {} = {} ({criterion}{})",
            r.law,
            r.variant,
            claim.metric,
            show(&v),
            if holds { "" } else { ", fails" }
        ));
    }
    if chosen.is_empty() {
        parts.push(format!("no run of law {:?} was made", claim.law));
    }
    ClaimResult {
        text: claim.text.clone(),
        law: claim.law.clone(),
        reproduced: ok,
        evidence: parts.join("; "),
    }
}
