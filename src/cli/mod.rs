//! Subcommands, one file each. Each handler does its I/O at the edge and calls the library.

pub mod args;
pub mod bench;
pub mod bench_arms;
pub mod bench_images;
pub mod bench_measure;
pub mod bench_memory;
pub mod check;
pub mod corners;
pub mod equilibria;
pub mod golden;
pub mod kinematic;
pub mod merge;
pub mod plot;
pub mod progress;
pub mod report;
pub mod robot;
pub mod run;
pub mod scenarios;
pub mod sweep;

use clap::{Parser, Subcommand};

/// vs6d-sim: visual servoing of a torque-controlled Stäubli TX90 seen by an eye-to-hand
/// stereo rig. Reproduces the simulations of Cai et al., "Orthogonal Image Features for
/// Visual Servoing of a 6 DOF Manipulator with Uncalibrated Stereo Cameras".
///
/// Units are SI (m, rad, s, N·m) unless a name says otherwise; JSON goes to stdout,
/// diagnostics to stderr.
#[derive(Debug, Parser)]
#[command(name = "vs6d-sim", version, about, long_about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate the robot model and the physics plant at one state: forward kinematics,
    /// the marker Jacobian, the mass matrix, gravity and bias torques, and the joint
    /// acceleration from the model and from one rapier step.
    Robot(robot::RobotArgs),
    /// Validate a scenario and solve its Table I pixels into marker poses and joint
    /// configurations, without simulating.
    Check(check::CheckArgs),
    /// Run every law (and variant) of a scenario in parallel; write one MCAP recording per
    /// run and summary.json, and print a table of results and of the paper's claims.
    Run(run::RunArgs),
    /// Draw the paper figure of a scenario (Fig. 3–6, 8 or 9) as one PNG per panel.
    Plot(plot::PlotArgs),
    /// Compare every run of every scenario with its golden trajectory (tests/golden) over
    /// the whole run, or rewrite the changed ones with --bless.
    Golden(golden::GoldenArgs),
    /// Find the equilibria of a law's kinematic flow around a scenario's goal (attractive,
    /// saddle), with their residual, offset, visibility and reachability; optionally write
    /// a scenario starting near each attractive one.
    #[command(long_about = equilibria::LONG_ABOUT)]
    Equilibria(equilibria::EquilibriaArgs),
    /// Run one shard of a sweep file (many start/goal pairs × laws × camera errors) into
    /// DIR/shard-K-of-N.csv; resumable.
    Sweep(sweep::SweepArgs),
    /// Merge a sweep's shards into sweep.csv, sweep_summary.json (success rates with Wilson
    /// intervals) and figures.
    Merge(merge::MergeArgs),
    /// Write one page (HTML or Markdown) of a results directory: every scenario's claims,
    /// runs and figure panels, the sweeps, and what produced them.
    Report(report::ReportArgs),
    /// List the scenario files of a directory (default scenarios/), shared include files
    /// left out.
    Scenarios(scenarios::ScenariosArgs),
    /// Measure the cost of the pieces of the simulation (µs per call) and print it.
    Bench(bench::BenchArgs),
    /// Measure images mode's tag detector against the true projection over distances and
    /// slants, fit a noise model to its corner errors and compare it with the points
    /// mode's σ; write corner_error.png, corner_error.csv and corner_noise.json.
    Corners(corners::CornersArgs),
    /// One Test 1 run recorded to MCAP in memory; print its logged bytes and the peak RSS
    /// (run by `bench` as a child process).
    #[command(hide = true)]
    BenchMemory(bench_memory::BenchMemoryArgs),
}

/// Dispatch a parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Robot(a) => robot::run(&a),
        Command::Bench(a) => bench::run(&a),
        Command::BenchMemory(a) => bench_memory::run(&a),
        Command::Check(a) => check::run(&a),
        Command::Run(a) => run::run(&a),
        Command::Plot(a) => plot::run(&a),
        Command::Golden(a) => golden::run(&a),
        Command::Scenarios(a) => scenarios::run(&a),
        Command::Equilibria(a) => equilibria::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Merge(a) => merge::run(&a),
        Command::Report(a) => report::run(&a),
        Command::Corners(a) => corners::run(&a),
    }
}
