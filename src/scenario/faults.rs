//! The `[noise]` and `[faults]` tables: what the real cameras get wrong.

use serde::{Deserialize, Serialize};

use super::camera_spec::RigSpec;
use super::field_check::{fail, non_negative, positive, FieldCheck};

/// Camera faults injected into a run (all off by default), and how long a run may go
/// without a usable law output before it is given up as diverged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaultSpec {
    /// Probability that a camera frame starts a burst of lost frames.
    pub frame_drop_probability: f64,
    /// Frames lost per burst (≥ 1).
    pub drop_burst_frames: usize,
    /// Intervals [from_s, to_s] during which the marker is hidden from both cameras.
    pub occlusions_s: Vec<[f64; 2]>,
    /// Seed of the drop generator.
    pub seed: u64,
    /// A law that gives no usable command (marker not seen, singular or non-finite matrix)
    /// for longer than this, without a break, ends the run as diverged (s).
    pub max_hold_s: f64,
}

impl Default for FaultSpec {
    fn default() -> Self {
        Self {
            frame_drop_probability: 0.0,
            drop_burst_frames: 0,
            occlusions_s: Vec::new(),
            seed: 0,
            max_hold_s: 5.0,
        }
    }
}

impl FaultSpec {
    /// A probability, bursts of at least one frame when frames drop, occlusions that are
    /// intervals, and a positive hold time.
    pub fn check(&self) -> FieldCheck {
        let p = self.frame_drop_probability;
        if !(p.is_finite() && (0.0..=1.0).contains(&p)) {
            return fail("faults.frame_drop_probability", format!("must lie in [0, 1], got {p}"));
        }
        if p > 0.0 && self.drop_burst_frames == 0 {
            return fail("faults.drop_burst_frames", "must be at least 1 when frames are dropped");
        }
        for (i, [a, b]) in self.occlusions_s.iter().enumerate() {
            if !(a.is_finite() && b.is_finite() && *a >= 0.0 && a < b) {
                return fail(
                    &format!("faults.occlusions_s.{i}"),
                    format!("[{a}, {b}] must be an interval with 0 ≤ from < to"),
                );
            }
        }
        positive("faults.max_hold_s", self.max_hold_s)
    }
}

/// Pixel noise of the real cameras.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseSpec {
    /// Standard deviation of Gaussian pixel noise (px).
    pub sigma_px: f64,
    /// Round observed pixels to whole pixels.
    pub round_to_pixel: bool,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl Default for NoiseSpec {
    fn default() -> Self {
        Self { sigma_px: 0.0, round_to_pixel: false, seed: 1 }
    }
}

impl NoiseSpec {
    /// A standard deviation of zero or more, below the smaller image side of `rig`.
    pub fn check(&self, rig: &RigSpec) -> FieldCheck {
        let sigma = self.sigma_px;
        non_negative("noise.sigma_px", sigma)?;
        let image_side = rig.smallest_image_side_px();
        if sigma >= image_side {
            return fail(
                "noise.sigma_px",
                format!(
                    "{sigma} px is not below the smaller image side ({image_side} px): every corner would \
                     land anywhere, leaving nothing to servo on"
                ),
            );
        }
        Ok(())
    }
}
