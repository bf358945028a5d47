//! An obstacle at run time: a sphere or an axis-aligned box whose centre moves as
//! c(t) = c₀ + v t + A sin(2π t / T).

use nalgebra::{Point3, Vector3};

use super::field::FieldGains;
use super::spec::{ObstacleShapeSpec, ObstacleSpec};

/// One obstacle, built from its [`ObstacleSpec`].
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Name of its reading.
    pub name: String,
    /// Sphere or box.
    pub shape: ObstacleShapeSpec,
    /// c₀: centre at t = 0, base frame (m).
    pub center_m: Vector3<f64>,
    /// v: constant velocity (m/s).
    pub velocity_m_s: Vector3<f64>,
    /// A: amplitude of the sinusoid (m).
    pub amplitude_m: Vector3<f64>,
    /// T: period of the sinusoid (s).
    pub period_s: f64,
    /// Its field.
    pub gains: FieldGains,
}

impl Obstacle {
    /// The obstacle described by `spec`, the `index`-th (0-based) of the list.
    pub fn from_spec(spec: &ObstacleSpec, index: usize) -> Self {
        Self {
            name: spec.reading_name(index),
            shape: spec.shape.clone(),
            center_m: Vector3::from(spec.center_m),
            velocity_m_s: Vector3::from(spec.velocity_m_s),
            amplitude_m: Vector3::from(spec.amplitude_m),
            period_s: spec.period_s,
            gains: FieldGains {
                enabled: spec.enabled,
                influence: spec.influence_m,
                gain: spec.gain,
                clearance: spec.clearance_m,
            },
        }
    }

    /// c(t) = c₀ + v t + A sin(2π t / T), base frame.
    pub fn center_at(&self, t: f64) -> Point3<f64> {
        let phase = std::f64::consts::TAU * t / self.period_s;
        Point3::from(self.center_m + self.velocity_m_s * t + self.amplitude_m * phase.sin())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centre_drifts_and_oscillates() {
        let spec = ObstacleSpec {
            center_m: [1.0, 0.0, 0.0],
            velocity_m_s: [0.0, 0.1, 0.0],
            amplitude_m: [0.0, 0.0, 0.2],
            period_s: 4.0,
            ..Default::default()
        };
        let o = Obstacle::from_spec(&spec, 2);
        assert_eq!(o.name, "obstacle_3");
        assert!((o.center_at(1.0) - Point3::new(1.0, 0.1, 0.2)).norm() < 1e-12);
        assert!((o.center_at(4.0) - Point3::new(1.0, 0.4, 0.0)).norm() < 1e-12);
    }
}
