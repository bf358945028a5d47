//! The estimate as the trajectory records it (and as `/calibration/condition` carries it), and
//! the run metrics drawn from it.

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::estimator::{Condition, FitState};
use super::pose::left_camera_error;
use crate::vision::StereoRig;
use crate::wire::PoseMsg;

/// One recorded instant of the online estimate: the trajectory's sample and the
/// `/calibration/condition` message alike (fields in the message's order).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.CalibrationCondition", description = "`/calibration/condition`.")]
pub struct EstimateSample {
    /// Simulated time (s).
    pub t: f64,
    /// `guess`, `fitted`, `degenerate` (the window's points on a line: estimate frozen) or
    /// `too_few` (too few pairs: estimate frozen).
    #[schemars(with = "String")]
    pub state: FitState,
    /// RMS spread of the window's base points along their principal axes, largest first (m).
    pub spread_m: [f64; 3],
    /// Pairs in the window.
    pub pairs: usize,
    /// Weighted RMS residual of the last fit (m).
    pub rms_residual_m: f64,
    /// Umeyama's scale of the last fit (a stereo-geometry diagnostic).
    pub scale: f64,
    /// Rotation error of the estimate from the true left camera (deg).
    pub error_deg: f64,
    /// Optical-centre error of the estimate (mm).
    pub error_mm: f64,
    /// The estimated T_c^b, `left_from_base` (its inverse is `/calibration/estimate`); a model
    /// rotation that is not orthonormal (Test 2's literal guess) is stored as its nearest
    /// rotation.
    #[serde(with = "crate::wire::isometry")]
    #[schemars(
        with = "PoseMsg",
        description = "The estimated T_c^b, `left_from_base` (its inverse is `/calibration/estimate`)."
    )]
    pub left_from_base: Isometry3<f64>,
}

impl EstimateSample {
    /// The sample at `t` of the estimate `estimate` (with its `condition`) against the true rig
    /// `truth` in force at `t`.
    pub fn new(t: f64, estimate: &StereoRig, condition: &Condition, truth: &StereoRig) -> EstimateSample {
        let (error_deg, error_mm) = left_camera_error(estimate, truth);
        let svd = estimate.left.rotation.svd(true, true);
        let polar = svd.u.expect("SVD was asked for U") * svd.v_t.expect("SVD was asked for V");
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(polar));
        EstimateSample {
            t,
            left_from_base: Isometry3::from_parts(Translation3::from(estimate.left.translation), rotation),
            state: condition.state,
            spread_m: condition.spread_m,
            pairs: condition.pairs,
            rms_residual_m: condition.rms_residual_m,
            scale: condition.scale,
            error_deg,
            error_mm,
        }
    }
}

/// The summary fields of the online estimate (all `null` when it is off).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct EstimateMetrics {
    /// Rotation error of the estimate from the true left camera at the end (deg).
    pub extrinsic_estimate_error_deg: Option<f64>,
    /// Optical-centre error of the estimate at the end (mm).
    pub extrinsic_estimate_error_mm: Option<f64>,
    /// The time from which the estimate stays within the scenario's `convergence` bounds
    /// (`estimate_tolerance_deg`, `estimate_tolerance_mm`) of the true left camera to the end
    /// (s); null if it is not within them at the end.
    pub extrinsic_estimate_settle_s: Option<f64>,
}

/// The estimate's summary fields from its recorded samples (all None for none): settled while
/// within `tolerance_deg` of rotation and `tolerance_mm` of optical-centre position.
pub fn estimate_metrics(
    samples: &[EstimateSample],
    tolerance_deg: f64,
    tolerance_mm: f64,
) -> EstimateMetrics {
    let Some(last) = samples.last() else {
        return EstimateMetrics::default();
    };
    let within = |s: &EstimateSample| s.error_deg < tolerance_deg && s.error_mm < tolerance_mm;
    let settled_from = samples.iter().rev().take_while(|s| within(s)).last().map(|s| s.t);
    EstimateMetrics {
        extrinsic_estimate_error_deg: Some(last.error_deg),
        extrinsic_estimate_error_mm: Some(last.error_mm),
        extrinsic_estimate_settle_s: settled_from,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, error_deg: f64, error_mm: f64) -> EstimateSample {
        EstimateSample {
            t,
            left_from_base: Isometry3::identity(),
            state: FitState::Fitted,
            spread_m: [0.1; 3],
            pairs: 10,
            rms_residual_m: 0.0,
            scale: 1.0,
            error_deg,
            error_mm,
        }
    }

    /// Every fit state, in declaration order.
    const FIT_STATES: [FitState; 4] =
        [FitState::Guess, FitState::Fitted, FitState::Degenerate, FitState::TooFew];

    #[test]
    fn every_fit_state_is_listed_once_and_reads_back_from_its_name() {
        for (i, state) in FIT_STATES.iter().enumerate() {
            // A new state does not compile until this match names it, and then fails here
            // until FIT_STATES lists it in its place.
            let declared = match state {
                FitState::Guess => 0,
                FitState::Fitted => 1,
                FitState::Degenerate => 2,
                FitState::TooFew => 3,
            };
            assert_eq!(declared, i, "{state:?}");
            let json = serde_json::to_string(state).unwrap();
            assert_eq!(json, format!("\"{}\"", state.as_str()));
            assert_eq!(serde_json::from_str::<FitState>(&json).unwrap(), *state);
        }
        assert!(serde_json::from_str::<FitState>("\"fitting\"").is_err());
    }

    #[test]
    fn a_sample_reads_back_from_its_message() {
        let s = EstimateSample {
            left_from_base: Isometry3::new(
                nalgebra::Vector3::new(0.1, 0.2, 0.3),
                nalgebra::Vector3::new(0.3, -0.2, 0.1),
            ),
            ..sample(1.5, 0.25, 3.0)
        };
        let json = serde_json::to_string(&s).unwrap();
        assert!(
            json.starts_with(r#"{"t":1.5,"state":"fitted","spread_m":[0.1,0.1,0.1],"pairs":10,"#),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<EstimateSample>(&json).unwrap(), s);
    }

    #[test]
    fn settling_is_the_start_of_the_last_stretch_within_both_bounds() {
        assert_eq!(estimate_metrics(&[], 1.0, 10.0), EstimateMetrics::default());
        let s = [
            sample(0.0, 20.0, 200.0),
            sample(1.0, 0.5, 5.0),
            sample(2.0, 0.5, 12.0),
            sample(3.0, 0.2, 3.0),
            sample(4.0, 0.1, 2.0),
        ];
        let m = estimate_metrics(&s, 1.0, 10.0);
        assert_eq!(m.extrinsic_estimate_settle_s, Some(3.0));
        assert_eq!(m.extrinsic_estimate_error_deg, Some(0.1));
        assert_eq!(m.extrinsic_estimate_error_mm, Some(2.0));
        assert_eq!(estimate_metrics(&s[..3], 1.0, 10.0).extrinsic_estimate_settle_s, None);
    }
}
