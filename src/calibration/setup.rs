//! What a run needs of uncalibrated cameras, as runtime values planned from the scenario: the
//! estimator's settings and initial guess, and the true rig's move.

use super::pose::{moved_rig, turn_about};
use super::spec::{CalibrationSpec, RigMoveSpec};
use crate::vision::StereoRig;

/// The online estimator of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationSetup {
    /// The estimator's settings.
    pub spec: CalibrationSpec,
    /// The rig the laws see until the first fit: the model rig with its left camera turned and
    /// shifted by the spec's guess error (the right camera following through the stereo
    /// calibration).
    pub guess: StereoRig,
}

impl CalibrationSetup {
    /// The estimator for a run whose controller models the rig as `model_rig`; None when
    /// online estimation is off.
    pub fn plan(spec: &CalibrationSpec, model_rig: &StereoRig) -> Option<CalibrationSetup> {
        if !spec.online {
            return None;
        }
        let centre = model_rig.left.centre_in_base().expect("a model camera with an invertible R");
        let g = turn_about(&centre, spec.guess_rotation_deg, spec.guess_offset_m);
        Some(CalibrationSetup { spec: spec.clone(), guess: moved_rig(model_rig, &g) })
    }
}

/// The true rig moved during a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigMove {
    /// From this time on (s)…
    pub at_s: f64,
    /// …this rig makes the images.
    pub rig: StereoRig,
}

impl RigMove {
    /// The move `spec` of the true rig `truth`: both cameras turned about the left camera's
    /// optical centre and shifted.
    pub fn plan(spec: &RigMoveSpec, truth: &StereoRig) -> RigMove {
        let centre = truth.left.centre_in_base().expect("a true camera with a rotation");
        RigMove {
            at_s: spec.at_s,
            rig: moved_rig(truth, &turn_about(&centre, spec.rotation_deg, spec.offset_m)),
        }
    }
}
