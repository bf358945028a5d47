//! G6DVS (beyond the paper): 6DVS with a geodesic orientation error. The position feature is
//! the paper's X_s through the virtual orthogonal cameras (eqs. 4–14, block J_v unchanged);
//! the orientation error is the rotation vector θu of R·R_dᵀ (base frame), whose rate is
//! Malis' L_ω(θ, u) ω = (I − (θ/2)[u]× + (1 − sinc θ / sinc²(θ/2))[u]×²) ω, the inverse left
//! Jacobian of SO(3). J_img = diag(J_v, L_ω) stays block diagonal, and full rank wherever
//! J_v is and θ < 2π: det L_ω = θ² / (2 (1 − cos θ)).
//!
//! **At θ = π** the axis is ambiguous (θu and −θu are the same rotation), and from pixels the
//! sign nalgebra picks follows the noise, so a goal turned by a half turn would see e jump by
//! 2π between ticks. The rule: within [`HALF_TURN_BAND_RAD`] of π, u is taken in the
//! hemisphere of the goal's marker normal n_d (u·n_d ≥ 0; if u ⊥ n_d, of the goal's x axis,
//! then its y axis), with the angle θ' = 2π − θ when u is flipped, so e is continuous inside
//! the band and a half turn about the normal always turns the same way. The price: a turn of
//! up to π + band may be taken the long way (at most 2·band more than the geodesic).

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

use super::layout::{FeatureBlock, DEG};
use super::pbvs::rotation_vector_rate;
use super::sixdvs::SixDvs;
use super::virtual_cameras::VirtualCameras;
use super::{Law, LawContext, LawEval};
use crate::error::Result;
use crate::vision::StereoObservation;

/// How close to a half turn (rad) the axis of θu is fixed by the goal's marker normal
/// rather than by nalgebra's sign (5°: wider than the orientation noise of the stereo
/// marker pose and than the first ticks' transient of a turn started at exactly π).
pub const HALF_TURN_BAND_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// The G6DVS law.
#[derive(Debug, Clone, PartialEq)]
pub struct G6Dvs {
    /// X_s's virtual cameras (the 6DVS part of the law).
    position: SixDvs,
    goal: Option<GeodesicGoal>,
}

/// The goal in the frame of the law: its 3D visual position and orientation.
#[derive(Debug, Clone, PartialEq)]
struct GeodesicGoal {
    x_s: Vector3<f64>,
    rotation: UnitQuaternion<f64>,
}

/// θu of `r_e` = R·R_dᵀ, with the half-turn rule of this module: within `band` of π, the
/// axis is in the hemisphere of the first of `references` it is not perpendicular to. From a
/// quaternion, whose angle 2·atan2(|q_v|, |q_w|) is exact near π (a rotation matrix's axis
/// from its skew part vanishes there: nalgebra's `Rotation3::scaled_axis` is zero at π).
pub fn geodesic_error(r_e: &UnitQuaternion<f64>, references: &[Vector3<f64>], band: f64) -> Vector3<f64> {
    let theta_u = r_e.scaled_axis();
    let angle = theta_u.norm();
    if angle < std::f64::consts::PI - band {
        return theta_u;
    }
    let u = theta_u / angle;
    let side = references.iter().map(|r| u.dot(r)).find(|d| d.abs() > 1e-9).unwrap_or(1.0);
    if side >= 0.0 {
        theta_u
    } else {
        -u * (std::f64::consts::TAU - angle)
    }
}

impl G6Dvs {
    /// A G6DVS law with these virtual cameras.
    pub fn new(cameras: VirtualCameras) -> Self {
        Self { position: SixDvs::new(cameras), goal: None }
    }
}

impl Law for G6Dvs {
    fn name(&self) -> &'static str {
        "g6dvs"
    }

    fn dim(&self) -> usize {
        6
    }

    fn needs_stereo(&self) -> bool {
        true
    }

    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()> {
        if ctx.rig.mono {
            return Err(super::mono_refusal(self.name()));
        }
        let p = self.position.visual_pose(ctx, desired)?;
        self.goal = Some(GeodesicGoal { x_s: p.x_s, rotation: p.rotation });
        Ok(())
    }

    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        let goal = self.goal.as_ref().expect("set_goal before evaluate");
        let p = self.position.visual_pose(ctx, current)?;
        let d = goal.rotation.to_rotation_matrix().into_inner();
        let references = [d.column(2).into_owned(), d.column(0).into_owned(), d.column(1).into_owned()];
        let e_w = geodesic_error(&(p.rotation * goal.rotation.inverse()), &references, HALF_TURN_BAND_RAD);
        let e_x = p.x_s - goal.x_s;
        let s = DVector::from_iterator(6, p.x_s.iter().chain(p.theta.iter()).copied());
        let e = DVector::from_iterator(6, e_x.iter().chain(e_w.iter()).copied());
        let j_v = self.position.cameras.j_v(&p.x_left, &ctx.rig.left.rotation);
        let mut j_img = DMatrix::zeros(6, 6);
        j_img.view_mut((0, 0), (3, 3)).copy_from(&j_v);
        j_img.view_mut((3, 3), (3, 3)).copy_from(&rotation_vector_rate(&e_w));
        Ok(LawEval { s, e, j_img, unused_corners: Vec::new() })
    }

    fn units(&self) -> DVector<f64> {
        DVector::from_vec(vec![10.0, 10.0, 10.0, 0.05, 0.05, 0.05])
    }

    /// θu's components, each within ±π, wrap like angles (a goal turning through θ = π flips
    /// the axis, which wrapping undoes only in part).
    fn feature_layout(&self) -> Vec<FeatureBlock> {
        vec![
            FeatureBlock::new("X_s error (px)", 0, &["u_v1", "u_v2", "v_v2"], 1.0),
            FeatureBlock::new("θu error (deg)", 3, &["θu_x", "θu_y", "θu_z"], DEG).angles(),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn axis(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z).normalize()
    }

    #[test]
    fn a_half_turn_turns_towards_the_goal_normal_whatever_sign_nalgebra_picks() {
        let n = Vector3::z();
        let refs = [n, Vector3::x(), Vector3::y()];
        for turn in [
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI),
            UnitQuaternion::from_axis_angle(&-Vector3::z_axis(), std::f64::consts::PI),
        ] {
            let e = geodesic_error(&turn, &refs, HALF_TURN_BAND_RAD);
            assert!((e - n * std::f64::consts::PI).norm() < 1e-9, "{e}");
        }
        // 178° about −n is 182° about +n; 170° about −n stays as it is.
        let near = UnitQuaternion::from_axis_angle(&-Vector3::z_axis(), 178f64.to_radians());
        let e = geodesic_error(&near, &refs, HALF_TURN_BAND_RAD);
        assert!((e - n * 182f64.to_radians()).norm() < 1e-9, "{e}");
        let far = UnitQuaternion::from_axis_angle(&-Vector3::z_axis(), 170f64.to_radians());
        let e = geodesic_error(&far, &refs, HALF_TURN_BAND_RAD);
        assert!((e + n * 170f64.to_radians()).norm() < 1e-9, "{e}");
        // An axis across the normal falls back to the goal's x axis.
        let across = UnitQuaternion::from_axis_angle(&-Vector3::x_axis(), std::f64::consts::PI);
        let e = geodesic_error(&across, &refs, HALF_TURN_BAND_RAD);
        assert!((e - Vector3::x() * std::f64::consts::PI).norm() < 1e-9, "{e}");
    }

    proptest! {
        /// Whatever representation the rule picks, it is the same rotation, and L_ω maps ω to
        /// its rate (checked by a central difference, inside and outside the half-turn band).
        #[test]
        fn the_error_is_the_rotation_and_l_omega_its_rate(x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
                                                         angle in 0.05f64..std::f64::consts::PI, w in proptest::array::uniform3(-1.0f64..1.0)) {
            prop_assume!(Vector3::new(x, y, z).norm() > 0.1);
            let refs = [Vector3::z(), Vector3::x(), Vector3::y()];
            let r_e = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis(x, y, z)), angle);
            let e = geodesic_error(&r_e, &refs, HALF_TURN_BAND_RAD);
            prop_assert!(UnitQuaternion::new(e).angle_to(&r_e) < 1e-9);
            prop_assert!(e.norm() < std::f64::consts::PI + HALF_TURN_BAND_RAD + 1e-12);
            let omega = Vector3::from(w);
            let h = 1e-6;
            let at = |t: f64| geodesic_error(&(UnitQuaternion::new(omega * t) * r_e), &refs, HALF_TURN_BAND_RAD);
            let (ep, em) = (at(h), at(-h));
            // Skip the measure-zero steps across the band's edge, where the rule switches.
            prop_assume!((ep - em).norm() < 1e-3);
            let fd = (ep - em) / (2.0 * h);
            let l = rotation_vector_rate(&e);
            prop_assert!((fd - l * omega).norm() < 1e-5 * (1.0 + fd.norm()), "fd {} vs {}", fd, l * omega);
            prop_assert!(l.determinant().abs() > 0.5);
        }
    }
}
