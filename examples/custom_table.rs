//! A new optional world effect end to end: `scenarios/exp3_disturbance.toml`'s `[disturbance]`
//! (a 20 N push on the marker), run through the library and its metric printed per law.
//!
//!     cargo run --release --example custom_table
//!
//! The effect lives in `src/disturbance/`: its spec (`DisturbanceSpec`, an `EffectSpec`: its
//! `check()`, its metric names, its build), its runtime object (`Disturbance`, an `Effect`:
//! joint torques τ_ext = J_pᵀF, its `/disturbance` message, its metric). Outside it the
//! effect touched two files:
//!   src/lib.rs            `pub mod disturbance;`
//!   src/scenario/spec.rs  the `disturbance` field of `ScenarioSpec` and its entry in
//!                         `ScenarioSpec::effects`
//! The loop takes any world effect through `src/effect.rs`: `validate` checks it (and lets
//! claims test its metrics), `plan` builds it once, drive adds its torques past saturation
//! (`Plant::step_with_external`), log records its message at each sample and its metrics at
//! the end, the recording writes and reads back its channel, `summary.json` has its metrics
//! by name.

use vs6d_sim::scenario::{load, solve};
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::simulate;

fn main() -> anyhow::Result<()> {
    let scenario = load("scenarios/exp3_disturbance.toml".as_ref())?;
    let solved = solve(&scenario)?;
    let (width, height) = (scenario.spec.rig.left.width_px as f64, scenario.spec.rig.left.height_px as f64);
    for run in plan(&scenario, &solved)? {
        let traj = simulate(&run)?;
        let m = evaluate(&traj, &scenario.spec.convergence, width, height);
        let peak = m.effects.get("disturbance_peak_error_px").copied().flatten();
        let peak = peak.map_or("—".into(), |p| format!("{p:.2} px"));
        println!(
            "{:8} {:?}  disturbance_peak_error_px = {peak}  final_error_px = {:.3}",
            run.law, m.status, m.final_error_px
        );
    }
    Ok(())
}
