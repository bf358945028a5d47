//! Test 1's desired pose as the start, the goal that pose turned about the marker normal by
//! each angle given (deg): every law's status, failure mechanism, error decay and command
//! ratio. With `--explain`, how each failed run failed: the first commanded rotation against
//! the geodesic one, the Euler-space path, which joint failed and when (issue 21).
//!
//!     cargo run --release --example turn_about_normal -- 160 180 -160 [--duration 40] [--laws ibvs] [--explain]

use std::path::Path;

use nalgebra::Vector3;
use vs6d_sim::robot::{frame_jacobian, link_poses};
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::turn_about_normal;
use vs6d_sim::sim::{simulate, RunSetup, Trajectory};

struct Args {
    duration: f64,
    laws: Option<Vec<String>>,
    explain: bool,
    angles: Vec<f64>,
}

fn parse() -> anyhow::Result<Args> {
    let mut a = Args { duration: 40.0, laws: None, explain: false, angles: Vec::new() };
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--duration" => a.duration = it.next().expect("a duration").parse()?,
            "--laws" => a.laws = Some(it.next().expect("laws").split(',').map(String::from).collect()),
            "--explain" => a.explain = true,
            v => a.angles.push(v.parse::<f64>()?),
        }
    }
    Ok(a)
}

/// The first commanded rotation against the geodesic, the Euler path and the failing joint.
fn explain(run: &RunSetup, traj: &Trajectory) {
    let start = traj.samples[0].base_from_marker;
    let goal = traj.goals[0].base_from_marker;
    let geodesic = (goal.rotation * start.rotation.inverse()).scaled_axis();
    println!(
        "    geodesic turn θu = {:.1}° about ({:.2}, {:.2}, {:.2}) (base frame)",
        geodesic.norm().to_degrees(),
        geodesic.x / geodesic.norm(),
        geodesic.y / geodesic.norm(),
        geodesic.z / geodesic.norm()
    );
    let model = &run.controller_model;
    let frame = model.frame("marker").expect("a marker frame");
    if let Some(first) = traj.samples.iter().find(|s| s.qd_r.norm() > 0.0) {
        if first.e.len() == 6 {
            let deg: Vec<String> = first.e.iter().skip(3).map(|v| format!("{:.1}", v.to_degrees())).collect();
            println!("    first law error, orientation block (deg): [{}]", deg.join(", "));
        }
        let twist = frame_jacobian(model, &link_poses(model, &first.q), frame) * first.qd_r;
        let w: Vector3<f64> = twist.fixed_rows::<3>(3).into();
        let angle = w.angle(&geodesic).to_degrees();
        println!(
            "    first commanded ω at t = {:.3} s: {:.3} rad/s, {angle:.1}° from the geodesic axis",
            first.t,
            w.norm()
        );
    }
    let betas: Vec<f64> = traj.samples.iter().filter_map(|s| s.s.get(4).copied()).collect();
    if traj.samples[0].s.len() == 6 {
        let (lo, hi) = betas.iter().fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        let min_cos = betas.iter().map(|b| b.cos().abs()).fold(f64::MAX, f64::min);
        println!(
            "    s[4] (β for the Euler laws) over the run: {:.1}° … {:.1}°, min |cos| {min_cos:.3}",
            lo.to_degrees(),
            hi.to_degrees()
        );
    }
    if traj.samples[0].e.len() == 6 {
        // A wrapped Euler error component that jumps by ≈ 360° flips the commanded rotation.
        let jump = traj
            .samples
            .windows(2)
            .flat_map(|w| (3..6).map(move |k| ((w[1].e[k] - w[0].e[k]).abs(), k, w[1].t)))
            .fold((0.0, 0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        println!(
            "    largest jump of an orientation error component between samples: e[{}] by {:.1}° at t = {:.2} s",
            jump.1,
            jump.0.to_degrees(),
            jump.2
        );
    }
    let last = traj.samples.last().expect("samples");
    let q: Vec<String> = last.q.iter().map(|v| format!("{:.0}", v.to_degrees())).collect();
    let q5 = traj.samples.iter().map(|s| s.q[4].abs()).fold(f64::MAX, f64::min);
    println!(
        "    q at the end (deg): [{}]; smallest |q5| on the way {:.1}° (wrist singularity at 0); peak q̇_r {:.2} rad/s",
        q.join(", "),
        q5.to_degrees(),
        traj.samples.iter().map(|s| s.qd_r.amax()).fold(0.0, f64::max)
    );
    let max_speeds = model.max_speeds();
    let worst = traj
        .samples
        .iter()
        .flat_map(|s| (0..6).map(move |j| (s.qd[j].abs() / max_speeds[j], j, s.t)))
        .fold((0.0, 0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    println!(
        "    highest joint speed: joint {} at {:.0} % of its rated speed at t = {:.2} s; ended: {}",
        worst.1 + 1,
        100.0 * worst.0,
        worst.2,
        traj.stop.as_ref().map_or("ran its time".to_string(), |s| s.to_string())
    );
}

fn main() -> anyhow::Result<()> {
    let args = parse()?;
    let scenario = load(Path::new("scenarios/test1_large_motion.toml"))?;
    let solved = solve(&scenario)?;
    let desired = solved.endpoint("desired").expect("a desired endpoint");
    let runs = plan(&scenario, &solved)?;
    let [w, h] = solved.rig.common_image_size_px();
    for deg in &args.angles {
        for base in runs.iter().filter(|r| r.variant == "nominal") {
            if args.laws.as_ref().is_some_and(|l| !l.contains(&base.law)) {
                continue;
            }
            let mut run = base.clone();
            if let Err(e) = turn_about_normal(&mut run, desired.q, &desired.base_from_marker, *deg) {
                println!("{deg:>7.1}° {:<7} {e}", base.law);
                continue;
            }
            run.duration_s = args.duration;
            let traj = simulate(&run)?;
            let m = evaluate(&traj, &scenario.spec.convergence, w, h);
            println!(
                "{deg:>7.1}° {:<7} {:<14} err {:>8.2} px  decay {:>8}  ρ {:>6.3}  failure {:<18} {}",
                run.law,
                m.status.as_str(),
                m.final_error_px,
                m.error_decay_per_s.map_or("—".into(), |d| format!("{d:.4}")),
                m.final_command_ratio,
                m.failure.map_or("", |f| f.as_str()),
                m.reason
            );
            if args.explain && m.failure.is_some() {
                explain(&run, &traj);
            }
        }
    }
    Ok(())
}
