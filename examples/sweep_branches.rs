//! For each sample of a sweep file: the IK branches of its start and goal configurations (a
//! sample is a pure function of the file's seed and its index; the goal's is in the start's
//! branch whenever it has a configuration there). Given the merged sweep's directory too,
//! each law's success and failure mechanisms split by whether the goal's configuration is in
//! the start's branch (shoulder, elbow, wrist flip) or not, as `sweep_summary.json`'s
//! `same_branch` and `branch_change`; without it, one CSV line per sample
//! (`sample,start_branch,goal_branch,same_branch,start_q5_deg,goal_q5_deg`).
//!
//!     cargo run --release --example sweep_branches -- scenarios/sweeps/rotation_group.toml results/sweeps/rotation_group

use std::collections::BTreeMap;
use std::path::Path;

use vs6d_sim::sweep::load_sweep;
use vs6d_sim::sweep::CsvRow;
use vs6d_sim::sweep::Prepared;

/// Success and failure mechanisms per law, for the samples whose branch change is `change`.
fn split(rows: &[CsvRow], same: &BTreeMap<usize, bool>, change: bool) {
    let mut laws: BTreeMap<String, (usize, usize, BTreeMap<String, usize>)> = BTreeMap::new();
    for r in rows {
        let Some(&s) = r.get("sample").parse().ok().and_then(|i: usize| same.get(&i)) else { continue };
        if s == change {
            continue;
        }
        let e = laws.entry(r.get("law").to_string()).or_default();
        e.1 += 1;
        if r.get("status") == "converged" {
            e.0 += 1;
        } else {
            *e.2.entry(r.get("failure").to_string()).or_default() += 1;
        }
    }
    println!("{}:", if change { "goal in another IK branch" } else { "goal in the start's IK branch" });
    for (law, (ok, n, failures)) in laws {
        let f: Vec<String> = failures.iter().map(|(k, v)| format!("{k} {v}")).collect();
        println!(
            "  {law:<8} {ok:>5}/{n:<5} {:>5.1} %  {}",
            100.0 * ok as f64 / n.max(1) as f64,
            f.join(", ")
        );
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let file = args.first().cloned().unwrap_or_else(|| "scenarios/sweeps/rotation_group.toml".into());
    let sweep = load_sweep(Path::new(&file))?;
    let n = sweep.spec.samples;
    let prepared = Prepared::new(sweep)?;
    let mut same = BTreeMap::new();
    let mut lines = vec!["sample,start_branch,goal_branch,same_branch,start_q5_deg,goal_q5_deg".to_string()];
    for i in 0..n {
        let Ok(s) = prepared.sample(i) else { continue };
        same.insert(i, !s.branch_change());
        lines.push(format!(
            "{i},{},{},{},{:.1},{:.1}",
            s.start_branch,
            s.goal_branch,
            !s.branch_change(),
            s.start.1[4].to_degrees(),
            s.goal.1[4].to_degrees()
        ));
    }
    let Some(dir) = args.get(1) else {
        println!("{}", lines.join("\n"));
        return Ok(());
    };
    let csv = std::fs::read_to_string(Path::new(dir).join("sweep.csv"))?;
    let rows: Vec<CsvRow> = csv.lines().skip(1).filter_map(CsvRow::parse).collect();
    let changed = same.values().filter(|s| !**s).count();
    println!("{} samples, {changed} with the goal in another IK branch than the start", same.len());
    split(&rows, &same, false);
    split(&rows, &same, true);
    Ok(())
}
