//! The type of an equilibrium from the flow's linearisation ẋ ≈ A·δ: attractive when
//! every eigenvalue of A has a negative real part (every nearby start flows in), repelling
//! when every one is positive, a saddle otherwise (some directions flow in, some out).

use nalgebra::Matrix6;
use serde::Serialize;

/// The type of an equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Every eigenvalue's real part < 0: a local attractor (a start near it stays).
    Attractive,
    /// Real parts of both signs (or one of them zero): the flow passes it by.
    Saddle,
    /// Every real part > 0.
    Repelling,
}

impl Kind {
    /// The name printed and written to JSON.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Attractive => "attractive",
            Kind::Saddle => "saddle",
            Kind::Repelling => "repelling",
        }
    }
}

/// The real parts of A's eigenvalues, ascending.
pub fn real_parts(a: &Matrix6<f64>) -> [f64; 6] {
    let mut re: Vec<f64> = a.complex_eigenvalues().iter().map(|z| z.re).collect();
    re.sort_by(f64::total_cmp);
    [re[0], re[1], re[2], re[3], re[4], re[5]]
}

/// The type of an equilibrium whose flow Jacobian has eigenvalue real parts `re`.
pub fn classify(re: &[f64; 6]) -> Kind {
    if re.iter().all(|r| *r < 0.0) {
        Kind::Attractive
    } else if re.iter().all(|r| *r > 0.0) {
        Kind::Repelling
    } else {
        Kind::Saddle
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix6, Rotation3, Vector3};

    /// A similar matrix S·D·S⁻¹ (D block-diagonal with known eigenvalues) is non-symmetric
    /// and has exactly D's eigenvalues.
    fn similar(d: Matrix6<f64>) -> Matrix6<f64> {
        let mut s = Matrix6::identity();
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0)), 0.7);
        s.fixed_view_mut::<3, 3>(0, 0).copy_from(r.matrix());
        s[(0, 5)] = 0.4;
        s[(4, 1)] = -0.3;
        s * d * s.try_inverse().expect("invertible")
    }

    #[test]
    fn a_linear_flow_with_known_eigenvalues_is_classified_by_their_real_parts() {
        // A rotation block (−0.5 ± 2i) and four real eigenvalues.
        let mut d = Matrix6::from_diagonal(&nalgebra::Vector6::new(-0.5, -0.5, -1.0, -2.0, -3.0, -0.1));
        d[(0, 1)] = 2.0;
        d[(1, 0)] = -2.0;
        let re = real_parts(&similar(d));
        let want = [-3.0, -2.0, -1.0, -0.5, -0.5, -0.1];
        for (r, w) in re.iter().zip(want) {
            assert!((r - w).abs() < 1e-9, "{re:?}");
        }
        assert_eq!(classify(&re), Kind::Attractive);
        d[(5, 5)] = 0.2;
        assert_eq!(classify(&real_parts(&similar(d))), Kind::Saddle);
        assert_eq!(classify(&real_parts(&similar(-d))), Kind::Saddle);
        let pos = similar(Matrix6::from_diagonal(&nalgebra::Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0)));
        assert_eq!(classify(&real_parts(&pos)), Kind::Repelling);
        assert_eq!(classify(&real_parts(&-Matrix6::identity())), Kind::Attractive);
    }
}
