//! What each piece of the simulation costs, measured here and now, and whether memory grows
//! with run length beyond what a run logs: [`measure`] returns a [`BenchReport`];
//! `cli/bench.rs` prints it.

use std::hint::black_box;
use std::time::Instant;

use std::collections::BTreeMap;

use serde::Serialize;
use vs6d_sim::physics::{Coriolis, LibraryStep, Plant, PlantConfig, PlantRoute};
use vs6d_sim::robot::{inverse_dynamics, mass_matrix};
use vs6d_sim::robot::{regressor, regressor_products, ParameterVector};
use vs6d_sim::robot::{JointVector, RobotModel};
use vs6d_sim::sim::{law_step, LawStepInput};

use super::bench_arms::ArmFigures;
use super::bench_images::ImagesFigures;
use super::bench_memory::{measure_in_child, slope, MemoryReport};

/// The batch: the four paper scenarios.
const BATCH: [&str; 4] = vs6d_sim::scenario::PAPER_SCENARIOS;

/// Every run of the four paper scenarios, with what its recording needs.
struct BatchRun {
    run: vs6d_sim::sim::RunSetup,
    scenario: std::sync::Arc<vs6d_sim::scenario::Scenario>,
}

fn batch_runs() -> anyhow::Result<Vec<BatchRun>> {
    let mut all = Vec::new();
    for path in BATCH {
        let scenario = vs6d_sim::scenario::load(std::path::Path::new(path))?;
        let solved = vs6d_sim::scenario::solve(&scenario)?;
        let runs = vs6d_sim::sim::plan(&scenario, &solved)?;
        let scenario = std::sync::Arc::new(scenario);
        all.extend(runs.into_iter().map(|run| BatchRun { run, scenario: scenario.clone() }));
    }
    Ok(all)
}

/// The sweep of the regions study; `bench` times its first [`REGIONS_SAMPLES`] samples.
const REGIONS_SWEEP: &str = "scenarios/sweeps/convergence_regions.toml";
const REGIONS_SAMPLES: usize = 100;

/// Runs per second of the first `max_samples` samples of a sweep on `threads` threads (rows
/// only, as a shard computes them).
fn sweep_rate(path: &str, max_samples: usize, threads: usize) -> anyhow::Result<f64> {
    let sweep = vs6d_sim::sweep::load_sweep(std::path::Path::new(path))?;
    let samples: Vec<usize> = (0..sweep.spec.samples.min(max_samples)).collect();
    let prepared = vs6d_sim::sweep::Prepared::new(sweep)?;
    let (pool, _) = super::args::thread_pool(Some(threads))?;
    let start = Instant::now();
    let rows = pool.install(|| prepared.run_samples(&samples, &|_| false, &|| {}))?.rows;
    Ok(rows.len() as f64 / start.elapsed().as_secs_f64())
}

/// Median over `repeats` of the wall time of every run of the four paper scenarios on
/// `threads` threads, each simulated and encoded to MCAP in memory as `run` would write it;
/// started longest first as `batch::run` starts a scenario's runs, or in plan order.
fn batch_wall_s(
    all: &[BatchRun],
    urdf_text: &str,
    threads: usize,
    repeats: usize,
    longest_first: bool,
) -> anyhow::Result<f64> {
    use rayon::prelude::*;
    let (pool, _) = super::args::thread_pool(Some(threads))?;
    let one = |_: usize, b: &BatchRun| -> anyhow::Result<usize> {
        let traj = vs6d_sim::sim::simulate(&b.run)?;
        let input = vs6d_sim::record::RunRecordInput::for_run(&traj, &b.run, &b.scenario, urdf_text, "bench");
        Ok(vs6d_sim::record::encode_run(&input)?.len())
    };
    let mut walls = Vec::new();
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let bytes: Vec<usize> = pool.install(|| {
            if longest_first {
                vs6d_sim::batch::longest_first(all, |b| b.run.duration_s, one)
            } else {
                all.par_iter().enumerate().map(|(i, b)| one(i, b)).collect::<anyhow::Result<Vec<_>>>()
            }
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
fn memory(durations: &[f64]) -> anyhow::Result<MemoryFigures> {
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
    Ok(MemoryFigures {
        scenario: BATCH[0],
        law: MEMORY_LAW,
        runs,
        mcap_bytes_per_sim_s: mcap,
        trajectory_bytes_per_sim_s: trajectory,
        logged_bytes_per_sim_s: mcap + trajectory,
        peak_rss_growth_bytes_per_sim_s: rss,
        unlogged_growth_bytes_per_sim_s: rss.map(|g| g - (mcap + trajectory)),
    })
}

/// Median over `repeats` of the mean µs per call of `f` over `calls` calls.
pub(super) fn median_us(repeats: usize, calls: usize, mut f: impl FnMut(usize)) -> f64 {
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

/// Every figure `vs6d-sim bench` reports (docs/performance.md keys; µs are medians of `repeats`).
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// One physics step at the default solver iterations, route and Coriolis term (µs).
    pub physics_step_us: f64,
    /// The same through rapier's whole pipeline (`PlantRoute::Pipeline`, the route before
    /// issue 22), measured in the same run (µs).
    pub physics_step_us_pipeline: f64,
    /// The same on the direct route with the explicit Coriolis term (µs; the default since
    /// issue 22).
    pub physics_step_us_explicit: f64,
    /// The same on the direct route with rapier's implicit Coriolis term (µs; bit-identical to
    /// the pipeline).
    pub physics_step_us_implicit: f64,
    /// `physics_step_us / physics_step_us_pipeline`.
    pub physics_step_ratio_to_pipeline: f64,
    /// The whole loop per simulated millisecond of one Test 1 run on one thread, by law (µs;
    /// empty with `--quick`).
    pub loop_us_per_sim_ms: BTreeMap<String, f64>,
    /// Runs per second of the first 100 samples of `convergence_regions` (× 4 laws, early
    /// stop, no recordings) on one thread; None with --quick.
    pub regions_runs_per_s_j1: Option<f64>,
    /// The same on two threads.
    pub regions_runs_per_s_j2: Option<f64>,
    /// One torque-control step: gains every 4th, regressor products, adaptation (µs).
    pub control_step_us: f64,
    /// One camera frame: project, triangulate, fit the pose (µs).
    pub camera_frame_us: f64,
    /// One law update (the loop's law step) by law (µs).
    pub law_update_us: BTreeMap<String, f64>,
    /// Simulated seconds per wall second of one Test 1 run on one thread, by law.
    pub realtime_factor: BTreeMap<String, f64>,
    /// The paper batch at -j 1 (s; None with `--quick`).
    pub batch_wall_s_j1: Option<f64>,
    /// Runs per second of the smoke sweep (scenarios/sweeps/smoke.toml, 8 samples × 4 laws,
    /// early stop, no recordings) on one thread; None with --quick.
    pub sweep_runs_per_s_j1: Option<f64>,
    /// The same on two threads.
    pub sweep_runs_per_s_j2: Option<f64>,
    /// The paper batch at -j 2 (s; None with `--quick`).
    pub batch_wall_s_j2: Option<f64>,
    /// The paper batch at -j 2 with its runs started in plan order (s; None with `--quick`):
    /// `batch_wall_s_j2` starts the longest first, as `batch::run` does.
    pub batch_wall_s_j2_plan_order: Option<f64>,
    /// Runs in the batch.
    pub batch_runs: usize,
    /// j1 / j2.
    pub batch_speedup: Option<f64>,
    /// Repeats of each whole run and of the batch.
    pub batch_repeats: usize,
    /// One physics step with 1 solver iteration (µs).
    pub physics_step_us_1_iteration: f64,
    /// One physics step with 4 solver iterations, rapier's default (µs).
    pub physics_step_us_4_iterations: f64,
    /// RNEA inverse dynamics (µs).
    pub rnea_us: f64,
    /// The mass matrix M(q) (µs).
    pub mass_matrix_us: f64,
    /// The full 6×66 regressor (µs).
    pub regressor_us: f64,
    /// Y·θ and Yᵀ·s without Y (µs).
    pub regressor_products_us: f64,
    /// Cores available.
    pub cores: usize,
    /// Peak memory against run length.
    pub memory: MemoryFigures,
    /// Images mode: render and detect per frame, and its real-time factor.
    pub images: ImagesFigures,
    /// The model's and the plant's costs per arm, side by side in this run: `tx90`, and `ur5`
    /// and `panda` where their URDFs are cached (`scripts/robots.sh`).
    pub arms: BTreeMap<String, ArmFigures>,
    /// Repeats per component figure (not in the JSON).
    #[serde(skip)]
    pub repeats: usize,
}

/// Peak memory and logged bytes against run length.
#[derive(Debug, Clone, Serialize)]
pub struct MemoryFigures {
    /// The scenario of the memory runs.
    pub scenario: &'static str,
    /// Its law.
    pub law: &'static str,
    /// One report per duration, each from its own process.
    pub runs: Vec<MemoryReport>,
    /// MCAP bytes per simulated second.
    pub mcap_bytes_per_sim_s: f64,
    /// Trajectory bytes per simulated second.
    pub trajectory_bytes_per_sim_s: f64,
    /// Both, per simulated second.
    pub logged_bytes_per_sim_s: f64,
    /// Peak RSS growth per simulated second (None where RSS is unavailable).
    pub peak_rss_growth_bytes_per_sim_s: Option<f64>,
    /// Growth not explained by what is logged.
    pub unlogged_growth_bytes_per_sim_s: Option<f64>,
}

/// What `measure` measures with: the robot, the repeats, and whether to skip the long figures.
#[derive(Debug, Clone)]
pub struct BenchSettings {
    /// The robot description.
    pub urdf: std::path::PathBuf,
    /// Repeats per component figure; the median is reported.
    pub repeats: usize,
    /// Repeats of each whole run and of the whole batch; the median is reported.
    pub batch_repeats: usize,
    /// Skip the whole-run, batch and sweep timings, and measure memory on short runs.
    pub quick: bool,
}

/// The state every component figure is measured at: q, q̇ and q̈ (also q̇_r and q̈_r).
struct BenchState {
    q: JointVector,
    qd: JointVector,
    qdd: JointVector,
}

const STATE: BenchState = BenchState {
    q: JointVector::new(0.3, -0.5, 1.2, 0.4, -0.7, 0.2),
    qd: JointVector::new(0.2, -0.1, 0.3, 0.5, -0.2, 0.4),
    qdd: JointVector::new(1.0, 0.5, -0.5, 2.0, 1.0, -1.0),
};

/// Measure every figure of the report (a minute or two; `quick` much less), in the order
/// the figures have always been measured in.
pub fn measure(settings: &BenchSettings) -> anyhow::Result<BenchReport> {
    let model = RobotModel::from_urdf_file(&settings.urdf)?;
    model.require_dof(vs6d_sim::robot::DOF, "bench --urdf")?;
    let dynamics = dynamics_figures(&model, settings.repeats);
    let physics = PhysicsBench { model: &model, repeats: settings.repeats };
    let steps = physics.routes()?;
    let control_step_us = control_step_us(&model, settings.repeats);
    let scenario = vs6d_sim::scenario::load(std::path::Path::new(BATCH[0]))?;
    let solved = vs6d_sim::scenario::solve(&scenario)?;
    let pose = solved.endpoint("initial").expect("initial").base_from_marker;
    let camera_frame_us = camera_frame_us(&solved, &pose, settings.repeats);
    let runs = vs6d_sim::sim::plan(&scenario, &solved)?;
    let (law_update_us, realtime_factor) = law_figures(&runs, &pose, settings)?;
    let throughput = if settings.quick { Throughput::default() } else { throughput(settings)? };
    let loop_us_per_sim_ms = realtime_factor.iter().map(|(law, rt)| (law.clone(), 1000.0 / rt)).collect();
    let physics_step_us_1_iteration = if PlantConfig::default().solver_iterations == 1 {
        steps.default_us
    } else {
        physics.default_route(1)?
    };
    let physics_step_us_4_iterations = physics.default_route(4)?;
    let images = super::bench_images::measure(settings.repeats, settings.batch_repeats, settings.quick)?;
    let memory = memory(if settings.quick { &MEMORY_DURATIONS_QUICK_S } else { &MEMORY_DURATIONS_S })?;
    let arms = super::bench_arms::measure(settings.repeats)?;
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let t = throughput;
    Ok(BenchReport {
        physics_step_us: steps.default_us,
        physics_step_us_pipeline: steps.pipeline_us,
        physics_step_us_explicit: steps.explicit_us,
        physics_step_us_implicit: steps.implicit_us,
        physics_step_ratio_to_pipeline: steps.default_us / steps.pipeline_us,
        loop_us_per_sim_ms,
        regions_runs_per_s_j1: t.regions_j1,
        regions_runs_per_s_j2: t.regions_j2,
        control_step_us,
        camera_frame_us,
        law_update_us,
        realtime_factor,
        batch_wall_s_j1: t.batch_j1,
        sweep_runs_per_s_j1: t.sweep_j1,
        sweep_runs_per_s_j2: t.sweep_j2,
        batch_wall_s_j2: t.batch_j2,
        batch_wall_s_j2_plan_order: t.batch_j2_plan_order,
        batch_runs: t.batch_runs,
        batch_speedup: t.batch_j1.zip(t.batch_j2).map(|(a, b)| a / b),
        batch_repeats: settings.batch_repeats,
        physics_step_us_1_iteration,
        physics_step_us_4_iterations,
        rnea_us: dynamics.rnea_us,
        mass_matrix_us: dynamics.mass_matrix_us,
        regressor_us: dynamics.regressor_us,
        regressor_products_us: dynamics.regressor_products_us,
        cores,
        memory,
        images,
        arms,
        repeats: settings.repeats,
    })
}

/// µs per call of the model's dynamics.
struct DynamicsFigures {
    rnea_us: f64,
    mass_matrix_us: f64,
    regressor_us: f64,
    regressor_products_us: f64,
}

fn dynamics_figures(model: &RobotModel, repeats: usize) -> DynamicsFigures {
    let BenchState { q, qd, qdd } = STATE;
    let rnea_us = median_us(repeats, 20_000, |_| {
        black_box(inverse_dynamics(model, black_box(&q), &qd, &qdd));
    });
    let mass_matrix_us = median_us(repeats, 5_000, |_| {
        black_box(mass_matrix(model, black_box(&q)));
    });
    let regressor_us = median_us(repeats, 5_000, |_| {
        black_box(regressor(model, black_box(&q), &qd, &qd, &qdd));
    });
    let theta = ParameterVector::from_iterator(model.parameters().iter().copied());
    let regressor_products_us = median_us(repeats, 20_000, |_| {
        black_box(regressor_products(model, black_box(&q), &qd, &qd, &qdd, &theta, &qd));
    });
    DynamicsFigures { rnea_us, mass_matrix_us, regressor_us, regressor_products_us }
}

/// One physics step of a plant holding the arm at the bench state under gravity torques.
struct PhysicsBench<'a> {
    model: &'a RobotModel,
    repeats: usize,
}

/// µs per physics step on each route, at the default solver iterations.
struct RouteFigures {
    default_us: f64,
    pipeline_us: f64,
    implicit_us: f64,
    explicit_us: f64,
}

impl PhysicsBench<'_> {
    /// µs per step with these settings.
    fn step_us(&self, iterations: usize, route: PlantRoute, coriolis: Coriolis) -> anyhow::Result<f64> {
        let config = PlantConfig { solver_iterations: iterations, route, coriolis, ..PlantConfig::default() };
        let mut plant = Plant::new(self.model, &config, vs6d_sim::physics::DEFAULT_DT_S)?;
        plant.set_state(&STATE.q, &JointVector::zeros())?;
        let tau = vs6d_sim::robot::gravity_torque(self.model, &STATE.q);
        Ok(median_us(self.repeats, 2_000, |_| {
            black_box(plant.library_step(&tau));
        }))
    }

    /// µs per step on the default route and Coriolis term.
    fn default_route(&self, iterations: usize) -> anyhow::Result<f64> {
        let defaults = PlantConfig::default();
        self.step_us(iterations, defaults.route, defaults.coriolis)
    }

    /// Every route at the default solver iterations.
    fn routes(&self) -> anyhow::Result<RouteFigures> {
        let iterations = PlantConfig::default().solver_iterations;
        // Every route in one run, alternating so that a change in machine load hits all alike.
        let (mut direct, mut pipeline, mut implicit) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..3 {
            direct.push(self.default_route(iterations)?);
            pipeline.push(self.step_us(iterations, PlantRoute::Pipeline, Coriolis::Implicit)?);
            implicit.push(self.step_us(iterations, PlantRoute::Direct, Coriolis::Implicit)?);
        }
        let median3 = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[1]
        };
        Ok(RouteFigures {
            default_us: median3(direct),
            pipeline_us: median3(pipeline),
            implicit_us: median3(implicit),
            explicit_us: self.step_us(iterations, PlantRoute::Direct, Coriolis::Explicit)?,
        })
    }
}

/// One torque-control step: gains (every 4th), regressor, feed-forward and adaptation (µs).
fn control_step_us(model: &RobotModel, repeats: usize) -> f64 {
    let BenchState { q, qd, qdd } = STATE;
    let spec = vs6d_sim::control::ControllerSpec::default();
    let mut controller = vs6d_sim::control::JointController::new(&spec, model);
    median_us(repeats, 5_000, |i| {
        if i % 4 == 0 {
            controller.update_gains(model, &q);
        }
        black_box(controller.torque(model, black_box(&q), &qd, &qd, &qdd, 0.001));
    })
}

/// One camera frame: project 4 corners in 2 cameras, triangulate, fit the pose (µs).
fn camera_frame_us(
    solved: &vs6d_sim::scenario::Solved,
    pose: &nalgebra::Isometry3<f64>,
    repeats: usize,
) -> f64 {
    let mut noise = vs6d_sim::vision::PixelNoise::new(0.3, false, 7);
    median_us(repeats, 5_000, |_| {
        let obs = vs6d_sim::vision::observe(&solved.rig, &solved.marker, black_box(pose), &mut noise);
        black_box(vs6d_sim::vision::marker_pose_from_stereo(&solved.rig, &solved.marker, &obs).ok());
    })
}

/// Per law: µs per law update, and (without `quick`) the real-time factor of its whole run.
fn law_figures(
    runs: &[vs6d_sim::sim::RunSetup],
    pose: &nalgebra::Isometry3<f64>,
    settings: &BenchSettings,
) -> anyhow::Result<(BTreeMap<String, f64>, BTreeMap<String, f64>)> {
    let mut law_update_us = BTreeMap::new();
    let mut realtime_factor = BTreeMap::new();
    for run in runs {
        law_update_us.insert(run.law.clone(), law_update(run, pose, settings.repeats)?);
        if !settings.quick {
            realtime_factor.insert(run.law.clone(), realtime(run, settings.batch_repeats)?);
        }
    }
    Ok((law_update_us, realtime_factor))
}

/// One law update of `run`'s law seeing the marker at `pose`: features, J_img, J_s and q̇_r
/// (µs).
fn law_update(
    run: &vs6d_sim::sim::RunSetup,
    pose: &nalgebra::Isometry3<f64>,
    repeats: usize,
) -> anyhow::Result<f64> {
    let mut law = vs6d_sim::laws::registry::build(&run.law, &run.law_settings).expect("registered");
    let ctx = vs6d_sim::laws::LawContext { rig: &run.model_rig, marker: &run.marker };
    let goal = &run.goals[0];
    law.set_goal(
        &ctx,
        &vs6d_sim::vision::StereoObservation { left: goal.left_px.map(Some), right: goal.right_px.map(Some) },
    )?;
    let start_obs = vs6d_sim::vision::observe(
        &run.true_rig,
        &run.marker,
        pose,
        &mut vs6d_sim::vision::PixelNoise::none(),
    );
    let frame = run.controller_model.frame("marker").expect("marker").clone();
    let units = law.units();
    let max_speeds = run.controller_model.max_speeds();
    let reference = vs6d_sim::control::SlidingReference::new(law.dim());
    let mut scratch = vs6d_sim::sim::LawScratch::new(law.dim());
    let dt = run.timing.estimate_dt_s;
    Ok(median_us(repeats, 2_000, |_| {
        let poses = vs6d_sim::robot::link_poses(&run.controller_model, &run.q0);
        let j = vs6d_sim::robot::frame_jacobian(&run.controller_model, &poses, &frame);
        let input = LawStepInput {
            robot_jacobian: &j,
            qd: &JointVector::zeros(),
            controller: &run.controller,
            max_speeds: &max_speeds,
            t: 0.0,
            dt,
            units: &units,
            goal_rate: None,
            qd_field: None,
        };
        black_box(law_step(law.as_ref(), &ctx, black_box(&start_obs), &reference, &input, &mut scratch).ok());
    }))
}

/// Simulated seconds per wall second of `run` on one thread, the median of `repeats`.
pub(super) fn realtime(run: &vs6d_sim::sim::RunSetup, repeats: usize) -> anyhow::Result<f64> {
    let mut walls = Vec::new();
    let mut simulated_s = run.duration_s;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let traj = vs6d_sim::sim::simulate(run)?;
        walls.push(start.elapsed().as_secs_f64());
        // A run that ends early (diverged) simulated only up to its last sample.
        simulated_s = traj.samples.last().map_or(0.0, |s| s.t);
        black_box(traj);
    }
    walls.sort_by(f64::total_cmp);
    Ok(simulated_s / walls[walls.len() / 2])
}

/// The paper batch's wall time and the sweeps' runs per second at -j 1 and -j 2 (none with
/// `quick`).
#[derive(Debug, Default)]
struct Throughput {
    batch_j1: Option<f64>,
    batch_j2: Option<f64>,
    batch_j2_plan_order: Option<f64>,
    batch_runs: usize,
    sweep_j1: Option<f64>,
    sweep_j2: Option<f64>,
    regions_j1: Option<f64>,
    regions_j2: Option<f64>,
}

fn throughput(settings: &BenchSettings) -> anyhow::Result<Throughput> {
    let all = batch_runs()?;
    let urdf_text = std::fs::read_to_string(&settings.urdf)?;
    let batch_j1 = batch_wall_s(&all, &urdf_text, 1, settings.batch_repeats, true)?;
    let batch_j2 = batch_wall_s(&all, &urdf_text, 2, settings.batch_repeats, true)?;
    let batch_j2_plan_order = batch_wall_s(&all, &urdf_text, 2, settings.batch_repeats, false)?;
    let smoke = |threads| sweep_rate("scenarios/sweeps/smoke.toml", usize::MAX, threads);
    let (sweep_j1, sweep_j2) = (smoke(1)?, smoke(2)?);
    let regions = |threads| sweep_rate(REGIONS_SWEEP, REGIONS_SAMPLES, threads);
    let (regions_j1, regions_j2) = (regions(1)?, regions(2)?);
    Ok(Throughput {
        batch_j1: Some(batch_j1),
        batch_j2: Some(batch_j2),
        batch_j2_plan_order: Some(batch_j2_plan_order),
        batch_runs: all.len(),
        sweep_j1: Some(sweep_j1),
        sweep_j2: Some(sweep_j2),
        regions_j1: Some(regions_j1),
        regions_j2: Some(regions_j2),
    })
}
