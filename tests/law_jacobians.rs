//! For every law, J_img·J(q) equals a central difference of the law's error through
//! forward kinematics and projection; a flipped sign fails.

mod common;

use nalgebra::DVector;
use proptest::prelude::*;
use vs6d_sim::laws::registry::{build, names, LawSettings, LAWS};
use vs6d_sim::laws::visual_jacobian;
use vs6d_sim::laws::Interaction;
use vs6d_sim::laws::LawContext;
use vs6d_sim::laws::ReferencePoint;
use vs6d_sim::laws::VirtualCameras;
use vs6d_sim::robot::{frame_jacobian, link_poses};
use vs6d_sim::robot::{JointVector, RobotModel};
use vs6d_sim::vision::{observe, Marker, PixelNoise, StereoObservation};

/// The model's marker Jacobian at q.
fn marker_jacobian(model: &RobotModel, q: &JointVector) -> nalgebra::Matrix6<f64> {
    let frame = model.frame("marker").expect("marker frame");
    frame_jacobian(model, &link_poses(model, q), frame)
}

fn settings(reference: ReferencePoint) -> LawSettings {
    LawSettings {
        virtual_cameras: VirtualCameras { lambda_m: 4.0, ..VirtualCameras::default() },
        ibvs_interaction: Interaction::Current,
        dvs25_reference: reference,
        ..LawSettings::default()
    }
}

fn check_law(name: &str, reference: ReferencePoint, dq: JointVector) -> Result<(), TestCaseError> {
    check_law_seeing(name, &settings(reference), dq, |_| {})
}

/// The finite-difference check of one law with the observation passed through `hide` (which
/// may take image points away) at every q.
fn check_law_seeing(
    name: &str,
    settings: &LawSettings,
    dq: JointVector,
    hide: impl Fn(&mut StereoObservation),
) -> Result<(), TestCaseError> {
    let m = common::tx90();
    let rig = common::facing_rig(&m);
    let marker = Marker::square(0.1);
    let ctx = LawContext { rig: &rig, marker: &marker };
    let mut law = build(name, settings).expect("registered");
    let full_at =
        |q: &JointVector| observe(&rig, &marker, &common::marker_pose(&m, q), &mut PixelNoise::none());
    let obs_at = |q: &JointVector| {
        let mut obs = full_at(q);
        hide(&mut obs);
        obs
    };
    let goal = common::q_ref() + JointVector::new(0.05, -0.05, 0.04, 0.1, -0.08, 0.06);
    law.set_goal(&ctx, &full_at(&goal)).expect("goal");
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

    /// Every registered law with its default reference point, so that a new one is checked
    /// as soon as it is in the registry.
    #[test]
    fn every_registered_law_jacobian_matches_finite_differences(dq in offset()) {
        for law in LAWS {
            check_law(law.name, ReferencePoint::Corner1, dq)?;
        }
    }

    /// 2.5DVS's other reference point, the marker centre (a setting of that law, not a law).
    #[test]
    fn dvs25_centre_jacobian_matches_finite_differences(dq in offset()) {
        check_law("2.5dvs", ReferencePoint::Centre, dq)?;
    }
}

/// How corners get lost: corner 3 by the right camera only (the left still sees it), and
/// corner 2 by both cameras.
const LOSSES: [Loss; 2] = [
    Loss { what: "corner 3 lost by the right camera", hide: |o| o.right[2] = None, rows: &[8 + 4, 8 + 5] },
    Loss {
        what: "corner 2 lost by both cameras",
        hide: |o| {
            o.left[1] = None;
            o.right[1] = None;
        },
        rows: &[2, 3, 8 + 2, 8 + 3],
    },
];

/// A way of losing image points and the rows of e they are (8·camera + 2·corner and the next).
struct Loss {
    what: &'static str,
    hide: fn(&mut StereoObservation),
    rows: &'static [usize],
}

/// With corners lost, IBVS under `interaction` gives a finite 16 × 6 J and a 16-vector e whose
/// lost rows are zero and whose other rows are those of the full observation.
fn lost_corners_drop_their_rows(interaction: Interaction) {
    let m = common::tx90();
    let rig = common::facing_rig(&m);
    let marker = Marker::square(0.1);
    let ctx = LawContext { rig: &rig, marker: &marker };
    let settings = LawSettings { ibvs_interaction: interaction, ..settings(ReferencePoint::Corner1) };
    let mut law = build("ibvs", &settings).expect("registered");
    let obs_at =
        |q: &JointVector| observe(&rig, &marker, &common::marker_pose(&m, q), &mut PixelNoise::none());
    law.set_goal(&ctx, &obs_at(&common::q_ref())).expect("goal");
    let full = obs_at(&(common::q_ref() + JointVector::new(0.08, -0.06, 0.05, -0.1, 0.07, 0.09)));
    let all = law.evaluate(&ctx, &full).expect("every corner seen");
    for loss in &LOSSES {
        let what = format!("{interaction:?}, {}", loss.what);
        let mut partial = full;
        (loss.hide)(&mut partial);
        let ev = law.evaluate(&ctx, &partial).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(ev.e.len(), 16, "{what}");
        assert_eq!(ev.j_img.shape(), (16, 6), "{what}");
        assert!(ev.e.iter().chain(ev.j_img.iter()).all(|x| x.is_finite()), "{what}");
        assert_eq!(ev.unused_corners.len(), 1, "{what}");
        for r in 0..16 {
            let (row, full_row) = (ev.j_img.row(r), all.j_img.row(r));
            if loss.rows.contains(&r) {
                assert_eq!((ev.e[r], row.norm()), (0.0, 0.0), "{what}: row {r} is dropped");
            } else {
                assert_eq!(ev.e[r], all.e[r], "{what}: row {r}");
                assert!(row.norm() > 1.0, "{what}: row {r} is kept");
                assert!((row - full_row).norm() < 1e-8 * full_row.norm(), "{what}: row {r}");
            }
        }
    }
}

#[test]
fn ibvs_current_drops_the_rows_of_lost_corners() {
    lost_corners_drop_their_rows(Interaction::Current);
}

#[test]
fn ibvs_desired_drops_the_rows_of_lost_corners() {
    lost_corners_drop_their_rows(Interaction::Desired);
}

#[test]
fn ibvs_mean_drops_the_rows_of_lost_corners() {
    lost_corners_drop_their_rows(Interaction::Mean);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// The current interaction matrix with corners lost still differentiates e (the mean and
    /// desired ones approximate it, and no finite difference checks an approximation).
    #[test]
    fn ibvs_jacobian_with_lost_corners_matches_finite_differences(dq in offset()) {
        for loss in &LOSSES {
            check_law_seeing("ibvs", &settings(ReferencePoint::Corner1), dq, loss.hide)?;
        }
    }
}

#[test]
fn ibvs_current_needs_three_corners_seen_by_both_cameras_and_says_so() {
    // Corner depths come from stereo: with two corners in both images, the others cannot be
    // placed, and the current and mean matrices say so; the desired one needs no depth.
    let m = common::tx90();
    let rig = common::facing_rig(&m);
    let marker = Marker::square(0.1);
    let ctx = LawContext { rig: &rig, marker: &marker };
    let mut obs = observe(&rig, &marker, &common::marker_pose(&m, &common::q_ref()), &mut PixelNoise::none());
    let goal = obs;
    obs.right[0] = None;
    obs.left[3] = None;
    for interaction in [Interaction::Current, Interaction::Mean, Interaction::Desired] {
        let settings = LawSettings { ibvs_interaction: interaction, ..LawSettings::default() };
        let mut law = build("ibvs", &settings).expect("registered");
        law.set_goal(&ctx, &goal).expect("goal");
        match (interaction, law.evaluate(&ctx, &obs)) {
            (Interaction::Desired, r) => assert!(r.is_ok(), "{r:?}"),
            (_, r) => {
                let err = r.expect_err("two corners in stereo do not fix the others").to_string();
                assert!(err.contains("2 of 4 corners are seen by both cameras"), "{interaction:?}: {err}");
            }
        }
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
    let m = common::tx90();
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
