//! The sweep's figures, drawn from its rows: success rate per law against the relative
//! rotation (every pair, per axis class, same-branch and branch-change pairs apart) and
//! against the rotation about the optical axis, with Wilson intervals; and where runs fail.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::axes::{AxisClass, BINS, BIN_DEG};
use super::merge::run_key;
use super::stats::wilson95;
use super::table::CsvRow;
use crate::error::{Error, Result};
use crate::laws::registry;
use crate::plot::{draw_failure_map, draw_rate_chart, FailedRuns, RateBin, RateCurve};
use crate::plot::{law_look, run_label, run_look};

/// Success rate per law (or law-variant, by [`run_key`]) in the bins with `edges` of a
/// column, each with its Wilson 95 % interval; None for a bin with no run of the law.
fn success_by(rows: &[CsvRow], column: &str, edges: &[f64]) -> BTreeMap<String, Vec<Option<RateBin>>> {
    let mut out: BTreeMap<String, Vec<(usize, usize)>> = BTreeMap::new();
    for r in rows {
        let Some(x) = r.number(column) else { continue };
        let Some(bin) = edges.windows(2).position(|w| x >= w[0] && x <= w[1]) else { continue };
        let e = out.entry(run_key(r)).or_insert_with(|| vec![(0, 0); edges.len() - 1]);
        e[bin].1 += 1;
        if r.get("status") == "converged" {
            e[bin].0 += 1;
        }
    }
    out.into_iter()
        .map(|(key, counts)| {
            let bins = counts
                .iter()
                .zip(edges.windows(2))
                .map(|(&(converged, runs), w)| {
                    (runs > 0).then(|| RateBin {
                        x: 0.5 * (w[0] + w[1]),
                        runs,
                        converged,
                        rate: converged as f64 / runs as f64,
                        ci95: wilson95(converged, runs),
                    })
                })
                .collect();
            (key, bins)
        })
        .collect()
}

/// The law and variant of a summary key (`law` or `law-variant`).
fn split_key(key: &str) -> (&str, &str) {
    key.split_once('-').unwrap_or((key, "nominal"))
}

fn rate_chart(
    file: &Path,
    title: &str,
    x_label: &str,
    edges: &[f64],
    rates: &BTreeMap<String, Vec<Option<RateBin>>>,
) -> Result<()> {
    // In the registry's order (the paper's laws first), as every figure lists them.
    let mut keys: Vec<&String> = rates.keys().collect();
    keys.sort_by_key(|k| {
        (
            registry::LAWS.iter().position(|l| l.name == split_key(k).0).unwrap_or(usize::MAX),
            split_key(k).1 != "nominal",
        )
    });
    let curves: Vec<RateCurve> = keys
        .into_iter()
        .map(|k| (k, &rates[k]))
        .map(|(key, bins)| {
            let (law, variant) = split_key(key);
            let runs: usize = bins.iter().flatten().map(|b| b.runs).sum();
            RateCurve {
                label: format!("{} (n = {runs})", run_label(law, variant)),
                look: run_look(law, variant),
                bins: bins.clone(),
            }
        })
        .collect();
    draw_rate_chart(file, title, x_label, edges, &curves)
}

fn failure_map(file: &Path, rows: &[CsvRow]) -> Result<()> {
    let point = |r: &CsvRow| Some((r.number("rotation_deg")?, r.number("optical_axis_rotation_deg")?));
    let converged: Vec<(f64, f64)> =
        rows.iter().filter(|r| r.get("status") == "converged").filter_map(point).collect();
    let mut by_law: BTreeMap<&str, Vec<(f64, f64)>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.get("status") != "converged") {
        if let Some(p) = point(r) {
            by_law.entry(r.get("law")).or_default().push(p);
        }
    }
    let mut by_law: Vec<(&str, Vec<(f64, f64)>)> = by_law.into_iter().collect();
    by_law.sort_by_key(|(law, _)| registry::LAWS.iter().position(|l| l.name == *law).unwrap_or(usize::MAX));
    let failed: Vec<FailedRuns> = by_law
        .into_iter()
        .map(|(law, points)| FailedRuns { label: run_label(law, "nominal"), look: law_look(law), points })
        .collect();
    draw_failure_map(
        file,
        "Where runs fail: relative rotation vs rotation about the optical axis",
        &converged,
        &failed,
    )
}

/// The sweep's figures: success rate against the relative rotation and against the rotation
/// about the optical axis, per law; and where the failures sit.
pub fn figures(dir: &Path, rows: &[CsvRow]) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|cause| Error::Io { path: dir.to_path_buf(), cause })?;
    let rot: Vec<f64> = (0..=12).map(|i| 15.0 * i as f64).collect();
    let oa: Vec<f64> = (0..=12).map(|i| -180.0 + 30.0 * i as f64).collect();
    let a = dir.join("success_vs_rotation.png");
    rate_chart(
        &a,
        "Success rate vs relative rotation",
        "relative rotation (deg)",
        &rot,
        &success_by(rows, "rotation_deg", &rot),
    )?;
    let b = dir.join("success_vs_optical_axis_rotation.png");
    rate_chart(
        &b,
        "Success rate vs rotation about the optical axis",
        "rotation about the optical axis (deg)",
        &oa,
        &success_by(rows, "optical_axis_rotation_deg", &oa),
    )?;
    let c = dir.join("failures.png");
    failure_map(&c, rows)?;
    let mut files = vec![a, b, c];
    // The law's region apart from the arm's: same-branch pairs, and the pairs that need a
    // branch change (only the sides the sweep drew).
    for (change, stem, title) in [
        (false, "same_branch", "goal in the start's IK branch"),
        (true, "branch_change", "goal only in another IK branch"),
    ] {
        let side: Vec<CsvRow> = rows.iter().filter(|r| r.branch_change() == change).cloned().collect();
        if side.is_empty() {
            continue;
        }
        let file = dir.join(format!("success_vs_rotation_{stem}.png"));
        rate_chart(
            &file,
            &format!("Success rate vs relative rotation, {title}"),
            "relative rotation (deg)",
            &rot,
            &success_by(&side, "rotation_deg", &rot),
        )?;
        files.push(file);
    }
    // Per axis class, in 10° bins (only the classes the sweep drew): every pair, then the
    // same-branch pairs alone.
    let bins: Vec<f64> = (0..=BINS).map(|i| BIN_DEG * i as f64).collect();
    for class in AxisClass::ALL {
        let of_class: Vec<CsvRow> =
            rows.iter().filter(|r| r.get("axis_class") == class.as_str()).cloned().collect();
        if of_class.is_empty() {
            continue;
        }
        let same: Vec<CsvRow> = of_class.iter().filter(|r| !r.branch_change()).cloned().collect();
        for (stem, title, of) in
            [("", "", &of_class), ("_same_branch", ", goal in the start's IK branch", &same)]
        {
            if of.is_empty() {
                continue;
            }
            let file = dir.join(format!("success_vs_rotation_{}{stem}.png", class.as_str()));
            rate_chart(
                &file,
                &format!("Success rate vs relative rotation, axis class {}{title}", class.as_str()),
                "relative rotation (deg)",
                &bins,
                &success_by(of, "rotation_deg", &bins),
            )?;
            files.push(file);
        }
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::super::table::COLUMNS;
    use super::*;

    fn row(sample: usize, law: &str, rotation_deg: f64, status: &str) -> CsvRow {
        let mut cells = vec![String::new(); COLUMNS.len()];
        let mut set = |c: &str, v: String| cells[COLUMNS.iter().position(|k| *k == c).unwrap()] = v;
        set("sample", sample.to_string());
        set("law", law.into());
        set("variant", "nominal".into());
        set("rotation_deg", format!("{rotation_deg:.6}"));
        set("status", status.into());
        CsvRow { cells }
    }

    #[test]
    fn each_bin_has_its_rate_inside_its_wilson_interval() {
        // Bin 0–90°: 5 of 10 converge; bin 90–180°: 10 of 10; pbvs only in the first.
        let mut rows = Vec::new();
        for i in 0..10 {
            rows.push(row(i, "6dvs", 10.0 + i as f64, if i < 5 { "converged" } else { "local_minimum" }));
            rows.push(row(10 + i, "6dvs", 100.0 + i as f64, "converged"));
            rows.push(row(20 + i, "pbvs", 20.0, "converged"));
        }
        let bins = success_by(&rows, "rotation_deg", &[0.0, 90.0, 180.0]);
        let half = bins["6dvs"][0].expect("runs in 0–90°");
        assert_eq!((half.x, half.runs, half.converged, half.rate), (45.0, 10, 5, 0.5));
        // By hand, z = 1.96: p = 0.5, z²/n = 0.38416, centre = 0.5, half-width
        // = 1.96 √(0.025 + 0.009604) / 1.38416 = 0.26341.
        assert!((half.ci95[0] - 0.23659).abs() < 2e-4 && (half.ci95[1] - 0.76341).abs() < 2e-4, "{half:?}");
        let all = bins["6dvs"][1].expect("runs in 90–180°");
        assert_eq!(all.rate, 1.0);
        assert!(all.ci95[0] < 0.75 && all.ci95[1] == 1.0, "10 of 10 is not certainty: {all:?}");
        assert_eq!(bins["pbvs"][1], None, "no pbvs run in 90–180°");
        for b in bins.values().flatten().flatten() {
            assert!(b.ci95[0] <= b.rate && b.rate <= b.ci95[1], "{b:?}");
            assert_eq!(b.ci95, wilson95(b.converged, b.runs));
        }
    }

    #[test]
    fn the_sweep_figures_draw_from_rows() {
        let rows: Vec<CsvRow> = (0..12)
            .flat_map(|i| {
                let s = if i % 3 == 0 { "diverged" } else { "converged" };
                [row(i, "6dvs", 15.0 * i as f64, s), row(i, "g6dvs", 15.0 * i as f64, "converged")]
            })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let files = figures(dir.path(), &rows).unwrap();
        let names: Vec<String> =
            files.iter().map(|f| f.file_name().unwrap().to_string_lossy().into()).collect();
        assert!(names.contains(&"success_vs_rotation.png".to_string()), "{names:?}");
        for f in &files {
            assert!(std::fs::read(f).unwrap().starts_with(b"\x89PNG"), "{}", f.display());
        }
    }
}
