//! `vs6d-sim run`: every law × variant of a scenario, in parallel, with a summary.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use std::sync::OnceLock;

use anyhow::{bail, Context};
use clap::Args;
use vs6d_sim::batch::{self, Batch, Observer, Summary};
use vs6d_sim::laws::registry;
use vs6d_sim::limits::MAX_DURATION_S;
use vs6d_sim::metric_names::unit_of;
use vs6d_sim::provenance::Provenance;
use vs6d_sim::record::{write_atomically, write_run, RunRecordInput};
use vs6d_sim::scenario::{law_list_problem, validate};
use vs6d_sim::scenario::{load, Scenario};
use vs6d_sim::sim::metrics::Metrics;
use vs6d_sim::sim::run_stem;
use vs6d_sim::sim::{RunSetup, Trajectory};

/// Arguments of `vs6d-sim run`.
#[derive(Debug, Args)]
#[command(
    after_help = "A run's status (summary.json `status`, thresholds in the scenario's [convergence]):\n  \
converged      the max pixel error over both images stays below tolerance_px (1) for settle_s (2 s)\n  \
local_minimum  the law has stopped commanding motion with error left: its command ratio\n                 \
ρ = ‖J_s J_s⁺ e‖/‖e‖ (the share of its error its own inverse would remove) stayed below\n                 \
local_minimum_command_ratio (0.1) over the last settle_s, and the pixel error's decay rate\n                 \
−d ln(err)/dt there (error_decay_per_s) is below local_minimum_decay_per_s (0.01/s)\n  \
not_converged  otherwise: time ran out (a still-decreasing error says so, with its decay rate), or\n                 \
the law reached the goal it sees (its own ‖e‖ below 1 % of its start, the pixel error no\n                 \
longer decaying) with true error left: a biased equilibrium (wrong camera, lens or features)\n  \
diverged       the run stopped early: joint limit, over speed, torque saturation, no usable law output\n\n\
Examples:\n  vs6d-sim run scenarios/test3_local_minima.toml\n  \
                        vs6d-sim run scenarios/test1_large_motion.toml --laws 6dvs,ibvs -j 2 --out /tmp/t1"
)]
pub struct RunArgs {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Output directory (default: results/<scenario file stem>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Laws to run, comma-separated (default: the scenario's list): 6dvs, ibvs, pbvs, 2.5dvs, g6dvs.
    #[arg(long, value_delimiter = ',')]
    pub laws: Option<Vec<String>>,
    /// Worker threads (default: all cores). Results are identical whatever the number.
    #[arg(short = 'j', long)]
    pub jobs: Option<usize>,
    /// Override the scenario's simulated time (s), e.g. for a quick look.
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// Do not write the per-run MCAP recordings (only summary.json); recordings already in the
    /// output directory are kept.
    #[arg(long)]
    pub no_mcap: bool,
}

/// The source revision for the recordings' metadata (one definition, in the library).
pub use vs6d_sim::provenance::git_revision;

/// Make sure `dir` is a writable directory before any simulation starts.
pub fn prepare_output_dir(dir: &Path) -> anyhow::Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!("{}: exists and is not a directory", dir.display());
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the output directory", dir.display()))?;
    // Leftovers of an interrupted earlier run: never valid, always safe to remove.
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            if e.path().extension().is_some_and(|x| x == "partial") {
                std::fs::remove_file(e.path()).ok();
            }
        }
    }
    let probe = dir.join(".vs6d-write-test");
    std::fs::write(&probe, b"")
        .with_context(|| format!("{}: the output directory is not writable", dir.display()))?;
    std::fs::remove_file(&probe).ok();
    Ok(())
}

/// Remove the summary and the recordings this batch will write (none with `no_mcap`), left by
/// an earlier batch in `dir`: an interrupted or failed run must not leave an older file in its
/// place that looks like its result. Other files are left alone.
pub fn clear_previous_outputs(dir: &Path, runs: &[RunSetup], no_mcap: bool) -> anyhow::Result<()> {
    let names = runs.iter().filter(|_| !no_mcap).map(|r| format!("{}.mcap", run_stem(&r.law, &r.variant)));
    for name in std::iter::once("summary.json".to_string()).chain(names) {
        let path = dir.join(name);
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => bail!("{}: cannot remove the earlier output: {e}", path.display()),
        }
    }
    Ok(())
}

fn fmt_opt(x: Option<f64>) -> String {
    x.map_or("—".into(), |v| format!("{v:.2}"))
}

/// The `--laws` list checked: no empty names, only known laws, none twice.
pub fn laws_override(laws: &[String]) -> anyhow::Result<Vec<String>> {
    let known = registry::known_list();
    if laws.iter().all(|l| l.trim().is_empty()) {
        bail!("--laws: the list is empty; name at least one of {known}");
    }
    if let Some(i) = laws.iter().position(|l| l.trim().is_empty()) {
        bail!("--laws: entry {} is empty; known: {known}", i + 1);
    }
    if let Some((_, why)) = law_list_problem(laws) {
        bail!("--laws: {why}");
    }
    Ok(laws.to_vec())
}

/// The `--duration` value checked: a positive finite time no longer than a run may last,
/// after the setpoint change (at `change_at_s`) if there is one.
pub fn duration_override(d: f64, change_at_s: Option<f64>) -> anyhow::Result<f64> {
    if !(d.is_finite() && d > 0.0) {
        bail!("--duration: must be a positive number of seconds, got {d}");
    }
    if d > MAX_DURATION_S {
        bail!("--duration: {d} s is longer than the {MAX_DURATION_S} s a run may last");
    }
    if let Some(at) = change_at_s.filter(|at| d <= *at) {
        bail!("--duration: {d} s ends before the setpoint change at {at} s");
    }
    Ok(d)
}

/// What the batch reports, shown as it comes: one progress bar per run on a terminal, one
/// line per finished run otherwise; and each run recorded to MCAP as soon as it is simulated.
struct Shell<'a> {
    scenario: &'a Scenario,
    out: &'a Path,
    /// None with `--no-mcap`.
    recording: Option<(String, String)>,
    bars: Option<indicatif::MultiProgress>,
    style: indicatif::ProgressStyle,
    started: Vec<OnceLock<(Instant, Option<indicatif::ProgressBar>)>>,
}

impl Observer for Shell<'_> {
    fn started(&self, index: usize, run: &RunSetup) {
        let bar = self.bars.as_ref().map(|bars| {
            let b = bars.add(indicatif::ProgressBar::new(run.duration_s.round() as u64));
            b.set_style(self.style.clone());
            b.set_prefix(run_stem(&run.law, &run.variant));
            b
        });
        self.started[index].set((Instant::now(), bar)).ok();
    }

    fn progress(&self, index: usize, t: f64) {
        if let Some((_, Some(b))) = self.started[index].get() {
            b.set_position(t as u64);
        }
    }

    fn simulated(&self, _index: usize, run: &RunSetup, traj: &Trajectory) -> vs6d_sim::Result<()> {
        if let Some((urdf_text, revision)) = &self.recording {
            let input = RunRecordInput::for_run(traj, run, self.scenario, urdf_text, revision);
            write_run(&self.out.join(format!("{}.mcap", run_stem(&run.law, &run.variant))), &input)?;
        }
        Ok(())
    }

    fn finished(&self, index: usize, run: &RunSetup, metrics: &Metrics) {
        let Some((t0, bar)) = self.started[index].get() else { return };
        let done = format!("{} ({:.1} s)", metrics.status.as_str(), t0.elapsed().as_secs_f64());
        match bar {
            Some(b) => b.finish_with_message(done),
            None => eprintln!("  {}: {done}", run_stem(&run.law, &run.variant)),
        }
    }
}

/// The scenario of `args`, with `--laws` and `--duration` checked (and the scenario checked
/// again against the new duration): the selected laws (None: the file's).
fn load_with_overrides(args: &RunArgs) -> anyhow::Result<(Scenario, Option<Vec<String>>)> {
    let mut scenario = load(&args.scenario)?;
    // The file's law list stays: its claims are about every law it names, run or not.
    let selected = args.laws.as_deref().map(laws_override).transpose()?;
    if let Some(d) = args.duration {
        scenario.spec.duration_s =
            duration_override(d, scenario.spec.setpoint_change.as_ref().map(|c| c.at_s))?;
        // The periods were checked against the file's duration; check them against this one.
        validate(&scenario).with_context(|| format!("--duration {d}"))?;
    }
    Ok((scenario, selected))
}

/// The observer of a batch of `runs` writing to `out`, recording MCAP unless `no_mcap`.
fn shell<'a>(
    scenario: &'a Scenario,
    out: &'a Path,
    runs: &[RunSetup],
    no_mcap: bool,
) -> anyhow::Result<Shell<'a>> {
    let recording = if no_mcap {
        None
    } else {
        let urdf_text = std::fs::read_to_string(&scenario.urdf_path)
            .with_context(|| format!("{}: cannot read the URDF", scenario.urdf_path.display()))?;
        Some((urdf_text, git_revision()))
    };
    let quiet = !std::io::stderr().is_terminal();
    Ok(Shell {
        scenario,
        out,
        recording,
        bars: (!quiet).then(indicatif::MultiProgress::new),
        style: indicatif::ProgressStyle::with_template(
            "  {prefix:<22} [{bar:30}] {pos:>4}/{len} s, ETA {eta}  {msg}",
        )
        .expect("valid template")
        .progress_chars("=> "),
        started: runs.iter().map(|_| OnceLock::new()).collect(),
    })
}

/// The text of `path` if it is a kinematic scenario (a file that cannot be read is left to
/// the arm scenario loader, whose error names it).
pub fn kinematic_text(path: &Path) -> Option<String> {
    std::fs::read_to_string(path).ok().filter(|t| vs6d_sim::scenario::is_kinematic(t))
}

/// Run the subcommand.
pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    if let Some(text) = kinematic_text(&args.scenario) {
        return super::kinematic::run(args, &text);
    }
    let (scenario, selected) = load_with_overrides(args)?;
    // Everything that can reject the scenario runs before the output directory is touched.
    let planned = Batch::plan_selected(&scenario, selected.as_deref())?;
    let twin = twin_of(&scenario)?;
    let stem = args.scenario.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("results").join(&stem));
    let (pool, jobs) = super::args::thread_pool(args.jobs)?;
    prepare_output_dir(&out)?;
    clear_previous_outputs(&out, &planned.runs, args.no_mcap)?;
    eprintln!(
        "{}: {} runs of {:.0} s on {jobs} threads → {}",
        scenario.spec.name,
        planned.runs.len(),
        scenario.spec.duration_s,
        out.display()
    );
    let started = Instant::now();
    let shell = shell(&scenario, &out, &planned.runs, args.no_mcap)?;
    let mut summary = pool.install(|| batch::run(&planned, &shell))?;
    let files = std::iter::once(&scenario.source).chain(&scenario.include);
    summary.provenance = Some(Provenance::of_this_process(
        files.map(|s| (s.path.display().to_string(), s.text.as_str())),
        jobs,
    ));
    summary.kinematic_twin = twin.as_ref().map(|t| t.name.clone());
    let path = out.join("summary.json");
    write_atomically(&path, summary.to_json()?.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))?;
    println!(
        "{} — {} runs in {:.1} s wall",
        scenario.spec.name,
        summary.runs.len(),
        started.elapsed().as_secs_f64()
    );
    print_runs(&summary);
    print_claims(&summary);
    println!("summary: {}", out.join("summary.json").display());
    match twin {
        Some(twin) => run_twin(args, &out, twin),
        None => Ok(()),
    }
}

/// A scenario's kinematic twin, read and checked.
struct Twin {
    path: PathBuf,
    text: String,
    name: String,
}

/// The scenario's `kinematic_twin` (relative to the scenario file), read and loaded; None
/// without one, an error naming the field when it cannot be read or is not kinematic.
fn twin_of(scenario: &Scenario) -> anyhow::Result<Option<Twin>> {
    let Some(rel) = &scenario.spec.kinematic_twin else { return Ok(None) };
    let file = &scenario.source.path;
    let path = file.parent().unwrap_or(Path::new(".")).join(rel);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("{}: kinematic_twin: cannot read {}", file.display(), path.display()))?;
    if !vs6d_sim::scenario::is_kinematic(&text) {
        bail!(
            "{}: kinematic_twin: {} is not a kinematic scenario (it needs [plant] kind = \"kinematic\")",
            file.display(),
            path.display()
        );
    }
    let name = vs6d_sim::kinematic::load_kinematic(&path, &text)?.name;
    Ok(Some(Twin { path, text, name }))
}

/// Run the twin with the same `--laws`, `--duration`, `-j` and `--no-mcap`, into the directory
/// beside `out` named after the twin's file.
fn run_twin(args: &RunArgs, out: &Path, twin: Twin) -> anyhow::Result<()> {
    let stem = twin.path.file_stem().map(|s| s.to_os_string()).unwrap_or_default();
    let twin_args = RunArgs {
        scenario: twin.path.clone(),
        out: Some(out.parent().map_or_else(|| PathBuf::from(&stem), |p| p.join(&stem))),
        laws: args.laws.clone(),
        jobs: args.jobs,
        duration: args.duration,
        no_mcap: args.no_mcap,
    };
    println!("kinematic twin: {}", twin.path.display());
    super::kinematic::run(&twin_args, &twin.text)
}

/// A column header: `label` and the unit of run field `field` (from the one unit table).
fn head(label: &str, field: &str) -> String {
    match unit_of(field) {
        Some(unit) => format!("{label} {unit}"),
        None => label.to_string(),
    }
}

/// The two tables of the runs' metrics.
fn print_runs(summary: &Summary) {
    println!(
        "{:<22} {:<14} {:>8} {:>9} {:>9} {:>9} {:>9} {:>10} {:>9}",
        "run",
        "status",
        head("t_conv", "convergence_time_s"),
        head("err", "final_error_px"),
        head("pos", "final_position_error_mm"),
        head("rot", "final_orientation_error_deg"),
        head("path", "path_length_m"),
        head("line dev", "max_line_deviation_mm"),
        head("disturb", "position_disturbance_mm")
    );
    for r in &summary.runs {
        let m = &r.metrics;
        println!(
            "{:<22} {:<14} {:>8} {:>9.2} {:>9.2} {:>9.2} {:>9.3} {:>10.1} {:>9}",
            run_stem(&r.law, &r.variant),
            m.status.as_str(),
            fmt_opt(m.convergence_time_s),
            m.final_error_px,
            m.final_position_error_mm,
            m.final_orientation_error_deg,
            m.path_length_m,
            m.max_line_deviation_mm,
            fmt_opt(m.position_disturbance_mm),
        );
    }
    println!(
        "{:<22} {:>10} {:>10} {:>14} {:>14} {:>6}  reason",
        "run",
        head("line", "straight_line_m"),
        head("border", "min_border_margin_px"),
        head("peak q̇", "peak_joint_speed_rad_s"),
        head("peak τ", "peak_torque_nm"),
        head("hits", "limit_hits")
    );
    for r in &summary.runs {
        let m = &r.metrics;
        let peak = |v: &[f64; 6]| v.iter().copied().fold(f64::NAN, f64::max);
        println!(
            "{:<22} {:>10.3} {:>10.1} {:>14.3} {:>14.1} {:>6}  {}",
            run_stem(&r.law, &r.variant),
            m.straight_line_m,
            m.min_border_margin_px,
            peak(&m.peak_joint_speed_rad_s),
            peak(&m.peak_torque_nm),
            m.limit_hits,
            m.reason
        );
    }
    print_effect_metrics(summary);
}

/// A third table when the scenario has world effects: each run's effect metrics.
fn print_effect_metrics(summary: &Summary) {
    let Some(first) = summary.runs.first() else { return };
    let names: Vec<&String> = first.metrics.effects.keys().collect();
    if names.is_empty() {
        return;
    }
    // The names carry their units (STYLE).
    let heads: Vec<String> = names.iter().map(|n| format!("{n:>28}")).collect();
    println!("{:<22} {}", "run", heads.join(" "));
    for r in &summary.runs {
        let cells: Vec<String> = names
            .iter()
            .map(|n| format!("{:>28}", fmt_opt(r.metrics.effects.get(*n).copied().flatten())))
            .collect();
        println!("{:<22} {}", run_stem(&r.law, &r.variant), cells.join(" "));
    }
}

/// One line per claim: its verdict, its finding and the evidence.
fn print_claims(summary: &Summary) {
    for c in &summary.claims {
        println!(
            "[{}]{} {} — {}",
            match c.reproduced {
                Some(true) => "reproduced",
                Some(false) => "NOT reproduced",
                None => "not evaluated",
            },
            if c.beyond_paper { " (beyond the paper)" } else { "" },
            c.text,
            c.evidence
        );
    }
}
