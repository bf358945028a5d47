//! Rerun one run of a sweep (sample i, one law, the nominal variant) for longer than the sweep
//! did and without its early stop, printing its error, command ratio and joint speed over
//! time: does a stalled-looking run go on to converge, or is it a local minimum?
//!
//!     cargo run --release --example sweep_sample -- scenarios/sweeps/rotation_group.toml 161 ibvs 120

use std::path::Path;

use vs6d_sim::sim::metrics::{evaluate, pixel_error};
use vs6d_sim::sim::simulate;
use vs6d_sim::sweep::load_sweep;
use vs6d_sim::sweep::variants;
use vs6d_sim::sweep::Prepared;

fn main() -> anyhow::Result<()> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let (file, index, law) = (&a[0], a[1].parse::<usize>()?, &a[2]);
    let duration: f64 = a.get(3).map_or(Ok(120.0), |d| d.parse())?;
    let sweep = load_sweep(Path::new(file))?;
    let convergence = sweep.base.spec.convergence;
    let prepared = Prepared::new(sweep)?;
    let s = prepared.sample(index).map_err(|u| anyhow::anyhow!("{u}"))?;
    let template =
        prepared.templates.iter().find(|t| &t.law == law).ok_or_else(|| anyhow::anyhow!("no law {law}"))?;
    let mut run = prepared.setup(template, &s, &variants(&prepared.sweep)[0]);
    run.early_stop = None;
    run.duration_s = duration;
    let traj = simulate(&run)?;
    let step = (traj.samples.len() / 24).max(1);
    println!("{:>7} {:>9} {:>7} {:>10}", "t s", "err px", "ρ", "max|q̇|");
    for (i, x) in traj.samples.iter().enumerate().step_by(step) {
        println!(
            "{:>7.1} {:>9.3} {:>7.3} {:>10.2e}",
            x.t,
            pixel_error(&traj, i, 0),
            x.command_ratio,
            x.qd.amax()
        );
    }
    let [w, h] = prepared.image_size();
    let m = evaluate(&traj, &convergence, w, h);
    println!("{}: {} ({})", law, m.status.as_str(), m.reason);
    Ok(())
}
