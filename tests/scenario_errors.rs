//! Every malformed scenario is one error line naming the file, the line, the field and why:
//! the file's shape (fields, types, Table I quadrilaterals, the include). The value ranges
//! (periods, durations, gains, law lists, setpoint times) are in `edge_numbers.rs`.

use std::path::PathBuf;

use vs6d_sim::scenario::load;

const RIG: &str = r#"
[robot]
urdf = "URDF"

[marker]
side_m = 0.1

[rig.left]
fx_px = 800.0
fy_px = 800.0
cx_px = 320.0
cy_px = 240.0
position_m = [1.5, -1.0, 0.5]
look_at_m = [0.5, 0.0, 0.6]

[rig.right]
fx_px = 800.0
fy_px = 800.0
cx_px = 320.0
cy_px = 240.0
position_m = [1.6, -0.85, 0.5]
look_at_m = [0.5, 0.0, 0.6]
"#;

const SCENARIO: &str = r#"include = "common.toml"
duration_s = 10.0
laws = ["6dvs", "ibvs"]

[table_px]
initial = [[207, 254], [194, 212], [213, 200], [225, 238]]
desired = [[422, 379], [406, 307], [471, 290], [486, 360]]

[timing]
camera_dt_s = 0.03
"#;

struct Fixture {
    _dir: tempfile::TempDir,
    scenario: PathBuf,
}

fn fixture(scenario: &str) -> Fixture {
    let dir = tempfile::tempdir().expect("temp dir");
    let urdf = std::fs::canonicalize("urdf/tx90.urdf").expect("URDF");
    std::fs::write(dir.path().join("common.toml"), RIG.replace("URDF", &urdf.display().to_string())).unwrap();
    let path = dir.path().join("case.toml");
    std::fs::write(&path, scenario).unwrap();
    Fixture { _dir: dir, scenario: path }
}

fn error_of(scenario: &str) -> String {
    let f = fixture(scenario);
    let msg = load(&f.scenario).expect_err("the scenario must be rejected").to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    msg
}

fn assert_names(msg: &str, file: &str, line: usize, field: &str, why: &str) {
    assert!(msg.contains(&format!("{file}:{line}:")), "{msg}");
    assert!(msg.contains(field), "field {field} in: {msg}");
    assert!(msg.to_lowercase().contains(&why.to_lowercase()), "reason {why:?} in: {msg}");
}

#[test]
fn the_fixture_itself_is_valid() {
    let f = fixture(SCENARIO);
    let s = load(&f.scenario).expect("valid");
    assert_eq!(s.spec.laws, vec!["6dvs", "ibvs"]);
    assert_eq!(s.spec.name, "case");
    assert_eq!(s.spec.timing.estimate_dt_s, 0.004);
}

#[test]
fn unknown_field() {
    let msg = error_of(&SCENARIO.replace("camera_dt_s = 0.03", "camera_dt_s = 0.03\ncamera_rate = 5"));
    assert_names(&msg, "case.toml", 11, "timing.camera_rate", "unknown field");
}

#[test]
fn wrong_type() {
    let msg = error_of(&SCENARIO.replace("duration_s = 10.0", "duration_s = \"long\""));
    assert_names(&msg, "case.toml", 2, "duration_s", "invalid type");
}

#[test]
fn fewer_than_four_points() {
    let msg =
        error_of(&SCENARIO.replace(
            "[[207, 254], [194, 212], [213, 200], [225, 238]]",
            "[[207, 254], [194, 212], [213, 200]]",
        ));
    assert_names(&msg, "case.toml", 6, "table_px.initial", "length");
}

#[test]
fn pixel_outside_the_image() {
    let msg = error_of(&SCENARIO.replace("[486, 360]", "[686, 360]"));
    assert_names(&msg, "case.toml", 7, "table_px.desired", "outside");
}

#[test]
fn self_intersecting_quadrilateral() {
    let msg = error_of(&SCENARIO.replace(
        "[[422, 379], [406, 307], [471, 290], [486, 360]]",
        "[[422, 379], [471, 290], [406, 307], [486, 360]]",
    ));
    assert_names(&msg, "case.toml", 7, "table_px.desired", "intersects itself");
}

#[test]
fn mirrored_quadrilateral_shows_the_back() {
    let msg = error_of(&SCENARIO.replace(
        "[[422, 379], [406, 307], [471, 290], [486, 360]]",
        "[[486, 360], [471, 290], [406, 307], [422, 379]]",
    ));
    assert_names(&msg, "case.toml", 7, "table_px.desired", "back");
}

#[test]
fn errors_in_the_include_name_the_include() {
    let f = fixture(SCENARIO);
    let common = f.scenario.with_file_name("common.toml");
    let text = std::fs::read_to_string(&common).unwrap().replacen("fx_px = 800.0", "fx_px = -800.0", 1);
    std::fs::write(&common, text).unwrap();
    let msg = load(&f.scenario).unwrap_err().to_string();
    assert_names(&msg, "common.toml", 9, "rig.left.fx_px", "positive");
}

#[test]
fn missing_table_is_named() {
    let msg = error_of(&SCENARIO.replace("include = \"common.toml\"\n", ""));
    assert!(msg.contains("case.toml") && msg.contains("robot") && msg.contains("missing"), "{msg}");
}

#[test]
fn desired_pose_choice_is_a_known_word() {
    let msg = error_of(&SCENARIO.replace(
        "desired = [[422, 379], [406, 307], [471, 290], [486, 360]]",
        "desired = [[422, 379], [406, 307], [471, 290], [486, 360]]\ndesired_pose = \"second\"",
    ));
    assert_names(&msg, "case.toml", 8, "table_px.desired_pose", "unknown variant");
}

#[test]
fn fault_settings_out_of_range_name_the_field() {
    let msg = error_of(&format!("{SCENARIO}\n[faults]\nframe_drop_probability = 1.5\n"));
    assert_names(&msg, "case.toml", 13, "faults.frame_drop_probability", "[0, 1]");
    let msg = error_of(&format!("{SCENARIO}\n[faults]\nocclusions_s = [[3.0, 2.0]]\n"));
    assert_names(&msg, "case.toml", 13, "faults.occlusions_s[0]", "interval");
}

#[test]
fn unknown_claim_metric_is_named() {
    let claim =
        "\n[[claims]]\ntext = \"converges\"\nlaw = \"6dvs\"\nmetric = \"final_eror_px\"\nbelow = 0.5\n";
    let msg = error_of(&format!("{SCENARIO}{claim}"));
    assert_names(&msg, "case.toml", 15, "claims[0].metric", "unknown metric \"final_eror_px\"");
    assert!(msg.contains("final_error_px"), "the known metrics are listed: {msg}");
}

#[test]
fn a_factor_criterion_names_its_bad_law_or_factor() {
    let claim = |criterion: &str| {
        format!(
            "{SCENARIO}\n[[claims]]\ntext = \"robust\"\nlaw = \"6dvs\"\nvariant = \"consistent\"\n\
             metric = \"path_shift_mm\"\n{criterion}\n"
        )
    };
    let msg =
        error_of(&claim("below_factor_of = { law = \"ibvz\", variant = \"consistent\", factor = 1.5 }"));
    assert_names(&msg, "case.toml", 17, "claims[0].below_factor_of.law", "unknown law \"ibvz\"");
    let msg =
        error_of(&claim("below_factor_of = { law = \"ibvs\", variant = \"consistent\", factor = 0.0 }"));
    assert_names(&msg, "case.toml", 17, "claims[0].below_factor_of.factor", "positive");
    let msg = error_of(&claim("above_factor_of = { law = \"ibvs\", variant = \"nominal\", factor = -2.0 }"));
    assert_names(&msg, "case.toml", 17, "claims[0].above_factor_of.factor", "positive");
    let both = "below = 3.0\nbelow_factor_of = { law = \"ibvs\", variant = \"consistent\", factor = 1.5 }";
    let msg = error_of(&claim(both));
    assert_names(&msg, "case.toml", 12, "claims[0]", "exactly one of");
    assert!(msg.contains("below_factor_of"), "{msg}");
    let msg = error_of(&claim("below_factor_of = { law = \"ibvs\", factor = 1.5 }"));
    assert_names(&msg, "case.toml", 17, "claims", "missing field `variant`");
}

#[test]
fn recorded_images_need_images_mode() {
    let points = SCENARIO.replace("camera_dt_s = 0.03", "camera_dt_s = 0.03\n\n[record]\nimage_every = 5");
    assert_names(&error_of(&points), "case.toml", 13, "record.image_every", "applies to images mode");
    let images = points.replace("[record]", "[sensing]\nkind = \"images\"\n\n[record]");
    let f = fixture(&images);
    let s = load(&f.scenario).expect("images mode takes it");
    assert_eq!(s.spec.record.image_every, Some(5));
    let msg = error_of(&points.replace("image_every = 5", "image_every = -1"));
    assert_names(&msg, "case.toml", 13, "record.image_every", "invalid value");
}
