//! A sweep's early stop gives the verdict the run would reach at full length: a run whose
//! error dipped below the tolerance while the arm still moved is not called converged (one
//! creeps on into joint 5's limit, one drifts back out of the tolerance), nor one whose arm
//! is at rest speed but creeping onto a joint limit; a run that has converged with the arm at
//! rest, away from its limits, still ends early.

use std::path::Path;

use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::simulate;
use vs6d_sim::sweep::{load_sweep, variants, Prepared};

/// (status, failure, end time) of rotation_group's sample `index` for `law`, with the sweep's
/// early stop or at full length.
fn outcome(prepared: &Prepared, index: usize, law: &str, early: bool) -> (String, String, f64) {
    let s = prepared.sample(index).unwrap();
    let template = prepared.templates.iter().find(|t| t.law == law).unwrap();
    let mut run = prepared.setup(template, &s, &variants(&prepared.sweep)[0]);
    if !early {
        run.early_stop = None;
    }
    let traj = simulate(&run).unwrap();
    let [w, h] = prepared.image_size();
    let m = evaluate(&traj, &prepared.sweep.base.spec.convergence, w, h);
    let word = |v: serde_json::Value| v.as_str().unwrap_or_default().to_string();
    (
        word(serde_json::to_value(m.status).unwrap()),
        word(serde_json::to_value(m.failure).unwrap()),
        traj.samples.last().unwrap().t,
    )
}

#[test]
fn an_early_stopped_run_has_its_full_length_verdict() {
    let prepared =
        Prepared::new(load_sweep(Path::new("scenarios/sweeps/rotation_group.toml")).unwrap()).unwrap();
    let duration = prepared.templates[0].duration_s;
    // 304/6dvs is below 1 px for 2 s at 13 s while joint 5 creeps on into its limit (13.6 s);
    // 43/ibvs dips below 1 px and out again, and runs out of time at 0.99 px; 539/6dvs is below
    // 1 px and below the rest speed at 17 s, 1.6 mrad from joint 5's limit, and reaches it at
    // 19.6 s.
    let cases = [
        (304, "6dvs", "diverged"),
        (43, "ibvs", "not_converged"),
        (539, "6dvs", "diverged"),
        (0, "pbvs", "converged"),
    ];
    for (index, law, status) in cases {
        let (early, full) = (outcome(&prepared, index, law, true), outcome(&prepared, index, law, false));
        assert_eq!(
            (&early.0, &early.1),
            (&full.0, &full.1),
            "sample {index} {law}: early {early:?}, full {full:?}"
        );
        assert_eq!(early.0, status, "sample {index} {law}");
        if status == "converged" {
            assert!(early.2 < duration - 10.0, "a converged run at rest still ends early: {early:?}");
        }
    }
}
