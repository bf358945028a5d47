//! The paper's virtual orthogonal cameras (Sec. III-A, eqs. 4–14), φ = 0.
//!
//! Two virtual pinhole cameras looking along the −y_V and +x_V axes of a frame O_V that
//! shares the left camera's origin; together they see a point X_V as the 3D "visual
//! position" X_s = [u_v1, u_v2, v_v2] in pixels.

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

/// User-chosen parameters of the virtual cameras (all known, paper footnote 3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VirtualCameras {
    /// f·β, the virtual focal length (px).
    pub f_beta_px: f64,
    /// λ, distance of each virtual camera from O_V along its optical axis (m).
    pub lambda_m: f64,
    /// O_1 = [o11, o12]: optical centre of virtual camera 1 projected in O_V (m).
    pub o1_m: [f64; 2],
    /// O_2 = [o21, o22]: optical centre of virtual camera 2 projected in O_V (m).
    pub o2_m: [f64; 2],
    /// Principal point [c_x, c_y] of both virtual cameras (px).
    pub c_px: [f64; 2],
    /// R_V^Cl as roll, pitch, yaw (deg) (X_V = R_V^Cl · X_Cl).
    pub v_from_left_rpy_deg: [f64; 3],
}

impl Default for VirtualCameras {
    fn default() -> Self {
        Self {
            f_beta_px: 500.0,
            lambda_m: 3.0,
            o1_m: [0.0, 0.0],
            o2_m: [0.0, 0.0],
            c_px: [320.0, 240.0],
            v_from_left_rpy_deg: [0.0, 0.0, 0.0],
        }
    }
}

impl VirtualCameras {
    /// R_V^Cl.
    pub fn v_from_left(&self) -> Rotation3<f64> {
        let [r, p, y] = self.v_from_left_rpy_deg.map(f64::to_radians);
        Rotation3::from_euler_angles(r, p, y)
    }

    /// The two denominators (λ − y_V) and (x_V + λ) of eqs. (5) and (7) (m); both must stay
    /// positive (the point in front of both virtual cameras).
    pub fn depths(&self, x_v: &Vector3<f64>) -> (f64, f64) {
        (self.lambda_m - x_v.y, x_v.x + self.lambda_m)
    }

    /// Eq. (11): X_s = diag(fβ)·[(x_V − o11)/(λ − y_V), (y_V − o21)/(x_V + λ),
    /// (z_V − o22)/(x_V + λ)] + [c_x, c_x, c_y].
    pub fn visual_position(&self, x_v: &Vector3<f64>) -> Vector3<f64> {
        let (d1, d2) = self.depths(x_v);
        let fb = self.f_beta_px;
        Vector3::new(
            fb * (x_v.x - self.o1_m[0]) / d1 + self.c_px[0],
            fb * (x_v.y - self.o2_m[0]) / d2 + self.c_px[0],
            fb * (x_v.z - self.o2_m[1]) / d2 + self.c_px[1],
        )
    }

    /// Eq. (13): J_o = ∂[(x_V − o11)/(λ − y_V), …]/∂X_V.
    pub fn j_o(&self, x_v: &Vector3<f64>) -> Matrix3<f64> {
        let (d1, d2) = self.depths(x_v);
        let (o11, o21, o22) = (self.o1_m[0], self.o2_m[0], self.o2_m[1]);
        Matrix3::new(
            1.0 / d1,
            (x_v.x - o11) / (d1 * d1),
            0.0,
            -(x_v.y - o21) / (d2 * d2),
            1.0 / d2,
            0.0,
            -(x_v.z - o22) / (d2 * d2),
            0.0,
            1.0 / d2,
        )
    }

    /// Eq. (14): J_v = fβ·J_o·R_V^Cl·R_Cl^b, the map Ẋ_b → Ẋ_s, given the point in the left
    /// camera frame and the (model's) left-camera rotation R_Cl^b (not assumed orthonormal).
    pub fn j_v(&self, x_left: &Vector3<f64>, left_rotation: &Matrix3<f64>) -> Matrix3<f64> {
        let r_v = self.v_from_left();
        let x_v = r_v * x_left;
        self.j_o(&x_v) * self.f_beta_px * r_v.matrix() * left_rotation
    }

    /// How far X_V is from making J_o singular: det(J_o) scaled by the depths, so it reads
    /// as a dimensionless margin (1 at the O_V origin with o = 0, 0 on the singular plane).
    pub fn singularity_margin(&self, x_v: &Vector3<f64>) -> f64 {
        let (d1, d2) = self.depths(x_v);
        self.j_o(x_v).determinant() * d1 * d2 * d2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn cams() -> VirtualCameras {
        VirtualCameras {
            o1_m: [0.1, -0.05],
            o2_m: [0.07, 0.02],
            v_from_left_rpy_deg: [10.0, -20.0, 30.0],
            ..Default::default()
        }
    }

    proptest! {
        #[test]
        fn j_o_is_the_derivative_of_eq_11(x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0) {
            let c = cams();
            let p = Vector3::new(x, y, z);
            let j = c.j_o(&p) * c.f_beta_px;
            let h = 1e-6;
            for k in 0..3 {
                let e = Vector3::ith(k, h);
                let fd = (c.visual_position(&(p + e)) - c.visual_position(&(p - e))) / (2.0 * h);
                prop_assert!((fd - j.column(k)).norm() < 1e-5 * (1.0 + fd.norm()), "col {}: {} vs {}", k, fd, j.column(k));
            }
        }

        #[test]
        fn j_v_maps_base_velocities(x in -0.5f64..0.5, y in -0.5f64..0.5, z in 0.5f64..2.0) {
            let c = cams();
            let left = Rotation3::from_euler_angles(0.3, -0.2, 1.1);
            let t = Vector3::new(0.1, -0.4, 1.2);
            let xb = Vector3::new(x, y, z);
            let xs = |p: &Vector3<f64>| c.visual_position(&(c.v_from_left() * (left * p + t)));
            let j = c.j_v(&(left * xb + t), left.matrix());
            let h = 1e-6;
            for k in 0..3 {
                let e = Vector3::ith(k, h);
                let fd = (xs(&(xb + e)) - xs(&(xb - e))) / (2.0 * h);
                prop_assert!((fd - j.column(k)).norm() < 1e-5 * (1.0 + fd.norm()));
            }
        }
    }

    #[test]
    fn the_design_notes_singular_point_is_singular() {
        // λ = 2, o = 0, X_V = (−1.2, 0.8) meets the paper's Remark 2, yet J_o is singular.
        let c = VirtualCameras { lambda_m: 2.0, ..Default::default() };
        let p = Vector3::new(-1.2, 0.8, 0.3);
        assert!(c.j_o(&p).determinant().abs() < 1e-12);
        assert!(c.singularity_margin(&Vector3::zeros()) > 0.99);
    }
}
