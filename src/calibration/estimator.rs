//! The online estimator of T_c^b = `left_from_base`: a weighted Kabsch fit of the window's
//! point pairs, X_Cl ≈ R·X_b + t (eq. 3), refitted at every delivered frame.
//!
//! What the data determine: with the marker points in both frames, R and t are fixed once the
//! window's base-frame points span more than a line (rank ≥ 2 of their covariance). Along a
//! line (the marker centre moved on a straight path, or held still) the rotation about that
//! line is not determined; the estimator then says so ([`FitState::Degenerate`]) and keeps its
//! last estimate. The model's stereo geometry (focal lengths, baseline) is taken as given: a
//! focal error stretches the triangulated points along the viewing direction (depth ∝ f̂·b),
//! which no rigid T can absorb; Umeyama's scale is reported as a diagnostic of it.

use nalgebra::{Isometry3, Vector3};

use super::pose::{rig_with_left_extrinsics, stereo_in_left};
use super::spec::{CalibrationSpec, PairPoints};
use super::window::{PairWindow, PointPair};
use crate::vision::{corners_from_stereo, Marker, StereoObservation, StereoRig};
use crate::vision::{weighted_rigid_fit, weighted_spread};

/// What the last fit attempt made of the window (recorded by its [`FitState::as_str`] name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FitState {
    /// No fit has been made: the estimate is the initial guess.
    Guess,
    /// The estimate is the fit of the current window.
    Fitted,
    /// The window's base points lie (nearly) on a line: the last estimate is kept.
    Degenerate,
    /// Too few pairs in the window (the marker not seen): the last estimate is kept.
    TooFew,
}

impl FitState {
    /// The snake-case name (as recorded).
    pub fn as_str(self) -> &'static str {
        match self {
            FitState::Guess => "guess",
            FitState::Fitted => "fitted",
            FitState::Degenerate => "degenerate",
            FitState::TooFew => "too_few",
        }
    }
}

/// The condition of the estimate: the state of the last fit attempt and the window it saw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// What the last attempt made of the window.
    pub state: FitState,
    /// RMS spread of the window's base points along their principal axes, largest first (m).
    pub spread_m: [f64; 3],
    /// Pairs in the window.
    pub pairs: usize,
    /// Weighted RMS residual of the last fit (m; 0 before any fit).
    pub rms_residual_m: f64,
    /// Umeyama's scale of the last fit (1 before any fit).
    pub scale: f64,
}

/// The estimator: the model's stereo geometry, the window, and the current estimate as a rig.
#[derive(Debug, Clone)]
pub struct OnlineEstimator {
    spec: CalibrationSpec,
    model: StereoRig,
    stereo: StereoRig,
    window: PairWindow,
    rig: StereoRig,
    condition: Condition,
}

impl OnlineEstimator {
    /// An estimator with `model`'s intrinsics and stereo calibration, starting from `guess`
    /// (the rig the laws see until the first fit).
    pub fn new(spec: &CalibrationSpec, model: &StereoRig, guess: StereoRig) -> OnlineEstimator {
        OnlineEstimator {
            spec: spec.clone(),
            model: *model,
            stereo: stereo_in_left(model),
            window: PairWindow::new(spec.window_s, spec.forget_s),
            rig: guess,
            condition: Condition {
                state: FitState::Guess,
                spread_m: [0.0; 3],
                pairs: 0,
                rms_residual_m: 0.0,
                scale: 1.0,
            },
        }
    }

    /// The rig of the current estimate (the laws' `LawContext::rig`).
    pub fn rig(&self) -> &StereoRig {
        &self.rig
    }

    /// The condition of the current estimate.
    pub fn condition(&self) -> &Condition {
        &self.condition
    }

    /// The pairs one frame exposed at `t` gives: the marker points at the controller's
    /// `base_from_marker` (FK at the exposure) and the same points triangulated in the left
    /// camera frame. None when fewer than three corners are seen by both cameras.
    pub fn frame_pairs(
        &self,
        t: f64,
        base_from_marker: &Isometry3<f64>,
        marker: &Marker,
        observation: &StereoObservation,
    ) -> Option<Vec<PointPair>> {
        let camera = corners_from_stereo(&self.stereo, marker, observation).ok()?;
        let base = marker.corners_in_base(base_from_marker);
        let pairs = match self.spec.points {
            PairPoints::Corners => {
                (0..4).map(|i| PointPair { t, base: base[i], camera: camera[i] }).collect()
            }
            PairPoints::Centre => {
                let mean = |p: &[Vector3<f64>; 4]| p.iter().sum::<Vector3<f64>>() / 4.0;
                vec![PointPair { t, base: mean(&base), camera: mean(&camera) }]
            }
        };
        Some(pairs)
    }

    /// Add one frame's pairs (see [`Self::frame_pairs`]) and refit at `now`. Returns whether the
    /// estimate changed.
    pub fn add_frame(
        &mut self,
        now: f64,
        base_from_marker: &Isometry3<f64>,
        marker: &Marker,
        observation: &StereoObservation,
    ) -> bool {
        let pairs = self.frame_pairs(now, base_from_marker, marker, observation).unwrap_or_default();
        self.add_pairs(now, pairs)
    }

    /// Add pairs and refit the window at `now`: a fit when it holds at least `min_pairs` pairs
    /// whose base points spread at least `min_spread_m` along their second principal axis;
    /// else the last estimate is kept and the condition says why. Returns whether the estimate
    /// changed.
    pub fn add_pairs(&mut self, now: f64, pairs: Vec<PointPair>) -> bool {
        self.window.push(now, pairs);
        let (base, camera, weights) = self.window.fit_data(now);
        self.condition.pairs = base.len();
        self.condition.spread_m = weighted_spread(&base, &weights);
        if base.len() < self.spec.min_pairs.max(3) {
            self.condition.state = FitState::TooFew;
            return false;
        }
        if self.condition.spread_m[1] < self.spec.min_spread_m {
            self.condition.state = FitState::Degenerate;
            return false;
        }
        let Ok(fit) = weighted_rigid_fit(&base, &camera, &weights) else {
            self.condition.state = FitState::Degenerate;
            return false;
        };
        let left_from_base = fit.to_from_from;
        self.rig = rig_with_left_extrinsics(
            &self.model,
            left_from_base.rotation.to_rotation_matrix().matrix(),
            &left_from_base.translation.vector,
        );
        self.condition.state = FitState::Fitted;
        self.condition.rms_residual_m = fit.rms_residual_m;
        self.condition.scale = fit.scale;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibration::pose::{left_camera_error, moved_rig, turn_about};
    use crate::rng::Rng;
    use crate::vision::tests::{facing_rig, test_rig};
    use crate::vision::{observe, PixelNoise};
    use nalgebra::UnitQuaternion;

    fn spec() -> CalibrationSpec {
        CalibrationSpec { online: true, window_s: 1e9, forget_s: 1e9, ..CalibrationSpec::default() }
    }

    /// A marker pose on a 3D path in front of the test rig (k-th of a sequence).
    fn pose_on_path(k: usize) -> Isometry3<f64> {
        let s = k as f64 * 0.1;
        let p = Vector3::new(0.15 * (1.3 * s).sin(), 0.2 * s.cos(), 0.12 * (0.7 * s).sin());
        let roll = 0.5 * (0.9 * s).sin();
        facing_rig(p, roll) * UnitQuaternion::from_euler_angles(0.2 * s.sin(), 0.15 * s.cos(), 0.0)
    }

    /// A guess 20° and 0.2 m off the truth.
    fn guess(truth: &StereoRig) -> StereoRig {
        let c = truth.left.centre_in_base().unwrap();
        moved_rig(truth, &turn_about(&c, [8.0, -12.0, 14.0], [0.1, -0.15, 0.08]))
    }

    #[test]
    fn noise_free_pairs_recover_the_camera_pose() {
        let truth = test_rig();
        let marker = Marker::square(0.1);
        let start = guess(&truth);
        let (deg0, mm0) = left_camera_error(&start, &truth);
        assert!(deg0 > 19.0 && mm0 > 190.0, "the guess is {deg0}° and {mm0} mm off");
        for points in [PairPoints::Corners, PairPoints::Centre] {
            let mut est = OnlineEstimator::new(&CalibrationSpec { points, ..spec() }, &truth, start);
            for k in 0..40 {
                let pose = pose_on_path(k);
                let obs = observe(&truth, &marker, &pose, &mut PixelNoise::none());
                est.add_frame(k as f64 * 0.03, &pose, &marker, &obs);
            }
            assert_eq!(est.condition().state, FitState::Fitted, "{points:?}");
            let (r, t) = (&est.rig().left.rotation, &est.rig().left.translation);
            assert!(
                (r - truth.left.rotation).amax() < 1e-9,
                "{points:?}: R off by {}",
                (r - truth.left.rotation).amax()
            );
            assert!(
                (t - truth.left.translation).amax() < 1e-9,
                "{points:?}: t off by {}",
                (t - truth.left.translation).amax()
            );
            assert!((est.rig().right.rotation - truth.right.rotation).amax() < 1e-9);
            assert!((est.rig().right.translation - truth.right.translation).amax() < 1e-9);
            assert!((est.condition().scale - 1.0).abs() < 1e-9);
        }
    }

    /// The error of a fit of `frames` noisy frames, averaged over seeds.
    fn noisy_error(frames: usize, seeds: u64) -> (f64, f64) {
        let truth = test_rig();
        let marker = Marker::square(0.1);
        let (mut deg, mut mm) = (0.0, 0.0);
        for seed in 0..seeds {
            let mut est = OnlineEstimator::new(&spec(), &truth, guess(&truth));
            let mut noise = PixelNoise::new(0.5, false, 100 + seed);
            let mut pick = Rng::seeded(7 + seed);
            for k in 0..frames {
                let pose = pose_on_path((pick.uniform() * 60.0) as usize);
                let obs = observe(&truth, &marker, &pose, &mut noise);
                est.add_frame(k as f64 * 0.03, &pose, &marker, &obs);
            }
            let (d, m) = left_camera_error(est.rig(), &truth);
            deg += d / seeds as f64;
            mm += m / seeds as f64;
        }
        (deg, mm)
    }

    #[test]
    fn with_pixel_noise_the_error_shrinks_with_the_number_of_pairs() {
        let few = noisy_error(5, 20);
        let some = noisy_error(40, 20);
        let many = noisy_error(320, 20);
        // Independent noise: the error falls about as 1/√n (×8 pairs → ÷2.8).
        assert!(some.0 < few.0 / 2.0 && many.0 < some.0 / 2.0, "rotation error {few:?} {some:?} {many:?}");
        assert!(some.1 < few.1 / 2.0 && many.1 < some.1 / 2.0, "position error {few:?} {some:?} {many:?}");
        assert!(many.0 < 0.2 && many.1 < 5.0, "{many:?}");
    }

    #[test]
    fn a_motion_along_one_line_is_reported_as_degenerate_and_the_estimate_kept() {
        let truth = test_rig();
        let marker = Marker::square(0.1);
        let start = guess(&truth);
        let mut est =
            OnlineEstimator::new(&CalibrationSpec { points: PairPoints::Centre, ..spec() }, &truth, start);
        let direction = Vector3::new(0.3, -0.5, 0.2).normalize();
        for k in 0..40 {
            // A pure translation along one line, the marker's orientation fixed.
            let pose = facing_rig(direction * (k as f64 * 0.005 - 0.1), 0.3);
            let obs = observe(&truth, &marker, &pose, &mut PixelNoise::none());
            assert!(!est.add_frame(k as f64 * 0.03, &pose, &marker, &obs));
        }
        let c = est.condition();
        assert_eq!(c.state, FitState::Degenerate);
        assert!(c.spread_m[0] > 0.05 && c.spread_m[1] < 1e-9, "{:?}", c.spread_m);
        assert_eq!(*est.rig(), start, "a degenerate window must not move the estimate");
        // The same line with the corners: the marker's own extent fixes the rotation.
        let mut est = OnlineEstimator::new(&spec(), &truth, start);
        for k in 0..40 {
            let pose = facing_rig(direction * (k as f64 * 0.005 - 0.1), 0.3);
            let obs = observe(&truth, &marker, &pose, &mut PixelNoise::none());
            est.add_frame(k as f64 * 0.03, &pose, &marker, &obs);
        }
        assert_eq!(est.condition().state, FitState::Fitted);
        let (deg, mm) = left_camera_error(est.rig(), &truth);
        assert!(deg < 1e-7 && mm < 1e-6, "{deg}° {mm} mm");
    }

    #[test]
    fn an_unseen_marker_leaves_too_few_pairs() {
        let truth = test_rig();
        let marker = Marker::square(0.1);
        let mut est = OnlineEstimator::new(&spec(), &truth, guess(&truth));
        let hidden = StereoObservation { left: [None; 4], right: [None; 4] };
        assert!(!est.add_frame(0.0, &pose_on_path(0), &marker, &hidden));
        assert_eq!(est.condition().state, FitState::TooFew);
        assert_eq!(est.condition().pairs, 0);
    }
}
