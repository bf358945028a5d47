//! The Sec. V constraint scenarios in the whole loop: each scenario's target path forces its
//! constraint, so 6DVS with the field keeps every sampled margin positive while the same run
//! with the field switched off (variant `fields_off`) violates it — the test fails if a
//! field stops acting, acts the wrong way, or if a path stops forcing its constraint.

use std::path::Path;

use rayon::prelude::*;
use vs6d_sim::scenario::{load, solve};
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::simulate;

/// (scenario, the constraint it forces).
const CASES: [(&str, &str); 4] = [
    ("exp2_singularity", "singularity"),
    ("exp2_table", "table"),
    ("exp2_self_collision", "self_collision"),
    ("exp2_obstacle", "ball"),
];

#[test]
fn every_field_holds_its_constraint_that_the_target_forces() {
    let results: Vec<String> = CASES
        .par_iter()
        .flat_map(|(scenario, constraint)| {
            let s = load(Path::new(&format!("scenarios/{scenario}.toml"))).unwrap();
            let solved = solve(&s).unwrap();
            let runs: Vec<_> = plan(&s, &solved).unwrap().into_iter().filter(|r| r.law == "6dvs").collect();
            let variants: Vec<&str> = runs.iter().map(|r| r.variant.as_str()).collect();
            assert_eq!(variants, ["nominal", "fields_off"], "{scenario}");
            runs.par_iter()
                .map(|r| {
                    let traj = simulate(r).unwrap();
                    let [w, h] = r.true_rig.common_image_size_px();
                    let m = evaluate(&traj, &s.spec.convergence, w, h);
                    let c = m
                        .constraints
                        .get(*constraint)
                        .unwrap_or_else(|| panic!("{scenario}: no {constraint}"));
                    let held = c.violations == 0 && c.min_distance_m > 0.0;
                    let expected = r.variant == "nominal";
                    if held == expected {
                        String::new()
                    } else {
                        format!(
                            "{scenario}/{}: {} violations, min margin {:.4}",
                            r.variant, c.violations, c.min_distance_m
                        )
                    }
                })
                .collect::<Vec<_>>()
        })
        .filter(|f| !f.is_empty())
        .collect();
    assert!(results.is_empty(), "{results:#?}");
}
