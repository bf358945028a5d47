//! `vs6d-sim robot`: the model and the plant at one state.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use nalgebra::{Const, DimMin};
use serde_json::json;
use vs6d_sim::physics::{acceleration_under, PlantConfig, DEFAULT_DT_S};
use vs6d_sim::robot::{bias_torque, forward_dynamics, gravity_torque, mass_matrix};
use vs6d_sim::robot::{frame_jacobian, frame_pose, link_poses};
use vs6d_sim::robot::{JointMatrixN, JointVector, JointVectorN, RobotModel};

use super::args::{matrix6_rows, matrix_rows, parse_number_list, pose_rows, vec6, NumberList};

/// Arguments of `vs6d-sim robot`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  vs6d-sim robot --q 0,0,1.5708,0,0,0 --qd 0.1,0,0,0,0,0 --json\n  \
                      vs6d-sim robot --urdf target/robots/ur5_robot.urdf --frame tool0 --q 0,-1,1,0,0,0 --json\n  \
                      vs6d-sim robot --urdf target/robots/panda.urdf --q 0,-0.8,0,-2.4,0,1.6,0.8 --json")]
pub struct RobotArgs {
    /// Any six- or seven-joint arm's URDF (default: urdf/tx90.urdf, printed with its flange and
    /// marker).
    /// With --urdf or --frame the output names one frame: base_from_frame, jacobian_frame.
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// The frame printed with --urdf: a link on the chain (default: flange where the URDF has
    /// it, otherwise the chain's last moving link).
    #[arg(long)]
    pub frame: Option<String>,
    /// Joint angles q1,…,qn in rad, one per joint of the arm (within the joint limits;
    /// default: all zero).
    #[arg(long, value_parser = parse_number_list, allow_hyphen_values = true)]
    pub q: Option<NumberList>,
    /// Joint velocities in rad/s (default: all zero).
    #[arg(long, value_parser = parse_number_list, allow_hyphen_values = true)]
    pub qd: Option<NumberList>,
    /// Joint torques in N·m applied for the accelerations (default: zero, so the arm falls).
    #[arg(long, value_parser = parse_number_list, allow_hyphen_values = true)]
    pub tau: Option<NumberList>,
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
    match model.dof() {
        6 => run_arm::<6>(args, &urdf, &model),
        7 => run_arm::<7>(args, &urdf, &model),
        n => anyhow::bail!("{}: {n} joints; vs6d-sim robot reads arms of 6 or 7", urdf.display()),
    }
}

/// The state of `args` for an N-joint arm: q (checked against the limits), q̇ and τ.
struct Inputs<const N: usize> {
    q: JointVectorN<N>,
    qd: JointVectorN<N>,
    tau: JointVectorN<N>,
}

impl<const N: usize> Inputs<N> {
    fn read(args: &RobotArgs, model: &RobotModel) -> anyhow::Result<Self> {
        let one = |flag: &str, values: &Option<NumberList>| -> anyhow::Result<JointVectorN<N>> {
            match values {
                None => Ok(JointVectorN::<N>::zeros()),
                Some(NumberList(v)) if v.len() == N => Ok(JointVectorN::<N>::from_column_slice(v)),
                Some(NumberList(v)) => anyhow::bail!(
                    "{flag}: expected {N} comma-separated numbers, one per joint of {}, got {}",
                    model.name,
                    v.len()
                ),
            }
        };
        let inputs =
            Inputs { q: one("--q", &args.q)?, qd: one("--qd", &args.qd)?, tau: one("--tau", &args.tau)? };
        model.check_limits(&inputs.q, "--q").map_err(anyhow::Error::from)?;
        Ok(inputs)
    }
}

fn run_arm<const N: usize>(args: &RobotArgs, urdf: &Path, model: &RobotModel) -> anyhow::Result<()>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let inputs = Inputs::<N>::read(args, model)?;
    if args.urdf.is_some() || args.frame.is_some() || N != 6 {
        return run_frame(args, &inputs, urdf, model);
    }
    let six = |v: &JointVectorN<N>| JointVector::from_column_slice(v.as_slice());
    run_tx90(args, &Inputs { q: six(&inputs.q), qd: six(&inputs.qd), tau: six(&inputs.tau) }, urdf, model)
}

/// The TX90's output: its flange and its marker (no --urdf, no --frame).
fn run_tx90(args: &RobotArgs, inputs: &Inputs<6>, urdf: &Path, model: &RobotModel) -> anyhow::Result<()> {
    let (model, args_q, args_qd, args_tau) = (model, &inputs.q, &inputs.qd, &inputs.tau);
    let flange =
        model.frame("flange").with_context(|| format!("{}: no link named flange", urdf.display()))?;
    let marker =
        model.frame("marker").with_context(|| format!("{}: no link named marker", urdf.display()))?;
    let poses = link_poses(model, args_q);
    let base_from_flange = frame_pose(&poses, flange);
    let base_from_marker = frame_pose(&poses, marker);
    let jac = frame_jacobian(model, &poses, marker);
    let m = mass_matrix(model, args_q);
    let g = gravity_torque(model, args_q);
    let b = bias_torque(model, args_q, args_qd);
    let qdd_model = forward_dynamics(model, args_q, args_qd, args_tau)?;
    let qdd_physics =
        acceleration_under(model, &PlantConfig::default(), args_q, args_qd, args_tau, DEFAULT_DT_S)?;
    if args.json {
        let out = json!({
            "q": vec6(args_q),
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
    println!("q (rad)              {}", row(args_q));
    println!("q̇ (rad/s)            {}", row(args_qd));
    println!("τ (N·m)              {}", row(args_tau));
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
struct State<const N: usize> {
    m: JointMatrixN<N>,
    g: JointVectorN<N>,
    b: JointVectorN<N>,
    qdd_model: JointVectorN<N>,
    qdd_physics: JointVectorN<N>,
}

fn state<const N: usize>(model: &RobotModel, x: &Inputs<N>) -> anyhow::Result<State<N>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    Ok(State {
        m: mass_matrix(model, &x.q),
        g: gravity_torque(model, &x.q),
        b: bias_torque(model, &x.q, &x.qd),
        qdd_model: forward_dynamics(model, &x.q, &x.qd, &x.tau)?,
        qdd_physics: acceleration_under(model, &PlantConfig::default(), &x.q, &x.qd, &x.tau, DEFAULT_DT_S)?,
    })
}

/// The output for one named frame of any arm (`--urdf`, `--frame`).
fn run_frame<const N: usize>(
    args: &RobotArgs,
    x: &Inputs<N>,
    urdf: &Path,
    model: &RobotModel,
) -> anyhow::Result<()>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let name = args.frame.clone().unwrap_or_else(|| model.default_frame_name());
    let frame = model.chain_frame(&name).with_context(|| {
        format!(
            "{}: --frame {name}: no link of that name on the chain (links: {})",
            urdf.display(),
            model.chain_links().join(", ")
        )
    })?;
    let poses = link_poses(model, &x.q);
    let base_from_frame = frame_pose(&poses, &frame);
    let jac = frame_jacobian(model, &poses, &frame);
    let s = state(model, x)?;
    if args.json {
        let out = json!({
            "robot": model.name,
            "urdf": urdf.display().to_string(),
            "frame": name,
            "joints": model.joints.iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
            "q": x.q.as_slice(),
            "qd": x.qd.as_slice(),
            "tau": x.tau.as_slice(),
            "base_from_frame": pose_rows(&base_from_frame),
            "jacobian_frame": matrix_rows(&jac),
            "armature": model.per_joint::<N>(|j| j.armature).as_slice(),
            "mass_matrix": matrix_rows(&s.m),
            "gravity_torque": s.g.as_slice(),
            "bias_torque": s.b.as_slice(),
            "qdd_model": s.qdd_model.as_slice(),
            "qdd_physics": s.qdd_physics.as_slice(),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    let row = |v: &JointVectorN<N>| v.iter().map(|x| format!("{x:10.4}")).collect::<Vec<_>>().join(" ");
    let t = base_from_frame.translation.vector;
    let (r, p, y) = base_from_frame.rotation.euler_angles();
    println!("robot {} ({}), frame {name}", model.name, urdf.display());
    println!("q (rad)              {}", row(&x.q));
    println!("q̇ (rad/s)            {}", row(&x.qd));
    println!("τ (N·m)              {}", row(&x.tau));
    println!("{name} position (m)  {:.4} {:.4} {:.4}", t.x, t.y, t.z);
    println!("{name} rpy (deg)     {:.2} {:.2} {:.2}", r.to_degrees(), p.to_degrees(), y.to_degrees());
    println!("{name} Jacobian [v; ω], base frame, columns = joints:");
    for i in 0..6 {
        let r = jac.row(i).transpose();
        println!("  {}", r.iter().map(|x| format!("{x:10.4}")).collect::<Vec<_>>().join(" "));
    }
    println!("armature (kg·m²)     {}", row(&model.per_joint::<N>(|j| j.armature)));
    println!("mass matrix M(q) (kg·m²), armature included:");
    for i in 0..N {
        println!("  {}", row(&s.m.row(i).transpose()));
    }
    println!("gravity g(q) (N·m)   {}", row(&s.g));
    println!("bias C q̇ + g (N·m)   {}", row(&s.b));
    println!("q̈ model (rad/s²)     {}", row(&s.qdd_model));
    println!("q̈ physics (rad/s²)   {}", row(&s.qdd_physics));
    Ok(())
}
