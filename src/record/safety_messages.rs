//! The messages of a run with safety fields: `/constraints` (each constraint's margin and
//! whether its field acts) and the `/scene` entity `safety` (the link capsules as thick lines,
//! the table top, the obstacles).
//!
//! A [`ConstraintSample`] holds only the margins and flags, in the run's constraint order;
//! its message carries each constraint's name beside them, so a reader (or Foxglove's plot
//! panel) needs nothing else to tell them apart.

use nalgebra::{Isometry3, Point3, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::channel::{ChannelDef, Frame};
use super::foxglove::{Color, CubePrimitive, Duration, LinePrimitive, SceneEntity, Time, BASE_FRAME};
use super::recorder::Out;
use crate::error::Result;
use crate::safety::ScenePrimitive;
use crate::sim::ConstraintSample;
use crate::wire::{PoseMsg, Vector3Msg};

/// `/constraints`: each safety constraint's margin and whether its field acts.
pub const CONSTRAINTS: ChannelDef = ChannelDef { topic: "/constraints", schema: "vs6d.Constraints" };

/// Side of the square drawn for the table top (m).
const TABLE_SIDE_M: f64 = 3.0;

/// One constraint at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.Constraint")]
pub struct ConstraintMsg {
    /// Its name (`singularity`, `table`, `self_collision`, or the obstacle's).
    pub name: String,
    /// Its margin (m; rad for the singularity): below zero a violation.
    pub margin: f64,
    /// Whether its field acts (enabled and inside its influence distance).
    pub active: bool,
}

/// `/constraints`: every constraint at one sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.Constraints")]
pub struct ConstraintsMsg {
    /// Simulated time (s).
    pub t: f64,
    /// The constraints, in the run's order.
    pub constraints: Vec<ConstraintMsg>,
}

/// The `/constraints` message of a sample at `t`.
pub fn constraints_msg(t: f64, names: &[String], sample: &ConstraintSample) -> ConstraintsMsg {
    ConstraintsMsg {
        t,
        constraints: names
            .iter()
            .zip(&sample.margins)
            .zip(&sample.active)
            .map(|((name, margin), active)| ConstraintMsg {
                name: name.clone(),
                margin: *margin,
                active: *active,
            })
            .collect(),
    }
}

impl ConstraintsMsg {
    /// The sample this message was written from (its names are the run's constraint names).
    pub fn sample(&self) -> ConstraintSample {
        ConstraintSample {
            margins: self.constraints.iter().map(|c| c.margin).collect(),
            active: self.constraints.iter().map(|c| c.active).collect(),
        }
    }
}

/// `/constraints` at a sample.
pub fn write_constraints(out: &mut Out, f: &Frame) -> Result<()> {
    let traj = f.input.trajectory;
    match traj.constraints.get(f.i) {
        Some(c) => out.put(f.ns, &constraints_msg(f.sample.t, &traj.constraint_names, c)),
        None => Ok(()),
    }
}

fn v3(p: &Point3<f64>) -> Vector3Msg {
    Vector3Msg { x: p.x, y: p.y, z: p.z }
}

fn cube(center: Vector3<f64>, size: Vector3<f64>, color: Color) -> CubePrimitive {
    CubePrimitive {
        pose: PoseMsg::from_isometry(&Isometry3::translation(center.x, center.y, center.z)),
        size: Vector3Msg { x: size.x, y: size.y, z: size.z },
        color,
    }
}

/// The `/scene` entity of the safety geometry at one instant, base frame: each capsule as a
/// line as thick as its diameter, the table top as a thin slab, a sphere obstacle as its
/// bounding cube (the scene schema carries no spheres), a box as itself.
pub fn safety_scene(stamp: Time, primitives: &[ScenePrimitive]) -> SceneEntity {
    let (mut lines, mut cubes) = (Vec::new(), Vec::new());
    let obstacle = Color { r: 0.9, g: 0.3, b: 0.1, a: 0.6 };
    for p in primitives {
        match p {
            ScenePrimitive::Capsule { a, b, radius_m, .. } => lines.push(LinePrimitive {
                kind: 0,
                pose: PoseMsg::from_isometry(&Isometry3::identity()),
                thickness: 2.0 * radius_m,
                scale_invariant: false,
                points: vec![v3(a), v3(b)],
                color: Color { r: 0.3, g: 0.6, b: 0.9, a: 0.35 },
                colors: Vec::new(),
                indices: Vec::new(),
            }),
            ScenePrimitive::Table { height_m } => cubes.push(cube(
                Vector3::new(0.0, 0.0, height_m - 0.01),
                Vector3::new(TABLE_SIDE_M, TABLE_SIDE_M, 0.02),
                Color { r: 0.55, g: 0.45, b: 0.35, a: 0.5 },
            )),
            ScenePrimitive::Sphere { center, radius_m, .. } => {
                cubes.push(cube(center.coords, Vector3::repeat(2.0 * radius_m), obstacle))
            }
            ScenePrimitive::Box { center, half_extents_m, .. } => {
                cubes.push(cube(center.coords, half_extents_m * 2.0, obstacle))
            }
        }
    }
    SceneEntity {
        timestamp: stamp,
        frame_id: BASE_FRAME.into(),
        id: "safety".into(),
        lifetime: Duration { sec: 0, nsec: 0 },
        frame_locked: false,
        metadata: Vec::new(),
        arrows: Vec::new(),
        cubes,
        spheres: Vec::new(),
        cylinders: Vec::new(),
        lines,
        triangles: Vec::new(),
        texts: Vec::new(),
        models: Vec::new(),
    }
}
