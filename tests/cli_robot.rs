//! `vs6d-sim robot` at the process boundary: its JSON, its accelerations, its errors.

mod common;

use proptest::prelude::*;
use serde_json::Value;

use common::vs6d as run;

fn json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn translation(v: &Value, key: &str) -> [f64; 3] {
    let m = &v[key];
    [0, 1, 2].map(|r| m[r][3].as_f64().unwrap())
}

fn vector(v: &Value, key: &str) -> Vec<f64> {
    v[key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn flange_at_zero_and_at_q3_ninety() {
    let v = json(&["robot", "--q", "0,0,0,0,0,0", "--json"]);
    let t = translation(&v, "base_from_flange");
    assert!(
        (t[0] - 0.05).abs() < 1e-12 && (t[1] - 0.05).abs() < 1e-12 && (t[2] - 1.428).abs() < 1e-12,
        "{t:?}"
    );
    for r in 0..3 {
        for c in 0..3 {
            let expected = if r == c { 1.0 } else { 0.0 };
            assert!((v["base_from_flange"][r][c].as_f64().unwrap() - expected).abs() < 1e-12);
        }
    }
    let q3 = format!("0,0,{},0,0,0", std::f64::consts::FRAC_PI_2);
    let v = json(&["robot", "--q", &q3, "--json"]);
    let t = translation(&v, "base_from_flange");
    assert!(
        (t[0] - 0.575).abs() < 1e-12 && (t[1] - 0.05).abs() < 1e-12 && (t[2] - 0.903).abs() < 1e-12,
        "{t:?}"
    );
    for key in ["q", "base_from_marker", "jacobian_marker", "mass_matrix", "gravity_torque", "bias_torque"] {
        assert!(!v[key].is_null(), "missing {key}");
    }
    // The drives' armature (J_m·N², from the URDF's transmissions) is on M(q)'s diagonal:
    // the wrist's M66 is the rotor's 33e-6 · 76.686² = 0.194 kg·m² plus the light links.
    let armature = vector(&v, "armature");
    let expected =
        [200e-6 * 62.6111f64.powi(2), 200e-6 * 107.815f64.powi(2), 0.0, 0.0, 0.0, 33e-6 * 76.686f64.powi(2)];
    for i in [0, 1, 5] {
        assert!((armature[i] - expected[i]).abs() < 1e-9, "armature {armature:?}");
    }
    let m66 = v["mass_matrix"][5][5].as_f64().unwrap();
    assert!(m66 > armature[5] && m66 < armature[5] + 1e-3, "M66 = {m66}, armature {}", armature[5]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn physics_and_model_accelerations_agree(
        q in proptest::array::uniform6(-1.2f64..1.2),
        qd in proptest::array::uniform6(-0.5f64..0.5),
        tau in proptest::array::uniform6(-20.0f64..20.0),
    ) {
        let join = |v: &[f64; 6]| v.iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(",");
        let v = json(&["robot", "--q", &join(&q), "--qd", &join(&qd), "--tau", &join(&tau), "--json"]);
        let model = vector(&v, "qdd_model");
        let physics = vector(&v, "qdd_physics");
        let norm = |a: &[f64]| a.iter().map(|x| x * x).sum::<f64>().sqrt();
        let diff: Vec<f64> = model.iter().zip(&physics).map(|(a, b)| a - b).collect();
        prop_assert!(norm(&diff) < 0.01 * norm(&model), "model {:?} physics {:?}", model, physics);
    }
}

fn error_of(args: &[&str]) -> String {
    let out = run(args);
    assert!(!out.status.success(), "expected failure for {args:?}");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.stdout.is_empty(), "nothing on stdout on failure");
    err
}

#[test]
fn wrong_count_non_number_and_out_of_limits_name_the_flag() {
    let e = error_of(&["robot", "--q", "1,2,3"]);
    assert!(e.contains("--q") && e.contains("expected 6"), "{e}");
    let e = error_of(&["robot", "--qd", "0,0,x,0,0,0"]);
    assert!(e.contains("--qd") && e.contains("\"x\""), "{e}");
    let e = error_of(&["robot", "--q", "0,0,3.0,0,0,0"]);
    assert!(e.contains("--q") && e.contains("joint 3") && e.contains("3"), "{e}");
    let e = error_of(&["robot", "--tau", "0,0,nan,0,0,0"]);
    assert!(e.contains("--tau") && e.contains("not finite"), "{e}");
}

#[test]
fn missing_and_malformed_urdf_name_the_file_and_element() {
    let e = error_of(&["robot", "--urdf", "no/such.urdf"]);
    assert!(e.contains("no/such.urdf") && e.contains("cannot read"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.urdf");
    let text = std::fs::read_to_string("urdf/tx90.urdf")
        .unwrap()
        .replace("<joint name=\"joint_3\" type=\"revolute\">", "<joint name=\"joint_3\" type=\"prismatic\">");
    std::fs::write(&bad, text).unwrap();
    let e = error_of(&["robot", "--urdf", bad.to_str().unwrap()]);
    assert!(e.contains("bad.urdf") && e.contains("joint joint_3") && e.contains("Prismatic"), "{e}");
    std::fs::write(&bad, "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    let e = error_of(&["robot", "--urdf", bad.to_str().unwrap()]);
    assert!(e.contains("bad.urdf") && e.contains("<robot>"), "{e}");
}

#[test]
fn text_form_is_readable() {
    let out = run(&["robot", "--q", "0,0,1.5708,0,0,0"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("flange position (m)  0.5750 0.0500 0.9030"), "{text}");
    assert!(text.contains("q̈ physics"));
}

/// A 4×4 pose from the JSON's nested rows.
fn pose(v: &Value, key: &str) -> nalgebra::Matrix4<f64> {
    nalgebra::Matrix4::from_fn(|r, c| v[key][r][c].as_f64().unwrap())
}

fn matrix6(v: &Value, key: &str) -> nalgebra::Matrix6<f64> {
    nalgebra::Matrix6::from_fn(|r, c| v[key][r][c].as_f64().unwrap())
}

const STATE: [&str; 6] =
    ["--q", "0.3,-0.4,1.1,0.5,-0.7,0.9", "--qd", "0.2,-0.1,0.3,0.4,-0.5,0.6", "--tau", "5,-3,2,1,0.5,-0.2"];

#[test]
fn urdf_and_frame_print_that_frame_with_the_tx90s_numbers() {
    let legacy = json(&[&["robot"], &STATE[..], &["--json"]].concat());
    let named = json(
        &[&["robot", "--urdf", "urdf/tx90.urdf", "--frame", "marker"], &STATE[..], &["--json"]].concat(),
    );
    assert_eq!(named["frame"], "marker");
    assert_eq!(named["base_from_frame"], legacy["base_from_marker"]);
    assert_eq!(named["jacobian_frame"], legacy["jacobian_marker"]);
    for key in ["armature", "mass_matrix", "gravity_torque", "bias_torque", "qdd_model", "qdd_physics"] {
        assert_eq!(named[key], legacy[key], "{key}");
    }
    // Without --frame: the flange.
    let default = json(&[&["robot", "--urdf", "urdf/tx90.urdf"], &STATE[..], &["--json"]].concat());
    assert_eq!(default["frame"], "flange");
    assert_eq!(default["base_from_frame"], legacy["base_from_flange"]);
    // A moving link's own frame is one too: link_6 is where the flange sits.
    let link = json(&[&["robot", "--frame", "link_6"], &STATE[..], &["--json"]].concat());
    assert_eq!(link["base_from_frame"], legacy["base_from_flange"]);
    let e = error_of(&["robot", "--urdf", "urdf/tx90.urdf", "--frame", "tool0"]);
    assert!(
        e.contains("tx90.urdf") && e.contains("--frame tool0") && e.contains("link_6, flange, marker"),
        "{e}"
    );
}

#[test]
fn fixed_links_before_the_first_joint_and_side_branches_are_read() {
    // The TX90 mounted as a UR's URDF is: a `world` root, a fixed joint to base_link (here
    // moved and turned about z), a rigid side link on the base and a tool frame beside the
    // flange on link_6, with a gripper's prismatic finger on it (locked at 0).
    let (turn, shift) = (0.7f64, nalgebra::Vector3::new(0.3, -0.2, 0.1));
    let text = std::fs::read_to_string("urdf/tx90.urdf").unwrap().replace(
        "  <joint name=\"joint_1\" type=\"revolute\">",
        &format!(
            "  <link name=\"world\"/>\n  <link name=\"base\"/>\n  <link name=\"tool0\"/>\n\
             <joint name=\"world_joint\" type=\"fixed\"><origin xyz=\"{} {} {}\" rpy=\"0 0 {turn}\"/>\
             <parent link=\"world\"/><child link=\"base_link\"/></joint>\n\
             <joint name=\"base_fixed\" type=\"fixed\"><origin xyz=\"0 0 0\" rpy=\"0 0 3.14159\"/>\
             <parent link=\"base_link\"/><child link=\"base\"/></joint>\n\
             <joint name=\"tool0_fixed\" type=\"fixed\"><origin xyz=\"0 0.1 0.2\" rpy=\"-1.25 0 0\"/>\
             <parent link=\"link_6\"/><child link=\"tool0\"/></joint>\n\
             <link name=\"finger\"/><joint name=\"finger_joint\" type=\"prismatic\">\
             <origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/><axis xyz=\"0 1 0\"/>\
             <limit lower=\"0\" upper=\"0.04\" effort=\"20\" velocity=\"0.2\"/>\
             <parent link=\"tool0\"/><child link=\"finger\"/></joint>\n  <joint name=\"joint_1\" type=\"revolute\">",
            shift.x, shift.y, shift.z
        ),
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mounted.urdf");
    std::fs::write(&path, text).unwrap();
    let urdf = path.to_str().unwrap();
    let legacy = json(&[&["robot"], &STATE[..], &["--json"]].concat());
    let mounted = json(&[&["robot", "--urdf", urdf, "--frame", "marker"], &STATE[..], &["--json"]].concat());
    let world_from_base = nalgebra::Isometry3::new(shift, nalgebra::Vector3::z() * turn).to_homogeneous();
    let expected = world_from_base * pose(&legacy, "base_from_marker");
    assert!((pose(&mounted, "base_from_frame") - expected).abs().max() < 1e-12);
    // The Jacobian turns with the base; M and g do not (gravity is along the turn's axis).
    let r = world_from_base.fixed_view::<3, 3>(0, 0).into_owned();
    let mut rot = nalgebra::Matrix6::zeros();
    rot.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    rot.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    let jac = rot * matrix6(&legacy, "jacobian_marker");
    assert!((matrix6(&mounted, "jacobian_frame") - jac).abs().max() < 1e-12);
    assert!((matrix6(&mounted, "mass_matrix") - matrix6(&legacy, "mass_matrix")).abs().max() < 1e-10);
    for key in ["gravity_torque", "bias_torque", "qdd_model"] {
        let diff = vector(&mounted, key)
            .iter()
            .zip(vector(&legacy, key))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-9, "{key} differs by {diff}");
    }
    // The side frame: the flange (on link_6's origin) times its fixed joint.
    let tool = json(&[&["robot", "--urdf", urdf, "--frame", "tool0"], &STATE[..], &["--json"]].concat());
    let link6_from_tool =
        nalgebra::Isometry3::new(nalgebra::Vector3::new(0.0, 0.1, 0.2), nalgebra::Vector3::x() * -1.25)
            .to_homogeneous();
    let expected = world_from_base * pose(&legacy, "base_from_flange") * link6_from_tool;
    assert!((pose(&tool, "base_from_frame") - expected).abs().max() < 1e-12);
    let finger = json(&[&["robot", "--urdf", urdf, "--frame", "finger"], &STATE[..], &["--json"]].concat());
    let tool_from_finger = nalgebra::Translation3::new(0.0, 0.0, 0.05).to_homogeneous();
    assert!((pose(&finger, "base_from_frame") - expected * tool_from_finger).abs().max() < 1e-12);
}

#[test]
fn text_form_with_urdf_names_the_frame() {
    let out = run(&["robot", "--urdf", "urdf/tx90.urdf", "--frame", "marker", "--q", "0,0,1.5708,0,0,0"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("frame marker") && text.contains("marker Jacobian"), "{text}");
    assert!(text.contains("q̈ physics"));
}

#[test]
fn a_seven_joint_arm_prints_seven_joint_arrays_and_its_plant_agrees() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("srs7.urdf");
    std::fs::write(&urdf, common::srs7::urdf()).unwrap();
    let urdf = urdf.to_str().unwrap();
    let state = [
        "--q",
        "0.3,0.6,-0.4,1.2,0.5,-0.7,0.2",
        "--qd",
        "0.2,-0.1,0.3,0.4,-0.5,0.6,0.1",
        "--tau",
        "5,-3,2,1,0.5,-0.2,0.1",
    ];
    let v = json(&[&["robot", "--urdf", urdf, "--frame", "flange"], &state[..], &["--json"]].concat());
    for key in ["q", "qd", "tau", "armature", "gravity_torque", "bias_torque", "qdd_model", "qdd_physics"] {
        assert_eq!(vector(&v, key).len(), 7, "{key}");
    }
    assert_eq!(v["mass_matrix"].as_array().unwrap().len(), 7);
    assert!(v["mass_matrix"].as_array().unwrap().iter().all(|r| r.as_array().unwrap().len() == 7));
    assert!(v["jacobian_frame"].as_array().unwrap().iter().all(|r| r.as_array().unwrap().len() == 7));
    let (model, physics) = (vector(&v, "qdd_model"), vector(&v, "qdd_physics"));
    let norm = |a: &[f64]| a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let diff: Vec<f64> = model.iter().zip(&physics).map(|(a, b)| a - b).collect();
    assert!(norm(&diff) < 0.01 * norm(&model), "model {model:?} physics {physics:?}");
    // Default frame: the last moving link (no flange link of that name on a chain's link list
    // is needed), and zero defaults sized by the arm.
    let v = json(&["robot", "--urdf", urdf, "--json"]);
    assert_eq!(v["frame"], "flange");
    assert_eq!(vector(&v, "q"), vec![0.0; 7]);
    // Six values for seven joints name the flag and the count.
    let e = error_of(&["robot", "--urdf", urdf, "--q", "0,0,0,0,0,0"]);
    assert!(e.contains("--q") && e.contains("expected 7") && e.contains("srs7"), "{e}");
}

#[test]
fn a_scenario_refuses_a_seven_joint_arm_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("srs7.urdf");
    std::fs::write(&urdf, common::srs7::urdf()).unwrap();
    let text = std::fs::read_to_string("scenarios/test1_large_motion.toml").unwrap();
    let mut doc: toml_edit::DocumentMut = text.parse().unwrap();
    doc["robot"]["urdf"] = toml_edit::value(urdf.to_str().unwrap());
    std::fs::copy("scenarios/common.toml", dir.path().join("common.toml")).unwrap();
    let scenario = dir.path().join("seven.toml");
    std::fs::write(&scenario, doc.to_string()).unwrap();
    let e = error_of(&["check", scenario.to_str().unwrap()]);
    assert!(e.contains("robot.urdf") && e.contains("7 joints") && e.contains("six-joint"), "{e}");
}
