//! Heap allocations per piece of the loop, counted by a wrapping global allocator:
//! `cargo bench --bench allocations`. Counts, not times: the same on any machine.

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use vs6d_sim::physics::{Coriolis, Plant, PlantConfig, PlantRoute};
use vs6d_sim::robot::{JointVector, JointVectorN, RobotModel};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
static BYTES: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(layout.size() as u64, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(new_size as u64, Ordering::Relaxed);
        // SAFETY: as for `dealloc`, and `new_size` is what the caller asks for.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations and bytes per call of `f`, over `calls` calls after one warm-up call.
fn per_call(calls: u64, mut f: impl FnMut()) -> (f64, f64) {
    f();
    let (a0, b0) = (ALLOCATIONS.load(Ordering::Relaxed), BYTES.load(Ordering::Relaxed));
    for _ in 0..calls {
        f();
    }
    let (a1, b1) = (ALLOCATIONS.load(Ordering::Relaxed), BYTES.load(Ordering::Relaxed));
    ((a1 - a0) as f64 / calls as f64, (b1 - b0) as f64 / calls as f64)
}

fn row(what: &str, (allocs, bytes): (f64, f64)) {
    println!("{what:<48} {allocs:8.2} allocations {bytes:10.0} bytes");
}

fn main() -> anyhow::Result<()> {
    let scenario = vs6d_sim::scenario::load(Path::new("scenarios/test1_large_motion.toml"))?;
    let solved = vs6d_sim::scenario::solve(&scenario)?;
    let runs = vs6d_sim::sim::plan(&scenario, &solved)?;
    println!("per call, after a warm-up call (Test 1's start state)");
    physics_rows(&runs[0])?;
    arm_rows()?;
    controller_and_camera_rows(&runs[0]);
    law_rows(&runs, &solved)?;
    whole_run_rows(&runs);
    Ok(())
}

/// The plant's step on each route and Coriolis term, at rest and moving.
fn physics_rows(run: &vs6d_sim::sim::RunSetup) -> anyhow::Result<()> {
    let (model, q) = (&run.controller_model, run.q0);
    let tau = vs6d_sim::robot::gravity_torque(model, &q);
    // At rest, and moving at 1.5 rad/s (where rapier's implicit Coriolis solve checks itself
    // for energy injection), on each route and Coriolis term.
    let routes = [
        ("direct, implicit", PlantRoute::Direct, Coriolis::Implicit),
        ("direct, explicit", PlantRoute::Direct, Coriolis::Explicit),
        ("pipeline", PlantRoute::Pipeline, Coriolis::Implicit),
    ];
    for (what, route, coriolis) in routes {
        for (state, qd0) in [("at rest", JointVector::zeros()), ("1.5 rad/s", JointVector::repeat(1.5))] {
            let config = PlantConfig { route, coriolis, ..run.plant };
            let mut plant = Plant::new(&run.plant_model, &config, run.timing.physics_dt_s)?;
            plant.set_state(&q, &qd0)?;
            // Short enough that the moving arm stays near 1.5 rad/s and inside its limits.
            row(
                &format!("physics step ({what}, {state})"),
                per_call(100, || {
                    black_box(plant.step(&tau));
                }),
            );
        }
    }
    Ok(())
}

/// The plant's default step on each arm (issue 33): the TX90, and the UR5 and the Panda where
/// `scripts/robots.sh` has cached their URDFs (`$VS6D_ROBOTS`, default `target/robots`).
fn arm_rows() -> anyhow::Result<()> {
    for (label, urdf) in vs6d_sim::robot::known_arms() {
        if !urdf.exists() {
            println!("physics step ({label}): {} not cached (scripts/robots.sh VENV)", urdf.display());
            continue;
        }
        let model = RobotModel::from_urdf_file(&urdf)?;
        match model.dof() {
            6 => arm_row::<6>(label, &model)?,
            7 => arm_row::<7>(label, &model)?,
            n => anyhow::bail!("{}: {n} joints", urdf.display()),
        }
    }
    Ok(())
}

/// One arm's plant step at the middle of its joint ranges, held by its gravity torques.
fn arm_row<const N: usize>(label: &str, model: &RobotModel) -> anyhow::Result<()>
where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    let q: JointVectorN<N> = model.per_joint::<N>(|j| (j.lower + j.upper) / 2.0);
    let mut plant = Plant::<N>::new(model, &PlantConfig::default(), vs6d_sim::physics::DEFAULT_DT_S)?;
    plant.set_state(&q, &JointVectorN::<N>::zeros())?;
    let tau = vs6d_sim::robot::gravity_torque(model, &q);
    row(
        &format!("physics step ({label}, {N} joints, default route)"),
        per_call(100, || {
            black_box(plant.step(&tau));
        }),
    );
    Ok(())
}

/// The torque-control step, the controller's gains and one camera frame.
fn controller_and_camera_rows(run: &vs6d_sim::sim::RunSetup) {
    let (model, q) = (&run.controller_model, run.q0);
    let (qd, qdd) = (JointVector::repeat(0.1), JointVector::repeat(0.2));
    let mut controller = vs6d_sim::control::JointController::new(&run.controller, model);
    row(
        "torque-control step",
        per_call(2_000, || {
            black_box(controller.torque(model, &q, &qd, &qd, &qdd, 0.001));
        }),
    );
    row("controller gains K_d(q) (every 4 ms)", per_call(2_000, || controller.update_gains(model, &q)));

    let pose = run.goals[0].base_from_marker;
    let mut noise = vs6d_sim::vision::PixelNoise::new(0.3, false, 7);
    row(
        "camera frame (project 2×4 corners)",
        per_call(2_000, || {
            black_box(vs6d_sim::vision::observe(&run.true_rig, &run.marker, &pose, &mut noise));
        }),
    );
}

/// One evaluation of each law at Test 1's start.
fn law_rows(runs: &[vs6d_sim::sim::RunSetup], solved: &vs6d_sim::scenario::Solved) -> anyhow::Result<()> {
    for r in runs {
        let mut law = vs6d_sim::laws::registry::build(&r.law, &r.law_settings).expect("registered");
        let ctx = vs6d_sim::laws::LawContext { rig: &r.model_rig, marker: &r.marker };
        let goal = &r.goals[0];
        let goal_obs = vs6d_sim::vision::StereoObservation {
            left: goal.left_px.map(Some),
            right: goal.right_px.map(Some),
        };
        law.set_goal(&ctx, &goal_obs)?;
        let obs = vs6d_sim::vision::observe(
            &r.true_rig,
            &r.marker,
            &solved.endpoint("initial").expect("initial").base_from_marker,
            &mut vs6d_sim::vision::PixelNoise::none(),
        );
        row(
            &format!("law evaluate {}", r.law),
            per_call(500, || {
                black_box(law.evaluate(&ctx, &obs).ok());
            }),
        );
    }
    Ok(())
}

/// Whole runs, per simulated millisecond.
fn whole_run_rows(runs: &[vs6d_sim::sim::RunSetup]) {
    let run = &runs[0];
    // A whole run: allocations per simulated millisecond (setup included: the plant, the
    // camera path, the trajectory's buffers), for every law and both Coriolis terms.
    for seconds in [2.0, 8.0] {
        let mut short = run.clone();
        short.duration_s = seconds;
        let (allocs, bytes) = per_call(1, || {
            black_box(vs6d_sim::sim::simulate(&short).ok());
        });
        let steps = seconds * 1000.0;
        row(
            &format!("whole {seconds:.0} s run of {}, per 1 ms step", run.law),
            (allocs / steps, bytes / steps),
        );
    }
    for r in &runs[1..] {
        let mut whole = r.clone();
        whole.duration_s = 8.0;
        let (allocs, bytes) = per_call(1, || {
            black_box(vs6d_sim::sim::simulate(&whole).ok());
        });
        row(&format!("whole 8 s run of {}, per 1 ms step", r.law), (allocs / 8000.0, bytes / 8000.0));
    }
    let mut implicit = run.clone();
    implicit.duration_s = 8.0;
    implicit.plant.coriolis = Coriolis::Implicit;
    let (allocs, bytes) = per_call(1, || {
        black_box(vs6d_sim::sim::simulate(&implicit).ok());
    });
    row(
        &format!("whole 8 s run of {}, implicit Coriolis, per 1 ms", run.law),
        (allocs / 8000.0, bytes / 8000.0),
    );
}
