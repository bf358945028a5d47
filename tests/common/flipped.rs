//! A law with its image Jacobian's sign reversed: the closed-loop tests' control, which must
//! fail where the law converges (the eye-in-hand sign in an eye-to-hand rig, and back).

use nalgebra::DVector;
use vs6d_sim::error::Result;
use vs6d_sim::laws::{Law, LawContext, LawEval};
use vs6d_sim::vision::StereoObservation;

/// The wrapped law with `J_img` negated; everything else passes through.
#[derive(Clone)]
pub struct Flipped(pub Box<dyn Law>);

impl Law for Flipped {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()> {
        self.0.set_goal(ctx, desired)
    }
    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        let mut ev = self.0.evaluate(ctx, current)?;
        ev.j_img = -ev.j_img;
        Ok(ev)
    }
    fn units(&self) -> DVector<f64> {
        self.0.units()
    }
}
