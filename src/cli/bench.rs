//! `vs6d-sim bench`: what each piece of the simulation costs, measured here and now.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use serde_json::json;
use vs6d_sim::physics::{Plant, PlantConfig};
use vs6d_sim::robot::dynamics::{inverse_dynamics, mass_matrix};
use vs6d_sim::robot::regressor::regressor;
use vs6d_sim::robot::{JointVector, RobotModel};

/// Arguments of `vs6d-sim bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The robot description.
    #[arg(long, default_value = "urdf/tx90.urdf")]
    pub urdf: PathBuf,
    /// Repeats per figure; the median is reported.
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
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
    let physics = |iterations: usize| -> anyhow::Result<f64> {
        let config = PlantConfig { solver_iterations: iterations, ..PlantConfig::default() };
        let mut plant = Plant::new(&model, &config)?;
        plant.set_state(&q, &JointVector::zeros())?;
        let tau = vs6d_sim::robot::dynamics::gravity_torque(&model, &q);
        Ok(median_us(args.repeats, 2_000, |_| {
            black_box(plant.step(&tau));
        }))
    };
    let physics_step_us = physics(PlantConfig::default().solver_iterations)?;
    let physics_step_us_1_iteration = physics(1)?;
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    if args.json {
        let out = json!({
            "physics_step_us": physics_step_us,
            "physics_step_us_1_iteration": physics_step_us_1_iteration,
            "rnea_us": rnea_us,
            "mass_matrix_us": mass_matrix_us,
            "regressor_us": regressor_us,
            "cores": cores,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("median of {} repeats, {cores} cores", args.repeats);
        println!("physics step (1 ms, default solver)  {physics_step_us:9.2} µs");
        println!("physics step (1 solver iteration)    {physics_step_us_1_iteration:9.2} µs");
        println!("RNEA inverse dynamics                {rnea_us:9.2} µs");
        println!("mass matrix M(q)                     {mass_matrix_us:9.2} µs");
        println!("regressor Y (6×60)                   {regressor_us:9.2} µs");
    }
    Ok(())
}
