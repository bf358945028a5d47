//! `vs6d-sim merge DIR`: every shard of a sweep into `sweep.csv`, `sweep_summary.json` and
//! `figures/`; names the missing shards and fails if any is missing or incomplete.

use std::path::PathBuf;

use clap::Args;
use vs6d_sim::sweep::merge;

/// Arguments of `vs6d-sim merge`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  vs6d-sim merge results/sweeps/smoke")]
pub struct MergeArgs {
    /// The directory the shards were written to.
    pub dir: PathBuf,
}

/// Run the subcommand.
pub fn run(args: &MergeArgs) -> anyhow::Result<()> {
    let merged = merge(&args.dir)?;
    let s = &merged.summary;
    println!("sweep {}: {} samples from {} shards", s.sweep, s.samples, s.shards);
    println!(
        "{:<22} {:>6} {:>9} {:>15} {:>8} {:>8} {:>10} {:>10}",
        "law", "runs", "success", "95 % interval", "lmin", "diverged", "t50 s", "line50 mm"
    );
    for (law, l) in &s.laws {
        let f = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.1}"));
        println!(
            "{law:<22} {:>6} {:>8.1}% {:>6.1}–{:<6.1}% {:>8} {:>8} {:>10} {:>10}",
            l.runs,
            100.0 * l.success_rate,
            100.0 * l.success_ci95[0],
            100.0 * l.success_ci95[1],
            l.local_minimum,
            l.diverged,
            f(l.convergence_time_s.p50),
            f(l.max_line_deviation_mm.p50)
        );
    }
    let c = &s.coverage;
    for (class, pairs) in &c.pairs {
        let cells: Vec<String> = pairs.iter().map(|n| n.to_string()).collect();
        println!("coverage {class:<14} (pairs per 10° bin, 0–180°): {}", cells.join(" "));
    }
    if c.undrawn > 0 {
        eprintln!("merge: {} samples could not be drawn (see each shard's stderr)", c.undrawn);
    }
    for bin in &c.empty_requested {
        eprintln!("merge: the sweep asks for {bin} and no pair was drawn there");
    }
    for f in &merged.files {
        println!("wrote {}", f.display());
    }
    Ok(())
}
