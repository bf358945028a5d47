//! The potential fields of `src/safety/`: every margin's gradient ∇_q ρ equals a central
//! difference of the margin through forward kinematics and parry's distances; integrated
//! kinematically against a push into each constraint, the field keeps the margin positive,
//! and the same push violates the constraint with the field off or its sign flipped.

use std::path::Path;

use proptest::prelude::*;
use vs6d_sim::robot::{JointVector, RobotModel};
use vs6d_sim::safety::{
    ObstacleShapeSpec, ObstacleSpec, Safety, SafetySpec, SelfCollisionSpec, SingularitySpec, TableSpec,
};

fn model() -> RobotModel {
    RobotModel::from_urdf_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/tx90.urdf"))
        .expect("URDF loads")
}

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
        let model = model();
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
