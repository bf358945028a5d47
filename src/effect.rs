//! Optional world effects: a scenario table that acts on the plant as a world input, records
//! its own channel and reports its own metrics, plugged into the loop through two traits so
//! that a new one lives in its own module (see `src/disturbance/` and
//! `examples/custom_table.rs`).
//!
//! An effect's spec ([`EffectSpec`]) is a field of the scenario listed by
//! `ScenarioSpec::effects`; `validate` checks every one and `plan` builds every one once
//! into an [`Effect`]. In the run, drive adds each effect's joint torques to the plant's
//! (past saturation: they are no motor's), log records each effect's message at every
//! recorded sample, and at the end each effect turns the run into its metrics. The
//! recording writes each effect's messages on its own channel, which the reader reads back
//! as a [`EffectTrack`]; the metrics go into `summary.json` by name.

use std::collections::BTreeMap;
use std::fmt::Debug;
use std::sync::Arc;

use serde_json::Value;

use crate::field_check::FieldCheck;
use crate::robot::{JointVector, RobotModel};

/// An effect's scenario table, deserialized.
pub trait EffectSpec: Debug + Send + Sync {
    /// Its table's name in the scenario (e.g. `disturbance`), where errors of its build point.
    fn table(&self) -> &'static str;
    /// Its fields' validity in a scenario of `duration_s` simulated seconds; a failing field
    /// is named from the top of the scenario (e.g. `disturbance.duration_s`).
    fn check(&self, duration_s: f64) -> FieldCheck;
    /// The names of the metrics its runs report (claims may test them). Each must be new to
    /// `summary.json`'s run line (`validate` refuses one that is not).
    fn metric_names(&self) -> &'static [&'static str];
    /// The runtime object of one run on the plant's `model`; Err with the reason (the
    /// scenario's model lacks a frame it needs, say).
    fn build(&self, model: &RobotModel) -> std::result::Result<Arc<dyn Effect>, String>;
}

/// One instant of a run as an effect sees it.
#[derive(Debug, Clone, Copy)]
pub struct WorldInstant<'a> {
    /// The plant's own model (the truth, not the controller's nominal one).
    pub model: &'a RobotModel,
    /// Joint angles (rad).
    pub q: &'a JointVector,
    /// Simulated time (s).
    pub t: f64,
}

/// What a whole run gives an effect's metrics, one entry per recorded sample.
#[derive(Debug, Clone, Copy)]
pub struct RunView<'a> {
    /// Sample times (s).
    pub t: &'a [f64],
    /// The image error at each sample against the goal then in force: the largest
    /// coordinate difference, over both images' corners, of a true pixel from its goal (px;
    /// ∞ while a corner is unseen).
    pub pixel_error_px: &'a [f64],
}

/// An effect of one run, built once by `plan` and shared read-only by the loop.
pub trait Effect: Debug + Send + Sync {
    /// The topic of its channel (e.g. `/disturbance`).
    fn topic(&self) -> &'static str;
    /// Its message's schema name (e.g. `vs6d.Disturbance`) and JSON Schema document.
    fn schema(&self) -> (&'static str, Value);
    /// The generalized joint torques the world exerts through it now (N·m); None when it
    /// does not act, and the plant then steps exactly as without it.
    fn joint_torques(&self, at: &WorldInstant) -> Option<JointVector>;
    /// The time after which it no longer acts (s; ∞ if it may act to the end): a run that
    /// may stop once its outcome is decided (a sweep's) runs at least this long.
    fn acts_until(&self) -> f64;
    /// Its message at one recorded sample.
    fn message(&self, at: &WorldInstant) -> Value;
    /// Its metrics over the whole run: every name of [`EffectSpec::metric_names`], None
    /// for one the run has no value of (it ended before the effect acted, say).
    fn metrics(&self, run: &RunView) -> BTreeMap<String, Option<f64>>;
}

/// What one effect recorded in a run: its channel and its metrics.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EffectTrack {
    /// The channel's topic.
    pub topic: String,
    /// The schema name.
    pub schema_name: String,
    /// The JSON Schema document.
    pub schema: Value,
    /// One message per recorded sample (the writer and the reader check the count).
    pub messages: Vec<Value>,
    /// Its metrics (empty when read back from a recording: they are in `summary.json`).
    pub metrics: BTreeMap<String, Option<f64>>,
}

impl EffectTrack {
    /// The empty track of `effect`, with room for `samples` messages.
    pub fn of(effect: &dyn Effect, samples: usize) -> EffectTrack {
        let (schema_name, schema) = effect.schema();
        EffectTrack {
            topic: effect.topic().to_string(),
            schema_name: schema_name.to_string(),
            schema,
            messages: Vec::with_capacity(samples),
            metrics: BTreeMap::new(),
        }
    }
}

/// The key of an effect channel's MCAP channel metadata that marks it as one (its value is
/// `"true"`): the reader takes only marked channels as effects and skips other unknown
/// topics, as it always has.
pub const CHANNEL_MARK: &str = "vs6d.effect";

/// The mark recordings written before the world effects had their name carried
/// (`vs6d.feature`); the reader takes it as [`CHANNEL_MARK`].
pub const EARLIER_CHANNEL_MARK: &str = "vs6d.feature";

/// Whether an MCAP channel's `metadata` marks it as a world effect's.
pub fn is_marked(metadata: &std::collections::BTreeMap<String, String>) -> bool {
    [CHANNEL_MARK, EARLIER_CHANNEL_MARK].iter().any(|k| metadata.get(*k).is_some_and(|v| v == "true"))
}

/// The time until which any of `effects` may act (s; 0 without any).
pub fn acting_until(effects: &[Arc<dyn Effect>]) -> f64 {
    effects.iter().map(|f| f.acts_until()).fold(0.0, f64::max)
}

/// The generalized torques of every effect acting at `at`, summed; None when none acts.
pub fn world_torques(effects: &[Arc<dyn Effect>], at: &WorldInstant) -> Option<JointVector> {
    effects.iter().filter_map(|f| f.joint_torques(at)).reduce(|a, b| a + b)
}
