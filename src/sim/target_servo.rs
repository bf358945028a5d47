//! The servo's side of a moving target: every law update the goal becomes the target's
//! filtered features, and (with feed-forward) the error's rate due to the goal's own motion,
//! ∂e/∂t, is found by evaluating a second copy of the law at the goal a moment earlier.
//!
//! ```text
//! ∂e/∂t ≈ [e(s; s_d) − e(s; s_d − ṡ_d h)] / h
//! ```
//!
//! at the current features s, with s_d and ṡ_d the filtered desired pixels and their rate.
//! Being a derivative of the law's own error, it serves every law alike (6DVS's virtual
//! visual space, IBVS's pixels, PBVS's and 2.5DVS's pose errors).

use nalgebra::DVector;

use crate::error::Result;
use crate::laws::wrap_angle;
use crate::laws::{Law, LawContext};
use crate::moving_target::observation_of;
use crate::moving_target::TargetSpec;
use crate::vision::StereoObservation;

/// The step of the goal's finite difference (s): well below the target's time scales, well
/// above round-off in pixels.
pub const GOAL_RATE_STEP_S: f64 = 0.004;

/// What the target's stream hands the servo at a law update (sensing's `target_feed`).
#[derive(Debug, Clone, PartialEq)]
pub struct TargetFeed {
    /// A re-acquisition restarted the stream's filter since the last update.
    pub restarted: bool,
    /// The desired pixels now (16 coordinates, left then right).
    pub desired: Vec<f64>,
    /// Their rate (px/s).
    pub rate: Vec<f64>,
}

/// The servo's side of a moving target: the law's goal follows the target's features, and
/// (with feed-forward) the error's rate due to the goal's own motion is fed forward.
pub struct GoalRate {
    /// The law at the goal a moment earlier (None without feed-forward).
    earlier: Option<Box<dyn Law>>,
    /// The law's angle components, whose difference wraps ([`Law::angle_components`], taken once).
    angles: Vec<usize>,
    /// Time over which the feed-forward comes back after a re-acquisition (s).
    blend_s: f64,
    /// When the last re-acquisition restarted the filter (s).
    restarted_at: Option<f64>,
}

impl GoalRate {
    /// The goal rate of `spec`'s target for `law` (copied when `spec` feeds the goal's rate
    /// forward).
    pub fn new(spec: &TargetSpec, law: &dyn Law) -> GoalRate {
        GoalRate {
            earlier: spec.feed_forward.then(|| law.clone_law()),
            angles: law.angle_components(),
            blend_s: spec.reacquire_blend_s,
            restarted_at: None,
        }
    }

    /// Set `law`'s goal at time `t` to the target's desired features in `feed`; with
    /// feed-forward, ∂e/∂t at the features `current` (feature units per s), times
    /// w = (t − t_r)/blend_s (at most 1) for `reacquire_blend_s` after a re-acquisition at t_r.
    pub fn update_goal(
        &mut self,
        law: &mut dyn Law,
        ctx: &LawContext,
        current: &StereoObservation,
        t: f64,
        feed: &TargetFeed,
    ) -> Result<Option<DVector<f64>>> {
        if feed.restarted {
            self.restarted_at = Some(t);
        }
        law.set_goal(ctx, &observation_of(&feed.desired))?;
        let Some(earlier) = self.earlier.as_mut() else {
            return Ok(None);
        };
        let de =
            goal_rate_wrapped(law, earlier.as_mut(), ctx, current, &feed.desired, &feed.rate, &self.angles)?;
        let weight = match self.restarted_at {
            Some(t_r) if self.blend_s > 0.0 => ((t - t_r) / self.blend_s).min(1.0),
            _ => 1.0,
        };
        Ok(Some(de * weight))
    }
}

/// ∂e/∂t at `current` for a goal at the pixels `desired` moving at `rate` (px/s): `law`
/// has its goal at `desired`, `earlier` is set here to the goal `GOAL_RATE_STEP_S` before.
pub fn goal_rate(
    law: &dyn Law,
    earlier: &mut dyn Law,
    ctx: &LawContext,
    current: &StereoObservation,
    desired: &[f64],
    rate: &[f64],
) -> Result<DVector<f64>> {
    goal_rate_wrapped(law, earlier, ctx, current, desired, rate, &law.angle_components())
}

/// [`goal_rate`] with the law's angle components given (`angles`).
fn goal_rate_wrapped(
    law: &dyn Law,
    earlier: &mut dyn Law,
    ctx: &LawContext,
    current: &StereoObservation,
    desired: &[f64],
    rate: &[f64],
    angles: &[usize],
) -> Result<DVector<f64>> {
    let h = GOAL_RATE_STEP_S;
    let before: Vec<f64> = desired.iter().zip(rate).map(|(s, r)| s - r * h).collect();
    earlier.set_goal(ctx, &observation_of(&before))?;
    let e_now = law.evaluate(ctx, current)?.e;
    let e_before = earlier.evaluate(ctx, current)?.e;
    let mut de = e_now - e_before;
    // An angle error that wraps at ±π between the two goals moved by 2π less than it seems.
    for &i in angles {
        de[i] = wrap_angle(de[i]);
    }
    Ok(de / h)
}
