//! [`Safety`]: the measured constraints of a scenario, evaluated at a joint configuration.

use nalgebra::{Matrix3x6, Point3};

use super::capsules::{
    arm_capsules, LinkCapsule, PlacedCapsule, OBSTACLE_CAPSULES, SELF_COLLISION_PAIRS, TABLE_CAPSULES,
    UPPER_ARM,
};
use super::distance::{capsule_ball, capsule_box, capsule_capsule, capsule_table, Proximity};
use super::field::{distance_gradient, point_jacobian, FieldGains};
use super::obstacle::Obstacle;
use super::spec::{ObstacleShapeSpec, SafetySpec};
use super::state::{ConstraintReading, PairReading, SafetyState};
use crate::error::{Error, Result};
use crate::robot::link_poses;
use crate::robot::{JointVector, RobotModel};

/// Index of joint 3 (the elbow) in q.
const ELBOW: usize = 2;

/// The constraints a scenario measures, ready to evaluate. Holds no state between calls.
#[derive(Debug, Clone, PartialEq)]
pub struct Safety {
    capsules: Vec<LinkCapsule>,
    singularity: Option<FieldGains>,
    table: Option<(FieldGains, f64)>,
    self_collision: Option<FieldGains>,
    obstacles: Vec<Obstacle>,
}

/// A pair's reading from its closest approach: ρ = d − clearance, ∇_q ρ = (J_b − J_a)ᵀ n.
fn pair_reading(
    constraint: usize,
    between: [&'static str; 2],
    prox: &Proximity,
    clearance: f64,
    j_a: Matrix3x6<f64>,
    j_b: Matrix3x6<f64>,
) -> PairReading {
    PairReading {
        constraint,
        between,
        margin: prox.distance_m - clearance,
        witness: Some((prox.point_a, prox.point_b)),
        gradient: distance_gradient(&j_a, &j_b, &prox.normal),
    }
}

fn config_error(field: String, reason: String) -> Error {
    Error::Config { what: "safety".into(), field, reason }
}

impl Safety {
    /// Check `spec` and build its constraints for `model` (which must have a `marker` frame).
    /// Also rejects a table top so high that the upper arm's shoulder end is always inside
    /// its clearance.
    pub fn new(spec: &SafetySpec, model: &RobotModel) -> Result<Safety> {
        spec.check().map_err(|(field, reason)| config_error(field, reason))?;
        let capsules = arm_capsules(model)
            .ok_or_else(|| config_error("safety".into(), "the robot model has no `marker` frame".into()))?;
        let table = spec.table.as_ref().map(|t| {
            let gains = FieldGains {
                enabled: t.enabled,
                influence: t.influence_m,
                gain: t.gain,
                clearance: t.clearance_m,
            };
            (gains, t.height_m)
        });
        if let Some((gains, height)) = &table {
            let poses = link_poses(model, &JointVector::zeros());
            let shoulder = capsules[UPPER_ARM].placed(&poses);
            let lowest = shoulder.a.z - shoulder.radius_m - gains.clearance;
            if *height >= lowest {
                return Err(config_error(
                    "safety.table.height_m".into(),
                    format!(
                        "must lie below {lowest} m (the shoulder's height less the upper arm's radius and the \
                         clearance), got {height}"
                    ),
                ));
            }
        }
        Ok(Safety {
            capsules,
            singularity: spec.singularity.as_ref().map(|s| FieldGains {
                enabled: s.enabled,
                influence: s.influence_rad,
                gain: s.gain,
                clearance: s.clearance_rad,
            }),
            table,
            self_collision: spec.self_collision.as_ref().map(|c| FieldGains {
                enabled: c.enabled,
                influence: c.influence_m,
                gain: c.gain,
                clearance: c.clearance_m,
            }),
            obstacles: spec.obstacle.iter().enumerate().map(|(k, o)| Obstacle::from_spec(o, k)).collect(),
        })
    }

    /// The arm's capsules, in the order of [`super::capsules`]'s table.
    pub fn capsules(&self) -> &[LinkCapsule] {
        &self.capsules
    }

    /// The obstacles, in the scenario's order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The table top's height, if the table is measured (m).
    pub fn table_height_m(&self) -> Option<f64> {
        self.table.map(|(_, h)| h)
    }

    /// Names of the measured constraints, in the order of [`SafetyState::readings`].
    pub fn constraint_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        if self.singularity.is_some() {
            names.push("singularity".to_string());
        }
        if self.table.is_some() {
            names.push("table".to_string());
        }
        if self.self_collision.is_some() {
            names.push("self_collision".to_string());
        }
        names.extend(self.obstacles.iter().map(|o| o.name.clone()));
        names
    }

    /// Every measured pair at configuration `q` and time `t` (s; it moves the obstacles),
    /// with its margin and ∇_q of its margin, in constraint order.
    pub fn pairs(&self, model: &RobotModel, q: &JointVector, t: f64) -> Vec<PairReading> {
        let poses = link_poses(model, q);
        let placed: Vec<PlacedCapsule> = self.capsules.iter().map(|c| c.placed(&poses)).collect();
        let jac = |i: usize, p: &Point3<f64>| point_jacobian(model, &poses, &self.capsules[i], p);
        let none = Matrix3x6::zeros();
        let mut out = Vec::new();
        let mut constraint = 0;
        if let Some(g) = &self.singularity {
            let mut gradient = JointVector::zeros();
            gradient[ELBOW] = if q[ELBOW] >= 0.0 { 1.0 } else { -1.0 };
            out.push(PairReading {
                constraint,
                between: ["q3", "q3 = 0"],
                margin: q[ELBOW].abs() - g.clearance,
                witness: None,
                gradient,
            });
            constraint += 1;
        }
        if let Some((g, height)) = &self.table {
            for i in TABLE_CAPSULES {
                let prox = capsule_table(&placed[i], *height);
                out.push(pair_reading(
                    constraint,
                    [self.capsules[i].name, "table"],
                    &prox,
                    g.clearance,
                    jac(i, &prox.point_a),
                    none,
                ));
            }
            constraint += 1;
        }
        if let Some(g) = &self.self_collision {
            for (i, j) in SELF_COLLISION_PAIRS {
                let prox = capsule_capsule(&placed[i], &placed[j]);
                let (j_a, j_b) = (jac(i, &prox.point_a), jac(j, &prox.point_b));
                let between = [self.capsules[i].name, self.capsules[j].name];
                out.push(pair_reading(constraint, between, &prox, g.clearance, j_a, j_b));
            }
            constraint += 1;
        }
        for o in &self.obstacles {
            let center = o.center_at(t);
            for i in OBSTACLE_CAPSULES {
                let prox = match &o.shape {
                    ObstacleShapeSpec::Sphere { radius_m } => capsule_ball(&placed[i], &center, *radius_m),
                    ObstacleShapeSpec::Box { half_extents_m } => {
                        capsule_box(&placed[i], &center, half_extents_m)
                    }
                };
                let j_a = jac(i, &prox.point_a);
                out.push(pair_reading(
                    constraint,
                    [self.capsules[i].name, "obstacle"],
                    &prox,
                    o.gains.clearance,
                    j_a,
                    none,
                ));
            }
            constraint += 1;
        }
        out
    }

    fn gains(&self, constraint: usize) -> FieldGains {
        let fields = self
            .singularity
            .iter()
            .chain(self.table.iter().map(|(g, _)| g))
            .chain(self.self_collision.iter());
        let obstacles = self.obstacles.iter().map(|o| &o.gains);
        *fields.chain(obstacles).nth(constraint).expect("every pair's constraint is measured")
    }

    /// q̇_apf = −Σ ∇_q U over the active pairs at `q` and `t` alone, as the loop needs it every
    /// law update: the same sum, in the same order, as [`Safety::evaluate`]'s, without the
    /// readings (their names are strings, built anew each call).
    pub fn field(&self, model: &RobotModel, q: &JointVector, t: f64) -> JointVector {
        let mut qd_apf = JointVector::zeros();
        for pair in self.pairs(model, q, t) {
            let g = self.gains(pair.constraint);
            if g.active(pair.margin) {
                qd_apf += pair.gradient * g.push(pair.margin);
            }
        }
        qd_apf
    }

    /// The constraints at configuration `q` and time `t` (s), and q̇_apf = −Σ ∇_q U over the
    /// active pairs (each pair its own Khatib potential on its margin).
    pub fn evaluate(&self, model: &RobotModel, q: &JointVector, t: f64) -> SafetyState {
        let names = self.constraint_names();
        let gains: Vec<FieldGains> = (0..names.len()).map(|k| self.gains(k)).collect();
        let mut readings: Vec<ConstraintReading> = names
            .into_iter()
            .map(|name| ConstraintReading {
                name,
                margin: f64::INFINITY,
                active: false,
                between: ["", ""],
                witness: None,
            })
            .collect();
        let mut qd_apf = JointVector::zeros();
        for pair in self.pairs(model, q, t) {
            let g = gains[pair.constraint];
            let reading = &mut readings[pair.constraint];
            if g.active(pair.margin) {
                reading.active = true;
                qd_apf += pair.gradient * g.push(pair.margin);
            }
            if pair.margin < reading.margin {
                reading.margin = pair.margin;
                reading.between = pair.between;
                reading.witness = pair.witness;
            }
        }
        SafetyState { readings, qd_apf }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::safety::spec::{ObstacleSpec, SelfCollisionSpec, SingularitySpec, TableSpec};
    use crate::safety::ScenePrimitive;

    fn model() -> RobotModel {
        RobotModel::from_urdf_file(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/urdf/tx90.urdf"
        )))
        .expect("the project URDF loads")
    }

    fn everything(enabled: bool) -> SafetySpec {
        SafetySpec {
            singularity: Some(SingularitySpec { enabled, ..Default::default() }),
            table: Some(TableSpec { enabled, ..Default::default() }),
            self_collision: Some(SelfCollisionSpec { enabled, ..Default::default() }),
            obstacle: vec![ObstacleSpec { enabled, ..Default::default() }],
            compare_fields_off: false,
        }
    }

    #[test]
    fn nothing_measured_by_default() {
        let model = model();
        let safety = Safety::new(&SafetySpec::default(), &model).unwrap();
        let state = safety.evaluate(&model, &JointVector::zeros(), 0.0);
        assert!(state.readings.is_empty());
        assert_eq!(state.qd_apf, JointVector::zeros());
        assert_eq!(safety.scene(&model, &JointVector::zeros(), 0.0).len(), 6);
    }

    #[test]
    fn readings_come_in_constraint_order_and_a_disabled_field_still_measures() {
        let model = model();
        // Straight up (q3 = 0): the singularity is violated.
        let q = JointVector::zeros();
        let on = Safety::new(&everything(true), &model).unwrap().evaluate(&model, &q, 0.0);
        let off = Safety::new(&everything(false), &model).unwrap().evaluate(&model, &q, 0.0);
        let names: Vec<&str> = on.readings.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["singularity", "table", "self_collision", "obstacle_1"]);
        assert!((on.readings[0].margin + 0.1).abs() < 1e-12 && on.readings[0].active);
        assert!(on.qd_apf[2] > 0.0, "pushed towards q3 > 0");
        assert_eq!(off.qd_apf, JointVector::zeros());
        assert!(off.readings.iter().all(|r| !r.active));
        for (a, b) in on.readings.iter().zip(&off.readings) {
            assert_eq!(a.margin, b.margin);
        }
    }

    #[test]
    fn a_table_through_the_shoulder_is_rejected_by_field() {
        let spec = SafetySpec {
            table: Some(TableSpec { height_m: 0.4, ..Default::default() }),
            ..Default::default()
        };
        match Safety::new(&spec, &model()) {
            Err(Error::Config { field, .. }) => assert_eq!(field, "safety.table.height_m"),
            other => panic!("expected a config error, got {other:?}"),
        }
        let bad = SafetySpec {
            table: Some(TableSpec { gain: f64::NAN, ..Default::default() }),
            ..Default::default()
        };
        assert!(
            matches!(Safety::new(&bad, &model()), Err(Error::Config { field, .. }) if field == "safety.table.gain")
        );
    }

    #[test]
    fn the_scene_holds_capsules_table_and_obstacles() {
        let model = model();
        let safety = Safety::new(&everything(true), &model).unwrap();
        let scene = safety.scene(&model, &JointVector::zeros(), 0.0);
        assert_eq!(scene.len(), 6 + 1 + 1);
        assert!(matches!(scene[6], ScenePrimitive::Table { height_m } if height_m == 0.0));
        assert!(matches!(&scene[7], ScenePrimitive::Sphere { name, .. } if name == "obstacle_1"));
    }
}
