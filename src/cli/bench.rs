//! `vs6d-sim bench`: what each piece of the simulation costs, measured here and now, and
//! whether memory grows with run length beyond what a run logs.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use serde_json::json;
use vs6d_sim::physics::{Plant, PlantConfig};
use vs6d_sim::robot::dynamics::{inverse_dynamics, mass_matrix};
use vs6d_sim::robot::regressor::{regressor, regressor_products, ParameterVector};
use vs6d_sim::robot::{JointVector, RobotModel};

use super::bench_memory::{measure_in_child, slope, MemoryReport};

/// Arguments of `vs6d-sim bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The robot description.
    #[arg(long, default_value = "urdf/tx90.urdf")]
    pub urdf: PathBuf,
    /// Repeats per figure; the median is reported.
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Repeats of each whole run and of the whole batch (seconds each); the median is reported.
    #[arg(long, default_value_t = 3)]
    pub batch_repeats: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Skip the whole-run and whole-batch timings (most of the two minutes) and measure memory
    /// on 2, 4 and 8 s runs instead of 10, 20 and 40 s (the start of a run logs more per
    /// second, so the per-second figures read ≈ 8 % higher).
    #[arg(long)]
    pub quick: bool,
}

const BATCH: [&str; 4] = [
    "scenarios/test1_large_motion.toml",
    "scenarios/test2_calibration_error.toml",
    "scenarios/test3_local_minima.toml",
    "scenarios/test4_decoupling.toml",
];

/// Every run of the four paper scenarios, with what its recording needs.
struct BatchRun {
    run: vs6d_sim::sim::RunSetup,
    scenario: std::sync::Arc<vs6d_sim::scenario::Scenario>,
}

fn batch_runs() -> anyhow::Result<Vec<BatchRun>> {
    let mut all = Vec::new();
    for path in BATCH {
        let scenario = vs6d_sim::scenario::load(std::path::Path::new(path))?;
        let solved = vs6d_sim::scenario::solve::solve(&scenario)?;
        let runs = vs6d_sim::sim::plan::plan(&scenario, &solved)?;
        let scenario = std::sync::Arc::new(scenario);
        all.extend(runs.into_iter().map(|run| BatchRun { run, scenario: scenario.clone() }));
    }
    Ok(all)
}

/// Median over `repeats` of the wall time of every run of the four paper scenarios on
/// `threads` threads, each simulated and encoded to MCAP in memory as `run` would write it.
fn batch_wall_s(all: &[BatchRun], urdf_text: &str, threads: usize, repeats: usize) -> anyhow::Result<f64> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    let mut walls = Vec::new();
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let bytes: Vec<usize> = pool.install(|| {
            all.par_iter()
                .map(|b| -> anyhow::Result<usize> {
                    let traj = vs6d_sim::sim::simulate(&b.run)?;
                    let input = vs6d_sim::record::RunRecordInput::for_run(
                        &traj,
                        &b.run,
                        &b.scenario,
                        urdf_text,
                        "bench",
                    );
                    Ok(vs6d_sim::record::encode_run(&input)?.len())
                })
                .collect::<anyhow::Result<Vec<_>>>()
        })?;
        black_box(bytes);
        walls.push(start.elapsed().as_secs_f64());
    }
    walls.sort_by(f64::total_cmp);
    Ok(walls[walls.len() / 2])
}

/// Simulated durations (s) of the memory runs, full and `--quick`.
const MEMORY_DURATIONS_S: [f64; 3] = [10.0, 20.0, 40.0];
const MEMORY_DURATIONS_QUICK_S: [f64; 3] = [2.0, 4.0, 8.0];
/// The law of the memory runs (on Test 1).
const MEMORY_LAW: &str = "6dvs";

/// Peak RSS and logged bytes of one run per duration, each in its own process, and how
/// each grows per simulated second.
fn memory(durations: &[f64]) -> anyhow::Result<serde_json::Value> {
    let runs: Vec<MemoryReport> = durations
        .iter()
        .map(|d| measure_in_child(std::path::Path::new(BATCH[0]), MEMORY_LAW, *d))
        .collect::<anyhow::Result<_>>()?;
    let per_s = |f: &dyn Fn(&MemoryReport) -> f64| {
        slope(&runs.iter().map(|r| (r.duration_s, f(r))).collect::<Vec<_>>())
    };
    let mcap = per_s(&|r| r.mcap_bytes as f64);
    let trajectory = per_s(&|r| r.trajectory_bytes as f64);
    let rss = runs
        .iter()
        .all(|r| r.peak_rss_bytes.is_some())
        .then(|| per_s(&|r| r.peak_rss_bytes.unwrap_or(0) as f64));
    Ok(json!({
        "scenario": BATCH[0],
        "law": MEMORY_LAW,
        "runs": runs,
        "mcap_bytes_per_sim_s": mcap,
        "trajectory_bytes_per_sim_s": trajectory,
        "logged_bytes_per_sim_s": mcap + trajectory,
        "peak_rss_growth_bytes_per_sim_s": rss,
        "unlogged_growth_bytes_per_sim_s": rss.map(|g| g - (mcap + trajectory)),
    }))
}

/// Median over `repeats` of the mean µs per call of `f` over `calls` calls.
fn median_us(repeats: usize, calls: usize, mut f: impl FnMut(usize)) -> f64 {
    let mut samples: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            for i in 0..calls {
                f(i);
            }
            start.elapsed().as_secs_f64() * 1e6 / calls as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// Run the subcommand.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let model = RobotModel::from_urdf_file(&args.urdf)?;
    let q = JointVector::new(0.3, -0.5, 1.2, 0.4, -0.7, 0.2);
    let qd = JointVector::new(0.2, -0.1, 0.3, 0.5, -0.2, 0.4);
    let qdd = JointVector::new(1.0, 0.5, -0.5, 2.0, 1.0, -1.0);
    let rnea_us = median_us(args.repeats, 20_000, |_| {
        black_box(inverse_dynamics(&model, black_box(&q), &qd, &qdd));
    });
    let mass_matrix_us = median_us(args.repeats, 5_000, |_| {
        black_box(mass_matrix(&model, black_box(&q)));
    });
    let regressor_us = median_us(args.repeats, 5_000, |_| {
        black_box(regressor(&model, black_box(&q), &qd, &qd, &qdd));
    });
    let theta = ParameterVector::from_iterator(model.parameters().iter().copied());
    let regressor_products_us = median_us(args.repeats, 20_000, |_| {
        black_box(regressor_products(&model, black_box(&q), &qd, &qd, &qdd, &theta, &qd));
    });
    let physics = |iterations: usize| -> anyhow::Result<f64> {
        let config = PlantConfig { solver_iterations: iterations, ..PlantConfig::default() };
        let mut plant = Plant::new(&model, &config, vs6d_sim::physics::DEFAULT_DT_S)?;
        plant.set_state(&q, &JointVector::zeros())?;
        let tau = vs6d_sim::robot::dynamics::gravity_torque(&model, &q);
        Ok(median_us(args.repeats, 2_000, |_| {
            black_box(plant.step(&tau));
        }))
    };
    let physics_step_us = physics(PlantConfig::default().solver_iterations)?;
    // One torque-control step: gains, regressor, feed-forward and adaptation.
    let spec = vs6d_sim::control::ControllerSpec::default();
    let mut controller = vs6d_sim::control::JointController::new(&spec, &model);
    let control_step_us = median_us(args.repeats, 5_000, |i| {
        if i % 4 == 0 {
            controller.update_gains(&model, &q);
        }
        black_box(controller.torque(&model, black_box(&q), &qd, &qd, &qdd, 0.001));
    });
    // One camera frame: project 4 corners in 2 cameras, triangulate, fit the pose.
    let scenario = vs6d_sim::scenario::load(std::path::Path::new(BATCH[0]))?;
    let solved = vs6d_sim::scenario::solve::solve(&scenario)?;
    let pose = solved.endpoint("initial").expect("initial").base_from_marker;
    let mut noise = vs6d_sim::vision::PixelNoise::new(0.3, false, 7);
    let camera_frame_us = median_us(args.repeats, 5_000, |_| {
        let obs = vs6d_sim::vision::observe(&solved.rig, &solved.marker, black_box(&pose), &mut noise);
        black_box(vs6d_sim::vision::marker_pose_from_stereo(&solved.rig, &solved.marker, &obs).ok());
    });
    // One law update: features, J_img, J_s and q̇_r, per law.
    let runs = vs6d_sim::sim::plan::plan(&scenario, &solved)?;
    let mut law_update_us = serde_json::Map::new();
    let mut realtime_factor = serde_json::Map::new();
    for run in &runs {
        let mut law = vs6d_sim::laws::registry::build(&run.law, &run.law_settings).expect("registered");
        let ctx = vs6d_sim::laws::LawContext { rig: &run.model_rig, marker: &run.marker };
        let goal = &run.goals[0];
        law.set_goal(
            &ctx,
            &vs6d_sim::vision::StereoObservation {
                left: goal.left_px.map(Some),
                right: goal.right_px.map(Some),
            },
        )?;
        let start_obs = vs6d_sim::vision::observe(
            &run.true_rig,
            &run.marker,
            &pose,
            &mut vs6d_sim::vision::PixelNoise::none(),
        );
        let frame = run.controller_model.frame("marker").expect("marker").clone();
        let xdot = nalgebra::DVector::from_element(law.dim(), 1.0);
        let us = median_us(args.repeats, 2_000, |_| {
            let ev = law.evaluate(&ctx, black_box(&start_obs)).expect("law evaluates at the start");
            let poses = vs6d_sim::robot::kinematics::link_poses(&run.controller_model, &run.q0);
            let j = vs6d_sim::robot::kinematics::frame_jacobian(&run.controller_model, &poses, &frame);
            let j_s = vs6d_sim::laws::joint_path::visual_jacobian(&ev.j_img, &j);
            black_box(
                vs6d_sim::laws::joint_path::joint_reference(
                    &j_s,
                    &xdot,
                    if law.dim() == 6 { 0.0 } else { 1e-3 },
                )
                .ok(),
            );
        });
        law_update_us.insert(run.law.clone(), us.into());
        if !args.quick {
            let mut walls = Vec::new();
            let mut simulated_s = run.duration_s;
            for _ in 0..args.batch_repeats.max(1) {
                let start = Instant::now();
                let traj = vs6d_sim::sim::simulate(run)?;
                walls.push(start.elapsed().as_secs_f64());
                // A run that ends early (diverged) simulated only up to its last sample.
                simulated_s = traj.samples.last().map_or(0.0, |s| s.t);
                black_box(traj);
            }
            walls.sort_by(f64::total_cmp);
            realtime_factor.insert(run.law.clone(), (simulated_s / walls[walls.len() / 2]).into());
        }
    }
    let (batch_j1, batch_j2, batch_runs_n) = if args.quick {
        (None, None, 0)
    } else {
        let all = batch_runs()?;
        let urdf_text = std::fs::read_to_string(&args.urdf)?;
        let j1 = batch_wall_s(&all, &urdf_text, 1, args.batch_repeats)?;
        let j2 = batch_wall_s(&all, &urdf_text, 2, args.batch_repeats)?;
        (Some(j1), Some(j2), all.len())
    };
    let physics_step_us_1_iteration =
        if PlantConfig::default().solver_iterations == 1 { physics_step_us } else { physics(1)? };
    let physics_step_us_4_iterations = physics(4)?;
    let memory = memory(if args.quick { &MEMORY_DURATIONS_QUICK_S } else { &MEMORY_DURATIONS_S })?;
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    if args.json {
        let out = json!({
            "physics_step_us": physics_step_us,
            "control_step_us": control_step_us,
            "camera_frame_us": camera_frame_us,
            "law_update_us": law_update_us,
            "realtime_factor": realtime_factor,
            "batch_wall_s_j1": batch_j1,
            "batch_wall_s_j2": batch_j2,
            "batch_runs": batch_runs_n,
            "batch_speedup": batch_j1.zip(batch_j2).map(|(a, b)| a / b),
            "batch_repeats": args.batch_repeats,
            "physics_step_us_1_iteration": physics_step_us_1_iteration,
            "physics_step_us_4_iterations": physics_step_us_4_iterations,
            "rnea_us": rnea_us,
            "mass_matrix_us": mass_matrix_us,
            "regressor_us": regressor_us,
            "regressor_products_us": regressor_products_us,
            "cores": cores,
            "memory": memory,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("median of {} repeats, {cores} cores", args.repeats);
        let default_iterations = PlantConfig::default().solver_iterations;
        println!("physics step ({default_iterations} iteration, default)   {physics_step_us:9.2} µs");
        println!("physics step (4, rapier's default)    {physics_step_us_4_iterations:9.2} µs");
        println!("RNEA inverse dynamics                {rnea_us:9.2} µs");
        println!("mass matrix M(q)                     {mass_matrix_us:9.2} µs");
        println!("regressor Y (6×60)                   {regressor_us:9.2} µs");
        println!("Y·θ and Yᵀ·s without Y (O(n))        {regressor_products_us:9.2} µs");
        println!("torque-control step                  {control_step_us:9.2} µs");
        println!("camera frame (2×4 px, stereo pose)   {camera_frame_us:9.2} µs");
        for (law, us) in &law_update_us {
            println!("law update {law:<8}                  {:9.2} µs", us.as_f64().unwrap_or(f64::NAN));
        }
        for (law, rt) in &realtime_factor {
            let rt = rt.as_f64().unwrap_or(f64::NAN);
            println!(
                "real-time factor {law:<8} (Test 1)    {rt:9.1} × (simulated s per wall s, 1 thread; a 60 s run ≈ {:.2} s)",
                60.0 / rt
            );
        }
        print_memory(&memory);
        if let (Some(j1), Some(j2)) = (batch_j1, batch_j2) {
            println!(
                "paper batch (4 scenarios, {batch_runs_n} runs, MCAP encoded in memory, median of {}) {j1:.2} s at -j 1, {j2:.2} s at -j 2 (speed-up {:.2}×)",
                args.batch_repeats.max(1),
                j1 / j2
            );
        }
    }
    Ok(())
}

/// The text form of [`memory`]'s figures.
fn print_memory(memory: &serde_json::Value) {
    let mib = |v: &serde_json::Value| {
        v.as_f64().map_or("unavailable".to_string(), |b| format!("{:.1} MiB", b / 1048576.0))
    };
    let kib = |v: &serde_json::Value| {
        v.as_f64().map_or("unavailable".to_string(), |b| format!("{:.1} KiB", b / 1024.0))
    };
    for r in memory["runs"].as_array().into_iter().flatten() {
        println!(
            "peak RSS, {} Test 1 run of {:>4} s        {:>12}  (trajectory {}, MCAP {})",
            memory["law"].as_str().unwrap_or(""),
            r["duration_s"],
            mib(&r["peak_rss_bytes"]),
            kib(&r["trajectory_bytes"]),
            kib(&r["mcap_bytes"]),
        );
    }
    println!(
        "per simulated second: MCAP {}, trajectory {}, peak RSS growth {} (unlogged {})",
        kib(&memory["mcap_bytes_per_sim_s"]),
        kib(&memory["trajectory_bytes_per_sim_s"]),
        kib(&memory["peak_rss_growth_bytes_per_sim_s"]),
        kib(&memory["unlogged_growth_bytes_per_sim_s"]),
    );
}
