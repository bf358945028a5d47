//! The rows of several merged sweeps of the same pairs (e.g. `rotation_group` for four laws and
//! `rotation_group_g6dvs` for the fifth) set side by side: the sweep's figures drawn from all
//! of them into OUT, and each law's success per axis class and 30° bin of the relative
//! rotation, over every pair and over the pairs whose goal is in the start's IK branch, as
//! Markdown. Checks first that every sample has the same pose draw in every directory.
//!
//!     cargo run --release --example sweep_compare -- scenarios/sweeps/rotation_group_g6dvs.toml OUT DIR1 DIR2 …

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context};
use vs6d_sim::sweep::figures;
use vs6d_sim::sweep::load_sweep;
use vs6d_sim::sweep::CsvRow;
use vs6d_sim::sweep::Prepared;

const CLASSES: [(&str, &str); 3] =
    [("marker_normal", "marker normal"), ("optical_axis", "optical axis"), ("other", "other")];

/// One Markdown table: a row per (class, law), a column per 30° bin; `keep` picks the samples.
fn table(rows: &[CsvRow], laws: &[String], keep: impl Fn(usize) -> bool) -> String {
    let mut cells: BTreeMap<(String, String, usize), (usize, usize)> = BTreeMap::new();
    for r in rows {
        let Ok(sample) = r.get("sample").parse::<usize>() else { continue };
        let Some(angle) = r.number("rotation_deg") else { continue };
        if !keep(sample) {
            continue;
        }
        let bin = ((angle / 30.0) as usize).min(5);
        let c = cells.entry((r.get("axis_class").to_string(), r.get("law").to_string(), bin)).or_default();
        c.0 += 1;
        c.1 += usize::from(r.get("status") == "converged");
    }
    let mut out = String::from(
        "| class | law | 0–30° | 30–60° | 60–90° | 90–120° | 120–150° | 150–180° |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (class, label) in CLASSES {
        for (i, law) in laws.iter().enumerate() {
            let row: Vec<String> = (0..6)
                .map(|b| match cells.get(&(class.to_string(), law.clone(), b)) {
                    Some((n, ok)) if i == 0 => format!("{:.0} % ({n})", 100.0 * *ok as f64 / *n as f64),
                    Some((n, ok)) => format!("{:.0} %", 100.0 * *ok as f64 / *n as f64),
                    None => "—".into(),
                })
                .collect();
            out += &format!("| {} | {law} | {} |\n", if i == 0 { label } else { "" }, row.join(" | "));
        }
    }
    out
}

/// Success per 10° bin, every pair of every class, a column per law.
fn fine_table(rows: &[CsvRow], laws: &[String]) -> String {
    let mut cells: BTreeMap<(String, usize), (usize, usize)> = BTreeMap::new();
    for r in rows {
        let Some(angle) = r.number("rotation_deg") else { continue };
        let c = cells.entry((r.get("law").to_string(), ((angle / 10.0) as usize).min(17))).or_default();
        c.0 += 1;
        c.1 += usize::from(r.get("status") == "converged");
    }
    let mut out = format!("| bin | {} |\n|---|{}\n", laws.join(" | "), "---|".repeat(laws.len()));
    for b in 0..18 {
        let row: Vec<String> = laws
            .iter()
            .map(|l| cells.get(&(l.clone(), b)).map_or("—".into(), |(n, ok)| format!("{ok}/{n}")))
            .collect();
        out += &format!("| {}–{}° | {} |\n", 10 * b, 10 * b + 10, row.join(" | "));
    }
    out
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 {
        bail!("usage: sweep_compare SWEEP_FILE OUT DIR1 DIR2 …");
    }
    let sweep = load_sweep(Path::new(&args[0]))?;
    let out = Path::new(&args[1]);
    let mut rows: Vec<CsvRow> = Vec::new();
    let mut draws: BTreeMap<usize, (String, String, String)> = BTreeMap::new();
    for dir in &args[2..] {
        let file = Path::new(dir).join("sweep.csv");
        let text = std::fs::read_to_string(&file).with_context(|| format!("{}", file.display()))?;
        for r in text.lines().skip(1).filter_map(CsvRow::parse) {
            let i: usize = r.get("sample").parse()?;
            let draw = (
                r.get("seed").to_string(),
                r.get("translation_m").to_string(),
                r.get("rotation_deg").to_string(),
            );
            match draws.get(&i) {
                Some(d) if *d != draw => bail!(
                    "{}: sample {i} is another pose draw than before: {draw:?} vs {d:?}",
                    file.display()
                ),
                _ => draws.insert(i, draw),
            };
            rows.push(r);
        }
    }
    rows.sort_by(CsvRow::order);
    let mut laws: Vec<String> = Vec::new();
    for r in &rows {
        if !laws.iter().any(|l| l == r.get("law")) {
            laws.push(r.get("law").to_string());
        }
    }
    let order = vs6d_sim::laws::registry::names();
    laws.sort_by_key(|l| order.iter().position(|n| n == l).unwrap_or(usize::MAX));
    std::fs::create_dir_all(out)?;
    for f in figures(out, &rows)? {
        println!("wrote {}", f.display());
    }
    let prepared = Prepared::new(sweep)?;
    let mut same = BTreeMap::new();
    for &i in draws.keys() {
        if let Ok(s) = prepared.sample(i) {
            same.insert(i, !s.branch_change());
        }
    }
    println!(
        "{} samples with rows, {} with the goal in the start's IK branch\n",
        draws.len(),
        same.values().filter(|s| **s).count()
    );
    println!("All pairs (number of pairs in brackets):\n\n{}", table(&rows, &laws, |_| true));
    println!(
        "Pairs whose goal is in the start's branch:\n\n{}",
        table(&rows, &laws, |i| same.get(&i).copied().unwrap_or(false))
    );
    println!("Successes per 10° bin, every class:\n\n{}", fine_table(&rows, &laws));
    Ok(())
}
