//! `vs6d-sim robot`: the model and the plant at one state.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use serde_json::json;
use vs6d_sim::physics::{acceleration_under, PlantConfig, DEFAULT_DT_S};
use vs6d_sim::robot::{bias_torque, forward_dynamics, gravity_torque, mass_matrix};
use vs6d_sim::robot::{frame_jacobian, frame_pose, link_poses};
use vs6d_sim::robot::{JointMatrix, JointVector, RobotModel};

use super::args::{matrix6_rows, parse_joint_vector, pose_rows, vec6};

/// Arguments of `vs6d-sim robot`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  vs6d-sim robot --q 0,0,1.5708,0,0,0 --qd 0.1,0,0,0,0,0 --json\n  \
                      vs6d-sim robot --urdf target/robots/ur5_robot.urdf --frame tool0 --q 0,-1,1,0,0,0 --json")]
pub struct RobotArgs {
    /// Any six-joint arm's URDF (default: urdf/tx90.urdf, printed with its flange and marker).
    /// With --urdf or --frame the output names one frame: base_from_frame, jacobian_frame.
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// The frame printed with --urdf: a link on the chain (default: flange where the URDF has
    /// it, otherwise the chain's last moving link).
    #[arg(long)]
    pub frame: Option<String>,
    /// Joint angles q1,…,q6 in rad (within the joint limits).
    #[arg(long, value_parser = parse_joint_vector, allow_hyphen_values = true, default_value = "0,0,0,0,0,0")]
    pub q: JointVector,
    /// Joint velocities in rad/s.
    #[arg(long, value_parser = parse_joint_vector, allow_hyphen_values = true, default_value = "0,0,0,0,0,0")]
    pub qd: JointVector,
    /// Joint torques in N·m applied for the accelerations (default: zero, so the arm falls).
    #[arg(long, value_parser = parse_joint_vector, allow_hyphen_values = true, default_value = "0,0,0,0,0,0")]
    pub tau: JointVector,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The TX90 shipped with the project, read when --urdf is absent.
const DEFAULT_URDF: &str = "urdf/tx90.urdf";

/// Run the subcommand.
pub fn run(args: &RobotArgs) -> anyhow::Result<()> {
    let urdf = args.urdf.clone().unwrap_or_else(|| PathBuf::from(DEFAULT_URDF));
    let model = RobotModel::from_urdf_file(&urdf)?;
    model.check_limits(&args.q, "--q").map_err(anyhow::Error::from)?;
    if args.urdf.is_some() || args.frame.is_some() {
        return run_frame(args, &urdf, &model);
    }
    let flange =
        model.frame("flange").with_context(|| format!("{}: no link named flange", urdf.display()))?;
    let marker =
        model.frame("marker").with_context(|| format!("{}: no link named marker", urdf.display()))?;
    let poses = link_poses(&model, &args.q);
    let base_from_flange = frame_pose(&poses, flange);
    let base_from_marker = frame_pose(&poses, marker);
    let jac = frame_jacobian(&model, &poses, marker);
    let m = mass_matrix(&model, &args.q);
    let g = gravity_torque(&model, &args.q);
    let b = bias_torque(&model, &args.q, &args.qd);
    let qdd_model = forward_dynamics(&model, &args.q, &args.qd, &args.tau)?;
    let qdd_physics =
        acceleration_under(&model, &PlantConfig::default(), &args.q, &args.qd, &args.tau, DEFAULT_DT_S)?;
    if args.json {
        let out = json!({
            "q": vec6(&args.q),
            "base_from_flange": pose_rows(&base_from_flange),
            "base_from_marker": pose_rows(&base_from_marker),
            "jacobian_marker": matrix6_rows(&jac),
            "armature": vec6(&model.armature()),
            "mass_matrix": matrix6_rows(&m),
            "gravity_torque": vec6(&g),
            "bias_torque": vec6(&b),
            "qdd_model": vec6(&qdd_model),
            "qdd_physics": vec6(&qdd_physics),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    let row = |v: &JointVector| v.iter().map(|x| format!("{x:10.4}")).collect::<Vec<_>>().join(" ");
    let t = base_from_flange.translation.vector;
    let tm = base_from_marker.translation.vector;
    let (r, p, y) = base_from_marker.rotation.euler_angles();
    println!("robot {} ({})", model.name, urdf.display());
    println!("q (rad)              {}", row(&args.q));
    println!("q̇ (rad/s)            {}", row(&args.qd));
    println!("τ (N·m)              {}", row(&args.tau));
    println!("flange position (m)  {:.4} {:.4} {:.4}", t.x, t.y, t.z);
    println!("marker position (m)  {:.4} {:.4} {:.4}", tm.x, tm.y, tm.z);
    println!("marker rpy (deg)     {:.2} {:.2} {:.2}", r.to_degrees(), p.to_degrees(), y.to_degrees());
    println!("marker Jacobian [v; ω], base frame, columns = joints:");
    for i in 0..6 {
        println!("  {}", row(&jac.row(i).transpose()));
    }
    println!("armature (kg·m²)     {}", row(&model.armature()));
    println!("mass matrix M(q) (kg·m²), armature included:");
    for i in 0..6 {
        println!("  {}", row(&m.row(i).transpose()));
    }
    println!("gravity g(q) (N·m)   {}", row(&g));
    println!("bias C q̇ + g (N·m)   {}", row(&b));
    println!("q̈ model (rad/s²)     {}", row(&qdd_model));
    println!("q̈ physics (rad/s²)   {}", row(&qdd_physics));
    Ok(())
}

/// The model's and the plant's quantities at the state of `args`, shared by both outputs.
struct State {
    m: JointMatrix,
    g: JointVector,
    b: JointVector,
    qdd_model: JointVector,
    qdd_physics: JointVector,
}

fn state(model: &RobotModel, args: &RobotArgs) -> anyhow::Result<State> {
    Ok(State {
        m: mass_matrix(model, &args.q),
        g: gravity_torque(model, &args.q),
        b: bias_torque(model, &args.q, &args.qd),
        qdd_model: forward_dynamics(model, &args.q, &args.qd, &args.tau)?,
        qdd_physics: acceleration_under(
            model,
            &PlantConfig::default(),
            &args.q,
            &args.qd,
            &args.tau,
            DEFAULT_DT_S,
        )?,
    })
}

/// The output for one named frame of any arm (`--urdf`, `--frame`).
fn run_frame(args: &RobotArgs, urdf: &Path, model: &RobotModel) -> anyhow::Result<()> {
    let name = args.frame.clone().unwrap_or_else(|| model.default_frame_name());
    let frame = model.chain_frame(&name).with_context(|| {
        format!(
            "{}: --frame {name}: no link of that name on the chain (links: {})",
            urdf.display(),
            model.chain_links().join(", ")
        )
    })?;
    let poses = link_poses(model, &args.q);
    let base_from_frame = frame_pose(&poses, &frame);
    let jac = frame_jacobian(model, &poses, &frame);
    let s = state(model, args)?;
    if args.json {
        let out = json!({
            "robot": model.name,
            "urdf": urdf.display().to_string(),
            "frame": name,
            "joints": model.joints.iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
            "q": vec6(&args.q),
            "qd": vec6(&args.qd),
            "tau": vec6(&args.tau),
            "base_from_frame": pose_rows(&base_from_frame),
            "jacobian_frame": matrix6_rows(&jac),
            "armature": vec6(&model.armature()),
            "mass_matrix": matrix6_rows(&s.m),
            "gravity_torque": vec6(&s.g),
            "bias_torque": vec6(&s.b),
            "qdd_model": vec6(&s.qdd_model),
            "qdd_physics": vec6(&s.qdd_physics),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    let row = |v: &JointVector| v.iter().map(|x| format!("{x:10.4}")).collect::<Vec<_>>().join(" ");
    let t = base_from_frame.translation.vector;
    let (r, p, y) = base_from_frame.rotation.euler_angles();
    println!("robot {} ({}), frame {name}", model.name, urdf.display());
    println!("q (rad)              {}", row(&args.q));
    println!("q̇ (rad/s)            {}", row(&args.qd));
    println!("τ (N·m)              {}", row(&args.tau));
    println!("{name} position (m)  {:.4} {:.4} {:.4}", t.x, t.y, t.z);
    println!("{name} rpy (deg)     {:.2} {:.2} {:.2}", r.to_degrees(), p.to_degrees(), y.to_degrees());
    println!("{name} Jacobian [v; ω], base frame, columns = joints:");
    for i in 0..6 {
        println!("  {}", row(&jac.row(i).transpose()));
    }
    println!("armature (kg·m²)     {}", row(&model.armature()));
    println!("mass matrix M(q) (kg·m²), armature included:");
    for i in 0..6 {
        println!("  {}", row(&s.m.row(i).transpose()));
    }
    println!("gravity g(q) (N·m)   {}", row(&s.g));
    println!("bias C q̇ + g (N·m)   {}", row(&s.b));
    println!("q̈ model (rad/s²)     {}", row(&s.qdd_model));
    println!("q̈ physics (rad/s²)   {}", row(&s.qdd_physics));
    Ok(())
}
