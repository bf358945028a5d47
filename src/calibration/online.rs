//! The loop's side of online calibration: the joint angles at each exposure (a real controller
//! time-stamps its joint readings and its images), pairing each delivered frame with them, and
//! the estimator.

use std::collections::VecDeque;

use super::estimate::EstimateSample;
use super::estimator::{FitState, OnlineEstimator};
use super::setup::CalibrationSetup;
use crate::robot::FixedFrame;
use crate::robot::{frame_pose, link_poses};
use crate::robot::{JointVector, RobotModel};
use crate::vision::{Marker, StereoObservation, StereoRig};

/// Exposure times within this (s) are the same instant.
const SAME_INSTANT_S: f64 = 1e-9;

/// The estimator in a running loop.
#[derive(Debug, Clone)]
pub struct OnlineCalibration {
    estimator: OnlineEstimator,
    /// (exposure time, joint angles) of the frames not yet delivered, oldest first.
    exposures: VecDeque<(f64, JointVector)>,
    /// Whether the first fit (the end of the guess) is yet to be reported.
    first_fit_pending: bool,
}

impl OnlineCalibration {
    /// The estimator of `setup` for a controller whose stereo geometry is `model_rig`'s.
    pub fn new(setup: &CalibrationSetup, model_rig: &StereoRig) -> OnlineCalibration {
        OnlineCalibration {
            estimator: OnlineEstimator::new(&setup.spec, model_rig, setup.guess),
            exposures: VecDeque::new(),
            first_fit_pending: true,
        }
    }

    /// The rig of the current estimate.
    pub fn rig(&self) -> &StereoRig {
        self.estimator.rig()
    }

    /// A frame was exposed at `t` with the joints at `q`.
    pub fn exposed(&mut self, t: f64, q: &JointVector) {
        self.exposures.push_back((t, *q));
    }

    /// Frames delivered (each with its exposure time), paired with the joint angles at their
    /// exposure through the controller's `model` FK of `marker_frame`; returns whether the
    /// estimate changed.
    pub fn delivered(
        &mut self,
        frames: &[(f64, StereoObservation)],
        model: &RobotModel,
        marker_frame: &FixedFrame,
        marker: &Marker,
    ) -> bool {
        let mut changed = false;
        for (exposed_t, observation) in frames {
            // Exposures of lost frames are never delivered: skip past them.
            while self.exposures.front().is_some_and(|(t, _)| *t < exposed_t - SAME_INSTANT_S) {
                self.exposures.pop_front();
            }
            let Some((_, q)) = self.exposures.pop_front() else { continue };
            let base_from_marker = frame_pose(&link_poses(model, &q), marker_frame);
            changed |= self.estimator.add_frame(*exposed_t, &base_from_marker, marker, observation);
        }
        changed
    }

    /// True once: at the first call after the first fit replaced the initial guess.
    pub fn take_first_fit(&mut self) -> bool {
        let first = self.first_fit_pending && self.estimator.condition().state == FitState::Fitted;
        if first {
            self.first_fit_pending = false;
        }
        first
    }

    /// The estimate at `t` against the true rig in force then.
    pub fn sample(&self, t: f64, truth: &StereoRig) -> EstimateSample {
        EstimateSample::new(t, self.estimator.rig(), self.estimator.condition(), truth)
    }
}
