//! How `scenarios/test3_found_local_minimum.toml`'s goal was chosen: Test 3's desired pose
//! tilted about axes in the marker plane, each tilt kept if the marker is in view and
//! reachable in the scenario's IK branch, then searched for attractive IBVS (current)
//! equilibria that are in view and reachable.
//! `cargo run --release --example oblique_goal_search`.

use std::path::Path;

use nalgebra::{Isometry3, Unit, UnitQuaternion, Vector3};
use vs6d_sim::equilibria::in_view;
use vs6d_sim::equilibria::left_pixels;
use vs6d_sim::equilibria::{find, Flow, Kind, Reach, SearchSettings};
use vs6d_sim::laws::Ibvs;
use vs6d_sim::laws::Interaction;
use vs6d_sim::robot::solve_all;
use vs6d_sim::scenario::{load, solve};

fn main() -> anyhow::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = load(&root.join("scenarios/test3_local_minima.toml"))?;
    let solved = solve(&scenario)?;
    let base = solved.endpoint("desired").expect("desired").base_from_marker;
    let frame = solved.model.frame("marker").expect("marker frame");
    let reach = Reach { model: &solved.model, frame };
    let branch = scenario.spec.robot.ik_branch;
    for az in (0..360).step_by(30) {
        let a = (az as f64).to_radians();
        let axis = base.rotation * Vector3::new(a.cos(), a.sin(), 0.0);
        for tilt in [30.0_f64, 40.0, 50.0] {
            let turn = UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), tilt.to_radians());
            let goal = Isometry3::from_parts(base.translation, turn * base.rotation);
            let reachable = solve_all(&solved.model, frame, &goal)?.iter().any(|s| s.branch == branch);
            if !in_view(&solved.rig, &solved.marker, &goal) || !reachable {
                continue;
            }
            let flow = Flow::new(
                Box::new(Ibvs::new(Interaction::Current)),
                &solved.rig,
                &solved.marker,
                &goal,
                scenario.spec.controller.pinv_damping,
            )?;
            let found = find(&flow, reach, &goal, SearchSettings { random_seeds: 10, rng_seed: 1 });
            for e in
                found.iter().filter(|e| e.kind == Kind::Attractive && !e.is_goal && e.visible && e.reachable)
            {
                let facing = e.facing_deg;
                println!(
                    "azimuth {az:3}° tilt {tilt:2}°: minimum {:6.1} mm {:6.1}°, residual {:.2} max {:.2} rms px, margin {:.0} px, facing {:.0}/{:.0}°, branch ok {}",
                    e.offset_mm, e.offset_deg, e.residual_max_px, e.residual_rms_px, e.margin_px, facing[0], facing[1],
                    e.ik_branches.contains(&branch)
                );
                println!("    goal left px {:?}", left_pixels(&solved.rig, &solved.marker, &goal));
            }
        }
    }
    Ok(())
}
