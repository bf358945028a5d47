//! Wall-clock cost of one `Safety::evaluate` with every constraint kind measured (the
//! singularity, the table, the 9 self-collision pairs, a sphere and a box): the loop calls it
//! at every 4 ms law update. `cargo run --release --example safety_timing`.

use std::path::Path;
use std::time::Instant;

use vs6d_sim::robot::{JointVector, RobotModel};
use vs6d_sim::safety::{
    ObstacleShapeSpec, ObstacleSpec, Safety, SafetySpec, SelfCollisionSpec, SingularitySpec, TableSpec,
};

fn main() -> anyhow::Result<()> {
    let model = RobotModel::from_urdf_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/tx90.urdf"))?;
    let spec = SafetySpec {
        singularity: Some(SingularitySpec::default()),
        table: Some(TableSpec { height_m: 0.2, ..Default::default() }),
        self_collision: Some(SelfCollisionSpec::default()),
        obstacle: vec![
            ObstacleSpec { center_m: [0.5, 0.3, 0.9], ..Default::default() },
            ObstacleSpec {
                shape: ObstacleShapeSpec::Box { half_extents_m: [0.15, 0.1, 0.2] },
                center_m: [-0.3, -0.5, 0.6],
                ..Default::default()
            },
        ],
        compare_fields_off: false,
    };
    let safety = Safety::new(&spec, &model)?;
    let n = 20_000;
    let mut checksum = 0.0;
    let start = Instant::now();
    for k in 0..n {
        let s = k as f64 * 1e-4;
        let q = JointVector::from([s.sin(), 0.4 + 0.3 * s.cos(), 1.0 + 0.5 * s.sin(), s, 0.5, -s]);
        checksum += safety.evaluate(&model, &q, k as f64 * 0.004).qd_apf.sum();
    }
    let per_call = start.elapsed().as_secs_f64() / n as f64;
    println!("Safety::evaluate: {:.1} µs per call over {n} calls (checksum {checksum:.3e})", per_call * 1e6);
    Ok(())
}
