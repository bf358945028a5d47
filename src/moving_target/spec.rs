//! The scenario's `[target]` table: a moving desired pose instead of a fixed goal.

use serde::{Deserialize, Serialize};

use crate::field_check::{non_negative, positive};
use crate::limits::MAX_DURATION_S;

/// When the desired features are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetMode {
    /// Taught (the paper's Experiment 1): the hand-held marker's features were recorded by
    /// the rig beforehand and are replayed, each dated at its exposure, with no latency.
    #[default]
    Taught,
    /// Live (Experiment 2): the rig watches the target during the run; its frames reach the
    /// law after the cameras' latency, like the robot's own.
    Live,
}

/// What one stretch of the target's path does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentKind {
    /// The marker centre moves by `move_mm` along a straight line while the marker turns by
    /// the rotation vector `turn_deg` (both in the base frame).
    Line,
    /// The whole marker pose turns by `angle_deg` about `axis` through the point `center_mm`
    /// (from the marker centre at the segment's start): a curve on a sphere, the marker
    /// turning with it like a label on a globe.
    Sphere,
    /// The target rests.
    Pause,
}

/// One stretch of the target's path (`[[target.segment]]`). Every motion follows a
/// minimum-jerk time law σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵ over its duration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSegmentSpec {
    /// What the segment does.
    pub kind: SegmentKind,
    /// How long it takes (s).
    pub duration_s: f64,
    /// `line`: displacement of the marker centre, base frame (mm; default none).
    pub move_mm: Option<[f64; 3]>,
    /// `line`: rotation vector of the marker's turn, base frame (deg; default none).
    pub turn_deg: Option<[f64; 3]>,
    /// `sphere`: the centre, from the marker centre at the segment's start, base frame (mm).
    pub center_mm: Option<[f64; 3]>,
    /// `sphere`: the axis of the turn, base frame (any length but zero).
    pub axis: Option<[f64; 3]>,
    /// `sphere`: the angle of the turn (deg).
    pub angle_deg: Option<f64>,
}

impl TargetSegmentSpec {
    /// A segment of `kind` lasting `duration_s`, with none of its optional fields set.
    pub fn new(kind: SegmentKind, duration_s: f64) -> Self {
        Self { kind, duration_s, move_mm: None, turn_deg: None, center_mm: None, axis: None, angle_deg: None }
    }
}

/// How the desired features rejoin the target when it is found again after a loss.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reacquire {
    /// The filter restarts at the new detection (at rest, with the first detection's
    /// uncertainty) and the feed-forward is blended back in over `reacquire_blend_s`.
    /// Restarting the sliding reference as well (S_d = S absorbing the error's jump) was
    /// measured on `exp2_target_lost` and not kept: 6DVS's ratio 0.31 instead of 0.43, but a
    /// tracking RMS of 20.0 mm instead of 17.3 (14.5 before either).
    Restart,
    /// The filter corrects with the new detection like any other: the jump from the held
    /// detection becomes a burst of estimated rate, fed forward (the behaviour before issue
    /// 25). The default: on `exp1_teach_execute` (a taught path, lost for 0.3–0.5 s) a
    /// restart turns the filter's smooth pull towards the new detection into a step of the
    /// goal: 2.5DVS's tracking RMS goes from 4.05 to 5.14 mm (its 5 mm claim fails) and the
    /// no-feed-forward variants' re-acquisition ratio from 0.8–1.3 to 2.3–2.7.
    #[default]
    Continue,
}

/// A moving target (scenario `[target]` table). Its path starts at the scenario's desired
/// endpoint (Table I's desired pixels), rests there until `start_s`, then runs its segments
/// in order and rests at the last pose. The run's goal is that last pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TargetSpec {
    /// Taught (recorded, replayed) or live (watched during the run). Default `taught`.
    pub mode: TargetMode,
    /// When the target leaves the desired endpoint (s); the robot approaches it before. Default 5.
    pub start_s: f64,
    /// Start of the window over which tracking errors are reported (s; default `start_s`).
    pub track_from_s: Option<f64>,
    /// Feed the desired features' rate forward into the law (ẋ_d of the sliding reference).
    /// Default true.
    pub feed_forward: bool,
    /// Also run every law without feed-forward (variant `no_feed_forward`), for contrast.
    /// Default false.
    pub compare_without_feed_forward: bool,
    /// Amplitude of the hand's tremor on each axis of the marker centre (mm; default 0).
    pub tremor_mm: f64,
    /// Amplitude of the tremor on each axis of the marker's rotation (deg; default 0).
    pub tremor_deg: f64,
    /// Centre frequency of the tremor (Hz; default 8, physiological tremor is 4–12 Hz).
    pub tremor_hz: f64,
    /// Pixel noise of the target's detection (px, standard deviation; default 0).
    pub noise_px: f64,
    /// Stretches [from_s, to_s] in which the target is not detected: the last detection is
    /// held (as the paper does). Default none.
    pub lost_s: Vec<[f64; 2]>,
    /// Spectral density of the white acceleration of the constant-velocity filter on the
    /// desired features (px²/s³): lower is smoother and slower. Default 2e4.
    pub filter_psd: f64,
    /// The filter's measurement standard deviation (px; default 1).
    pub filter_sigma_px: f64,
    /// What a re-acquisition does (the first detection after a lost stretch); default
    /// `"continue"`. See [`Reacquire`].
    pub reacquire: Reacquire,
    /// With `reacquire = "restart"`: the feed-forward ∂e/∂t is blended back in linearly over
    /// this time after the re-acquisition is delivered (s; default 0.5; 0 gives it back at once).
    pub reacquire_blend_s: f64,
    /// Seed of the tremor's phases and of the detection noise. Default 7.
    pub seed: u64,
    /// The path, in order.
    #[serde(rename = "segment")]
    pub segments: Vec<TargetSegmentSpec>,
}

impl Default for TargetSpec {
    fn default() -> Self {
        Self {
            mode: TargetMode::Taught,
            start_s: 5.0,
            track_from_s: None,
            feed_forward: true,
            compare_without_feed_forward: false,
            tremor_mm: 0.0,
            tremor_deg: 0.0,
            tremor_hz: 8.0,
            noise_px: 0.0,
            lost_s: Vec::new(),
            filter_psd: 2e4,
            filter_sigma_px: 1.0,
            reacquire: Reacquire::Continue,
            reacquire_blend_s: 0.5,
            seed: 7,
            segments: Vec::new(),
        }
    }
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl TargetSpec {
    /// The start of the tracking-error window (s).
    pub fn track_from(&self) -> f64 {
        self.track_from_s.unwrap_or(self.start_s)
    }

    /// When the path's last segment ends (s).
    pub fn end_s(&self) -> f64 {
        self.start_s + self.segments.iter().map(|s| s.duration_s).sum::<f64>()
    }

    /// Check every field; the error names it (`target.segment.2.axis`).
    pub fn check(&self) -> Result<(), (String, String)> {
        let nonneg = |name: &str, v: f64| non_negative(&format!("target.{name}"), v);
        let pos = |name: &str, v: f64| positive(&format!("target.{name}"), v);
        nonneg("start_s", self.start_s)?;
        if let Some(t) = self.track_from_s {
            nonneg("track_from_s", t)?;
        }
        nonneg("tremor_mm", self.tremor_mm)?;
        nonneg("tremor_deg", self.tremor_deg)?;
        pos("tremor_hz", self.tremor_hz)?;
        nonneg("noise_px", self.noise_px)?;
        pos("filter_psd", self.filter_psd)?;
        pos("filter_sigma_px", self.filter_sigma_px)?;
        nonneg("reacquire_blend_s", self.reacquire_blend_s)?;
        for (i, [a, b]) in self.lost_s.iter().enumerate() {
            if !(a.is_finite() && b.is_finite() && *a >= 0.0 && a < b) {
                return Err((
                    format!("target.lost_s.{i}"),
                    format!("[{a}, {b}] must be an interval with 0 ≤ from < to"),
                ));
            }
        }
        if self.segments.is_empty() {
            return Err(("target.segment".into(), "a target needs at least one [[target.segment]]".into()));
        }
        for (i, s) in self.segments.iter().enumerate() {
            check_segment(s).map_err(|(f, why)| (format!("target.segment.{i}.{f}"), why))?;
        }
        // The path is checked to stay in view every 50 ms: a path longer than any run may
        // last would be a time bomb for that check and means nothing to a run.
        if self.end_s() > MAX_DURATION_S {
            return Err((
                "target.segment".into(),
                format!(
                    "the path ends at {} s, later than the {MAX_DURATION_S} s a run may last",
                    self.end_s()
                ),
            ));
        }
        Ok(())
    }
}

fn check_segment(s: &TargetSegmentSpec) -> Result<(), (String, String)> {
    if !(s.duration_s.is_finite() && s.duration_s > 0.0) {
        return Err(("duration_s".into(), format!("must be a positive number, got {}", s.duration_s)));
    }
    let named: [(&str, bool); 5] = [
        ("move_mm", s.move_mm.is_some()),
        ("turn_deg", s.turn_deg.is_some()),
        ("center_mm", s.center_mm.is_some()),
        ("axis", s.axis.is_some()),
        ("angle_deg", s.angle_deg.is_some()),
    ];
    let allowed: &[&str] = match s.kind {
        SegmentKind::Line => &["move_mm", "turn_deg"],
        SegmentKind::Sphere => &["center_mm", "axis", "angle_deg"],
        SegmentKind::Pause => &[],
    };
    if let Some((field, _)) = named.iter().find(|(f, given)| *given && !allowed.contains(f)) {
        return Err((field.to_string(), format!("does not apply to a {:?} segment", s.kind).to_lowercase()));
    }
    for (field, v) in [("move_mm", s.move_mm), ("turn_deg", s.turn_deg), ("center_mm", s.center_mm)] {
        if v.is_some_and(|v| !finite3(&v)) {
            return Err((field.into(), "must be three finite numbers".into()));
        }
    }
    match s.kind {
        SegmentKind::Line if s.move_mm.is_none() && s.turn_deg.is_none() => {
            Err(("move_mm".into(), "a line segment needs move_mm, turn_deg or both".into()))
        }
        SegmentKind::Sphere => {
            let axis =
                s.axis.ok_or_else(|| ("axis".to_string(), "a sphere segment needs an axis".to_string()))?;
            if !finite3(&axis) || axis.iter().all(|x| *x == 0.0) {
                return Err(("axis".into(), format!("must be a finite, non-zero vector, got {axis:?}")));
            }
            s.center_mm
                .ok_or_else(|| ("center_mm".to_string(), "a sphere segment needs a centre".to_string()))?;
            match s.angle_deg {
                Some(a) if a.is_finite() => Ok(()),
                Some(a) => Err(("angle_deg".into(), format!("must be a finite number, got {a}"))),
                None => Err(("angle_deg".into(), "a sphere segment needs an angle".into())),
            }
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pause(duration_s: f64) -> TargetSegmentSpec {
        TargetSegmentSpec::new(SegmentKind::Pause, duration_s)
    }

    #[test]
    fn a_path_longer_than_any_run_is_refused_by_field() {
        // Found by the fuzz: a 4e300 s segment made the in-view check loop for ever.
        let spec = TargetSpec { segments: vec![pause(1.0), pause(4e300)], ..TargetSpec::default() };
        let (field, why) = spec.check().unwrap_err();
        assert_eq!(field, "target.segment");
        assert!(why.contains("later than"), "{why}");
        assert!(TargetSpec { segments: vec![pause(1.0)], ..TargetSpec::default() }.check().is_ok());
    }

    #[test]
    fn a_field_of_another_kind_of_segment_is_named() {
        let mut seg = pause(1.0);
        seg.axis = Some([0.0, 0.0, 1.0]);
        let spec = TargetSpec { segments: vec![pause(1.0), seg], ..TargetSpec::default() };
        assert_eq!(spec.check().unwrap_err().0, "target.segment.1.axis");
    }
}
