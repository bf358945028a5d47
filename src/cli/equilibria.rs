//! `vs6d-sim equilibria`: the equilibria of a law's kinematic flow around a scenario's goal.

use std::path::{Component, Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use serde_json::json;
use vs6d_sim::equilibria::{find, same_pose, Equilibrium, Flow, Reach, SearchSettings};
use vs6d_sim::equilibria::{left_pixels, scenario_text, start_near, StartFile};
use vs6d_sim::laws::registry;
use vs6d_sim::laws::Interaction;
use vs6d_sim::scenario::DesiredPoseChoice;
use vs6d_sim::scenario::{load, Scenario};
use vs6d_sim::scenario::{solve, Solved};

/// What `vs6d-sim equilibria --help` teaches.
pub const LONG_ABOUT: &str = "\
Find the equilibria of a law's kinematic flow around a scenario's goal.

The flow is the motion the law commands at unit gain if the robot followed exactly: with
the marker at pose x, the noise-free stereo pixels give the law's error e(x) and image
Jacobian J_img(x), and the marker twist is V(x) = -J_img(x)+ e(x) (the pseudo-inverse the
loop uses: exact for the 6-feature laws, damped by the controller's pinv_damping for
IBVS). The robot does not enter: this is the law's own geometry.

An EQUILIBRIUM is a pose where V = 0: the law commands no motion. The goal (e = 0) is one;
any other is a pose where the law stops with an error left (for IBVS, where J_img^T e = 0
with e != 0: a critical point of the stereo reprojection error).

Each is classified by the eigenvalues of the flow's 6x6 Jacobian dV/dx there (central
differences on the pose manifold):
  attractive  every real part < 0: starts near it flow into it and stay (a local minimum
              when it is not the goal; the goal must be one)
  saddle      real parts of both signs: some directions flow in, others out; a run
              passes it by
  repelling   every real part > 0

Seeds: the goal; its planar flip about each camera's ray (the normal mirrored about the
line of sight, position kept: the perspective ambiguity of a plane); 180-degree turns about
the marker normal, each optical axis and the marker's x and y axes; and --seeds random
poses in view. Each is polished by Levenberg-Marquardt on V, and duplicates (within 1 mm
and 1 degree) merged.

For each equilibrium: residual (max and RMS over the 16 pixel coordinates against the
goal's pixels), offset from the goal (mm, deg), whether both cameras see every corner and
the marker's front (with the smallest border margin, px), the angle between the marker
normal and the line to each camera, and whether the robot can hold the marker there (an IK
solution inside the joint limits in any branch).";

/// Arguments of `vs6d-sim equilibria`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  vs6d-sim equilibria scenarios/test3_local_minima.toml\n  \
                  vs6d-sim equilibria scenarios/test3_found_local_minimum.toml --law ibvs --json\n  \
                  vs6d-sim equilibria scenarios/test3_found_local_minimum.toml --write-scenarios /tmp/minima")]
pub struct EquilibriaArgs {
    /// The scenario file (its desired endpoint is the goal).
    pub scenario: PathBuf,
    /// The law whose flow is searched: 6dvs, ibvs, pbvs, 2.5dvs, g6dvs.
    #[arg(long, default_value = "ibvs")]
    pub law: String,
    /// IBVS's interaction matrix: current L, desired L*, or mean ½(L + L*).
    #[arg(long, default_value = "current", value_parser = ["current", "desired", "mean"])]
    pub interaction: String,
    /// Random seed poses in view, besides the systematic ones.
    #[arg(long, default_value_t = 40)]
    pub seeds: usize,
    /// Seed of the random poses (the result is deterministic for a given value).
    #[arg(long, default_value_t = 1)]
    pub rng_seed: u64,
    /// Print a JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write, for each attractive non-goal equilibrium in view and reachable, a scenario
    /// starting 10 mm / 10° from it into this directory (each is checked to load and solve).
    #[arg(long)]
    pub write_scenarios: Option<PathBuf>,
}

fn interaction(name: &str) -> Interaction {
    match name {
        "desired" => Interaction::Desired,
        "mean" => Interaction::Mean,
        _ => Interaction::Current,
    }
}

/// The equilibria of the law's flow for a loaded, solved scenario.
pub fn analyse(
    scenario: &Scenario,
    solved: &Solved,
    args: &EquilibriaArgs,
) -> anyhow::Result<Vec<Equilibrium>> {
    let mut settings = scenario.spec.law_settings.clone();
    settings.ibvs_interaction = interaction(&args.interaction);
    let law = registry::build(&args.law, &settings).with_context(|| {
        format!("--law {}: no such law (registered: {})", args.law, registry::known_list())
    })?;
    let goal = solved.endpoint("desired").context("the scenario has no desired endpoint")?.base_from_marker;
    let flow = Flow::new(law, &solved.rig, &solved.marker, &goal, scenario.spec.controller.pinv_damping)?;
    let frame = solved.model.frame("marker").context("the URDF has no marker frame")?;
    let reach = Reach { model: &solved.model, frame };
    let search = SearchSettings { random_seeds: args.seeds, rng_seed: args.rng_seed };
    Ok(find(&flow, reach, &goal, search))
}

/// Attractive, not the goal, in view and reachable: a local minimum a run can start near.
fn usable_minimum(e: &Equilibrium) -> bool {
    e.kind == vs6d_sim::equilibria::Kind::Attractive && !e.is_goal && e.visible && e.reachable
}

/// What the list says about the law, in one sentence.
fn verdict(law: &str, found: &[Equilibrium]) -> String {
    let minima = found.iter().filter(|e| usable_minimum(e)).count();
    let others_in_view = found.iter().filter(|e| !e.is_goal && e.visible).count();
    let goal_ok = found.iter().any(|e| e.is_goal && e.kind == vs6d_sim::equilibria::Kind::Attractive);
    let mut s = format!(
        "{law}: goal {}; {minima} attractive non-goal equilibri{} in view and reachable; {others_in_view} non-goal in view in all",
        if goal_ok { "attractive" } else { "NOT found attractive" },
        if minima == 1 { "um" } else { "a" },
    );
    if law == "6dvs" && others_in_view > 0 {
        s.push_str(" (6DVS's flow was expected to have none in view besides the goal)");
    }
    s
}

fn print_table(found: &[Equilibrium]) {
    println!(
        "{:>2} {:<10} {:>4} {:>8} {:>8} {:>8} {:>7} {:>7} {:>7} {:>12} {:>5}  {:<40} seeds",
        "#",
        "type",
        "goal",
        "res max",
        "res rms",
        "offset",
        "offset",
        "margin",
        "in",
        "facing L/R",
        "reach",
        "Re(eigenvalues) 1/s"
    );
    println!(
        "{:>2} {:<10} {:>4} {:>8} {:>8} {:>8} {:>7} {:>7} {:>7} {:>12} {:>5}",
        "", "", "", "px", "px", "mm", "deg", "px", "view", "deg", ""
    );
    for (i, e) in found.iter().enumerate() {
        let re: Vec<String> = e.eigenvalue_real_parts.iter().map(|r| format!("{r:.2}")).collect();
        println!(
            "{:>2} {:<10} {:>4} {:>8.3} {:>8.3} {:>8.1} {:>7.1} {:>7.1} {:>7} {:>5.0}/{:<6.0} {:>5}  {:<40} {}",
            i,
            e.kind.name(),
            if e.is_goal { "yes" } else { "" },
            e.residual_max_px,
            e.residual_rms_px,
            e.offset_mm,
            e.offset_deg,
            e.margin_px,
            if e.visible { "yes" } else { "no" },
            e.facing_deg[0],
            e.facing_deg[1],
            if e.reachable { "yes" } else { "no" },
            re.join(" "),
            e.seeds.join(","),
        );
    }
}

/// Run the subcommand.
pub fn run(args: &EquilibriaArgs) -> anyhow::Result<()> {
    let scenario = load(&args.scenario)?;
    if scenario.spec.rig.mount != vs6d_sim::vision::Mount::EyeToHand {
        anyhow::bail!(
            "{}: rig.mount: equilibria seeds marker poses before a fixed rig; an eye-in-hand scenario is not supported",
            args.scenario.display()
        );
    }
    let solved = solve(&scenario)?;
    if !vs6d_sim::robot::has_closed_form(&solved.model) {
        anyhow::bail!(
            "{}: robot.urdf: equilibria reports each equilibrium's reachability by the TX90's closed-form IK branches; {} has no closed form (not TX90-shaped)",
            args.scenario.display(),
            scenario.urdf_path.display()
        );
    }
    let found = analyse(&scenario, &solved, args)?;
    let written = match &args.write_scenarios {
        Some(dir) => write_scenarios(&scenario, &solved, args, &found, dir)?,
        None => Vec::new(),
    };
    let summary = verdict(&args.law, &found);
    if args.json {
        let out = json!({
            "scenario": scenario.spec.name,
            "law": args.law,
            // Only IBVS has a choice of interaction matrix.
            "interaction": (args.law == "ibvs").then_some(&args.interaction),
            "goal_base_from_marker": found.iter().find(|e| e.is_goal).map(|e| e.base_from_marker),
            "equilibria": found,
            "summary": summary,
            "written_scenarios": written,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "equilibria of the {} flow{} toward the goal of {} ({} systematic seeds + {} random)",
        args.law,
        if args.law == "ibvs" { format!(" ({} interaction)", args.interaction) } else { String::new() },
        args.scenario.display(),
        vs6d_sim::equilibria::SYSTEMATIC_SEEDS,
        args.seeds
    );
    print_table(&found);
    println!("{summary}");
    for w in &written {
        println!("wrote {}", w.display());
    }
    Ok(())
}

/// `to` relative to the directory `from` (both made absolute first).
fn relative_path(from: &Path, to: &Path) -> anyhow::Result<PathBuf> {
    let from = std::fs::canonicalize(from).with_context(|| format!("{}", from.display()))?;
    let to = std::fs::canonicalize(to).with_context(|| format!("{}", to.display()))?;
    let (a, b): (Vec<Component>, Vec<Component>) = (from.components().collect(), to.components().collect());
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..a.len() {
        out.push("..");
    }
    for c in &b[common..] {
        out.push(c);
    }
    Ok(out)
}

/// Write and check one start file per usable minimum; the paths written.
fn write_scenarios(
    scenario: &Scenario,
    solved: &Solved,
    args: &EquilibriaArgs,
    found: &[Equilibrium],
    dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let urdf = relative_path(dir, &scenario.urdf_path)?;
    let goal = found.iter().find(|e| e.is_goal).context("the goal was not found as an equilibrium")?.pose;
    let frame = solved.model.frame("marker").context("the URDF has no marker frame")?;
    let reach = Reach { model: &solved.model, frame };
    let mut written = Vec::new();
    for (i, e) in found.iter().enumerate().filter(|(_, e)| usable_minimum(e)) {
        let Some((start, branch)) =
            start_near(&solved.rig, &solved.marker, reach, &e.pose, &goal, scenario.spec.robot.ik_branch)
        else {
            eprintln!(
                "equilibrium #{i}: no start 10 mm / 10° from it in view and reachable with the goal; skipped"
            );
            continue;
        };
        let name = format!("{}_{}_minimum_{i}", scenario.spec.name, args.law.replace('.', ""));
        let path = dir.join(format!("{name}.toml"));
        let description = format!(
            "Starts 10 mm / 10° from attractive equilibrium #{i} of the {} ({}) flow of {} \
             ({:.0} mm, {:.0}° from the goal, residual {:.2} px RMS)",
            args.law, args.interaction, scenario.spec.name, e.offset_mm, e.offset_deg, e.residual_rms_px
        );
        let mut file = StartFile {
            name: &name,
            description: &description,
            initial: left_pixels(&solved.rig, &solved.marker, &start).context("start behind a camera")?,
            desired: left_pixels(&solved.rig, &solved.marker, &goal).context("goal behind a camera")?,
            desired_pose: DesiredPoseChoice::NearestToInitial,
            branch,
            urdf: urdf.to_str().context("URDF path is not UTF-8")?,
            ibvs_interaction: interaction(&args.interaction),
        };
        let mut ok = false;
        for choice in [DesiredPoseChoice::NearestToInitial, DesiredPoseChoice::Alternative] {
            file.desired_pose = choice;
            std::fs::write(&path, scenario_text(&scenario.spec, &file)?)
                .with_context(|| format!("{}: cannot write", path.display()))?;
            let back = solve(&load(&path)?)?;
            let pose = |n: &str| back.endpoint(n).map(|p| p.base_from_marker);
            if pose("initial").is_some_and(|p| same_pose(&p, &start))
                && pose("desired").is_some_and(|p| same_pose(&p, &goal))
            {
                ok = true;
                break;
            }
        }
        if !ok {
            std::fs::remove_file(&path).ok();
            bail!("{}: the written pixels do not solve back to the start and the goal", path.display());
        }
        written.push(path);
    }
    Ok(written)
}
