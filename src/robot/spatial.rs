//! Spatial (6D) vectors in the [v; ω] order used throughout the project.

use nalgebra::{Isometry3, Matrix3, Vector3};

/// A motion vector (twist or spatial acceleration): linear part `v` at the frame origin,
/// angular part `w`, both in the same frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Linear part (m/s or m/s²).
    pub v: Vector3<f64>,
    /// Angular part (rad/s or rad/s²).
    pub w: Vector3<f64>,
}

/// A force vector (wrench): force `f` and moment `n` about the frame origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Force (N).
    pub f: Vector3<f64>,
    /// Moment about the frame origin (N·m).
    pub n: Vector3<f64>,
}

impl Motion {
    /// A pure rotation rate `rate` about `axis` through the origin.
    pub fn angular(axis: &Vector3<f64>, rate: f64) -> Self {
        Self { v: Vector3::zeros(), w: axis * rate }
    }

    /// Express in the child frame a motion given in the parent frame, where
    /// `parent_from_child` places the child frame in the parent.
    pub fn to_child(&self, parent_from_child: &Isometry3<f64>) -> Self {
        let r_inv = parent_from_child.rotation.inverse();
        let p = parent_from_child.translation.vector;
        Self { v: r_inv * (self.v + self.w.cross(&p)), w: r_inv * self.w }
    }

    /// Spatial cross product `self × m` (the motion of m seen from a frame moving with self).
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion { v: self.w.cross(&m.v) + self.v.cross(&m.w), w: self.w.cross(&m.w) }
    }

    /// Dual cross product `self ×* f` (= −ad_selfᵀ f), the rate of change of a momentum f
    /// carried by a body moving with self.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force { f: self.w.cross(&f.f), n: self.v.cross(&f.f) + self.w.cross(&f.n) }
    }

    /// The power pairing `self · f` = v·f + ω·n of a motion and a force in the same frame.
    pub fn power(&self, f: &Force) -> f64 {
        self.v.dot(&f.f) + self.w.dot(&f.n)
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    fn add(self, o: Motion) -> Motion {
        Motion { v: self.v + o.v, w: self.w + o.w }
    }
}

impl Force {
    /// Express in the parent frame a force given in the child frame.
    pub fn to_parent(self, parent_from_child: &Isometry3<f64>) -> Self {
        let f = parent_from_child.rotation * self.f;
        let p = parent_from_child.translation.vector;
        Self { f, n: parent_from_child.rotation * self.n + p.cross(&f) }
    }
}

impl std::ops::Add for Force {
    type Output = Force;
    fn add(self, o: Force) -> Force {
        Force { f: self.f + o.f, n: self.n + o.n }
    }
}

/// A rigid body's spatial inertia about its frame origin, kept as (m, m·c, I_o).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInertia {
    /// Mass (kg).
    pub mass: f64,
    /// First moment m·c (kg·m).
    pub mc: Vector3<f64>,
    /// Rotational inertia about the frame origin (kg·m²).
    pub i_o: Matrix3<f64>,
}

impl std::ops::Add for SpatialInertia {
    type Output = SpatialInertia;
    /// The inertia of two bodies rigidly joined (both about the same origin, same axes).
    fn add(self, o: SpatialInertia) -> SpatialInertia {
        SpatialInertia { mass: self.mass + o.mass, mc: self.mc + o.mc, i_o: self.i_o + o.i_o }
    }
}

impl SpatialInertia {
    /// From the 10 standard parameters [m, m·c, Ixx, Ixy, Ixz, Iyy, Iyz, Izz].
    pub fn from_parameters(p: &[f64]) -> Self {
        Self {
            mass: p[0],
            mc: Vector3::new(p[1], p[2], p[3]),
            i_o: Matrix3::new(p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9]),
        }
    }

    /// The same body's inertia about the parent frame's origin, in parent axes, where
    /// `parent_from_child` places this (child) frame in the parent (parallel-axis theorem).
    pub fn to_parent(&self, parent_from_child: &Isometry3<f64>) -> Self {
        let r = parent_from_child.rotation.to_rotation_matrix();
        let p = parent_from_child.translation.vector;
        let h = r * self.mc;
        let (px, hx) = (p.cross_matrix(), h.cross_matrix());
        Self {
            mass: self.mass,
            mc: h + p * self.mass,
            i_o: r * self.i_o * r.transpose() - px * px * self.mass - (px * hx + hx * px),
        }
    }

    /// The momentum G·m of a body moving with motion m.
    pub fn apply(&self, m: &Motion) -> Force {
        Force { f: m.v * self.mass + m.w.cross(&self.mc), n: self.mc.cross(&m.v) + self.i_o * m.w }
    }

    /// Column k (0..10) of the 6×10 matrix K(m) with G·m = K(m)·θ.
    pub fn parameter_column(m: &Motion, k: usize) -> Force {
        let z = Vector3::zeros();
        let w = &m.w;
        match k {
            0 => Force { f: m.v, n: z },
            1..=3 => {
                let e = Vector3::ith(k - 1, 1.0);
                Force { f: w.cross(&e), n: e.cross(&m.v) }
            }
            4 => Force { f: z, n: Vector3::new(w.x, 0.0, 0.0) },
            5 => Force { f: z, n: Vector3::new(w.y, w.x, 0.0) },
            6 => Force { f: z, n: Vector3::new(w.z, 0.0, w.x) },
            7 => Force { f: z, n: Vector3::new(0.0, w.y, 0.0) },
            8 => Force { f: z, n: Vector3::new(0.0, w.z, w.y) },
            9 => Force { f: z, n: Vector3::new(0.0, 0.0, w.z) },
            _ => panic!("inertial parameter index {k} out of 0..10"),
        }
    }

    /// K(m)ᵀ·u: the gradient with respect to the 10 parameters of the power u·(G·m), so
    /// that entry k is `u.power(&parameter_column(m, k))`, without building the columns.
    pub fn parameter_power_gradient(m: &Motion, u: &Motion) -> [f64; 10] {
        // Columns 1..3 pair to e_k · (u_v × m_w + m_v × u_w); columns 4..9 are the
        // symmetric products of the two angular parts.
        let c = u.v.cross(&m.w) + m.v.cross(&u.w);
        let (a, b) = (&m.w, &u.w);
        [
            u.v.dot(&m.v),
            c.x,
            c.y,
            c.z,
            b.x * a.x,
            b.x * a.y + b.y * a.x,
            b.x * a.z + b.z * a.x,
            b.y * a.y,
            b.y * a.z + b.z * a.y,
            b.z * a.z,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn motion(rng: &mut Rng) -> Motion {
        let mut v = || Vector3::new(rng.gaussian(), rng.gaussian(), rng.gaussian());
        Motion { v: v(), w: v() }
    }

    #[test]
    fn parameter_power_gradient_pairs_u_with_each_parameter_column() {
        let mut rng = Rng::seeded(11);
        for _ in 0..50 {
            let (m, u) = (motion(&mut rng), motion(&mut rng));
            let grad = SpatialInertia::parameter_power_gradient(&m, &u);
            for (k, g) in grad.iter().enumerate() {
                let expected = u.power(&SpatialInertia::parameter_column(&m, k));
                assert!((g - expected).abs() < 1e-12 * (1.0 + expected.abs()), "k = {k}: {g} vs {expected}");
            }
        }
    }

    #[test]
    fn an_inertia_moved_to_the_parent_gives_the_same_momentum() {
        // G_parent · (X m) must equal X* (G_child · m) for any motion m.
        let mut rng = Rng::seeded(13);
        for _ in 0..50 {
            let axis = Vector3::new(rng.gaussian(), rng.gaussian(), rng.gaussian());
            let x = Isometry3::new(Vector3::new(rng.gaussian(), rng.gaussian(), rng.gaussian()), axis);
            let c = Vector3::new(rng.gaussian(), rng.gaussian(), rng.gaussian());
            let g = SpatialInertia::from_parameters(&[
                2.5,
                2.5 * c.x,
                2.5 * c.y,
                2.5 * c.z,
                3.0,
                0.1,
                -0.2,
                2.0,
                0.3,
                4.0,
            ]);
            let m_child = motion(&mut rng);
            // The same motion expressed in the parent: invert Motion::to_child.
            let m_parent = m_child.to_child(&x.inverse());
            let lhs = g.to_parent(&x).apply(&m_parent);
            let rhs = g.apply(&m_child).to_parent(&x);
            assert!((lhs.f - rhs.f).norm() + (lhs.n - rhs.n).norm() < 1e-10 * (1.0 + rhs.n.norm()));
        }
    }

    #[test]
    fn the_dual_cross_product_is_minus_the_adjoint_transpose() {
        // u·(v ×* f) = −(v × u)·f, the identity the regressor's Yᵀ·s relies on.
        let mut rng = Rng::seeded(12);
        for _ in 0..50 {
            let (u, v, g) = (motion(&mut rng), motion(&mut rng), motion(&mut rng));
            let f = Force { f: g.v, n: g.w };
            let (lhs, rhs) = (u.power(&v.cross_force(&f)), -v.cross(&u).power(&f));
            assert!((lhs - rhs).abs() < 1e-12 * (1.0 + lhs.abs()), "{lhs} vs {rhs}");
        }
    }
}
