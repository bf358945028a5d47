//! `run` and `check` of a kinematic scenario (`[plant] kind = "kinematic"`): a free-flying
//! camera, no arm. Each law × variant runs in parallel; summary.json and one MCAP per run go
//! to the output directory.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use rayon::prelude::*;
use vs6d_sim::kinematic::{
    encode_kinematic, load_kinematic, recording_metadata, simulate_kinematic, KinematicRun,
    KinematicScenario, KinematicSummary,
};
use vs6d_sim::laws::registry::{self, LawSettings};
use vs6d_sim::plot::{draw_kinematic, kinematic_file_name, KinematicCurves};
use vs6d_sim::record::write_atomically;
use vs6d_sim::sim::run_stem;

use super::check::CheckArgs;
use super::run::{laws_override, prepare_output_dir, RunArgs};

fn load(path: &Path, text: &str) -> anyhow::Result<KinematicScenario> {
    Ok(load_kinematic(path, text)?)
}

/// `check` of a kinematic scenario.
pub fn check(args: &CheckArgs, text: &str) -> anyhow::Result<()> {
    let spec = load(&args.scenario, text)?;
    let runs: Vec<String> = spec.law_runs().iter().map(|(l, v, _)| run_stem(l, v)).collect();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&spec.check_report())?);
        return Ok(());
    }
    let mount = serde_json::to_value(spec.rig.mount)?;
    println!("scenario {} ({}): {}", spec.name, args.scenario.display(), spec.description);
    println!(
        "  plant: kinematic (free-flying body, no arm); {} rig, {}",
        spec.rig().kind(),
        mount.as_str().unwrap_or("")
    );
    println!(
        "  {} iterations of {} s, λ = {}; limits {} m/s, {} deg/s",
        spec.iterations(),
        spec.kinematic.period_s,
        spec.kinematic.lambda,
        spec.kinematic.max_speed_m_s,
        spec.kinematic.max_rate_deg_s
    );
    println!("  runs: {}", runs.join(", "));
    println!("  laws: {}", serde_json::to_string(&spec.law_settings)?);
    Ok(())
}

/// `run` of a kinematic scenario.
pub fn run(args: &RunArgs, text: &str) -> anyhow::Result<()> {
    let mut spec = load(&args.scenario, text)?;
    if let Some(laws) = args.laws.as_deref() {
        spec.laws = laws_override(laws)?;
    }
    if let Some(d) = args.duration {
        spec.duration_s = d;
    }
    // --laws and --duration are checked as the file's own values are.
    spec.check()
        .map_err(|(field, reason)| anyhow::anyhow!("{}: {field}: {reason}", args.scenario.display()))?;
    let stem = args.scenario.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("results").join(&stem));
    let (pool, jobs) = super::args::thread_pool(args.jobs)?;
    prepare_output_dir(&out)?;
    let plan = spec.law_runs();
    clear_outputs(&out, &spec, &plan)?;
    eprintln!(
        "{}: {} kinematic runs of {} iterations on {jobs} threads → {}",
        spec.name,
        plan.len(),
        spec.iterations(),
        out.display()
    );
    let started = Instant::now();
    let runs: Vec<KinematicRun> = pool.install(|| {
        plan.par_iter()
            .map(|(law, variant, settings)| {
                let law = registry::build_known(law, settings).expect("checked law");
                simulate_kinematic(&spec, law, variant)
            })
            .collect()
    });
    if !args.no_mcap {
        let meta = recording_metadata(&spec.name, text, &super::run::git_revision());
        for r in &runs {
            let path = out.join(format!("{}.mcap", run_stem(&r.law, &r.variant)));
            let bytes = encode_kinematic(r, meta.clone())?;
            write_atomically(&path, &bytes).with_context(|| format!("{}: cannot write", path.display()))?;
        }
    }
    let figures = draw_kinematic(&spec.name, &runs.iter().map(curves).collect::<Vec<_>>(), &out)?;
    let summary = KinematicSummary::of(&spec, &runs);
    let path = out.join("summary.json");
    write_atomically(&path, summary.to_json()?.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))?;
    println!(
        "{} — {} kinematic runs in {:.1} s wall",
        spec.name,
        runs.len(),
        started.elapsed().as_secs_f64()
    );
    print_runs(&summary);
    println!("summary: {}", path.display());
    for f in figures {
        println!("figure: {}", f.display());
    }
    Ok(())
}

/// Remove what this batch writes, left by an earlier one: an interrupted run must not leave
/// an older file looking like its result.
fn clear_outputs(
    out: &Path,
    spec: &KinematicScenario,
    plan: &[(String, String, LawSettings)],
) -> anyhow::Result<()> {
    for name in ["summary.json".to_string(), kinematic_file_name(&spec.name)]
        .into_iter()
        .chain(plan.iter().map(|(l, v, _)| format!("{}.mcap", run_stem(l, v))))
    {
        match std::fs::remove_file(out.join(&name)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                anyhow::bail!("{}: cannot remove the earlier output: {e}", out.join(name).display())
            }
            _ => {}
        }
    }
    Ok(())
}

/// One line per run: status, iterations, final error, convergence time, peak speeds.
fn print_runs(summary: &KinematicSummary) {
    println!(
        "  {:<16} {:<14} {:>6} {:>12} {:>10} {:>10} {:>9}",
        "run", "status", "iters", "final (px)", "t_conv (s)", "peak m/s", "peak °/s"
    );
    for r in &summary.runs {
        println!(
            "  {:<16} {:<14} {:>6} {:>12.3e} {:>10} {:>10.3} {:>9.2}",
            run_stem(&r.law, &r.variant),
            r.status,
            r.iterations,
            r.final_error_px,
            r.convergence_time_s.map_or("—".into(), |t| format!("{t:.2}")),
            r.peak_speed_m_s,
            r.peak_rate_deg_s
        );
        if let Some(why) = &r.reason {
            println!("    stopped: {why}");
        }
    }
}

/// A run's curves for the figure.
fn curves(run: &KinematicRun) -> KinematicCurves {
    let start = run.samples.first().map(|s| s.world_from_body.translation.vector);
    KinematicCurves {
        law: run.law.clone(),
        variant: run.variant.clone(),
        t: run.samples.iter().map(|s| s.t).collect(),
        error_px: run.samples.iter().map(|s| s.pixel_error_px).collect(),
        speed_m_s: run
            .samples
            .iter()
            .map(|s| s.camera_twist.fixed_rows::<3>(0).norm() * s.saturation)
            .collect(),
        excursion_m: run
            .samples
            .iter()
            .map(|s| start.map_or(0.0, |p| (s.world_from_body.translation.vector - p).norm()))
            .collect(),
    }
}
