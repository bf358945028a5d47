//! For every law, J_img·J(q) equals a central difference of the law's error through
//! forward kinematics and projection; a flipped sign fails.

mod common;

use nalgebra::DVector;
use proptest::prelude::*;
use vs6d_sim::laws::dvs25::ReferencePoint;
use vs6d_sim::laws::ibvs::Interaction;
use vs6d_sim::laws::joint_path::visual_jacobian;
use vs6d_sim::laws::registry::{build, names, LawSettings};
use vs6d_sim::laws::virtual_cameras::VirtualCameras;
use vs6d_sim::laws::LawContext;
use vs6d_sim::robot::JointVector;
use vs6d_sim::sim::run::marker_jacobian;
use vs6d_sim::vision::{observe, Marker, PixelNoise};

fn settings(reference: ReferencePoint) -> LawSettings {
    LawSettings {
        virtual_cameras: VirtualCameras { lambda_m: 4.0, ..VirtualCameras::default() },
        ibvs_interaction: Interaction::Current,
        dvs25_reference: reference,
    }
}

fn check_law(name: &str, reference: ReferencePoint, dq: JointVector) -> Result<(), TestCaseError> {
    let m = common::model();
    let rig = common::facing_rig(&m);
    let marker = Marker::square(0.1);
    let ctx = LawContext { rig: &rig, marker: &marker };
    let mut law = build(name, &settings(reference)).expect("registered");
    let obs_at =
        |q: &JointVector| observe(&rig, &marker, &common::marker_pose(&m, q), &mut PixelNoise::none());
    let goal = common::q_ref() + JointVector::new(0.05, -0.05, 0.04, 0.1, -0.08, 0.06);
    law.set_goal(&ctx, &obs_at(&goal)).expect("goal");
    let q = common::q_ref() + dq;
    let ev = law.evaluate(&ctx, &obs_at(&q)).expect("evaluate");
    let j_s = visual_jacobian(&ev.j_img, &marker_jacobian(&m, &q));
    let h = 1e-6;
    for i in 0..6 {
        let e = JointVector::ith(i, h);
        let ep = law.evaluate(&ctx, &obs_at(&(q + e))).unwrap().e;
        let em = law.evaluate(&ctx, &obs_at(&(q - e))).unwrap().e;
        let fd: DVector<f64> = (ep - em) / (2.0 * h);
        let col = j_s.column(i);
        let scale = 1.0 + fd.norm();
        prop_assert!((&fd - col).norm() < 2e-4 * scale, "{name} column {i}: fd {fd} vs {col}");
        // A flipped sign would be caught: the column is not negligible.
        prop_assert!(fd.norm() > 1e-3 || col.norm() < 1e-3);
    }
    Ok(())
}

fn offset() -> impl Strategy<Value = JointVector> {
    proptest::array::uniform6(-0.15f64..0.15).prop_map(JointVector::from)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn sixdvs_jacobian_matches_finite_differences(dq in offset()) {
        check_law("6dvs", ReferencePoint::Corner1, dq)?;
    }

    #[test]
    fn ibvs_jacobian_matches_finite_differences(dq in offset()) {
        check_law("ibvs", ReferencePoint::Corner1, dq)?;
    }

    #[test]
    fn pbvs_jacobian_matches_finite_differences(dq in offset()) {
        check_law("pbvs", ReferencePoint::Corner1, dq)?;
    }

    #[test]
    fn dvs25_corner_jacobian_matches_finite_differences(dq in offset()) {
        check_law("2.5dvs", ReferencePoint::Corner1, dq)?;
    }

    #[test]
    fn dvs25_centre_jacobian_matches_finite_differences(dq in offset()) {
        check_law("2.5dvs", ReferencePoint::Centre, dq)?;
    }
}

#[test]
fn every_registered_law_builds() {
    for name in names() {
        assert_eq!(build(name, &LawSettings::default()).expect(name).name(), name);
    }
    assert!(build("nope", &LawSettings::default()).is_none());
}

#[test]
fn ibvs_needs_three_image_points_and_says_so() {
    let m = common::model();
    let rig = common::facing_rig(&m);
    let marker = Marker::square(0.1);
    let ctx = LawContext { rig: &rig, marker: &marker };
    let settings = LawSettings { ibvs_interaction: Interaction::Desired, ..LawSettings::default() };
    let mut law = build("ibvs", &settings).expect("registered");
    let full = observe(&rig, &marker, &common::marker_pose(&m, &common::q_ref()), &mut PixelNoise::none());
    law.set_goal(&ctx, &full).expect("goal");
    let mut obs = full;
    obs.right = [None; 4];
    obs.left[3] = None;
    let ev = law.evaluate(&ctx, &obs).expect("3 of 8 image points are enough");
    assert_eq!(ev.unused_corners, vec![0, 1, 2, 3], "each corner is missing from one image at least");
    obs.left[2] = None;
    let err = law.evaluate(&ctx, &obs).expect_err("2 of 8 are not").to_string();
    assert!(err.contains("only 2 of 8 image points visible"), "{err}");
}
