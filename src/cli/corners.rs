//! `vs6d-sim corners`: images mode's detector measured against the true projection over
//! distances and slants, a noise model fitted to it and compared with the points mode's σ
//! (issue 34). Writes corner_error.csv, corner_error.png and corner_noise.json.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use serde::Serialize;
use vs6d_sim::imaging::{corner_study, fit_noise, NoiseFit, StudyCell, StudyGrid};
use vs6d_sim::plot::{draw_corner_error, CornerCurve};
use vs6d_sim::record::write_atomically;
use vs6d_sim::scenario::{load, solve};

/// Arguments of `vs6d-sim corners`.
#[derive(Debug, Args)]
#[command(
    after_help = "The marker is placed on the left camera's optical axis at each distance, facing it, \
slanted about the camera's vertical axis; each cell is `--draws` frames, each at its own roll about the \
marker's normal and its own noise draw. The error of a corner is detected − true projection through the \
lens. The model σ(d, θ) = σ0 · d^α · (1/cos θ)^β is fitted by least squares on log σ over the cells.\n\n\
Examples:\n  vs6d-sim corners\n  vs6d-sim corners scenarios/test1_images.toml --draws 32 --out results/corners"
)]
pub struct CornersArgs {
    /// An images-mode scenario: its left camera (intrinsics and lens), marker and [sensing].
    #[arg(default_value = "scenarios/test1_images.toml")]
    pub scenario: PathBuf,
    /// A points-mode scenario whose [noise] sigma_px the fit is compared with.
    #[arg(long, default_value = "scenarios/test1_realistic_camera.toml")]
    pub points: PathBuf,
    /// Frames per (distance, slant) cell.
    #[arg(long, default_value_t = 16)]
    pub draws: usize,
    /// Output directory.
    #[arg(long, default_value = "results/corners")]
    pub out: PathBuf,
    /// Print the JSON (corner_noise.json's) to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// One cell, as corner_noise.json lists it.
#[derive(Debug, Serialize)]
struct CellRow {
    distance_m: f64,
    slant_deg: f64,
    side_px: f64,
    frames: usize,
    detected: usize,
    rms_px: Option<f64>,
    bias_px: Option<[f64; 2]>,
    sigma_px: Option<f64>,
    model_sigma_px: Option<f64>,
}

/// corner_noise.json.
#[derive(Debug, Serialize)]
struct Study {
    scenario: String,
    draws: usize,
    model: &'static str,
    sigma0_px: Option<f64>,
    distance_exponent: Option<f64>,
    slant_exponent: Option<f64>,
    r_squared_log: Option<f64>,
    pooled_sigma_px: Option<f64>,
    excess_kurtosis: Option<f64>,
    detection_rate: f64,
    points_scenario: String,
    points_sigma_px: f64,
    cells: Vec<CellRow>,
}

fn csv(cells: &[StudyCell]) -> String {
    let mut out = String::from("distance_m,slant_deg,frame_corner,dx_px,dy_px\n");
    for c in cells {
        for (i, e) in c.errors_px.iter().enumerate() {
            let _ = writeln!(out, "{},{},{},{},{}", c.distance_m, c.slant_deg, i, e.x, e.y);
        }
    }
    out
}

fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_atomically(path, bytes).with_context(|| format!("cannot write {}", path.display()))
}

/// Run the subcommand.
pub fn run(args: &CornersArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.draws >= 2, "--draws: at least 2 frames per cell, got {}", args.draws);
    let scenario = load(&args.scenario)?;
    anyhow::ensure!(
        !scenario.spec.sensing.is_points(),
        "{}: [sensing] kind must be \"images\" for a detector study",
        args.scenario.display()
    );
    let solved = solve(&scenario)?;
    let points = load(&args.points)?;
    let points_sigma_px = points.spec.noise.sigma_px;
    let grid = StudyGrid { draws: args.draws, ..StudyGrid::default() };
    let cells = corner_study(
        &solved.rig.left,
        &solved.marker,
        &scenario.spec.sensing,
        &grid,
        scenario.spec.noise.seed,
    )?;
    let fit = fit_noise(&cells);
    let study = study_of(args, &cells, fit, points_sigma_px);
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let json = serde_json::to_string_pretty(&study)?;
    write(&args.out.join("corner_noise.json"), json.as_bytes())?;
    write(&args.out.join("corner_error.csv"), csv(&cells).as_bytes())?;
    let figure = args.out.join("corner_error.png");
    let title = format!("{}: detected − true corner, by distance and slant", scenario.spec.name);
    draw_corner_error(&figure, &title, &curves(&grid, &cells, fit), points_sigma_px)?;
    if args.json {
        println!("{json}");
    } else {
        print_table(args, &study, fit);
        println!("wrote {}, corner_error.csv and corner_noise.json", figure.display());
    }
    Ok(())
}

/// corner_noise.json's content.
fn study_of(args: &CornersArgs, cells: &[StudyCell], fit: Option<NoiseFit>, points_sigma_px: f64) -> Study {
    let frames: usize = cells.iter().map(|c| c.frames).sum();
    let detected: usize = cells.iter().map(|c| c.detected).sum();
    Study {
        scenario: args.scenario.display().to_string(),
        draws: args.draws,
        model: "sigma(d, slant) = sigma0_px * d_m^distance_exponent * (1 / cos slant)^slant_exponent",
        sigma0_px: fit.map(|f| f.sigma0_px),
        distance_exponent: fit.map(|f| f.distance_exponent),
        slant_exponent: fit.map(|f| f.slant_exponent),
        r_squared_log: fit.map(|f| f.r_squared_log),
        pooled_sigma_px: fit.map(|f| f.pooled_sigma_px),
        excess_kurtosis: fit.map(|f| f.excess_kurtosis),
        detection_rate: detected as f64 / frames.max(1) as f64,
        points_scenario: args.points.display().to_string(),
        points_sigma_px,
        cells: cells
            .iter()
            .map(|c| CellRow {
                distance_m: c.distance_m,
                slant_deg: c.slant_deg,
                side_px: c.side_px,
                frames: c.frames,
                detected: c.detected,
                rms_px: c.rms_px(),
                bias_px: c.mean_px().map(|m| [m.x, m.y]),
                sigma_px: c.sigma_px(),
                model_sigma_px: fit.map(|f| f.sigma_at(c.distance_m, c.slant_deg)),
            })
            .collect(),
    }
}

/// The figure's curves: one per distance.
fn curves(grid: &StudyGrid, cells: &[StudyCell], fit: Option<NoiseFit>) -> Vec<CornerCurve> {
    grid.distances_m
        .iter()
        .map(|&d| {
            let row: Vec<&StudyCell> = cells.iter().filter(|c| c.distance_m == d).collect();
            CornerCurve {
                distance_m: d,
                slants_deg: row.iter().map(|c| c.slant_deg).collect(),
                rms_px: row.iter().map(|c| c.rms_px()).collect(),
                sigma_px: row.iter().map(|c| c.sigma_px()).collect(),
                model_sigma_px: row
                    .iter()
                    .map(|c| fit.map_or(f64::NAN, |f| f.sigma_at(d, c.slant_deg)))
                    .collect(),
            }
        })
        .collect()
}

fn print_table(args: &CornersArgs, study: &Study, fit: Option<NoiseFit>) {
    println!("distance  slant  side_px  detected  rms_px  sigma_px  model_px");
    for c in &study.cells {
        let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
        println!(
            "{:6.2} m {:5.0}° {:8.1} {:5}/{:<3} {:>7} {:>9} {:>9}",
            c.distance_m,
            c.slant_deg,
            c.side_px,
            c.detected,
            c.frames,
            f(c.rms_px),
            f(c.sigma_px),
            f(c.model_sigma_px)
        );
    }
    match fit {
        Some(f) => println!(
            "fit: sigma = {:.4} px · d^{:.2} · (1/cos θ)^{:.2} (R² of log σ {:.3}); pooled σ {:.4} px, excess kurtosis {:.2}; points mode ({}) σ = {} px",
            f.sigma0_px, f.distance_exponent, f.slant_exponent, f.r_squared_log, f.pooled_sigma_px, f.excess_kurtosis,
            args.points.display(), study.points_sigma_px
        ),
        None => println!("fit: too few cells with detections to fit"),
    }
}
