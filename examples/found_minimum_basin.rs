//! The kinematic basin of `scenarios/test3_found_local_minimum.toml`'s IBVS (current)
//! minimum: from 40 random starts r mm / r° around it, integrate the flow V = −J_img⁺ e
//! (Euler, 0.05 s steps at unit gain, 30 s) and count where each ends.
//! `cargo run --release --example found_minimum_basin`.

use std::path::Path;

use nalgebra::{Isometry3, Vector3, Vector6};
use vs6d_sim::equilibria::{find, retract, Flow, Kind, Reach, SearchSettings};
use vs6d_sim::laws::{Ibvs, Interaction};
use vs6d_sim::rng::Rng;
use vs6d_sim::scenario::{load, solve};

/// Where the flow from `x` ends after `steps` Euler steps of `dt`; None if it leaves the
/// poses where the law can be evaluated.
fn integrate(flow: &Flow, mut x: Isometry3<f64>, dt: f64, steps: usize) -> Option<Isometry3<f64>> {
    for _ in 0..steps {
        x = retract(&x, &(flow.velocity(&x)? * dt));
    }
    Some(x)
}

fn main() -> anyhow::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = load(&root.join("scenarios/test3_found_local_minimum.toml"))?;
    let solved = solve(&scenario)?;
    let goal = solved.endpoint("desired").expect("desired").base_from_marker;
    let frame = solved.model.frame("marker").expect("marker frame");
    let reach = Reach { model: &solved.model, frame };
    let damping = scenario.spec.controller.pinv_damping;
    let flow =
        Flow::new(Box::new(Ibvs::new(Interaction::Current)), &solved.rig, &solved.marker, &goal, damping)?;
    let found = find(&flow, reach, &goal, SearchSettings { random_seeds: 0, rng_seed: 1 });
    let minimum = found.iter().find(|e| e.kind == Kind::Attractive && !e.is_goal).expect("the minimum").pose;
    let near = |x: &Isometry3<f64>, p: &Isometry3<f64>| {
        (x.translation.vector - p.translation.vector).norm() < 1e-3 && x.rotation.angle_to(&p.rotation) < 0.01
    };
    let mut rng = Rng::seeded(3);
    for r in [10.0_f64, 20.0, 30.0, 40.0, 60.0] {
        let (mut to_minimum, mut to_goal) = (0, 0);
        for _ in 0..40 {
            let v = Vector3::from_fn(|_, _| rng.gaussian()).normalize() * r * 1e-3;
            let w = Vector3::from_fn(|_, _| rng.gaussian()).normalize() * r.to_radians();
            let start = retract(&minimum, &Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z));
            match integrate(&flow, start, 0.05, 600) {
                Some(x) if near(&x, &minimum) => to_minimum += 1,
                Some(x) if near(&x, &goal) => to_goal += 1,
                _ => {}
            }
        }
        println!("{r:2} mm / {r:2}°: {to_minimum} of 40 to the minimum, {to_goal} to the goal");
    }
    Ok(())
}
