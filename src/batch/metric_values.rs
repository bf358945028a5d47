//! A claim's metric read from a run's summary line: a field of the line as it is
//! serialized (docs/outputs.md), or one of the few metrics derived from those fields.

use super::run_summary::RunSummary;

/// A metric's value in a run: a word (`status`) or a number (none when the run has no
/// value for it).
#[derive(Debug, Clone, PartialEq)]
pub enum MetricValue {
    /// A word, e.g. a status.
    Text(String),
    /// A number; None when the run has none.
    Number(Option<f64>),
}

/// How a derived metric is computed from a run's summary line.
type Derive = fn(&RunSummary) -> Option<f64>;

/// The metrics that are not a field of the summary line but computed from its fields: the
/// only ones written out here; every other name is looked up in the serialized line.
const DERIVED: [(&str, Derive); 3] = [
    ("line_deviation_ratio", |r| {
        let m = &r.metrics;
        Some(m.max_line_deviation_mm / 1e3 / m.straight_line_m.max(1e-9))
    }),
    // Over every constraint of the run; none for a run without safety fields.
    ("constraint_violations", |r| {
        let c = &r.metrics.constraints;
        (!c.is_empty()).then(|| c.values().map(|m| m.violations as f64).sum())
    }),
    ("min_constraint_margin", |r| r.metrics.constraints.values().map(|m| m.min_distance_m).reduce(f64::min)),
];

/// The value of metric `name` in run `r`; no number for a name the summary line does not
/// hold (validation refuses those before a run is made).
///
/// The line is serialized through TOML rather than JSON because TOML keeps a NaN (the
/// metrics of a run that could not start) as a number, where JSON would make it a null
/// and so "none"; a None field is left out of the TOML, and so reads as none.
pub fn metric_value(r: &RunSummary, name: &str) -> MetricValue {
    if let Some((_, derive)) = DERIVED.iter().find(|(n, _)| *n == name) {
        return MetricValue::Number(derive(r));
    }
    let line = toml_edit::ser::to_document(r).expect("a run's summary line serializes");
    match line.get(name).and_then(toml_edit::Item::as_value) {
        Some(toml_edit::Value::String(s)) => MetricValue::Text(s.value().clone()),
        Some(toml_edit::Value::Float(x)) => MetricValue::Number(Some(*x.value())),
        Some(toml_edit::Value::Integer(i)) => MetricValue::Number(Some(*i.value() as f64)),
        _ => MetricValue::Number(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric_names::CLAIM_METRICS;
    use crate::sim::metrics::ConstraintMetrics;
    use crate::sim::metrics::Metrics;
    use crate::sim::metrics::PathShift;

    /// A run whose every optional metric has a value.
    fn full_run() -> RunSummary {
        let mut m = Metrics::failed("r".into());
        m.convergence_time_s = Some(1.0);
        m.position_disturbance_mm = Some(2.0);
        m.error_decay_per_s = Some(3.0);
        let t = &mut m.tracking;
        for x in [
            &mut t.tracking_rms_px,
            &mut t.tracking_rms_mm,
            &mut t.tracking_rms_deg,
            &mut t.tracking_max_mm,
            &mut t.tracking_chatter_ratio,
            &mut t.reacquire_torque_step_ratio,
        ] {
            *x = Some(4.0);
        }
        let e = &mut m.estimate;
        for x in [
            &mut e.extrinsic_estimate_error_deg,
            &mut e.extrinsic_estimate_error_mm,
            &mut e.extrinsic_estimate_settle_s,
        ] {
            *x = Some(5.0);
        }
        let d = &mut m.detector;
        for x in [
            &mut d.detector_corner_rms_px,
            &mut d.detector_corner_max_px,
            &mut d.detector_miss_rate,
            &mut d.detector_whole_frame_rate,
        ] {
            *x = Some(0.5);
        }
        let c = ConstraintMetrics { min_distance_m: 0.25, violations: 2, active_s: 1.0 };
        m.constraints.insert("obstacle".into(), c);
        let shift = PathShift { path_shift_mm: Some(6.0), image_path_shift_px: Some(7.0) };
        RunSummary { law: "6dvs".into(), variant: "nominal".into(), metrics: m, shift }
    }

    #[test]
    fn every_claim_metric_is_a_field_of_the_summary_line_or_derived() {
        let r = full_run();
        let json = serde_json::to_value(&r).unwrap();
        for name in CLAIM_METRICS {
            let derived = DERIVED.iter().any(|(n, _)| *n == name);
            assert!(derived != json.get(name).is_some(), "{name}: a field, or derived, not both");
            assert_ne!(metric_value(&r, name), MetricValue::Number(None), "{name}");
        }
    }

    #[test]
    fn a_nan_stays_a_number_and_a_none_reads_as_none() {
        let mut r = full_run();
        r.metrics.tracking.tracking_rms_mm = None;
        assert!(matches!(metric_value(&r, "final_error_px"), MetricValue::Number(Some(x)) if x.is_nan()));
        assert_eq!(metric_value(&r, "tracking_rms_mm"), MetricValue::Number(None));
        assert_eq!(metric_value(&r, "status"), MetricValue::Text("diverged".into()));
        assert_eq!(metric_value(&r, "path_shift_mm"), MetricValue::Number(Some(6.0)));
        assert_eq!(metric_value(&r, "constraint_violations"), MetricValue::Number(Some(2.0)));
        assert_eq!(metric_value(&r, "min_constraint_margin"), MetricValue::Number(Some(0.25)));
        assert_eq!(metric_value(&r, "no_such_metric"), MetricValue::Number(None));
    }

    #[test]
    fn a_world_feature_metric_is_new_to_the_line_and_read_by_name() {
        use crate::effect::EffectSpec;
        let mut r = full_run();
        let json = serde_json::to_value(&r).unwrap();
        let spec =
            crate::disturbance::DisturbanceSpec { force_n: [1.0, 0.0, 0.0], start_s: 0.0, duration_s: 1.0 };
        for name in spec.metric_names() {
            assert!(json.get(name).is_none() && !DERIVED.iter().any(|(n, _)| n == name), "{name} is taken");
            assert_eq!(metric_value(&r, name), MetricValue::Number(None));
            r.metrics.effects.insert(name.to_string(), Some(2.5));
            assert_eq!(metric_value(&r, name), MetricValue::Number(Some(2.5)));
            assert_eq!(serde_json::to_value(&r).unwrap()[name], 2.5);
            r.metrics.effects.insert(name.to_string(), None);
            assert_eq!(metric_value(&r, name), MetricValue::Number(None));
            assert!(serde_json::to_value(&r).unwrap()[name].is_null());
        }
    }
}
