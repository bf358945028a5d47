//! The potential fields of `src/safety/`: every margin's gradient ∇_q ρ equals a central
//! difference of the margin through forward kinematics and parry's distances; integrated
//! kinematically against a push into each constraint, the field keeps the margin positive,
//! and the same push violates the constraint with the field off or its sign flipped.

mod common;

use proptest::prelude::*;
use vs6d_sim::robot::JointVector;
use vs6d_sim::safety::{
    ObstacleShapeSpec, ObstacleSpec, Safety, SafetySpec, SelfCollisionSpec, SingularitySpec, TableSpec,
};

/// Every kind measured: the singularity, a table 0.2 m below the base's top, self-collision,
/// a moving sphere and a box.
fn everything() -> SafetySpec {
    SafetySpec {
        singularity: Some(SingularitySpec::default()),
        table: Some(TableSpec { height_m: 0.2, ..Default::default() }),
        self_collision: Some(SelfCollisionSpec::default()),
        obstacle: vec![
            ObstacleSpec {
                center_m: [0.5, 0.3, 0.9],
                velocity_m_s: [0.02, 0.0, 0.0],
                amplitude_m: [0.0, 0.0, 0.1],
                ..Default::default()
            },
            ObstacleSpec {
                name: Some("crate".into()),
                shape: ObstacleShapeSpec::Box { half_extents_m: [0.15, 0.1, 0.2] },
                center_m: [-0.3, -0.5, 0.6],
                ..Default::default()
            },
        ],
        ..Default::default()
    }
}

fn joint_vector() -> impl Strategy<Value = JointVector> {
    // Inside the TX90's limits, q3 kept off 0 so |q3| is differentiable.
    (-2.5..2.5f64, -1.5..1.5f64, 0.2..2.3f64, -2.0..2.0f64, -1.8..1.8f64, -2.0..2.0f64, any::<bool>())
        .prop_map(|(a, b, c, d, e, f, neg)| JointVector::from([a, b, if neg { -c } else { c }, d, e, f]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn every_margin_gradient_matches_a_central_difference(q in joint_vector(), t in 0.0..5.0f64) {
        let model = common::tx90();
        let safety = Safety::new(&everything(), &model).unwrap();
        let pairs = safety.pairs(&model, &q, t);
        prop_assert_eq!(pairs.len(), 1 + 4 + 9 + 5 + 5);
        let h = 1e-6;
        for k in 0..6 {
            let mut e = JointVector::zeros();
            e[k] = h;
            let plus = safety.pairs(&model, &(q + e), t);
            let minus = safety.pairs(&model, &(q - e), t);
            for (i, pair) in pairs.iter().enumerate() {
                let numeric = (plus[i].margin - minus[i].margin) / (2.0 * h);
                let analytic = pair.gradient[k];
                prop_assert!(
                    (numeric - analytic).abs() < 1e-5 * (1.0 + analytic.abs()),
                    "{:?} joint {}: numeric {} analytic {} (margin {})",
                    pair.between, k + 1, numeric, analytic, pair.margin
                );
            }
        }
    }
}

/// How the field enters the kinematic loop below.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Field {
    /// q̇ = q̇_push + q̇_apf.
    On,
    /// The constraint's `enabled = false`: q̇ = q̇_push (q̇_apf is zero).
    Off,
    /// q̇ = q̇_push − q̇_apf: the gradient's sign flipped.
    Flipped,
}

const DT_S: f64 = 0.004;

/// Integrate q̇ = q̇_push(q) ± q̇_apf at the law's 4 ms for `seconds`, with q̇ scaled down
/// uniformly to half of each joint's max speed as the loop does, and return the smallest
/// sampled margin of constraint `name`.
fn min_margin(
    spec: &SafetySpec,
    name: &str,
    q0: JointVector,
    seconds: f64,
    field: Field,
    push: impl Fn(&JointVector, f64) -> JointVector,
) -> f64 {
    let model = common::tx90();
    let safety = Safety::new(spec, &model).unwrap();
    let limit = model.max_speeds() * 0.5;
    let mut q = q0;
    let mut lowest = f64::INFINITY;
    for k in 0..(seconds / DT_S).round() as usize {
        let t = k as f64 * DT_S;
        let state = safety.evaluate(&model, &q, t);
        let reading = state.readings.iter().find(|r| r.name == name).expect("the constraint is measured");
        lowest = lowest.min(reading.margin);
        if field == Field::Off {
            assert_eq!(state.qd_apf, JointVector::zeros(), "a disabled field must not act");
        }
        let sign = if field == Field::Flipped { -1.0 } else { 1.0 };
        let mut qd = push(&q, t) + sign * state.qd_apf;
        let scale = qd.component_div(&limit).amax();
        if scale > 1.0 {
            qd /= scale;
        }
        q += qd * DT_S;
    }
    lowest
}

/// The three runs of one constraint: the field holds it, and off or flipped it is violated.
fn holds_only_with_the_field(
    spec: impl Fn(bool) -> SafetySpec,
    name: &str,
    q0: JointVector,
    seconds: f64,
    push: impl Fn(&JointVector, f64) -> JointVector + Copy,
) {
    let on = min_margin(&spec(true), name, q0, seconds, Field::On, push);
    let off = min_margin(&spec(false), name, q0, seconds, Field::Off, push);
    let flipped = min_margin(&spec(true), name, q0, seconds, Field::Flipped, push);
    eprintln!("{name}: min margin on {on:.4}, off {off:.4}, flipped {flipped:.4}");
    assert!(on > 0.0, "{name}: the field must hold the margin positive, min {on}");
    assert!(off < 0.0, "{name}: the push must violate the constraint without its field, min {off}");
    assert!(flipped < 0.0, "{name}: a flipped gradient must fail, min {flipped}");
}

fn joint_push(joint: usize, rad_s: f64) -> impl Fn(&JointVector, f64) -> JointVector + Copy {
    move |_, _| {
        let mut qd = JointVector::zeros();
        qd[joint] = rad_s;
        qd
    }
}

#[test]
fn the_singularity_field_keeps_the_elbow_bent() {
    let spec = |enabled| SafetySpec {
        singularity: Some(SingularitySpec { enabled, ..Default::default() }),
        ..Default::default()
    };
    // Straighten the elbow at 0.5 rad/s from q3 = 1 rad: it would cross q3 = 0 after 2 s.
    let q0 = JointVector::from([0.0, 0.4, 1.0, 0.0, 0.5, 0.0]);
    holds_only_with_the_field(spec, "singularity", q0, 4.0, joint_push(2, -0.5));
}

#[test]
fn the_table_field_keeps_the_arm_above_the_table() {
    let spec = |enabled| SafetySpec {
        table: Some(TableSpec { enabled, height_m: 0.2, ..Default::default() }),
        ..Default::default()
    };
    // Lean the shoulder forward at 0.3 rad/s: the wrist and marker go down through the table.
    let q0 = JointVector::from([0.0, 0.6, 1.2, 0.0, 0.5, 0.0]);
    holds_only_with_the_field(spec, "table", q0, 5.0, joint_push(1, 0.3));
}

#[test]
fn the_self_collision_field_keeps_the_marker_off_the_forearm() {
    let spec = |enabled| SafetySpec {
        self_collision: Some(SelfCollisionSpec { enabled, ..Default::default() }),
        ..Default::default()
    };
    // Bend the wrist back at 0.5 rad/s from q5 = 0.5 rad to 2.25 rad (inside its 2.44 rad
    // limit): the marker plate comes down onto the forearm from about q5 = 1.9 rad.
    let q0 = JointVector::from([0.0, 0.3, 1.2, 0.0, 0.5, 0.0]);
    holds_only_with_the_field(spec, "self_collision", q0, 3.5, joint_push(4, 0.5));
}

#[test]
fn the_obstacle_field_keeps_the_arm_off_a_sphere_in_its_way() {
    let model = common::tx90();
    let q0 = JointVector::from([0.0, 0.5, 1.2, 0.0, 0.5, 0.0]);
    // A sphere where the marker will be after turning the base by 0.6 rad.
    let mut q_hit = q0;
    q_hit[0] = 0.6;
    let poses = vs6d_sim::robot::link_poses(&model, &q_hit);
    let marker = vs6d_sim::robot::frame_pose(&poses, model.frame("marker").unwrap());
    let c = marker.translation.vector;
    let spec = |enabled| SafetySpec {
        obstacle: vec![ObstacleSpec {
            shape: ObstacleShapeSpec::Sphere { radius_m: 0.1 },
            center_m: [c.x, c.y, c.z],
            enabled,
            ..Default::default()
        }],
        ..Default::default()
    };
    holds_only_with_the_field(spec, "obstacle_1", q0, 4.0, joint_push(0, 0.3));
}

#[test]
fn the_obstacle_field_retreats_from_a_moving_box() {
    let model = common::tx90();
    let q0 = JointVector::from([0.0, 0.5, 1.2, 0.0, 0.5, 0.0]);
    let poses = vs6d_sim::robot::link_poses(&model, &q0);
    let marker = vs6d_sim::robot::frame_pose(&poses, model.frame("marker").unwrap());
    let c = marker.translation.vector;
    // A box coming at the standing arm's marker along +y at 0.1 m/s, 0.5 m away at t = 0.
    let spec = |enabled| SafetySpec {
        obstacle: vec![ObstacleSpec {
            shape: ObstacleShapeSpec::Box { half_extents_m: [0.1, 0.1, 0.1] },
            center_m: [c.x, c.y - 0.5, c.z],
            velocity_m_s: [0.0, 0.1, 0.0],
            enabled,
            ..Default::default()
        }],
        ..Default::default()
    };
    holds_only_with_the_field(spec, "obstacle_1", q0, 6.0, |_, _| JointVector::zeros());
}
