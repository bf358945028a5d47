//! Which runs a figure draws: the nominal run of each of its laws, and the check that there is
//! something to draw.

use super::run::PlotRun;
use crate::error::{Error, Result};

/// The nominal run of each law in `laws`, in that order (laws without one are skipped).
pub(crate) fn nominal_runs<'a>(runs: &'a [PlotRun], laws: &[&str]) -> Vec<&'a PlotRun> {
    laws.iter().filter_map(|law| runs.iter().find(|r| r.law == *law && r.variant == "nominal")).collect()
}

/// An error unless some run is there to draw (and each has samples and a goal).
pub(crate) fn require(figure: &str, runs: &[&PlotRun]) -> Result<()> {
    if runs.is_empty() {
        return Err(Error::Plot {
            what: figure.into(),
            reason: "none of the figure's laws is among the runs".into(),
        });
    }
    for r in runs {
        if r.t.is_empty() || r.goals.is_empty() {
            return Err(Error::Plot {
                what: format!("{figure}: {}", r.stem()),
                reason: "the run has no samples or no goal".into(),
            });
        }
    }
    Ok(())
}
