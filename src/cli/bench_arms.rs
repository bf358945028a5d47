//! `vs6d-sim bench`'s figures per arm, side by side in one run: the TX90 (`urdf/tx90.urdf`),
//! and the UR5 and the Panda where `scripts/robots.sh` has cached their URDFs (in
//! `$VS6D_ROBOTS`, default `target/robots`; an arm not cached is left out).

use std::collections::BTreeMap;
use std::hint::black_box;

use nalgebra::{Const, DimMin};
use serde::Serialize;
use vs6d_sim::physics::{LibraryStep, Plant, PlantConfig, DEFAULT_DT_S};
use vs6d_sim::robot::{gravity_torque, inverse_dynamics, known_arms, mass_matrix, JointVectorN, RobotModel};

use super::bench_measure::median_us;

/// One arm's model and plant costs.
#[derive(Debug, Clone, Serialize)]
pub struct ArmFigures {
    /// The URDF measured.
    pub urdf: String,
    /// Its actuated joints.
    pub dof: usize,
    /// One physics step on the default route, Coriolis term and solver iterations, holding
    /// the arm at the bench state under its gravity torques (µs).
    pub physics_step_us: f64,
    /// The same per simulated millisecond at the default physics step (µs).
    pub physics_us_per_sim_ms: f64,
    /// RNEA inverse dynamics (µs).
    pub rnea_us: f64,
    /// The mass matrix M(q) (µs).
    pub mass_matrix_us: f64,
}

/// The bench state of an N-joint arm: each joint a quarter of its half-range off the middle of
/// its limits (alternating sides), at most 0.5 rad off.
pub fn bench_q<const N: usize>(model: &RobotModel) -> JointVectorN<N> {
    model.per_joint::<N>(|j| j.lower + j.upper) * 0.5
        + JointVectorN::<N>::from_fn(|k, _| {
            let half = (model.joints[k].upper - model.joints[k].lower) / 2.0;
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            sign * (0.25 * half).min(0.5)
        })
}

/// Every cached arm's figures, by label.
pub fn measure(repeats: usize) -> anyhow::Result<BTreeMap<String, ArmFigures>> {
    let mut out = BTreeMap::new();
    for (label, urdf) in known_arms() {
        if !urdf.exists() {
            continue;
        }
        let model = RobotModel::from_urdf_file(&urdf)?;
        let figures = match model.dof() {
            6 => figures::<6>(&model, repeats)?,
            7 => figures::<7>(&model, repeats)?,
            n => anyhow::bail!("{}: {n} joints", urdf.display()),
        };
        out.insert(label.to_string(), ArmFigures { urdf: urdf.display().to_string(), ..figures });
    }
    Ok(out)
}

fn figures<const N: usize>(model: &RobotModel, repeats: usize) -> anyhow::Result<ArmFigures>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
    Plant<N>: LibraryStep<N>,
{
    let q = bench_q::<N>(model);
    let qd = JointVectorN::<N>::repeat(0.1);
    let mut plant = Plant::<N>::new(model, &PlantConfig::default(), DEFAULT_DT_S)?;
    plant.set_state(&q, &JointVectorN::<N>::zeros())?;
    let tau = gravity_torque(model, &q);
    let physics_step_us = median_us(repeats, 2_000, |_| {
        black_box(plant.library_step(&tau));
    });
    let rnea_us = median_us(repeats, 20_000, |_| {
        black_box(inverse_dynamics(model, black_box(&q), &qd, &qd));
    });
    let mass_matrix_us = median_us(repeats, 5_000, |_| {
        black_box(mass_matrix(model, black_box(&q)));
    });
    Ok(ArmFigures {
        urdf: String::new(),
        dof: N,
        physics_step_us,
        physics_us_per_sim_ms: physics_step_us * 1e-3 / DEFAULT_DT_S,
        rnea_us,
        mass_matrix_us,
    })
}
