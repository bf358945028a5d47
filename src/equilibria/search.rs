//! The whole search: seed, polish, deduplicate, describe.

use nalgebra::Isometry3;

use super::flow::Flow;
use super::polish::polish;
use super::report::{describe, same, Equilibrium, Reach};
use super::seeds::seeds;

/// How many seeds, and from which random stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SearchSettings {
    /// Random poses in view besides the systematic seeds (default 40).
    pub random_seeds: usize,
    /// Seed of the random poses (default 1).
    pub rng_seed: u64,
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self { random_seeds: 40, rng_seed: 1 }
    }
}

/// Every equilibrium of `flow` that a seed leads to, the goal first, then by kind
/// (attractive, saddle, repelling) and nearness to the goal in rotation. Each seed is
/// polished independently (the result does not depend on the order).
pub fn find(flow: &Flow, reach: Reach, goal: &Isometry3<f64>, settings: SearchSettings) -> Vec<Equilibrium> {
    let mut found: Vec<Equilibrium> = Vec::new();
    for seed in seeds(flow.rig(), flow.marker(), goal, settings.random_seeds, settings.rng_seed) {
        let Some(x) = polish(flow, &seed.base_from_marker) else { continue };
        if let Some(e) = found.iter_mut().find(|e| same(&e.pose, &x)) {
            e.seeds.push(seed.name);
            continue;
        }
        if let Some(e) = describe(flow, reach, goal, &x, &seed.name) {
            found.push(e);
        }
    }
    found.sort_by(|a, b| {
        (!a.is_goal, a.kind as u8, a.offset_deg)
            .partial_cmp(&(!b.is_goal, b.kind as u8, b.offset_deg))
            .expect("finite")
    });
    found
}
