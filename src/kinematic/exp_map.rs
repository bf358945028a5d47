//! The exponential map of a twist over a period, with ViSP's formulas and small-angle
//! branches (`vpExponentialMap::direct`, `vpMath::sinc`, `mcosc`, `msinc`).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6};

const ANG_MIN_SINC: f64 = 1.0e-8;
const ANG_MIN_MC: f64 = 2.5e-4;

fn sinc(sin_x: f64, x: f64) -> f64 {
    if x.abs() < ANG_MIN_SINC {
        1.0
    } else {
        sin_x / x
    }
}
fn mcosc(cos_x: f64, x: f64) -> f64 {
    if x.abs() < ANG_MIN_MC {
        0.5
    } else {
        (1.0 - cos_x) / x / x
    }
}
fn msinc(sin_x: f64, x: f64) -> f64 {
    if x.abs() < ANG_MIN_MC {
        1.0 / 6.0
    } else {
        (1.0 - sin_x / x) / x / x
    }
}

/// The displacement of a body moving at the constant twist `v` = [v; ω] (its own frame)
/// for `dt` seconds: R = cos θ·I + sinc θ·[u]× + mcosc θ·uuᵀ and
/// t = (sinc θ·I + msinc θ·uuᵀ + mcosc θ·[u]×)·v·dt, u = ω·dt, θ = |u|.
pub fn exp_twist(v: &Vector6<f64>, dt: f64) -> Isometry3<f64> {
    let u = Vector3::new(v[3], v[4], v[5]) * dt;
    let v_dt = Vector3::new(v[0], v[1], v[2]) * dt;
    let theta = u.norm();
    let (si, co) = theta.sin_cos();
    let (sinc, mcosc, msinc) = (sinc(si, theta), mcosc(co, theta), msinc(si, theta));
    let k = u.cross_matrix();
    let uu = u * u.transpose();
    let r: Matrix3<f64> = Matrix3::identity() * co + k * sinc + uu * mcosc;
    let t = (Matrix3::identity() * sinc + uu * msinc + k * mcosc) * v_dt;
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Isometry3::from_parts(Translation3::from(t), rotation)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_is_the_limit_of_many_small_steps() {
        let v = Vector6::new(0.3, -0.2, 0.5, 0.4, 0.9, -0.7);
        let whole = exp_twist(&v, 0.5);
        let n = 20000;
        let mut stepped = Isometry3::identity();
        for _ in 0..n {
            // First order steps of the same body twist.
            let h = 0.5 / n as f64;
            let w = Vector3::new(v[3], v[4], v[5]) * h;
            let step = Isometry3::from_parts(
                Translation3::from(Vector3::new(v[0], v[1], v[2]) * h),
                UnitQuaternion::from_scaled_axis(w),
            );
            stepped *= step;
        }
        let dt = (whole.translation.vector - stepped.translation.vector).norm();
        let dr = (whole.rotation.inverse() * stepped.rotation).angle();
        assert!(dt < 1e-4 && dr < 1e-9, "{dt} {dr}");
        // Its rotation is the rotation vector's.
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.4, 0.9, -0.7) * 0.5);
        assert!((whole.rotation.inverse() * r).angle() < 1e-14);
        // And a small rotation takes the series branch without a jump.
        let tiny = Vector6::new(0.1, 0.0, 0.0, 0.0, 0.0, 1e-4);
        let a = exp_twist(&tiny, 1.0);
        // The exact screw motion: a circle of radius 0.1/θ, θ = 1e-4.
        let th: f64 = 1e-4;
        let exact = Vector3::new(0.1 * th.sin() / th, 0.1 * (1.0 - th.cos()) / th, 0.0);
        assert!((a.translation.vector - exact).norm() < 1e-12, "{} vs {exact}", a.translation.vector);
    }
}
