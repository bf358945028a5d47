//! The `[[claims]]` tables: the paper's findings as measurable criteria on a run's metrics,
//! checked against the metric names `batch` evaluates them by.

use serde::{Deserialize, Serialize};

use super::field_check::{fail, FieldCheck};
use crate::laws::registry;
use crate::metric_names::{is_claim_metric, CLAIM_METRICS};

/// One of the paper's findings as a measurable criterion on a run's metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimSpec {
    /// The finding, in words.
    pub text: String,
    /// The law it is about (`all` for every law).
    pub law: String,
    /// The run variant (default: every variant of that law).
    pub variant: Option<String>,
    /// A metric of the summary (`status`, `final_error_px`, `max_line_deviation_mm`, …).
    pub metric: String,
    /// Holds if the metric equals this text (for `status`).
    pub equals: Option<String>,
    /// Holds if the metric is not this text.
    pub not_equals: Option<String>,
    /// Holds if the metric is below this.
    pub below: Option<f64>,
    /// Holds if the metric is above this.
    pub above: Option<f64>,
    /// Holds if the metric exceeds `factor` × the same metric of another run.
    pub above_factor_of: Option<RelativeSpec>,
    /// Holds if the metric is below `factor` × the same metric of another run.
    pub below_factor_of: Option<RelativeSpec>,
}

/// Another run to compare against.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelativeSpec {
    /// Its law.
    pub law: String,
    /// Its variant.
    pub variant: String,
    /// The factor.
    pub factor: f64,
}

impl ClaimSpec {
    /// Claim `index` of the file: a known law and metric (a claim metric, or one of
    /// `effect_metrics`, those the scenario's world effects report), exactly one criterion,
    /// and a factor criterion's run of a known law with a positive factor.
    pub fn check(&self, index: usize, effect_metrics: &[&str]) -> FieldCheck {
        let field = format!("claims.{index}");
        let text = &self.text;
        if self.law != "all" && registry::entry(&self.law).is_none() {
            return fail(&format!("{field}.law"), format!("claim {text:?}: unknown law {:?}", self.law));
        }
        if !is_claim_metric(&self.metric) && !effect_metrics.contains(&self.metric.as_str()) {
            return fail(
                &format!("{field}.metric"),
                format!(
                    "claim {text:?}: unknown metric {:?}; known: {}",
                    self.metric,
                    CLAIM_METRICS.iter().chain(effect_metrics).copied().collect::<Vec<_>>().join(", ")
                ),
            );
        }
        let criteria = [
            self.equals.is_some(),
            self.not_equals.is_some(),
            self.below.is_some(),
            self.above.is_some(),
            self.above_factor_of.is_some(),
            self.below_factor_of.is_some(),
        ];
        if criteria.iter().filter(|x| **x).count() != 1 {
            return fail(
                &field,
                format!(
                    "claim {text:?}: give exactly one of equals, not_equals, below, above, above_factor_of, \
                     below_factor_of"
                ),
            );
        }
        for (name, rel) in
            [("above_factor_of", &self.above_factor_of), ("below_factor_of", &self.below_factor_of)]
        {
            let Some(rel) = rel else { continue };
            if registry::entry(&rel.law).is_none() {
                return fail(
                    &format!("{field}.{name}.law"),
                    format!("claim {text:?}: unknown law {:?}", rel.law),
                );
            }
            if !(rel.factor.is_finite() && rel.factor > 0.0) {
                return fail(
                    &format!("{field}.{name}.factor"),
                    format!("claim {text:?}: the factor must be a positive number, got {}", rel.factor),
                );
            }
        }
        Ok(())
    }
}
