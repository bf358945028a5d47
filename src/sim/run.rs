//! The multi-rate loop of one run (ARCHITECTURE.md's bird's-eye view) as four subsystems, each owning its state and
//! its optional effects: [`Sensing`] (camera path, effect filter, pixel motion, target
//! stream, online calibration, rig move), [`Servo`] (law, sliding reference, q̇_r ramp, goal
//! rate, safety fields, holds), [`Drive`] (torque controller, saturation, trips) and [`Log`]
//! (the trajectory and the truth-side samples). A plain function from a [`RunSetup`] to a
//! [`Trajectory`]: no I/O, deterministic.

use super::drive::Drive;
use super::early_stop::Streak;
use super::instant::Instant;
use super::log::Log;
use super::markers::Markers;
use super::rates::Rates;
use super::sensing::Sensing;
use super::servo::Servo;
use super::setup::RunSetup;
use super::stop::Stop;
use super::trajectory::Trajectory;
use crate::error::{Error, Result};
use crate::laws::registry::build_known;
use crate::laws::Law;
use crate::physics::Plant;
use crate::robot::JointVector;

/// Run one simulation with the law the setup names.
pub fn simulate(run: &RunSetup) -> Result<Trajectory> {
    simulate_observed(run, &|_| {})
}

/// Like [`simulate`], calling `progress(t)` with the simulated time about every 0.5 s
/// (for a progress display; the callback must not influence the run).
pub fn simulate_observed(run: &RunSetup, progress: &(dyn Fn(f64) + Sync)) -> Result<Trajectory> {
    let law = build_known(&run.law, &run.law_settings)?;
    simulate_inner(run, law, progress, &|| false)
}

/// Run one simulation with a given law object (a law outside the registry, or a modified one).
pub fn simulate_with(run: &RunSetup, law: Box<dyn Law>) -> Result<Trajectory> {
    simulate_inner(run, law, &|_| {}, &|| false)
}

/// Like [`simulate_with`], with `progress` as for [`simulate_observed`], ending in
/// [`Error::Interrupted`] at the first progress tick (about every 0.5 s simulated) at which
/// `cancelled()` holds.
pub fn simulate_cancellable(
    run: &RunSetup,
    law: Box<dyn Law>,
    progress: &(dyn Fn(f64) + Sync),
    cancelled: &(dyn Fn() -> bool + Sync),
) -> Result<Trajectory> {
    simulate_inner(run, law, progress, cancelled)
}

fn simulate_inner(
    run: &RunSetup,
    law: Box<dyn Law>,
    progress: &(dyn Fn(f64) + Sync),
    cancelled: &(dyn Fn() -> bool + Sync),
) -> Result<Trajectory> {
    let mut sim = Simulation::start(run, law)?;
    let mut streak = Streak::default();
    let effects_until = crate::effect::acting_until(&run.effects);
    let mut stop = None;
    for k in 0..=sim.rates.total {
        if sim.rates.progress_tick(k) {
            if cancelled() {
                return Err(Error::Interrupted);
            }
            progress(sim.rates.time(k));
        }
        if let Err(s) = sim.step(k) {
            stop = Some(s);
            break;
        }
        if let Some(rule) = &run.early_stop {
            // Not decided while a world effect may still act (the streak is kept all along).
            if sim.rates.record_tick(k)
                && streak.decided(sim.log.trajectory(), rule, &run.plant_model)
                && sim.rates.time(k) >= effects_until
            {
                break;
            }
        }
    }
    let (hold_s, theta_hat) = (sim.servo.hold_s(), sim.drive.theta_hat());
    let (frames, detector) = sim.sensing.take_images();
    Ok(Trajectory { frames, detector, ..sim.log.finish(stop, hold_s, theta_hat, &run.effects) })
}

/// One run in progress: the plant and the four subsystems around it.
struct Simulation<'a> {
    run: &'a RunSetup,
    rates: Rates,
    markers: Markers,
    plant: Plant,
    sensing: Sensing,
    servo: Servo<'a>,
    drive: Drive,
    log: Log,
}

impl<'a> Simulation<'a> {
    /// The plant at rest at q0, the first frame in the filter, the law on the first goal.
    fn start(run: &'a RunSetup, law: Box<dyn Law>) -> Result<Simulation<'a>> {
        let rates = Rates::new(&run.timing, run.duration_s);
        let mut plant = Plant::new(&run.plant_model, &run.plant, rates.dt_s)?;
        plant.set_state(&run.q0, &JointVector::zeros())?;
        let markers = Markers::of(run)?;
        let (online, model_rig) = Sensing::starting_rig(run);
        let servo = Servo::start(run, &rates, law, &model_rig)?;
        let sensing = Sensing::start(run, &rates, &markers, (online, model_rig))?;
        let drive = Drive::start(run);
        let log = Log::start(run, &rates);
        Ok(Simulation { run, rates, markers, plant, sensing, servo, drive, log })
    }

    /// Physics step `k`, as ARCHITECTURE.md draws it: sense (the filters predicted to now, frames
    /// exposed and delivered), servo at the law tick, drive at the control tick, log at the
    /// record tick, advance the plant. A [`Stop`] ends the run.
    fn step(&mut self, k: usize) -> std::result::Result<(), Stop> {
        let (run, rates) = (self.run, self.rates);
        let now = Instant { k, t: rates.time(k), q: self.plant.q(), qd: self.plant.qd() };
        self.drive.check_state(&now)?;
        self.sensing.predict(&now);
        let change = self.servo.change_setpoint(run, now.t, self.sensing.model_rig())?;
        self.log.events(change);
        let frames = self.sensing.sense(run, &self.markers, &now, rates.camera_tick(k));
        self.log.events(frames);
        self.calibrate();
        if rates.law_tick(k) {
            self.drive.update_gains(run, &now.q);
            let robot_jacobian = self.markers.model_jacobian(run, &now.q);
            let input = self.sensing.law_input(&robot_jacobian);
            let (pixels, true_rig) = (self.sensing.law_pixels(), self.sensing.true_rig());
            self.log.law_input(run, &self.markers, &now, pixels, true_rig);
            let hold = self.servo.update(run, &rates, &now, &robot_jacobian, &input)?;
            self.log.events(hold);
        }
        if rates.control_tick(k) {
            self.drive.update(run, &rates, &now, self.servo.qd_r_at(now.t))?;
        }
        if rates.record_tick(k) {
            let parts = (&self.plant, &self.sensing, &self.servo, &self.drive);
            self.log.record(run, &self.markers, &now, parts);
        }
        if k < rates.total {
            let (events, stepped) = self.drive.advance(&mut self.plant, run, &rates, &now);
            self.log.events(events);
            stepped?;
        }
        Ok(())
    }

    /// A new online estimate of the rig, once the servo has set the law's goal through it, is
    /// the rig the law sees from now on (a goal the new rig cannot express keeps the previous
    /// one). The first fit also restarts the sliding reference, as a setpoint change does:
    /// S_d = S(t0)·e^(−κt) would otherwise carry the error measured through the guess (in the
    /// guess's frame) and steer the whole approach by it.
    fn calibrate(&mut self) {
        let Some(rig) = self.sensing.refit(self.run, &self.markers) else { return };
        if self.servo.regoal(self.run, &rig) && self.sensing.adopt(rig) {
            self.servo.restart_reference();
        }
    }
}
