//! Servo, the loop's second subsystem (ARCHITECTURE.md's "servo": VS law → joint-velocity reference q̇_r):
//! at every law update the law's error through the sliding reference and the (damped)
//! inverse becomes q̇_r, which ramps to each new output over the law period. The law's goals
//! (setpoint changes, a moving target's goal and its rate), the safety fields added to q̇_r,
//! and the holds when the law has no usable output live here.

use nalgebra::{DVector, Matrix6};

use super::instant::Instant;
use super::joint_ramp::JointRamp;
use super::law_step::{law_step, LawScratch, LawStep, LawStepInput};
use super::rates::Rates;
use super::sensing::LawInput;
use super::setup::RunSetup;
use super::stop::Stop;
use super::target_servo::GoalRate;
use super::trajectory::{Event, EventKind, Goal};
use crate::control::limit_change;
use crate::control::SlidingReference;
use crate::error::{Error, Result};
use crate::laws::{Law, LawContext};
use crate::robot::JointVector;
use crate::vision::{StereoObservation, StereoRig};

/// The law's latest usable output, as the log records it.
#[derive(Debug, Clone, PartialEq)]
pub struct LawOutput {
    /// Features s of the last usable update.
    pub s: DVector<f64>,
    /// Error e of the last usable update.
    pub e: DVector<f64>,
    /// ẋ_r of the last usable update.
    pub xdot_r: DVector<f64>,
    /// ‖S‖ of the sliding surface.
    pub s_norm: f64,
    /// ρ of the last usable update ([`LawStep::command_ratio`]).
    pub command_ratio: f64,
}

/// The servo side of one run in progress.
pub struct Servo<'a> {
    law: Box<dyn Law>,
    /// The law's feature units ([`Law::units`], taken once).
    units: DVector<f64>,
    /// The goal in force (index into the run's goals).
    goal: usize,
    reference: SlidingReference,
    /// The law update's buffers (and the updated reference, swapped in when a step is used).
    scratch: LawScratch,
    /// q̇_r between law updates, ramping to each new output over the law period.
    qd_r: JointRamp,
    latest: LawOutput,
    /// The goal rate of a moving target, when the run tracks one.
    target: Option<GoalRate>,
    /// Safety fields, when the run has them.
    safety: Option<&'a crate::safety::Safety>,
    /// Each joint's rated acceleration when q̇_r's change is limited (`[controller]`).
    max_accel: Option<JointVector>,
    max_speeds: JointVector,
    /// The step at which the current hold began, the longest a hold may last, and the time
    /// held so far (s).
    hold_since: Option<usize>,
    max_hold_steps: usize,
    hold_s: f64,
}

fn goal_observation(g: &Goal) -> StereoObservation {
    StereoObservation { left: g.left_px.map(Some), right: g.right_px.map(Some) }
}

impl<'a> Servo<'a> {
    /// `law` on the run's first goal as seen through `model_rig`, the reference at rest.
    pub fn start(
        run: &'a RunSetup,
        rates: &Rates,
        mut law: Box<dyn Law>,
        model_rig: &StereoRig,
    ) -> Result<Servo<'a>> {
        law.set_goal(&LawContext { rig: model_rig, marker: &run.marker }, &goal_observation(&run.goals[0]))?;
        let n = law.dim();
        let target = run.target.as_ref().map(|t| GoalRate::new(&t.spec, law.as_ref()));
        Ok(Servo {
            units: law.units(),
            law,
            goal: 0,
            reference: SlidingReference::new(n),
            scratch: LawScratch::new(n),
            qd_r: JointRamp::at_rest(),
            latest: LawOutput {
                s: DVector::zeros(n),
                e: DVector::zeros(n),
                xdot_r: DVector::zeros(n),
                s_norm: 0.0,
                command_ratio: 1.0,
            },
            target,
            safety: run.safety.as_ref(),
            max_accel: run.controller.max_accel_rad_s2.map(JointVector::from),
            max_speeds: run.controller_model.max_speeds(),
            hold_since: None,
            max_hold_steps: rates.steps_in(run.faults.max_hold_s),
            hold_s: 0.0,
        })
    }

    /// Move to the next goal when its time has come (Test 4's setpoint change), through the
    /// rig the law sees.
    /// Gives the event of the change, if one came.
    pub fn change_setpoint(
        &mut self,
        run: &RunSetup,
        t: f64,
        rig: &StereoRig,
    ) -> std::result::Result<Option<Event>, Stop> {
        let goals = &run.goals;
        if self.goal + 1 >= goals.len() || t + 1e-12 < goals[self.goal + 1].from_t {
            return Ok(None);
        }
        self.goal += 1;
        let next = &goals[self.goal];
        let ctx = LawContext { rig, marker: &run.marker };
        self.law.set_goal(&ctx, &goal_observation(next)).map_err(|e| Stop::SetpointChange {
            t,
            goal: next.name.clone(),
            error: e.to_string(),
        })?;
        self.reference.restart();
        Ok(Some(Event { t, kind: EventKind::SetpointChange, detail: format!("goal → {}", next.name) }))
    }

    /// The goal in force set afresh through a new estimate of the rig (its desired pixels
    /// are fixed, the features they give depend on the rig); whether the law could use it.
    pub fn regoal(&mut self, run: &RunSetup, rig: &StereoRig) -> bool {
        let ctx = LawContext { rig, marker: &run.marker };
        self.law.set_goal(&ctx, &goal_observation(&run.goals[self.goal])).is_ok()
    }

    /// Restart the sliding reference: S_d = S(t0)·e^(−κt) starts again from the error now.
    pub fn restart_reference(&mut self) {
        self.reference.restart();
    }

    /// One law update at `now` from sensing's output `input`, with the controller's marker
    /// Jacobian `robot_jacobian` at `now`; a hold when the law has no usable output (its event
    /// when the hold begins), a stop when the hold lasts too long.
    pub fn update(
        &mut self,
        run: &RunSetup,
        rates: &Rates,
        now: &Instant,
        robot_jacobian: &Matrix6<f64>,
        input: &LawInput,
    ) -> std::result::Result<Option<Event>, Stop> {
        let dt = rates.law_dt_s();
        let current = &input.observation;
        let ctx = LawContext { rig: &input.rig, marker: &run.marker };
        let goal_rate = match (&mut self.target, &input.feed) {
            (Some(target), Some(feed)) => target.update_goal(self.law.as_mut(), &ctx, current, now.t, feed),
            _ => Ok(None),
        };
        let qd_field = self.safety.map(|s| s.field(&run.controller_model, &now.q, now.t));
        let step = goal_rate.and_then(|goal_rate| {
            let input = LawStepInput {
                robot_jacobian,
                qd: &now.qd,
                controller: &run.controller,
                max_speeds: &self.max_speeds,
                t: now.t,
                dt,
                units: &self.units,
                goal_rate: goal_rate.as_ref(),
                qd_field: qd_field.as_ref(),
            };
            law_step(self.law.as_ref(), &ctx, current, &self.reference, &input, &mut self.scratch)
        });
        match step {
            Ok(step) => {
                self.accept(step, now.t, dt);
                Ok(None)
            }
            Err(e) => self.hold(run, rates, now, &e),
        }
    }

    /// Ramp q̇_r from where it is at `t` towards `target` over `dt`, no faster than the rated
    /// accelerations when they are set.
    fn ramp_to(&mut self, t: f64, target: JointVector, dt: f64) {
        let target = match &self.max_accel {
            Some(a) => limit_change(&self.qd_r.at(t).0, &target, a, dt),
            None => target,
        };
        self.qd_r.retarget(t, target, dt);
    }

    /// Take a usable law step at `t`: q̇_r ramps to its output over the law period `dt`.
    fn accept(&mut self, step: LawStep, t: f64, dt: f64) {
        std::mem::swap(&mut self.reference, &mut self.scratch.next_reference);
        self.ramp_to(t, step.qd_r, dt);
        self.latest.s = step.eval.s;
        self.latest.e = step.eval.e;
        let previous = std::mem::replace(&mut self.latest.xdot_r, step.reference.xdot_r);
        self.scratch.recycle(previous);
        self.latest.s_norm = step.reference.s_norm;
        self.latest.command_ratio = step.command_ratio;
        self.hold_since = None;
    }

    /// No usable step: bring q̇_r to zero over the law period (an event when the hold
    /// begins); a stop once it has lasted longer than the scenario allows (never at the step
    /// the hold begins, so no event is lost to a stop).
    fn hold(
        &mut self,
        run: &RunSetup,
        rates: &Rates,
        now: &Instant,
        why: &Error,
    ) -> std::result::Result<Option<Event>, Stop> {
        let (k, t, dt) = (now.k, now.t, rates.law_dt_s());
        let mut event = None;
        let since = *self.hold_since.get_or_insert_with(|| {
            event = Some(Event { t, kind: EventKind::LawHold, detail: why.to_string() });
            k
        });
        self.ramp_to(t, JointVector::zeros(), dt);
        if k - since > self.max_hold_steps {
            return Err(Stop::HoldTooLong {
                max_hold_s: run.faults.max_hold_s,
                since_s: rates.time(since),
                error: why.to_string(),
            });
        }
        self.hold_s += dt;
        Ok(event)
    }

    /// q̇_r and q̈_r at `t` (the ramp between law updates).
    pub fn qd_r_at(&self, t: f64) -> (JointVector, JointVector) {
        self.qd_r.at(t)
    }

    /// The law's latest usable output.
    pub fn latest(&self) -> &LawOutput {
        &self.latest
    }

    /// The index of the goal in force.
    pub fn goal(&self) -> usize {
        self.goal
    }

    /// How long the law has been held (s).
    pub fn hold_s(&self) -> f64 {
        self.hold_s
    }
}
