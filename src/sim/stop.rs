//! Why a run ended early: one enum for every place the loop gives up, so a new check is one
//! variant and its words, and the summary's `reason` is its `Display`.

use std::fmt;

use serde::{Deserialize, Serialize};

/// A run stopped before its duration ran out (status `diverged`).
///
/// Times are simulated seconds; joints are numbered 1…6 as in the paper. The `Display` text
/// is the summary's `reason` and the recording's `diverged` metadata, word for word.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Stop {
    /// q or q̇ of the plant became NaN or infinite.
    NonFiniteState {
        /// When (s).
        t: f64,
    },
    /// A joint ran faster than its rated speed (a real drive trips; the plant does not cap it).
    Overspeed {
        /// The joint (1…6).
        joint: usize,
        /// Its speed (rad/s).
        speed_rad_s: f64,
        /// Its rated speed (rad/s).
        max_rad_s: f64,
        /// When (s).
        t: f64,
    },
    /// The law could not take the next goal of a setpoint change.
    SetpointChange {
        /// When (s).
        t: f64,
        /// The goal's name.
        goal: String,
        /// The law's error.
        error: String,
    },
    /// The law gave no usable output for longer than the scenario allows.
    HoldTooLong {
        /// The limit (s).
        max_hold_s: f64,
        /// Start of the hold (s).
        since_s: f64,
        /// The law's last error.
        error: String,
    },
    /// The controller's torque became NaN or infinite.
    NonFiniteTorque {
        /// When (s).
        t: f64,
    },
    /// Torque saturated without a break for longer than the scenario allows.
    Saturation {
        /// The limit (s).
        limit_s: f64,
        /// The saturated joints (1…6) at the last step.
        joints: Vec<usize>,
    },
    /// A joint reached a position limit.
    JointLimit {
        /// The joints at a limit (1…6).
        joints: Vec<usize>,
        /// When (s).
        t: f64,
    },
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::NonFiniteState { t } => write!(f, "non-finite joint state at t = {t:.3} s"),
            Stop::Overspeed { joint, speed_rad_s, max_rad_s, t } => write!(
                f,
                "joint {joint} at {speed_rad_s:.2} rad/s exceeds its maximum speed {max_rad_s:.2} rad/s at t = {t:.3} s"
            ),
            Stop::SetpointChange { t, goal, error } => {
                write!(f, "the setpoint change at t = {t:.3} s to {goal} cannot be used: {error}")
            }
            Stop::HoldTooLong { max_hold_s, since_s, error } => write!(
                f,
                "no usable law output for more than {max_hold_s} s (since t = {since_s:.3} s): {error}"
            ),
            Stop::NonFiniteTorque { t } => write!(f, "non-finite torque command at t = {t:.3} s"),
            Stop::Saturation { limit_s, joints } => {
                write!(f, "torque saturated for more than {limit_s} s (joints {joints:?})")
            }
            Stop::JointLimit { joints, t } => {
                write!(f, "joint position limit reached (joints {joints:?}) at t = {t:.3} s")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_words_are_the_summary_reasons() {
        let s = Stop::Overspeed { joint: 5, speed_rad_s: 10.512, max_rad_s: 10.0, t: 0.7 };
        assert_eq!(
            s.to_string(),
            "joint 5 at 10.51 rad/s exceeds its maximum speed 10.00 rad/s at t = 0.700 s"
        );
        let s = Stop::Saturation { limit_s: 0.5, joints: vec![2, 3] };
        assert_eq!(s.to_string(), "torque saturated for more than 0.5 s (joints [2, 3])");
        let s = Stop::HoldTooLong { max_hold_s: 1.0, since_s: 2.1, error: "x".into() };
        assert_eq!(s.to_string(), "no usable law output for more than 1 s (since t = 2.100 s): x");
    }

    #[test]
    fn a_stop_survives_a_json_round_trip() {
        let s = Stop::JointLimit { joints: vec![3], t: 1.25 };
        let text = serde_json::to_string(&s).expect("serializes");
        assert!(text.contains("\"kind\":\"joint_limit\""), "{text}");
        assert_eq!(serde_json::from_str::<Stop>(&text).expect("parses"), s);
    }
}
