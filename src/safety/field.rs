//! Khatib's artificial potential field (the paper's ref. [28]) on one constraint's margin ρ:
//!
//! ```text
//! U(ρ)   = ½ η (1/ρ − 1/ρ₀)²        for ρ < ρ₀, 0 beyond
//! ∇_q U  = −η (1/ρ − 1/ρ₀) / ρ² · ∇_q ρ
//! q̇_apf  = −∇_q U
//! ```
//!
//! with ρ₀ the influence distance, η the gain and ρ clamped below at [`MARGIN_FLOOR`]·ρ₀ so
//! the field stays finite at and past the boundary (a violated constraint is pushed back
//! with the largest force). The gradient of a distance between a point p_a on a link and a
//! point p_b on another body, along the unit normal n from a to b, is
//! ∇_q ρ = (J_b − J_a)ᵀ n, with J_a, J_b the two points' translational Jacobians
//! (J_b = 0 for the table and for an obstacle: the field ignores the obstacle's own motion,
//! as Khatib's static field does).

use nalgebra::{Isometry3, Matrix3x6, Point3, Vector3};

use crate::robot::jacobian_at;
use crate::robot::{JointVector, RobotModel, DOF};

use super::capsules::{Body, LinkCapsule};

/// Lower clamp of the margin in the field, as a fraction of ρ₀.
pub const MARGIN_FLOOR: f64 = 0.01;

/// Influence distance, gain and clearance of one field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldGains {
    /// Whether the field acts.
    pub enabled: bool,
    /// ρ₀ (m, or rad for the singularity).
    pub influence: f64,
    /// η.
    pub gain: f64,
    /// Clearance subtracted from the distance to give the margin.
    pub clearance: f64,
}

impl FieldGains {
    /// Whether a margin lies inside the influence distance with the field on.
    pub fn active(&self, margin: f64) -> bool {
        self.enabled && margin < self.influence
    }

    /// U(ρ) = ½ η (1/ρ − 1/ρ₀)², zero at and beyond ρ₀.
    pub fn potential(&self, margin: f64) -> f64 {
        if margin >= self.influence {
            return 0.0;
        }
        let rho = margin.max(MARGIN_FLOOR * self.influence);
        0.5 * self.gain * (1.0 / rho - 1.0 / self.influence).powi(2)
    }

    /// −dU/dρ = η (1/ρ − 1/ρ₀) / ρ² ≥ 0: multiplied by ∇_q ρ it gives q̇_apf.
    pub fn push(&self, margin: f64) -> f64 {
        if margin >= self.influence {
            return 0.0;
        }
        let rho = margin.max(MARGIN_FLOOR * self.influence);
        self.gain * (1.0 / rho - 1.0 / self.influence) / (rho * rho)
    }
}

/// Translational Jacobian J_p (3×6, base frame) of the base-frame point `p` moving with
/// `capsule`'s body; zero for the fixed base.
pub fn point_jacobian(
    model: &RobotModel,
    poses: &[Isometry3<f64>; DOF],
    capsule: &LinkCapsule,
    p: &Point3<f64>,
) -> Matrix3x6<f64> {
    match capsule.body {
        Body::Base => Matrix3x6::zeros(),
        Body::Link(i) => {
            let in_link = poses[i].inverse_transform_point(p);
            jacobian_at(model, poses, i, &in_link.coords).fixed_rows::<3>(0).into_owned()
        }
    }
}

/// ∇_q ρ = (J_b − J_a)ᵀ n for a distance along the unit normal `n` from a to b.
pub fn distance_gradient(j_a: &Matrix3x6<f64>, j_b: &Matrix3x6<f64>, n: &Vector3<f64>) -> JointVector {
    (j_b - j_a).transpose() * n
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: FieldGains = FieldGains { enabled: true, influence: 0.2, gain: 0.5, clearance: 0.0 };

    #[test]
    fn push_is_minus_the_derivative_of_the_potential() {
        for rho in [0.01, 0.05, 0.1, 0.19] {
            let h = 1e-7;
            let du = (G.potential(rho + h) - G.potential(rho - h)) / (2.0 * h);
            assert!((G.push(rho) + du).abs() < 1e-5 * G.push(rho).max(1.0), "ρ = {rho}");
        }
    }

    #[test]
    fn the_field_vanishes_at_its_influence_distance_and_is_finite_past_the_boundary() {
        assert_eq!(G.potential(0.2), 0.0);
        assert_eq!(G.push(0.3), 0.0);
        assert!(G.push(0.199_999) < 1e-3);
        assert_eq!(G.push(-1.0), G.push(MARGIN_FLOOR * 0.2));
        assert!(G.push(-1.0).is_finite());
        assert!(!FieldGains { enabled: false, ..G }.active(0.0));
        assert!(G.active(0.1) && !G.active(0.2));
    }
}
