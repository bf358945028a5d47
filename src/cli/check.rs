//! `vs6d-sim check`: validate and solve a scenario without simulating.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;
use vs6d_sim::laws::zyx_angles;
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::{plan, run_stem};

use super::args::{pose_rows, vec6};

/// Arguments of `vs6d-sim check`.
#[derive(Debug, Args)]
#[command(after_help = "Example:\n  vs6d-sim check scenarios/test1_large_motion.toml --json")]
pub struct CheckArgs {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

fn px_rows(p: &[nalgebra::Vector2<f64>; 4]) -> Vec<[f64; 2]> {
    p.iter().map(|v| [v.x, v.y]).collect()
}

/// Run the subcommand.
pub fn run(args: &CheckArgs) -> anyhow::Result<()> {
    if let Some(text) = super::run::kinematic_text(&args.scenario) {
        return super::kinematic::check(args, &text);
    }
    let scenario = load(&args.scenario)?;
    let solved = solve(&scenario)?;
    let runs = plan(&scenario, &solved)?;
    let vc = &scenario.spec.law_settings.virtual_cameras;
    let endpoints: Vec<_> = solved
        .endpoints
        .iter()
        .map(|e| {
            let seen = solved.mount.rig_from_marker(&e.base_from_marker);
            let x_v = vc.v_from_left() * solved.rig.left.to_camera(&seen.translation.vector);
            json!({
                "name": e.name,
                "q": vec6(&e.q),
                "base_from_marker": pose_rows(&e.base_from_marker),
                "left_px": px_rows(&e.left_px),
                "right_px": px_rows(&e.right_px),
                "table_px": e.table_px,
                "max_reprojection_error_px": e.max_reprojection_error_px,
                "min_border_margin_px": e.min_border_margin_px,
                "euler_zyx_deg": zyx_angles(&e.base_from_marker.rotation.to_rotation_matrix()).map(f64::to_degrees).as_slice(),
                "virtual_camera_margin": vc.singularity_margin(&x_v),
                "pnp_choice": e.pnp_choice,
            })
        })
        .collect();
    let names: Vec<String> = runs.iter().map(|r| run_stem(&r.law, &r.variant)).collect();
    if args.json {
        let out = json!({
            "scenario": scenario.spec.name,
            "mount": solved.mount.mount().name(),
            "moving_frame": solved.mount.body_frame(),
            "endpoints": endpoints,
            "runs": names,
            "drives": solved.drives,
            "resolved": scenario.spec,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!("scenario {} ({}): {}", scenario.spec.name, args.scenario.display(), scenario.spec.description);
    for e in &solved.endpoints {
        let th = zyx_angles(&e.base_from_marker.rotation.to_rotation_matrix()).map(f64::to_degrees);
        let p = e.base_from_marker.translation.vector;
        println!("  {}:", e.name);
        println!(
            "    q (deg)            {}",
            e.q.iter().map(|x| format!("{:8.2}", x.to_degrees())).collect::<Vec<_>>().join(" ")
        );
        println!(
            "    {:<18} {:.4} {:.4} {:.4}   θ (deg) {:.1} {:.1} {:.1}",
            format!("{} (m)", solved.mount.body_frame()),
            p.x,
            p.y,
            p.z,
            th.x,
            th.y,
            th.z
        );
        if e.table_px.is_some() {
            println!("    Table I reproduced within {:.3} px; {}", e.max_reprojection_error_px, e.pnp_choice);
        }
        println!("    min border margin  {:.1} px (both cameras)", e.min_border_margin_px);
    }
    println!("  runs: {}", names.join(", "));
    println!("  controller: {}", serde_json::to_string(&scenario.spec.controller)?);
    println!("  laws: {}", serde_json::to_string(&scenario.spec.law_settings)?);
    Ok(())
}
