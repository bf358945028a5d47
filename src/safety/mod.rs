//! Safety fields added after the visual-servoing law: Khatib's artificial potential fields
//! (the paper's ref. [28]) keeping the arm off the elbow singularity, the table, itself and
//! obstacles (issue 13, Sec. V).
//!
//! Each constraint has a signed margin ρ (m; rad for the singularity), below zero a violation:
//!
//! ```text
//! singularity     ρ = |q3| − clearance_rad                       ∇_q ρ = sign(q3) e₃
//! table           ρ = min over capsules of  d(capsule, z ≤ h) − clearance_m
//! self_collision  ρ = min over pairs of     d(capsule_i, capsule_j) − clearance_m
//! obstacle        ρ = min over capsules of  d(capsule, obstacle(t)) − clearance_m
//!                 ∇_q ρ = (J_b − J_a)ᵀ n   (n from witness a to witness b)
//! ```
//!
//! with the distances by parry3d-f64 ([`distance`]), the capsules of [`capsules`] and every
//! pair inside its influence distance ρ₀ contributing Khatib's field ([`field`]):
//! U = ½ η (1/ρ − 1/ρ₀)², q̇_apf = −Σ ∇_q U = Σ η (1/ρ − 1/ρ₀) / ρ² ∇_q ρ. The loop adds
//! q̇_apf to the law's q̇_r before the speed limit. ρ is clamped at 1 % of ρ₀ inside the
//! field, so a violated constraint gets the largest finite push back.
//!
//! A violation is a sampled margin below zero. A constraint whose `enabled` is false is
//! still measured (its readings are reported) but adds nothing to q̇_apf. The field ignores
//! an obstacle's own velocity (Khatib's static potential); the margin uses its position at t.

mod capsules;
mod distance;
mod field;
mod monitor;
mod obstacle;
mod scene;
mod spec;
mod state;

pub use monitor::Safety;
pub use scene::ScenePrimitive;
pub use spec::{ObstacleShapeSpec, ObstacleSpec, SafetySpec, SelfCollisionSpec, SingularitySpec, TableSpec};
pub use state::{ConstraintReading, PairReading, SafetyState};
