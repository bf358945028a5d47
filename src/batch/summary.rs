//! `summary.json` (docs/outputs.md) as typed values.

use serde::Serialize;

pub use super::claims::ClaimVerdict;
pub use super::run_summary::RunSummary;
use crate::provenance::Provenance;

/// The summary of one batch: the scenario, each run's metrics, and the paper's claims.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// One entry per run, in plan order.
    pub runs: Vec<RunSummary>,
    /// The claims' verdicts, in the scenario file's order.
    pub claims: Vec<ClaimVerdict>,
    /// What produced it (set by `run`; absent from a batch run in a test).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub provenance: Option<Provenance>,
    /// The name of the kinematic scenario `run` ran beside it (the scenario's
    /// `kinematic_twin`), whose runs the report sets beside these; absent without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kinematic_twin: Option<String>,
}

impl Summary {
    /// The text of `summary.json`: pretty JSON with every object's keys sorted, the order the
    /// file has always had (scripts diff it byte for byte).
    pub fn to_json(&self) -> serde_json::Result<String> {
        serde_json::to_string_pretty(&serde_json::to_value(self)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::metrics::Metrics;
    use crate::sim::metrics::PathShift;

    #[test]
    fn the_json_has_the_section_11_keys_sorted() {
        let mut metrics = Metrics::failed("could not start: x".into());
        metrics.position_disturbance_mm = Some(1.5);
        let shift = PathShift { path_shift_mm: Some(2.5), image_path_shift_px: None };
        let run = RunSummary { law: "6dvs".into(), variant: "nominal".into(), metrics, shift };
        let claim = ClaimVerdict {
            text: "t".into(),
            law: "all".into(),
            variant: None,
            criterion: "status = converged".into(),
            reproduced: Some(false),
            evidence: "e".into(),
            beyond_paper: false,
        };
        let not_evaluated = ClaimVerdict { reproduced: None, ..claim.clone() };
        let s = Summary {
            scenario: "s".into(),
            runs: vec![run],
            claims: vec![claim, not_evaluated],
            provenance: None,
            kinematic_twin: None,
        };
        let v: serde_json::Value = serde_json::from_str(&s.to_json().unwrap()).unwrap();
        let keys: Vec<&String> = v["runs"][0].as_object().unwrap().keys().collect();
        let mut sorted = keys.clone();
        sorted.sort();
        assert_eq!(keys, sorted);
        for key in
            ["law", "variant", "status", "reason", "convergence_time_s", "final_error_px", "limit_hits"]
        {
            assert!(v["runs"][0].get(key).is_some(), "{key}");
        }
        assert_eq!(v["runs"][0]["position_disturbance_mm"], 1.5);
        assert_eq!(v["runs"][0]["path_shift_mm"], 2.5);
        assert!(v["runs"][0]["image_path_shift_px"].is_null());
        assert_eq!(v["claims"][0]["reproduced"], false);
        assert!(v["claims"][1]["reproduced"].is_null());
        let text = s.to_json().unwrap();
        assert!(text.find("\"claims\"").unwrap() < text.find("\"runs\"").unwrap());
    }
}
