//! The geometry the constraints see, in the base frame, for the recording's `/scene`.

use nalgebra::{Point3, Vector3};

use super::monitor::Safety;
use super::spec::ObstacleShapeSpec;
use crate::robot::link_poses;
use crate::robot::{JointVector, RobotModel};

/// One shape of the safety scene, base frame, SI units.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenePrimitive {
    /// A link capsule: the points within `radius_m` of the segment `a`–`b`.
    Capsule {
        /// Capsule name (e.g. `forearm`).
        name: String,
        /// Segment start (m).
        a: Point3<f64>,
        /// Segment end (m).
        b: Point3<f64>,
        /// Radius (m).
        radius_m: f64,
    },
    /// The table top: the plane z = `height_m` (everything below it is table).
    Table {
        /// Height (m).
        height_m: f64,
    },
    /// A spherical obstacle.
    Sphere {
        /// Obstacle name.
        name: String,
        /// Centre (m).
        center: Point3<f64>,
        /// Radius (m).
        radius_m: f64,
    },
    /// A box obstacle, edges along the base axes.
    Box {
        /// Obstacle name.
        name: String,
        /// Centre (m).
        center: Point3<f64>,
        /// Half-lengths along x, y, z (m).
        half_extents_m: Vector3<f64>,
    },
}

impl Safety {
    /// The capsules at `q`, the table if measured and the obstacles at time `t` (s).
    pub fn scene(&self, model: &RobotModel, q: &JointVector, t: f64) -> Vec<ScenePrimitive> {
        let poses = link_poses(model, q);
        let capsules = self.capsules().iter().map(|c| {
            let p = c.placed(&poses);
            ScenePrimitive::Capsule { name: c.name.to_string(), a: p.a, b: p.b, radius_m: p.radius_m }
        });
        let table = self.table_height_m().map(|height_m| ScenePrimitive::Table { height_m });
        let obstacles = self.obstacles().iter().map(|o| {
            let center = o.center_at(t);
            match &o.shape {
                ObstacleShapeSpec::Sphere { radius_m } => {
                    ScenePrimitive::Sphere { name: o.name.clone(), center, radius_m: *radius_m }
                }
                ObstacleShapeSpec::Box { half_extents_m } => ScenePrimitive::Box {
                    name: o.name.clone(),
                    center,
                    half_extents_m: Vector3::from(*half_extents_m),
                },
            }
        });
        capsules.chain(table).chain(obstacles).collect()
    }
}
