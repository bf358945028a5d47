//! What a run's safety constraints went through: each one's smallest sampled margin, how
//! many samples violated it (margin below zero) and how long its field acted.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::sim::trajectory::Trajectory;

/// One constraint over a run (`summary.json` runs' `constraints.<name>`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintMetrics {
    /// The smallest sampled margin (m; rad for the singularity).
    pub min_distance_m: f64,
    /// Samples whose margin is below zero.
    pub violations: usize,
    /// How long the field acted: enabled and inside its influence distance (s).
    pub active_s: f64,
}

/// Every constraint of `traj` by name (empty for a run without safety fields).
pub fn constraint_metrics(traj: &Trajectory) -> BTreeMap<String, ConstraintMetrics> {
    let dt = match traj.samples.as_slice() {
        [a, b, ..] => b.t - a.t,
        _ => 0.0,
    };
    traj.constraint_names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let margins = traj.constraints.iter().map(|c| c.margins[k]);
            let metrics = ConstraintMetrics {
                min_distance_m: margins.clone().fold(f64::INFINITY, f64::min),
                violations: margins.filter(|m| *m < 0.0).count(),
                active_s: traj.constraints.iter().filter(|c| c.active[k]).count() as f64 * dt,
            };
            (name.clone(), metrics)
        })
        .collect()
}
