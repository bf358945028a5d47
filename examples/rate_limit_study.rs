//! What limiting q̇_r's change by each joint's rated acceleration (`[controller]
//! max_accel_rad_s2`, src/control/rate_limit.rs) does (issue 24).
//!
//! The rated accelerations: the TX90's are not published, so they are derived from the model
//! as the URDF's effort limits allow: a_i = τ_max,i / (3 M_ii(q_d)), the spare third of each
//! limit (the URDF sets τ_max = 1.5 × static need; the extra 50 % is for accelerating) over
//! the joint's diagonal inertia at Test 1's desired configuration. `--accel a1,…,a6` overrides
//! them, `--scale k` multiplies them.
//!
//!     cargo run --release --example rate_limit_study -- turn 180 -180 170 -170 [--laws 6dvs,g6dvs]
//!     cargo run --release --example rate_limit_study -- tests
//!
//! `turn`: Test 1's desired pose turned about the marker normal (as `turn_about_normal`), each
//! law without and with the limit: status, and the highest joint speed against its rated
//! speed in the first second and over the run. `tests`: the four paper tests' scenario files
//! without and with the limit: every claim's verdict, and each run's status and numbers.

use std::path::Path;

use vs6d_sim::batch;
use vs6d_sim::batch::Batch;
use vs6d_sim::robot::mass_matrix_diagonal;
use vs6d_sim::robot::JointVector;
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::turn_about_normal;
use vs6d_sim::sim::{simulate, RunSetup, Trajectory};

const TESTS: [&str; 4] = [
    "scenarios/test1_large_motion.toml",
    "scenarios/test2_calibration_error.toml",
    "scenarios/test3_local_minima.toml",
    "scenarios/test4_decoupling.toml",
];

/// The highest |q̇_j| / rated_j over the samples with t ≤ `until`: (ratio, joint 1-based, t).
fn peak_speed(traj: &Trajectory, rated: &JointVector, until: f64) -> (f64, usize, f64) {
    traj.samples
        .iter()
        .filter(|s| s.t <= until)
        .flat_map(|s| (0..6).map(move |j| (s.qd[j].abs() / rated[j], j + 1, s.t)))
        .fold((0.0, 0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

fn parse_vector(s: &str) -> anyhow::Result<[f64; 6]> {
    let v: Vec<f64> = s.split(',').map(|x| x.trim().parse()).collect::<Result<_, _>>()?;
    v.try_into().map_err(|_| anyhow::anyhow!("--accel: expected 6 numbers"))
}

fn limited(run: &RunSetup, accel: Option<[f64; 6]>) -> RunSetup {
    let mut run = run.clone();
    run.controller.max_accel_rad_s2 = accel;
    run
}

fn turn(angles: &[f64], laws: Option<&[String]>, accel: [f64; 6]) -> anyhow::Result<()> {
    let scenario = load(Path::new(TESTS[0]))?;
    let solved = solve(&scenario)?;
    let desired = solved.endpoint("desired").expect("a desired endpoint");
    let runs = plan(&scenario, &solved)?;
    let [w, h] = solved.rig.common_image_size_px();
    println!("| turn | law | limit | status | failure | peak speed / rated, t ≤ 1 s | peak over the run | t_conv (s) |");
    println!("|---|---|---|---|---|---|---|---|");
    for deg in angles {
        for base in runs.iter().filter(|r| r.variant == "nominal") {
            if laws.is_some_and(|l| !l.contains(&base.law)) {
                continue;
            }
            let mut run = base.clone();
            turn_about_normal(&mut run, desired.q, &desired.base_from_marker, *deg)?;
            let rated = run.plant_model.max_speeds();
            for (name, a) in [("off", None), ("on", Some(accel))] {
                let traj = simulate(&limited(&run, a))?;
                let m = evaluate(&traj, &scenario.spec.convergence, w, h);
                let (early, je, te) = peak_speed(&traj, &rated, 1.0);
                let (all, ja, ta) = peak_speed(&traj, &rated, f64::INFINITY);
                println!(
                    "| {deg}° | {} | {name} | {} | {} | {:.0} % (joint {je}, {te:.2} s) | {:.0} % (joint {ja}, {ta:.2} s) | {} |",
                    run.law,
                    m.status.as_str(),
                    m.failure.map_or("—", |f| f.as_str()),
                    100.0 * early,
                    100.0 * all,
                    m.convergence_time_s.map_or("—".into(), |t| format!("{t:.2}"))
                );
            }
        }
    }
    Ok(())
}

fn tests(accel: [f64; 6]) -> anyhow::Result<()> {
    for file in TESTS {
        let scenario = load(Path::new(file))?;
        let mut verdicts = Vec::new();
        for a in [None, Some(accel)] {
            let mut planned = Batch::plan(&scenario)?;
            for r in &mut planned.runs {
                r.controller.max_accel_rad_s2 = a;
            }
            let summary = batch::run(&planned, &())?;
            for r in &summary.runs {
                let m = &r.metrics;
                let rated = planned.runs[0].plant_model.max_speeds();
                let peak = (0..6).map(|j| m.peak_joint_speed_rad_s[j] / rated[j]).fold(0.0, f64::max);
                println!(
                    "{file} limit {:<3} {:<7} {:<12} {:<14} t_conv {:>6} line {:>7.1} mm disturbance {:>6} mm shift {:>6} mm peak speed {:.0} % rated",
                    if a.is_some() { "on" } else { "off" },
                    r.law,
                    r.variant,
                    m.status.as_str(),
                    m.convergence_time_s.map_or("—".into(), |t| format!("{t:.2}")),
                    m.max_line_deviation_mm,
                    m.position_disturbance_mm.map_or("—".into(), |d| format!("{d:.2}")),
                    r.shift.path_shift_mm.map_or("—".into(), |d| format!("{d:.2}")),
                    100.0 * peak
                );
            }
            verdicts.push(summary.claims);
        }
        for (off, on) in verdicts[0].iter().zip(&verdicts[1]) {
            let v = |r: Option<bool>| match r {
                Some(true) => "reproduced",
                Some(false) => "NOT reproduced",
                None => "not evaluated",
            };
            let mark = if off.reproduced == on.reproduced { " " } else { "≠" };
            println!("{mark} {file}: {} — off: {} / on: {}", off.text, v(off.reproduced), v(on.reproduced));
            if off.reproduced != on.reproduced || off.beyond_paper {
                println!("      off: {}\n      on:  {}", off.evidence, on.evidence);
            }
        }
    }
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mut accel, mut scale, mut laws, mut angles) = (None, 1.0, None, Vec::new());
    let mut it = args.iter().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--accel" => accel = Some(parse_vector(it.next().expect("six numbers"))?),
            "--scale" => scale = it.next().expect("a factor").parse()?,
            "--laws" => {
                laws = Some(it.next().expect("laws").split(',').map(String::from).collect::<Vec<_>>())
            }
            v => angles.push(v.parse::<f64>()?),
        }
    }
    let accel = match accel {
        Some(a) => a,
        None => {
            let scenario = load(Path::new(TESTS[0]))?;
            let solved = solve(&scenario)?;
            let q_d = solved.endpoint("desired").expect("a desired endpoint").q;
            let model = &solved.model;
            let m = mass_matrix_diagonal(model, &q_d);
            let t = model.max_torques();
            let a: Vec<f64> = (0..6).map(|i| t[i] / (3.0 * m[i])).collect();
            println!("M_ii(q_d) = {m:?} kg·m², τ_max = {t:?} N·m");
            a.try_into().expect("six joints")
        }
    };
    let accel = accel.map(|a| a * scale);
    let shown: Vec<String> = accel.iter().map(|a| format!("{a:.1}")).collect();
    println!("rated accelerations (rad/s²): [{}]", shown.join(", "));
    match args.first().map(String::as_str) {
        Some("turn") => turn(&angles, laws.as_deref(), accel),
        Some("tests") => tests(accel),
        _ => anyhow::bail!(
            "usage: rate_limit_study turn ANGLE… [--laws …] | tests [--accel a1,…,a6] [--scale k]"
        ),
    }
}
