//! One-step probe of the plant's dynamics, for comparing it with the project's model.

use nalgebra::{Const, DimMin};

use super::config::PlantConfig;
use super::plant::Plant;
use super::plant::StepReport;
use crate::error::Result;
use crate::robot::{JointVectorN, RobotModel};

/// The plant's joint acceleration at (q, q̇) under τ: (q̇₁ − q̇₀)/dt over one step, with friction
/// and torque saturation off (the other settings from `config`). What the CLI prints as
/// `qdd_physics` next to the model's M⁻¹(τ − C·q̇ − g).
///
/// rapier's step is semi-implicit Euler over `solver_iterations` substeps, so this is the mean
/// acceleration over the `dt` step, O(dt) away from the instantaneous one.
pub fn acceleration_under<const N: usize>(
    model: &RobotModel,
    config: &PlantConfig,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
    tau: &JointVectorN<N>,
    dt: f64,
) -> Result<JointVectorN<N>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let probe = PlantConfig { friction: false, torque_saturation: false, ..*config };
    let mut plant = Plant::<N>::new(model, &probe, dt)?;
    plant.set_state(q, qd)?;
    let qd0 = plant.qd();
    plant.step(tau);
    Ok((plant.qd() - qd0) / dt)
}

/// A plant step as the library compiles it, for `vs6d-sim bench` to time: a generic function
/// gets a copy compiled into each crate that calls it, and the binary's copy of
/// [`Plant::step`] timed about 30 % slower than the library's (which the run loop uses) for the
/// same instructions. Implemented for the six- and seven-joint plants.
pub trait LibraryStep<const N: usize> {
    /// [`Plant::step`], compiled in the library.
    fn library_step(&mut self, tau: &JointVectorN<N>) -> StepReport<N>;
}

impl LibraryStep<6> for Plant<6> {
    #[inline(never)]
    fn library_step(&mut self, tau: &JointVectorN<6>) -> StepReport<6> {
        self.step(tau)
    }
}

impl LibraryStep<7> for Plant<7> {
    #[inline(never)]
    fn library_step(&mut self, tau: &JointVectorN<7>) -> StepReport<7> {
        self.step(tau)
    }
}
