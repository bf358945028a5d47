//! The target marker's scripted path: segments from the desired endpoint, each on a
//! minimum-jerk time law, and the hand's tremor on top.

use std::f64::consts::TAU;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::spec::{SegmentKind, TargetSegmentSpec, TargetSpec};
use crate::rng::Rng;

/// Minimum-jerk time law σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1] (clamped outside).
pub fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// One sinusoid of the tremor: frequency (Hz), phase (rad) and unit direction.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Wave {
    hz: f64,
    phase: f64,
    direction: Vector3<f64>,
}

/// The path of the target marker's pose in the base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetPath {
    start_s: f64,
    /// Each segment's start time and pose, and its spec.
    segments: Vec<(f64, Isometry3<f64>, TargetSegmentSpec)>,
    end_pose: Isometry3<f64>,
    tremor_m: f64,
    tremor_rad: f64,
    position_waves: Vec<Wave>,
    rotation_waves: Vec<Wave>,
}

/// The pose `seg` gives from `start` at the fraction `sigma` of its motion.
fn segment_pose(seg: &TargetSegmentSpec, start: &Isometry3<f64>, sigma: f64) -> Isometry3<f64> {
    match seg.kind {
        SegmentKind::Pause => *start,
        SegmentKind::Line => {
            let d = Vector3::from(seg.move_mm.unwrap_or([0.0; 3])) * 1e-3;
            let turn = Vector3::from(seg.turn_deg.unwrap_or([0.0; 3])).map(f64::to_radians);
            let rotation = UnitQuaternion::from_scaled_axis(turn * sigma) * start.rotation;
            Isometry3::from_parts(Translation3::from(start.translation.vector + d * sigma), rotation)
        }
        SegmentKind::Sphere => {
            let c = start.translation.vector + Vector3::from(seg.center_mm.unwrap_or([0.0; 3])) * 1e-3;
            let axis = Unit::new_normalize(Vector3::from(seg.axis.unwrap_or([0.0, 0.0, 1.0])));
            let r = UnitQuaternion::from_axis_angle(&axis, seg.angle_deg.unwrap_or(0.0).to_radians() * sigma);
            let about_c = Translation3::from(c) * r * Translation3::from(-c);
            about_c * start
        }
    }
}

fn waves(rng: &mut Rng, hz: f64) -> Vec<Wave> {
    // Three incommensurate tones around the centre frequency: an irregular, band-limited
    // chatter rather than one clean sine.
    [0.71, 1.0, 1.37]
        .iter()
        .map(|k| {
            let direction = Vector3::new(rng.gaussian(), rng.gaussian(), rng.gaussian());
            let direction = if direction.norm() > 1e-9 { direction.normalize() } else { Vector3::x() };
            Wave { hz: hz * k, phase: TAU * rng.uniform(), direction }
        })
        .collect()
}

fn wave_sum(waves: &[Wave], t: f64) -> Vector3<f64> {
    // Normalised so each axis swings about ±1 (RMS 1/√2 per tone, three tones).
    waves.iter().map(|w| w.direction * (TAU * w.hz * t + w.phase).sin()).sum::<Vector3<f64>>()
        * (3.0f64).sqrt().recip()
}

impl TargetPath {
    /// The path of `spec` from `start` (the desired endpoint's marker pose).
    pub fn new(spec: &TargetSpec, start: &Isometry3<f64>) -> TargetPath {
        let mut t = spec.start_s;
        let mut pose = *start;
        let mut segments = Vec::with_capacity(spec.segments.len());
        for seg in &spec.segments {
            segments.push((t, pose, seg.clone()));
            pose = segment_pose(seg, &pose, 1.0);
            t += seg.duration_s;
        }
        let mut rng = Rng::seeded(spec.seed);
        TargetPath {
            start_s: spec.start_s,
            segments,
            end_pose: pose,
            tremor_m: spec.tremor_mm * 1e-3,
            tremor_rad: spec.tremor_deg.to_radians(),
            position_waves: waves(&mut rng, spec.tremor_hz),
            rotation_waves: waves(&mut rng, spec.tremor_hz),
        }
    }

    /// The intended pose at `t` (no tremor): what the person means to do.
    pub fn pose(&self, t: f64) -> Isometry3<f64> {
        if t < self.start_s {
            return self.segments.first().map_or(self.end_pose, |(_, p, _)| *p);
        }
        for (t0, start, seg) in &self.segments {
            if t < t0 + seg.duration_s {
                return segment_pose(seg, start, min_jerk((t - t0) / seg.duration_s));
            }
        }
        self.end_pose
    }

    /// The pose the hand really holds at `t`: the intended one with the tremor added (a
    /// small translation of the centre and a small turn about it).
    pub fn held_pose(&self, t: f64) -> Isometry3<f64> {
        let pose = self.pose(t);
        if self.tremor_m == 0.0 && self.tremor_rad == 0.0 {
            return pose;
        }
        let dp = wave_sum(&self.position_waves, t) * self.tremor_m;
        let dr = UnitQuaternion::from_scaled_axis(wave_sum(&self.rotation_waves, t) * self.tremor_rad);
        Isometry3::from_parts(Translation3::from(pose.translation.vector + dp), dr * pose.rotation)
    }

    /// The pose at the end of the path (the run's goal).
    pub fn end_pose(&self) -> Isometry3<f64> {
        self.end_pose
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::moving_target::spec::SegmentKind;

    fn seg(kind: SegmentKind, duration_s: f64) -> TargetSegmentSpec {
        TargetSegmentSpec::new(kind, duration_s)
    }

    #[test]
    fn min_jerk_starts_and_ends_at_rest() {
        assert_eq!(min_jerk(0.0), 0.0);
        assert_eq!(min_jerk(1.0), 1.0);
        assert!((min_jerk(0.5) - 0.5).abs() < 1e-12);
        let h = 1e-6;
        assert!(((min_jerk(h) - min_jerk(0.0)) / h).abs() < 1e-6);
        assert!(((min_jerk(1.0) - min_jerk(1.0 - h)) / h).abs() < 1e-5);
    }

    #[test]
    fn segments_chain_and_a_sphere_keeps_its_radius() {
        let mut line = seg(SegmentKind::Line, 2.0);
        line.move_mm = Some([100.0, 0.0, 0.0]);
        line.turn_deg = Some([0.0, 0.0, 30.0]);
        let mut sphere = seg(SegmentKind::Sphere, 3.0);
        sphere.center_mm = Some([0.0, 0.0, -200.0]);
        sphere.axis = Some([1.0, 0.0, 0.0]);
        sphere.angle_deg = Some(40.0);
        let spec = TargetSpec {
            start_s: 1.0,
            segments: vec![line, seg(SegmentKind::Pause, 1.0), sphere],
            ..TargetSpec::default()
        };
        let start = Isometry3::translation(0.5, 0.0, 0.8);
        let path = TargetPath::new(&spec, &start);
        assert_eq!(path.pose(0.5), start);
        let after_line = path.pose(3.5);
        assert!((after_line.translation.vector - Vector3::new(0.6, 0.0, 0.8)).norm() < 1e-12);
        assert!((after_line.rotation.angle().to_degrees() - 30.0).abs() < 1e-9);
        let centre = Vector3::new(0.6, 0.0, 0.6);
        for t in [4.0, 5.0, 6.0, 7.0] {
            let r = (path.pose(t).translation.vector - centre).norm();
            assert!((r - 0.2).abs() < 1e-12, "t {t}: radius {r}");
        }
        assert_eq!(path.pose(100.0), path.end_pose());
        // The end of the sphere segment: turned 40° about x through the centre.
        let end = path.end_pose().translation.vector - centre;
        assert!((end.angle(&Vector3::new(0.0, 0.0, 0.2)).to_degrees() - 40.0).abs() < 1e-9);
    }

    #[test]
    fn tremor_is_small_bounded_and_deterministic() {
        let mut pause = seg(SegmentKind::Pause, 10.0);
        pause.duration_s = 10.0;
        let spec =
            TargetSpec { tremor_mm: 2.0, tremor_deg: 1.0, segments: vec![pause], ..TargetSpec::default() };
        let start = Isometry3::translation(0.5, 0.0, 0.8);
        let a = TargetPath::new(&spec, &start);
        let b = TargetPath::new(&spec, &start);
        let mut peak: f64 = 0.0;
        for k in 0..1000 {
            let t = k as f64 * 0.01;
            assert_eq!(a.held_pose(t), b.held_pose(t));
            let d = a.held_pose(t).translation.vector - start.translation.vector;
            peak = peak.max(d.amax());
        }
        assert!(peak > 0.5e-3 && peak <= 2.0e-3 * 3.0f64.sqrt() + 1e-12, "peak {peak}");
    }
}
