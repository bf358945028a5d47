//! The laws against ViSP (issue 32): tests/visp/oracle.cpp, built by scripts/visp/build.sh
//! against Debian's ViSP into `${CARGO_TARGET_DIR:-target}/visp/visp_oracle`, runs ViSP's own
//! tutorial-ibvs-4pts (current, desired and mean interaction) and its PBVS example
//! servoSimu3D_cdMc_CamVelocity; the same tasks run here as kinematic scenarios
//! (scenarios/visp_ibvs_4pts.toml, scenarios/visp_pbvs.toml) and must agree iteration by
//! iteration. Then the stereo laws' J_img against ViSP's vpFeaturePoint / vpFeatureThetaU
//! interaction matrices mapped by vpVelocityTwistMatrix, eye-to-hand and eye-in-hand.
//!
//! Without the oracle binary the tests skip with a message, except under CI (`CI` set),
//! where a missing oracle fails.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use nalgebra::{DMatrix, Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use vs6d_sim::kinematic::{load_kinematic, simulate_kinematic, KinematicRun};
use vs6d_sim::laws::registry::{self, LawSettings};
use vs6d_sim::laws::{camera_twist_map, Interaction, LawContext, PbvsError};
use vs6d_sim::vision::{cam_from_base_looking_at, observe, Camera, Marker, PixelNoise, StereoRig};

/// The oracle, or None (after saying why) when it was not built outside CI.
fn oracle() -> Option<PathBuf> {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    let bin = target.join("visp").join("visp_oracle");
    if bin.is_file() {
        return Some(bin);
    }
    let msg = format!(
        "{} is missing: run scripts/visp/install.sh && scripts/visp/build.sh (Debian's ViSP)",
        bin.display()
    );
    if std::env::var_os("CI").is_some() {
        panic!("{msg}");
    }
    eprintln!("skipped: {msg}");
    None
}

/// One row of the oracle's servo CSV.
struct Row {
    v: Vector6<f64>,
    pose: Isometry3<f64>,
    sat: f64,
}

fn run_oracle(bin: &Path, args: &[&str]) -> Vec<Row> {
    let out = Command::new(bin).args(args).output().expect("the oracle runs");
    assert!(out.status.success(), "visp_oracle {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some("k,vx,vy,vz,wx,wy,wz,e2,tx,ty,tz,tux,tuy,tuz,sat"));
    lines
        .enumerate()
        .map(|(k, l)| {
            let x: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
            assert_eq!(x.len(), 15, "row {l}");
            assert_eq!(x[0] as usize, k);
            let pose = Isometry3::from_parts(
                Translation3::new(x[8], x[9], x[10]),
                UnitQuaternion::from_scaled_axis(Vector3::new(x[11], x[12], x[13])),
            );
            Row { v: Vector6::from_column_slice(&x[1..7]), pose, sat: x[14] }
        })
        .collect()
}

/// The scenario's run of `law` (variant `variant`, "nominal" for the file's own settings).
fn kinematic_run(file: &str, law: &str, variant: &str) -> KinematicRun {
    let text = std::fs::read_to_string(file).unwrap();
    let spec = load_kinematic(Path::new(file), &text).unwrap();
    let (_, _, settings) = spec
        .law_runs()
        .into_iter()
        .find(|(l, v, _)| l == law && v == variant)
        .unwrap_or_else(|| panic!("{file} has no run {law} {variant:?}"));
    let run = simulate_kinematic(&spec, registry::build_known(law, &settings).unwrap(), variant);
    assert!(run.stop.is_none(), "{law} {variant}: {:?}", run.stop);
    run
}

/// Every iteration's twist, pose and saturation against ViSP's; the largest differences.
fn compare(run: &KinematicRun, rows: &[Row]) -> (f64, f64) {
    assert_eq!(run.samples.len(), rows.len(), "iterations");
    let (mut dv, mut dp) = (0.0f64, 0.0f64);
    for (k, (s, r)) in run.samples.iter().zip(rows).enumerate() {
        let v = (s.camera_twist - r.v).amax();
        let t = (s.camera_from_marker.translation.vector - r.pose.translation.vector).amax();
        let tu = (s.camera_from_marker.rotation.scaled_axis() - r.pose.rotation.scaled_axis()).amax();
        assert!(
            v <= 1e-9 && t <= 1e-9 && tu <= 1e-9,
            "iteration {k}: twist {v:e}, position {t:e}, θu {tu:e}"
        );
        assert!(
            (s.saturation - r.sat).abs() <= 1e-9,
            "iteration {k}: saturation {} vs {}",
            s.saturation,
            r.sat
        );
        (dv, dp) = (dv.max(v), dp.max(t.max(tu)));
    }
    (dv, dp)
}

/// The tutorial's 150 iterations leave ~16 px of error at f = 800 (λ = 0.5 over 6 s); the
/// scenario runs on until it converges, and ViSP is asked for as many iterations.
fn ibvs_against_visp(interaction: &str, variant: &str) {
    let Some(bin) = oracle() else { return };
    let run = kinematic_run("scenarios/visp_ibvs_4pts.toml", "ibvs", variant);
    let iters = run.samples.len().to_string();
    let rows = run_oracle(&bin, &["ibvs4pts", "--interaction", interaction, "--iters", &iters]);
    let (dv, dp) = compare(&run, &rows);
    println!("ibvs {interaction}: {iters} iterations, largest |Δv| {dv:e}, |Δpose| {dp:e}");
    // The tutorial's own 150 are the first rows; the run then converges.
    assert!(rows.len() > 150);
    assert_eq!(run.status(1.0), "converged", "final error {} px", run.samples.last().unwrap().pixel_error_px);
}

#[test]
fn ibvs_current_agrees_with_visp_tutorial_every_iteration() {
    ibvs_against_visp("current", "nominal");
}

#[test]
fn ibvs_desired_agrees_with_visp_tutorial_every_iteration() {
    ibvs_against_visp("desired", "desired");
}

#[test]
fn ibvs_mean_agrees_with_visp_tutorial_every_iteration() {
    ibvs_against_visp("mean", "mean");
}

#[test]
fn pbvs_agrees_with_visp_example_every_iteration() {
    let Some(bin) = oracle() else { return };
    let rows = run_oracle(&bin, &["pbvs"]);
    assert_eq!(rows.len(), 200);
    // ViSP's simulated camera saturates the first iterations: the scenario must too.
    assert!(rows.iter().filter(|r| r.sat < 1.0).count() >= 1);
    let run = kinematic_run("scenarios/visp_pbvs.toml", "pbvs", "nominal");
    assert_eq!(run.status(1.0), "converged", "final error {} px", run.samples.last().unwrap().pixel_error_px);
    let (dv, dp) = compare(&run, &rows);
    println!("pbvs: 200 iterations, largest |Δv| {dv:e}, |Δpose| {dp:e}");
}

/// The marker-frame default of L* is not ViSP's: it differs from the tutorial, measurably.
#[test]
fn ibvs_desired_held_in_the_marker_frame_is_not_visps() {
    let Some(bin) = oracle() else { return };
    let rows = run_oracle(&bin, &["ibvs4pts", "--interaction", "desired"]);
    let text = std::fs::read_to_string("scenarios/visp_ibvs_4pts.toml").unwrap();
    let spec = load_kinematic(Path::new("visp_ibvs_4pts.toml"), &text).unwrap();
    let settings = LawSettings { ibvs_interaction: Interaction::Desired, ..LawSettings::default() };
    let run = simulate_kinematic(&spec, registry::build_known("ibvs", &settings).unwrap(), "desired");
    let first = (run.samples[0].camera_twist - rows[0].v).amax();
    println!("ibvs desired, L* constant against the marker's twist: first twist differs by {first:e}");
    // The two differ by L*'s shift [I, [m − m*]×; 0, I], m − m* the start's offset.
    assert!(first > 1e-3, "the two definitions should differ ({first:e})");
}

// --- interaction matrices at random poses -------------------------------------------------

/// A small deterministic generator (xorshift), uniform in [−1, 1).
struct Draw(u64);
impl Draw {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vec3(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next()) * scale
    }
}

/// [t, θu] of an isometry as the oracle reads it (m, rad).
fn six(p: &Isometry3<f64>) -> String {
    let (t, tu) = (p.translation.vector, p.rotation.scaled_axis());
    format!("{:e} {:e} {:e} {:e} {:e} {:e}", t.x, t.y, t.z, tu.x, tu.y, tu.z)
}

/// The oracle's `interaction` answers to `lines`, one vector per line.
fn interaction(bin: &Path, lines: &[String]) -> Vec<Vec<f64>> {
    let mut child = Command::new(bin)
        .arg("interaction")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the oracle runs");
    // Written from a thread: the oracle answers as it reads, and a full stdout pipe would
    // otherwise block it while this side still writes.
    let mut stdin = child.stdin.take().unwrap();
    let text = lines.join("\n");
    let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    assert!(out.status.success(), "visp_oracle interaction: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let answers: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(answers.len(), lines.len());
    answers
}

/// A focal length whose division is exact, so J_img/f is ViSP's normalised interaction.
const F: f64 = 1024.0;

/// The two rigs: eye-to-hand (cameras in the base, marker near its origin) and eye-in-hand
/// (the law frame is the left camera's, the right camera 12 cm to its side).
fn rigs() -> [(StereoRig, &'static str); 2] {
    let eye = |y: f64| cam_from_base_looking_at(&Vector3::new(1.3, y, 0.5), &Vector3::zeros(), &Vector3::z());
    let to_hand = StereoRig::stereo(
        Camera::centred(F, 8192, 8192, &eye(0.25)),
        Camera::centred(F, 8192, 8192, &eye(-0.2)),
    );
    let right_from_left = Isometry3::from_parts(
        Translation3::new(-0.12, 0.01, 0.0),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.02, 0.1, -0.03)),
    );
    let in_hand = StereoRig::stereo(
        Camera::centred(F, 8192, 8192, &Isometry3::identity()),
        Camera::centred(F, 8192, 8192, &right_from_left),
    );
    [(to_hand, "eye_to_hand"), (in_hand, "eye_in_hand")]
}

/// A random marker pose in the rig's view: near the base origin (eye-to-hand, facing the
/// cameras) or ~0.8 m in front of the left camera (eye-in-hand).
fn random_pose(d: &mut Draw, mount: &str) -> Isometry3<f64> {
    let turn = UnitQuaternion::from_scaled_axis(d.vec3(0.6));
    match mount {
        "eye_to_hand" => {
            let facing =
                UnitQuaternion::from_scaled_axis(Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0));
            Isometry3::from_parts(Translation3::from(d.vec3(0.15)), turn * facing)
        }
        _ => Isometry3::from_parts(Translation3::from(d.vec3(0.15) + Vector3::new(0.0, 0.0, 0.8)), turn),
    }
}

/// cMf for each camera: F the marker centre m with the law frame's axes (eye-to-hand, where
/// the camera's twist relative to the marker is −V) or the left camera (eye-in-hand).
fn camera_from_f(camera: &Camera, m: &Vector3<f64>, mount: &str) -> Isometry3<f64> {
    let r = UnitQuaternion::from_matrix(&camera.rotation);
    let cam_from_law = Isometry3::from_parts(Translation3::from(camera.translation), r);
    match mount {
        "eye_to_hand" => cam_from_law * Translation3::from(*m),
        _ => cam_from_law,
    }
}

/// ViSP's rows mapped to the law's twist V: eye-to-hand they are already (SIGN −1 at m);
/// eye-in-hand ViSP's are against the left camera's twist v_c = B·V.
fn to_law_twist(visp: DMatrix<f64>, rig: &StereoRig, m: &Vector3<f64>, mount: &str) -> DMatrix<f64> {
    match mount {
        "eye_to_hand" => visp,
        _ => {
            let b: Matrix6<f64> = camera_twist_map(&rig.left, m);
            visp * DMatrix::from_column_slice(6, 6, b.as_slice())
        }
    }
}

const POSES: usize = 120;

#[test]
fn stereo_ibvs_jacobian_is_visps_point_interaction_stacked() {
    let Some(bin) = oracle() else { return };
    let marker = Marker::square(0.2);
    let mut d = Draw(0x9e37_79b9_7f4a_7c15);
    for (rig, mount) in rigs() {
        let ctx = LawContext { rig: &rig, marker: &marker };
        let mut law = registry::build_known("ibvs", &LawSettings::default()).unwrap();
        let goal = observe(&rig, &marker, &random_pose(&mut d, mount), &mut PixelNoise::none());
        law.set_goal(&ctx, &goal).unwrap();
        let sign = if mount == "eye_to_hand" { -1 } else { 1 };
        let (mut worst, mut largest) = (0.0f64, 0.0f64);
        let (mut lines, mut cases) = (Vec::new(), Vec::new());
        for _ in 0..POSES {
            let pose = random_pose(&mut d, mount);
            let eval = law.evaluate(&ctx, &observe(&rig, &marker, &pose, &mut PixelNoise::none())).unwrap();
            let corners = marker.corners_in_base(&pose);
            let m = corners.iter().sum::<Vector3<f64>>() / 4.0;
            for cam in [&rig.left, &rig.right] {
                for p in &corners {
                    let x = cam.to_camera(p);
                    let f = six(&camera_from_f(cam, &m, mount));
                    lines.push(format!("point {sign} 1 1 0 0 {f} {:e} {:e} {:e}", x.x, x.y, x.z));
                }
            }
            cases.push((eval.j_img / F, m));
        }
        // One oracle call for every pose: 8 answers (2 × 6 each) a pose.
        let answers = interaction(&bin, &lines);
        for ((ours, m), rows) in cases.iter().zip(answers.chunks(8)) {
            let visp = to_law_twist(DMatrix::from_row_slice(16, 6, &rows.concat()), &rig, m, mount);
            worst = worst.max((ours - &visp).amax());
            largest = largest.max(visp.amax());
        }
        println!("{mount}: stereo IBVS J_img/f vs ViSP at {POSES} poses: largest |Δ| {worst:e} (entries up to {largest:.3})");
        assert!(worst <= 1e-12, "{mount}: {worst:e}");
    }
}

#[test]
fn pbvs_theta_u_rows_are_visps_feature_theta_u() {
    let Some(bin) = oracle() else { return };
    let marker = Marker::square(0.2);
    let mut d = Draw(0x2545_f491_4f6c_dd1d);
    let settings = LawSettings { pbvs_error: PbvsError::Camera, ..LawSettings::default() };
    for (rig, mount) in rigs() {
        let ctx = LawContext { rig: &rig, marker: &marker };
        let mut law = registry::build_known("pbvs", &settings).unwrap();
        let goal_pose = random_pose(&mut d, mount);
        law.set_goal(&ctx, &observe(&rig, &marker, &goal_pose, &mut PixelNoise::none())).unwrap();
        let sign = if mount == "eye_to_hand" { -1 } else { 1 };
        let left = &rig.left;
        let in_left = |p: &Isometry3<f64>| camera_from_f(left, &Vector3::zeros(), "eye_in_hand") * p;
        let mut worst = 0.0f64;
        let (mut lines, mut cases) = (Vec::new(), Vec::new());
        for _ in 0..POSES {
            let pose = random_pose(&mut d, mount);
            let eval = law.evaluate(&ctx, &observe(&rig, &marker, &pose, &mut PixelNoise::none())).unwrap();
            let m = pose.translation.vector;
            // c*Mc = c*Mo · (cMo)⁻¹, both in the left camera.
            let cd_m_c = in_left(&goal_pose) * in_left(&pose).inverse();
            lines.push(format!(
                "thetau {sign} cdRc {} {}",
                six(&cd_m_c),
                six(&camera_from_f(left, &m, mount))
            ));
            cases.push((eval.j_img.rows(3, 3).into_owned(), m));
        }
        for ((ours, m), rows) in cases.iter().zip(interaction(&bin, &lines)) {
            let visp = to_law_twist(DMatrix::from_row_slice(3, 6, &rows), &rig, m, mount);
            worst = worst.max((ours - visp).amax());
        }
        println!("{mount}: PBVS θu rows vs ViSP's vpFeatureThetaU at {POSES} poses: largest |Δ| {worst:e}");
        assert!(worst <= 1e-12, "{mount}: {worst:e}");
    }
}
