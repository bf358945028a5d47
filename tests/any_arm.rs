//! An arm without the TX90's closed-form IK, from its URDF and a scenario alone (issue 33):
//! `[robot] reference_posture_deg` (numerical IK, nearest the posture) and `[robot]
//! marker_frame` (the marker fixed on a named link), and the tables that still need the TX90
//! refused by name. The arm here is the TX90 with a 2 cm wrist offset (joint 5 moved along
//! x), which is enough to break the closed form; the UR5 itself is run by
//! python/tests/test_ur5_scenario.py, which has the URDF cache scripts/robots.sh makes.

mod common;

use std::path::Path;

use vs6d_sim::robot::{frame_pose, link_poses, RobotModel};
use vs6d_sim::scenario::{load, solve};

/// The TX90's URDF with joint 5 moved 2 cm along x: no longer TX90-shaped.
fn offset_wrist_urdf(dir: &Path) -> String {
    let text = std::fs::read_to_string("urdf/tx90.urdf").unwrap();
    let moved = text.replacen(
        r#"<origin xyz="0 0 0.425" rpy="0 0 0"/>"#,
        r#"<origin xyz="0.02 0 0.425" rpy="0 0 0"/>"#,
        1,
    );
    assert_ne!(moved, text, "the joint-5 origin is in the URDF");
    let path = dir.join("offset_wrist.urdf");
    std::fs::write(&path, moved).unwrap();
    path.display().to_string()
}

/// Test 1 made standalone in `dir`, its URDF replaced by `urdf`, with `extra` lines added to
/// its `[robot]` table; returns the file's path.
fn scenario(dir: &Path, urdf: &str, extra: &str) -> std::path::PathBuf {
    let text = common::standalone("scenarios/test1_large_motion.toml");
    let tx90 = std::fs::canonicalize("urdf/tx90.urdf").unwrap().display().to_string();
    let text = text
        .replace(&format!("urdf = \"{tx90}\""), &format!("urdf = \"{urdf}\"\n{extra}"))
        .replace("duration_s = 40.0", "duration_s = 2.0");
    let path = dir.join("arm.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn error_of(path: &Path) -> String {
    match load(path).and_then(|s| solve(&s)) {
        Ok(_) => panic!("{}: expected an error", path.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn an_arm_without_the_closed_form_needs_a_reference_posture() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = offset_wrist_urdf(dir.path());
    let err = error_of(&scenario(dir.path(), &urdf, ""));
    assert!(err.contains("robot.reference_posture_deg") && err.contains("no closed-form IK"), "{err}");
    assert!(err.contains("arm.toml"), "the error names the file: {err}");
}

#[test]
fn numerical_endpoints_reach_the_marker_poses_nearest_the_posture() {
    let dir = tempfile::tempdir().unwrap();
    // The TX90's own closed-form solutions of Test 1, as the reference posture.
    let tx90 = solve(&load(Path::new("scenarios/test1_large_motion.toml")).unwrap()).unwrap();
    let q0 = tx90.endpoints[0].q;
    let deg: Vec<String> = q0.iter().map(|x| format!("{:.6}", x.to_degrees())).collect();
    let urdf = offset_wrist_urdf(dir.path());
    let path = scenario(dir.path(), &urdf, &format!("reference_posture_deg = [{}]", deg.join(", ")));
    let solved = solve(&load(&path).unwrap()).unwrap();
    let frame = solved.model.frame("marker").unwrap().clone();
    for (ep, tx) in solved.endpoints.iter().zip(&tx90.endpoints) {
        // The same Table I pixels, so the same marker poses; new joints that reach them.
        let reached = frame_pose(&link_poses(&solved.model, &ep.q), &frame);
        let dp = (reached.translation.vector - ep.base_from_marker.translation.vector).norm();
        let dr = reached.rotation.angle_to(&ep.base_from_marker.rotation);
        assert!(dp < 1e-9 && dr < 1e-9, "{}: the IK misses the pose by {dp} m, {dr} rad", ep.name);
        let px = (ep.max_reprojection_error_px - tx.max_reprojection_error_px).abs();
        assert!(px < 1e-9, "{}: Table I reproduced {px} px differently", ep.name);
        assert!(
            (ep.base_from_marker.translation.vector - tx.base_from_marker.translation.vector).norm() < 1e-9
        );
        // Near the TX90's branch (a 2 cm offset moves the joints by degrees, not turns).
        let moved = (ep.q - tx.q).amax();
        assert!(
            moved > 1e-4 && moved < 0.3,
            "{}: {moved} rad from the TX90 solution: {} vs {}",
            ep.name,
            ep.q,
            tx.q
        );
    }
    // A torque-level run of it converges towards the goal: the whole pipeline takes the arm.
    let out = dir.path().join("out");
    let (run, summary) = common::run_summary(
        &[path.to_str().unwrap(), "--laws", "pbvs", "--duration", "3", "--no-mcap"],
        &out,
    );
    assert!(String::from_utf8_lossy(&run.stdout).contains("pbvs"));
    let pbvs = &summary["runs"][0];
    assert!(pbvs["path_length_m"].as_f64().unwrap() > 0.05, "{pbvs}");
}

#[test]
fn a_marker_frame_on_the_flange_is_the_urdf_marker() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = std::fs::canonicalize("urdf/tx90.urdf").unwrap().display().to_string();
    // The TX90's URDF puts its marker 5 cm out along the flange's z axis, unrotated.
    let given =
        "marker_frame = { parent = \"flange\", parent_from_marker = [0.0, 0.0, 0.05, 0.0, 0.0, 0.0] }";
    let path = scenario(dir.path(), &urdf, given);
    let with = solve(&load(&path).unwrap()).unwrap();
    let without = solve(&load(Path::new("scenarios/test1_large_motion.toml")).unwrap()).unwrap();
    for (a, b) in with.endpoints.iter().zip(&without.endpoints) {
        assert!((a.q - b.q).amax() < 1e-12, "{}: {} vs {}", a.name, a.q, b.q);
    }
    // Moved 5 cm further out, every joint solution changes.
    let path = scenario(dir.path(), &urdf, &given.replace("0.05, 0.0, 0.0, 0.0]", "0.10, 0.0, 0.0, 0.0]"));
    let moved = solve(&load(&path).unwrap()).unwrap();
    assert!((moved.endpoints[0].q - without.endpoints[0].q).amax() > 1e-3);
    let m = RobotModel::from_urdf_file(Path::new("urdf/tx90.urdf")).unwrap();
    assert_eq!(m.frames.iter().filter(|f| f.name == "marker").count(), 1);
    assert_eq!(moved.model.frames.iter().filter(|f| f.name == "marker").count(), 1, "replaced, not added");
}

#[test]
fn a_marker_frame_on_an_unknown_link_or_a_carried_rig_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = std::fs::canonicalize("urdf/tx90.urdf").unwrap().display().to_string();
    let path = scenario(
        dir.path(),
        &urdf,
        "marker_frame = { parent = \"tool9\", parent_from_marker = [0, 0, 0, 0, 0, 0] }",
    );
    let err = error_of(&path);
    assert!(
        err.contains("robot.marker_frame.parent") && err.contains("tool9") && err.contains("flange"),
        "{err}"
    );
    let path = scenario(dir.path(), &urdf, "reference_posture_deg = [0, 0, 90, 0, nan, 0]");
    let err = error_of(&path);
    assert!(err.contains("robot.reference_posture_deg") && err.contains("finite"), "{err}");
}

#[test]
fn tables_that_need_the_tx90_are_refused_on_another_arm() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = offset_wrist_urdf(dir.path());
    let path = scenario(dir.path(), &urdf, "reference_posture_deg = [0, 0, 90, 0, 45, 0]");
    // Safety: the capsules are the TX90's.
    let text = std::fs::read_to_string(&path).unwrap() + "\n[safety]\n";
    let unsafe_path = dir.path().join("safety.toml");
    std::fs::write(&unsafe_path, text).unwrap();
    let err = error_of(&unsafe_path);
    assert!(err.contains("safety") && err.contains("capsules"), "{err}");
    // A sweep: the sampler's branches are the closed form's.
    let sweep = dir.path().join("sweep.toml");
    let smoke = std::fs::read_to_string("scenarios/sweeps/smoke.toml").unwrap();
    std::fs::write(&sweep, smoke.replace("../test1_large_motion.toml", "arm.toml")).unwrap();
    let err = vs6d_sim::sweep::load_sweep(&sweep).map(|_| ()).unwrap_err().to_string();
    assert!(err.contains("base") && err.contains("no closed-form IK"), "{err}");
    // Equilibria: reachability by the closed form's branches.
    let out = common::vs6d(&["equilibria", path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && stderr.contains("no closed form"), "{stderr}");
}

/// `[robot.drives]` with these keys (TOML lines) on the TX90.
fn with_drives(dir: &Path, lines: &str) -> std::path::PathBuf {
    let tx90 = std::fs::canonicalize("urdf/tx90.urdf").unwrap().display().to_string();
    let path = scenario(dir, &tx90, "");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, format!("{text}\n[robot.drives]\n{lines}\n")).unwrap();
    path
}

#[test]
fn every_drive_value_says_where_it_came_from() {
    let dir = tempfile::tempdir().unwrap();
    let tx90 = std::fs::canonicalize("urdf/tx90.urdf").unwrap().display().to_string();
    let solved = solve(&load(&scenario(dir.path(), &tx90, "")).unwrap()).unwrap();
    assert_eq!(solved.drives.len(), 6);
    let j1 = &solved.drives[0];
    assert_eq!(j1.joint, "joint_1");
    assert_eq!(j1.max_torque_nm.from, "urdf <limit effort>");
    assert_eq!(j1.max_speed_rad_s.from, "urdf <limit velocity>");
    assert_eq!(j1.armature_kg_m2.from, "urdf <transmission>");
    assert!((j1.armature_kg_m2.value - 200e-6 * 62.6111f64.powi(2)).abs() < 1e-9);
    let dynamics = |tag: &str| format!("urdf <dynamics {tag}> (0 where the attribute is absent)");
    assert_eq!(
        (j1.viscous_nm_s_per_rad.value, j1.viscous_nm_s_per_rad.from.clone()),
        (1.0, dynamics("damping"))
    );
    assert_eq!((j1.coulomb_nm.value, j1.coulomb_nm.from.clone()), (3.0, dynamics("friction")));
    // The TX90's URDF without its transmissions and <dynamics>: the defaults say so.
    let text = std::fs::read_to_string("urdf/tx90.urdf").unwrap();
    let mut bare = String::new();
    let mut inside = false;
    for line in text.lines() {
        let t = line.trim_start();
        inside |= t.starts_with("<transmission");
        if !inside && !t.starts_with("<dynamics") {
            bare += line;
            bare.push('\n');
        }
        inside &= !t.starts_with("</transmission>");
    }
    assert!(!bare
        .lines()
        .any(|l| ["<transmission", "<dynamics"].iter().any(|t| l.trim_start().starts_with(t))));
    let urdf = dir.path().join("bare.urdf");
    std::fs::write(&urdf, bare).unwrap();
    let solved = solve(&load(&scenario(dir.path(), &urdf.display().to_string(), "")).unwrap()).unwrap();
    for row in &solved.drives {
        assert_eq!(
            (row.armature_kg_m2.value, row.armature_kg_m2.from.as_str()),
            (0.0, "default 0 (no <transmission>)")
        );
        assert_eq!(
            (row.viscous_nm_s_per_rad.value, row.viscous_nm_s_per_rad.from.as_str()),
            (0.0, "default 0 (no <dynamics>)")
        );
        assert_eq!((row.coulomb_nm.value, row.coulomb_nm.from.as_str()), (0.0, "default 0 (no <dynamics>)"));
    }
}

#[test]
fn a_drive_table_replaces_the_urdfs_values_in_the_plant_and_the_controller() {
    let dir = tempfile::tempdir().unwrap();
    let path = with_drives(
        dir.path(),
        "gear_ratio = [100, 100, 100, 50, 50, 50]\nrotor_inertia_kg_m2 = [1e-4, 1e-4, 1e-4, 2e-5, 2e-5, 2e-5]\n\
         max_torque_nm = [300, 300, 150, 40, 40, 20]\ncoulomb_nm = [0, 0, 0, 0, 0, 0]",
    );
    let scenario = load(&path).unwrap();
    let solved = solve(&scenario).unwrap();
    let j4 = &solved.drives[3];
    assert_eq!(j4.armature_kg_m2.from, "scenario robot.drives.rotor_inertia_kg_m2 × gear_ratio²");
    assert!((j4.armature_kg_m2.value - 2e-5 * 2500.0).abs() < 1e-15);
    assert_eq!(
        (j4.max_torque_nm.value, j4.max_torque_nm.from.as_str()),
        (40.0, "scenario robot.drives.max_torque_nm")
    );
    assert_eq!(j4.coulomb_nm.from, "scenario robot.drives.coulomb_nm");
    // Keys not given keep the URDF's.
    assert_eq!(j4.max_speed_rad_s.from, "urdf <limit velocity>");
    let runs = vs6d_sim::sim::plan(&scenario, &solved).unwrap();
    let plant = &runs[0].plant_model;
    assert_eq!((plant.joints[3].max_torque, plant.joints[3].coulomb), (40.0, 0.0));
    assert!((plant.joints[3].armature - 0.05).abs() < 1e-15, "{}", plant.joints[3].armature);
    assert!((plant.armature()[0] - 1.0).abs() < 1e-12, "1e-4 · 100² on joint 1");
    // The controller's model has the same table, under Test 1's nominal-model error (its
    // armature scaled alike on every joint).
    let controller = &runs[0].controller_model;
    assert_eq!((controller.joints[3].max_torque, controller.joints[3].coulomb), (40.0, 0.0));
    let scale = controller.armature()[0] / 1.0;
    assert!((controller.joints[3].armature - 0.05 * scale).abs() < 1e-15 && scale > 0.0, "{scale}");
    // The URDF's own values were others: the table did replace them.
    let urdf = vs6d_sim::robot::RobotModel::from_urdf_file(Path::new("urdf/tx90.urdf")).unwrap();
    assert!(urdf.joints[3].max_torque != 40.0 && urdf.joints[3].armature != 0.05);
}

#[test]
fn a_bad_drive_table_names_the_key_and_why() {
    let dir = tempfile::tempdir().unwrap();
    let err = error_of(&with_drives(dir.path(), "max_torque_nm = [1, 2, 3, 4, 5]"));
    assert!(err.contains("robot.drives.max_torque_nm") && err.contains("5 values for the 6 joints"), "{err}");
    let err = error_of(&with_drives(dir.path(), "gear_ratio = [1, 1, 1, 1, 1, 1]"));
    assert!(err.contains("robot.drives.gear_ratio") && err.contains("rotor_inertia_kg_m2"), "{err}");
    let err = error_of(&with_drives(dir.path(), "viscous_nm_s_per_rad = [0, 0, -1, 0, 0, 0]"));
    assert!(err.contains("robot.drives.viscous_nm_s_per_rad") && err.contains("joint 3"), "{err}");
    let err = error_of(&with_drives(dir.path(), "max_speed_rad_s = [1, 1, 1, 1, 1, 0]"));
    assert!(err.contains("robot.drives.max_speed_rad_s") && err.contains("positive"), "{err}");
    let err = error_of(&with_drives(dir.path(), "max_speed_rad_s = [1, 1, 1, 1, 1, inf]"));
    assert!(err.contains("robot.drives.max_speed_rad_s") && err.contains("finite"), "{err}");
    let err = error_of(&with_drives(dir.path(), "gear = [1, 1, 1, 1, 1, 1]"));
    assert!(err.contains("gear"), "an unknown key is named: {err}");
}
