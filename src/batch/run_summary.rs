//! One run's line of `summary.json` (docs/outputs.md, run fields).

use serde::Serialize;

use crate::sim::metrics::Metrics;
use crate::sim::metrics::PathShift;
use crate::sim::RunId;

/// One run's line of `summary.json`: its identity, its metrics (the §11 run fields) and how
/// far its paths moved from the same law's run without camera error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// Law.
    pub law: String,
    /// Variant.
    pub variant: String,
    /// Metrics.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// The shift from the reference run (both None for a run that has none).
    #[serde(flatten)]
    pub shift: PathShift,
}

impl RunSummary {
    /// Whether this is the run `id` names.
    pub fn is(&self, id: &RunId) -> bool {
        self.law == id.law && self.variant == id.variant
    }
}
