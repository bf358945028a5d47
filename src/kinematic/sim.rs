//! One kinematic run: at each law period the true cameras see the marker, the law gives e
//! and J_img, the twist v = −λ L⁺ e (a truncated-SVD pseudo-inverse, as `vpServo`) is turned
//! into the camera's twist, scaled to the speed limits and integrated exactly over the
//! period (cMo ← exp(v·T)⁻¹·cMo, as `vpSimulatorCamera::setVelocity(CAMERA_FRAME, v)`).

use nalgebra::{DMatrix, DVector, Isometry3, Vector2, Vector3, Vector6};

use super::exp_map::exp_twist;
use super::spec::{pose_from_visp, KinematicScenario, Mount};
use crate::error::{Error, Result};
use crate::laws::{camera_twist_map, Law, LawContext};
use crate::vision::{corners_from_stereo, observe, PixelNoise, StereoObservation};

/// Singular values at or below this share of the largest are dropped from L⁺ (ViSP's
/// `vpMatrix::pseudoInverse` default).
pub const PINV_THRESHOLD: f64 = 1e-6;

/// One law period: the state at which iteration k's twist is computed, and that twist.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicSample {
    /// t = k·T (s).
    pub t: f64,
    /// The marker in the left camera frame, cMo.
    pub camera_from_marker: Isometry3<f64>,
    /// The moving body in the world: the left camera (eye-in-hand) or the marker
    /// (eye-to-hand); the world is the first camera frame, or the marker's.
    pub world_from_body: Isometry3<f64>,
    /// The law's twist as the left camera's, relative to the marker (v, ω), before scaling.
    pub camera_twist: Vector6<f64>,
    /// The scale the speed limits applied (1: none).
    pub saturation: f64,
    /// The law's features and error.
    pub s: DVector<f64>,
    /// e = s − s*.
    pub e: DVector<f64>,
    /// The corner pixels seen.
    pub left_px: [Option<Vector2<f64>>; 4],
    /// The right camera's (None on a mono rig).
    pub right_px: [Option<Vector2<f64>>; 4],
    /// The largest corner pixel error against the goal's, over both images (px).
    pub pixel_error_px: f64,
}

/// A finished kinematic run.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicRun {
    /// The law.
    pub law: String,
    /// The variant ("" for the scenario's own settings).
    pub variant: String,
    /// One sample per law period.
    pub samples: Vec<KinematicSample>,
    /// The goal's pixels.
    pub goal: StereoObservation,
    /// Why the run ended before its iterations (the marker left the image, the law failed).
    pub stop: Option<String>,
}

/// v_c = −λ (J_img·B⁻¹)⁺ e, computed as B·(−λ J_img⁺ e): the law's twist of the marker centre
/// m mapped to the left camera's.
fn camera_twist(
    j_img: &DMatrix<f64>,
    e: &DVector<f64>,
    lambda: f64,
    b: &nalgebra::Matrix6<f64>,
) -> Result<Vector6<f64>> {
    let svd = j_img.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let pinv = svd
        .pseudo_inverse(largest * PINV_THRESHOLD)
        .map_err(|why| Error::Numerical { what: "kinematic twist".into(), reason: why.to_string() })?;
    let big_v = -(pinv * e) * lambda;
    Ok(b * Vector6::from_column_slice(big_v.as_slice()))
}

/// The largest distance between seen corners and the goal's (px); +∞ if one is missing.
fn pixel_error(obs: &StereoObservation, goal: &StereoObservation, mono: bool) -> f64 {
    let sides = [(&obs.left, &goal.left), (&obs.right, &goal.right)];
    let mut worst: f64 = 0.0;
    for (now, want) in sides.iter().take(if mono { 1 } else { 2 }) {
        for (a, b) in now.iter().zip(want.iter()) {
            match (a, b) {
                (Some(a), Some(b)) => worst = worst.max((a - b).norm()),
                _ => return f64::INFINITY,
            }
        }
    }
    worst
}

/// The twist scaled as a whole so no component exceeds its limit (`vpRobot::saturateVelocities`).
fn saturation(v: &Vector6<f64>, max_speed: f64, max_rate: f64) -> f64 {
    (0..6).fold(1.0, |scale: f64, i| {
        let limit = if i < 3 { max_speed } else { max_rate };
        if v[i].abs() > limit {
            scale.min(limit / v[i].abs())
        } else {
            scale
        }
    })
}

/// Run `law` (named `law_name`, variant `variant`) through the scenario's task.
pub fn simulate_kinematic(spec: &KinematicScenario, mut law: Box<dyn Law>, variant: &str) -> KinematicRun {
    let rig = spec.rig();
    let marker = spec.marker();
    let ctx = LawContext { rig: &rig, marker: &marker };
    let task = &spec.kinematic;
    let goal =
        observe(&rig, &marker, &pose_from_visp(&task.desired_camera_from_marker), &mut PixelNoise::none());
    let mut run = KinematicRun {
        law: law.name().to_string(),
        variant: variant.to_string(),
        samples: Vec::new(),
        goal,
        stop: None,
    };
    if let Err(e) = law.set_goal(&ctx, &goal) {
        run.stop = Some(format!("the goal: {e}"));
        return run;
    }
    let mut c_m_o = pose_from_visp(&task.initial_camera_from_marker);
    // The world: the first camera frame (eye-to-hand) or the marker's (eye-in-hand).
    let mut world_from_body = match spec.rig.mount {
        Mount::EyeInHand => c_m_o.inverse(),
        Mount::EyeToHand => c_m_o,
    };
    let max_rate = task.max_rate_deg_s.to_radians();
    for k in 0..spec.iterations() {
        let t = k as f64 * task.period_s;
        let obs = observe(&rig, &marker, &c_m_o, &mut PixelNoise::none());
        let step = law.evaluate(&ctx, &obs).and_then(|eval| {
            let points = corners_from_stereo(&rig, &marker, &obs)?;
            let m = points.iter().sum::<Vector3<f64>>() / 4.0;
            let b = camera_twist_map(&rig.left, &m);
            Ok((camera_twist(&eval.j_img, &eval.e, task.lambda, &b)?, eval))
        });
        let (v, eval) = match step {
            Ok(done) => done,
            Err(e) => {
                run.stop = Some(format!("at t = {t:.3} s: {e}"));
                break;
            }
        };
        let scale = saturation(&v, task.max_speed_m_s, max_rate);
        run.samples.push(KinematicSample {
            t,
            camera_from_marker: c_m_o,
            world_from_body,
            camera_twist: v,
            saturation: scale,
            s: eval.s,
            e: eval.e,
            left_px: obs.left,
            right_px: obs.right,
            pixel_error_px: pixel_error(&obs, &goal, rig.mono),
        });
        let motion = exp_twist(&(v * scale), task.period_s);
        c_m_o = motion.inverse() * c_m_o;
        world_from_body = match spec.rig.mount {
            Mount::EyeInHand => world_from_body * motion,
            // The camera is the world: the marker's pose in it is cMo.
            Mount::EyeToHand => c_m_o,
        };
    }
    run
}

impl KinematicRun {
    /// converged (the last corner error below `tolerance_px`), not_converged, or diverged
    /// (the run ended early).
    pub fn status(&self, tolerance_px: f64) -> &'static str {
        match (&self.stop, self.samples.last()) {
            (Some(_), _) | (None, None) => "diverged",
            (None, Some(last)) if last.pixel_error_px < tolerance_px => "converged",
            _ => "not_converged",
        }
    }
}
