//! `vs6d-sim bench`: what each piece of the simulation costs, measured here and now
//! ([`measure`](super::bench_measure::measure)), printed as text or JSON.

use std::path::PathBuf;

use clap::Args;
use vs6d_sim::physics::PlantConfig;

use super::bench_measure::{measure, BenchReport, BenchSettings, MemoryFigures};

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

/// Run the subcommand.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let r = measure(&BenchSettings {
        urdf: args.urdf.clone(),
        repeats: args.repeats,
        batch_repeats: args.batch_repeats,
        quick: args.quick,
    })?;
    if args.json {
        // Through a JSON value, whose keys are sorted: the order the output has always had.
        println!("{}", serde_json::to_string_pretty(&serde_json::to_value(&r)?)?);
    } else {
        print_text(&r);
    }
    Ok(())
}

/// The text form of the report.
fn print_text(r: &BenchReport) {
    println!("median of {} repeats, {} cores", r.repeats, r.cores);
    let default_iterations = PlantConfig::default().solver_iterations;
    println!("physics step ({default_iterations} iteration, default)   {:9.2} µs", r.physics_step_us);
    println!(
        "physics step, rapier pipeline route  {:9.2} µs (default route: {:.2}× of it)",
        r.physics_step_us_pipeline, r.physics_step_ratio_to_pipeline
    );
    println!("physics step, explicit Coriolis      {:9.2} µs", r.physics_step_us_explicit);
    println!("physics step, implicit Coriolis      {:9.2} µs (direct route)", r.physics_step_us_implicit);
    println!("physics step (4, rapier's default)    {:9.2} µs", r.physics_step_us_4_iterations);
    println!("RNEA inverse dynamics                {:9.2} µs", r.rnea_us);
    println!("mass matrix M(q)                     {:9.2} µs", r.mass_matrix_us);
    println!("regressor Y (6×66)                   {:9.2} µs", r.regressor_us);
    println!("Y·θ and Yᵀ·s without Y (O(n))        {:9.2} µs", r.regressor_products_us);
    println!("torque-control step                  {:9.2} µs", r.control_step_us);
    println!("camera frame (2×4 px, stereo pose)   {:9.2} µs", r.camera_frame_us);
    for (law, us) in &r.law_update_us {
        println!("law update {law:<8}                  {us:9.2} µs");
    }
    for (law, rt) in &r.realtime_factor {
        println!(
            "real-time factor {law:<8} (Test 1)    {rt:9.1} × (simulated s per wall s, 1 thread; a 60 s run ≈ {:.2} s)",
            60.0 / rt
        );
    }
    for (law, us) in &r.loop_us_per_sim_ms {
        println!("whole loop {law:<8} (Test 1)          {us:9.2} µs per simulated ms");
    }
    print_memory(&r.memory);
    for (arm, a) in &r.arms {
        println!(
            "{arm:<6} ({} joints): physics step {:7.2} µs ({:.2} µs per simulated ms), RNEA {:5.2} µs, M(q) {:5.2} µs",
            a.dof, a.physics_step_us, a.physics_us_per_sim_ms, a.rnea_us, a.mass_matrix_us
        );
    }
    let images = &r.images;
    println!(
        "images mode ({}): render one camera's whole frame {:9.0} µs, detect the tag in it {:9.0} µs",
        images.scenario, images.render_us, images.detect_us
    );
    println!(
        "images mode, the tracked search's {} px window: render {:9.0} µs, detect {:9.0} µs",
        images.window_px, images.render_window_us, images.detect_window_us
    );
    if let Some(rt) = images.realtime_factor {
        println!("real-time factor, images mode, {} ({} s, 1 thread)  {rt:.2} ×", images.law, images.run_s);
    }
    if let Some(rec) = &images.recording {
        println!(
            "recording, images mode, {} ({} s): {:.1} MB with {} kept frames per camera, {:.1} MB without them",
            images.law,
            rec.run_s,
            rec.bytes as f64 / 1e6,
            rec.kept_frames,
            rec.bytes_without_images as f64 / 1e6
        );
    }
    if let (Some(j1), Some(j2)) = (r.sweep_runs_per_s_j1, r.sweep_runs_per_s_j2) {
        println!("sweep runs per second (smoke sweep, early stop)  {j1:.1} at -j 1, {j2:.1} at -j 2");
    }
    if let (Some(j1), Some(j2)) = (r.regions_runs_per_s_j1, r.regions_runs_per_s_j2) {
        println!("convergence_regions runs per second (first 100 samples × 4 laws)  {j1:.1} at -j 1, {j2:.1} at -j 2");
    }
    if let (Some(j1), Some(j2)) = (r.batch_wall_s_j1, r.batch_wall_s_j2) {
        println!(
            "paper batch (4 scenarios, {} runs, MCAP encoded in memory, median of {}) {j1:.2} s at -j 1, {j2:.2} s at -j 2 (speed-up {:.2}×; {:.2} s at -j 2 started in plan order)",
            r.batch_runs,
            r.batch_repeats.max(1),
            j1 / j2,
            r.batch_wall_s_j2_plan_order.unwrap_or(f64::NAN)
        );
    }
}

/// The text form of the memory figures.
fn print_memory(memory: &MemoryFigures) {
    let mib = |v: Option<f64>| v.map_or("unavailable".to_string(), |b| format!("{:.1} MiB", b / 1048576.0));
    let kib = |v: Option<f64>| v.map_or("unavailable".to_string(), |b| format!("{:.1} KiB", b / 1024.0));
    for run in &memory.runs {
        println!(
            "peak RSS, {} Test 1 run of {:>4} s        {:>12}  (trajectory {}, MCAP {})",
            memory.law,
            serde_json::json!(run.duration_s),
            mib(run.peak_rss_bytes.map(|b| b as f64)),
            kib(Some(run.trajectory_bytes as f64)),
            kib(Some(run.mcap_bytes as f64)),
        );
    }
    println!(
        "per simulated second: MCAP {}, trajectory {}, peak RSS growth {} (unlogged {})",
        kib(Some(memory.mcap_bytes_per_sim_s)),
        kib(Some(memory.trajectory_bytes_per_sim_s)),
        kib(memory.peak_rss_growth_bytes_per_sim_s),
        kib(memory.unlogged_growth_bytes_per_sim_s),
    );
}
