//! Why a run failed, as one word a sweep can count: read from how the run ended (its
//! [`Stop`], or its status) and from what its path went through.

use serde::Serialize;

use crate::laws::registry;
use crate::sim::stop::Stop;
use crate::sim::trajectory::{Status, Trajectory};

/// |cos β| below this on the way counts as passing the ZYX Euler singularity (β within
/// 2.9° of ±90°).
pub const EULER_SINGULAR_COS: f64 = 0.05;

/// The mechanism of a failed run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// A joint reached a position limit.
    JointLimit,
    /// A joint ran faster than its rated speed.
    OverSpeed,
    /// Torque saturated for longer than the scenario allows.
    TorqueSaturation,
    /// The law had no usable output for too long, with a corner out of an image.
    MarkerLost,
    /// The law had no usable output for too long with every corner seen (singular or
    /// non-finite law output).
    LawHold,
    /// A law with Euler-angle features passed cos β ≈ 0 on the way (its orientation feature's
    /// own singularity); whatever stopped the run followed from it.
    EulerSingularity,
    /// The law stopped commanding motion with error left ([`super::stall`]).
    LocalMinimum,
    /// Time ran out with the error still above tolerance.
    TimeOut,
    /// Non-finite state or torque, or a goal the law could not use.
    Numerical,
}

impl Failure {
    /// Every mechanism, in the order the summaries list them.
    pub const ALL: [Failure; 9] = [
        Failure::JointLimit,
        Failure::OverSpeed,
        Failure::TorqueSaturation,
        Failure::MarkerLost,
        Failure::LawHold,
        Failure::EulerSingularity,
        Failure::LocalMinimum,
        Failure::TimeOut,
        Failure::Numerical,
    ];

    /// The snake-case name (CSV cells, JSON keys).
    pub fn as_str(self) -> &'static str {
        match self {
            Failure::JointLimit => "joint_limit",
            Failure::OverSpeed => "over_speed",
            Failure::TorqueSaturation => "torque_saturation",
            Failure::MarkerLost => "marker_lost",
            Failure::LawHold => "law_hold",
            Failure::EulerSingularity => "euler_singularity",
            Failure::LocalMinimum => "local_minimum",
            Failure::TimeOut => "time_out",
            Failure::Numerical => "numerical",
        }
    }
}

/// The smallest |cos β| of the law's Euler pitch over the run (None for a law without Euler
/// features, or one outside the registry).
pub fn min_cos_pitch(traj: &Trajectory) -> Option<f64> {
    let index = registry::euler_pitch_index(&traj.law)?;
    traj.samples.iter().filter_map(|s| s.s.get(index)).map(|b| b.cos().abs()).reduce(f64::min)
}

/// The mechanism of a run that did not converge (None for a converged one).
pub fn failure(traj: &Trajectory, status: Status) -> Option<Failure> {
    if status == Status::Converged {
        return None;
    }
    if min_cos_pitch(traj).is_some_and(|c| c < EULER_SINGULAR_COS) {
        return Some(Failure::EulerSingularity);
    }
    let lost = || traj.samples.iter().any(|s| s.left_px.iter().chain(&s.right_px).any(Option::is_none));
    Some(match (&traj.stop, status) {
        (Some(Stop::JointLimit { .. }), _) => Failure::JointLimit,
        (Some(Stop::Overspeed { .. }), _) => Failure::OverSpeed,
        (Some(Stop::Saturation { .. }), _) => Failure::TorqueSaturation,
        (Some(Stop::HoldTooLong { .. }), _) if lost() => Failure::MarkerLost,
        (Some(Stop::HoldTooLong { .. }), _) => Failure::LawHold,
        (Some(_), _) => Failure::Numerical,
        (None, Status::LocalMinimum) => Failure::LocalMinimum,
        (None, _) => Failure::TimeOut,
    })
}
