//! The scenario's `[disturbance]` table.

use serde::{Deserialize, Serialize};

use std::sync::Arc;

use super::force::Disturbance;
use super::metric::METRICS;
use crate::effect::{Effect, EffectSpec};
use crate::field_check::{fail, positive, FieldCheck};
use crate::robot::RobotModel;

/// `[disturbance]`: a constant force `force_n` (base frame, N) at the marker's origin during
/// [`start_s`, `start_s + duration_s`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// The force [fx, fy, fz] in the base frame (N).
    pub force_n: [f64; 3],
    /// When it starts (s, ≥ 0).
    pub start_s: f64,
    /// How long it lasts (s, > 0).
    pub duration_s: f64,
}

impl EffectSpec for DisturbanceSpec {
    fn table(&self) -> &'static str {
        "disturbance"
    }

    /// A finite force, a start at or after 0 and before the run's end, a positive duration.
    fn check(&self, duration_s: f64) -> FieldCheck {
        for (i, f) in self.force_n.iter().enumerate() {
            if !f.is_finite() {
                return fail(
                    &format!("disturbance.force_n.{i}"),
                    format!("must be a finite number, got {f}"),
                );
            }
        }
        if !(self.start_s.is_finite() && self.start_s >= 0.0) {
            return fail("disturbance.start_s", format!("must be a finite number ≥ 0, got {}", self.start_s));
        }
        if self.start_s >= duration_s {
            return fail(
                "disturbance.start_s",
                format!("must be before the run's end (duration_s = {duration_s} s), got {}", self.start_s),
            );
        }
        positive("disturbance.duration_s", self.duration_s)
    }

    fn metric_names(&self) -> &'static [&'static str] {
        &METRICS
    }

    /// The force acts at the plant model's `marker` frame.
    fn build(&self, model: &RobotModel) -> std::result::Result<Arc<dyn Effect>, String> {
        let d = Disturbance::new(self.force_n, self.start_s, self.duration_s, model)
            .ok_or("the robot model has no `marker` frame to push")?;
        Ok(Arc::new(d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> DisturbanceSpec {
        DisturbanceSpec { force_n: [20.0, 0.0, 0.0], start_s: 1.0, duration_s: 0.5 }
    }

    #[test]
    fn a_model_without_a_marker_frame_is_refused() {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/tx90.urdf");
        let mut model = RobotModel::from_urdf_file(std::path::Path::new(urdf)).unwrap();
        assert!(spec().build(&model).is_ok());
        model.frames.retain(|f| f.name != "marker");
        let err = spec().build(&model).unwrap_err();
        assert!(err.contains("marker"), "{err}");
    }

    #[test]
    fn each_bad_field_is_named() {
        assert_eq!(spec().check(10.0), Ok(()));
        let bad = DisturbanceSpec { force_n: [0.0, f64::NAN, 0.0], ..spec() };
        assert_eq!(bad.check(10.0).unwrap_err().0, "disturbance.force_n.1");
        let bad = DisturbanceSpec { start_s: -1.0, ..spec() };
        assert_eq!(bad.check(10.0).unwrap_err().0, "disturbance.start_s");
        assert_eq!(spec().check(1.0).unwrap_err().0, "disturbance.start_s");
        let bad = DisturbanceSpec { duration_s: 0.0, ..spec() };
        assert_eq!(bad.check(10.0).unwrap_err().0, "disturbance.duration_s");
    }
}
