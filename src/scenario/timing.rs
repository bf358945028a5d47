//! The `[timing]` table: the periods of the multi-rate loop, each a whole number of physics
//! steps.

use serde::{Deserialize, Serialize};

use super::field_check::{fail, non_negative, positive, FieldCheck};
use crate::limits::{MAX_PHYSICS_STEPS, MAX_RECORDED_SAMPLES, MULTIPLE_TOLERANCE};
use crate::physics::DEFAULT_DT_S;

/// Periods of the multi-rate loop (s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimingSpec {
    /// Physics step.
    pub physics_dt_s: f64,
    /// Joint torque control period.
    pub control_dt_s: f64,
    /// VS-law period (the feature filter predicts every physics step, the law reads it at
    /// this period).
    pub estimate_dt_s: f64,
    /// Camera frame period.
    pub camera_dt_s: f64,
    /// Delay between a frame's exposure and its availability.
    pub latency_s: f64,
    /// Sample period of the recorded trajectory.
    pub record_dt_s: f64,
}

impl Default for TimingSpec {
    fn default() -> Self {
        Self {
            physics_dt_s: DEFAULT_DT_S,
            control_dt_s: 0.001,
            estimate_dt_s: 0.004,
            camera_dt_s: 0.030,
            latency_s: 0.0,
            record_dt_s: 0.01,
        }
    }
}

impl TimingSpec {
    /// The loop periods of a run of `duration` (s): each positive, no longer than the run,
    /// and a whole number of physics steps, because the loop counts steps and would
    /// otherwise silently round the period; and the run within the step and sample limits.
    pub fn check(&self, duration: f64) -> FieldCheck {
        let dt = self.physics_dt_s;
        for (name, v) in [
            ("timing.physics_dt_s", dt),
            ("timing.control_dt_s", self.control_dt_s),
            ("timing.estimate_dt_s", self.estimate_dt_s),
            ("timing.camera_dt_s", self.camera_dt_s),
            ("timing.record_dt_s", self.record_dt_s),
        ] {
            positive(name, v)?;
            if v > duration {
                return fail(name, format!("period {v} s is longer than duration_s = {duration} s"));
            }
            if v < dt {
                return fail(
                    name,
                    format!("period {v} s is shorter than the physics step timing.physics_dt_s = {dt} s"),
                );
            }
            self.whole_steps(name, v)?;
        }
        self.latency(duration)?;
        self.limits(duration)
    }

    /// The latency: zero or positive, shorter than the run, whole steps.
    fn latency(&self, duration: f64) -> FieldCheck {
        let latency = self.latency_s;
        non_negative("timing.latency_s", latency)?;
        if latency >= duration {
            return fail(
                "timing.latency_s",
                format!("{latency} s is not shorter than duration_s = {duration} s: no frame would arrive"),
            );
        }
        self.whole_steps("timing.latency_s", latency)
    }

    /// The run's physics steps and recorded samples within the limits, and its duration
    /// whole steps.
    fn limits(&self, duration: f64) -> FieldCheck {
        let dt = self.physics_dt_s;
        let steps = duration / dt;
        if steps > MAX_PHYSICS_STEPS {
            return fail(
                "timing.physics_dt_s",
                format!(
                    "duration_s = {duration} s in steps of {dt} s is {steps:.3e} physics steps, more than \
                     the {MAX_PHYSICS_STEPS:.0e} a run may take"
                ),
            );
        }
        self.whole_steps("duration_s", duration)?;
        let samples = duration / self.record_dt_s;
        if samples > MAX_RECORDED_SAMPLES {
            return fail(
                "timing.record_dt_s",
                format!(
                    "duration_s = {duration} s sampled every {} s is {samples:.3e} samples, more than the \
                     {MAX_RECORDED_SAMPLES:.0e} a run may record",
                    self.record_dt_s
                ),
            );
        }
        Ok(())
    }

    /// `v` (s) a whole multiple of the physics step.
    fn whole_steps(&self, field: &str, v: f64) -> FieldCheck {
        let dt = self.physics_dt_s;
        let ratio = v / dt;
        if (ratio - ratio.round()).abs() > MULTIPLE_TOLERANCE * ratio.max(1.0) {
            return fail(
                field,
                format!(
                    "{v} s is {ratio} physics steps; it must be a whole multiple of timing.physics_dt_s = {dt} s \
                     (the loop would round it to {} s)",
                    ratio.round() * dt
                ),
            );
        }
        Ok(())
    }
}
