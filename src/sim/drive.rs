//! Drive, the loop's third subsystem (ARCHITECTURE.md's "drive"): every control
//! period a torque command tracking q̇_r, and every physics step the plant advanced under it,
//! with what a real drive does about it — tripping on over-speed, sustained torque saturation
//! or a position limit. The world effects' joint torques ([`crate::effect`]) join the
//! plant's input there, past saturation.

use super::instant::Instant;
use super::rates::Rates;
use super::setup::RunSetup;
use super::stop::Stop;
use super::trajectory::{Event, EventKind};
use crate::control::JointController;
use crate::physics::Plant;
use crate::robot::JointVector;
use crate::robot::ParameterVector;

/// The drive side of one run in progress.
pub struct Drive {
    controller: JointController,
    /// θ̂ at the start, to report how far adaptation moved it.
    theta0: ParameterVector,
    tau_command: JointVector,
    s_q_norm: f64,
    /// The step at which the current stretch of torque saturation began.
    saturated_since: Option<usize>,
    /// Each joint's rated speed in the plant (a real drive trips above it).
    rated_speeds: JointVector,
}

impl Drive {
    /// The controller of `run`, no torque commanded yet.
    pub fn start(run: &RunSetup) -> Drive {
        let controller = JointController::new(&run.controller, &run.controller_model);
        Drive {
            theta0: *controller.theta_hat(),
            controller,
            tau_command: JointVector::zeros(),
            s_q_norm: 0.0,
            saturated_since: None,
            rated_speeds: run.plant_model.max_speeds(),
        }
    }

    /// A finite state within every joint's rated speed (a real drive trips above it; the plant
    /// does not limit speed itself).
    pub fn check_state(&self, now: &Instant) -> std::result::Result<(), Stop> {
        let (t, q, qd, rated) = (now.t, &now.q, &now.qd, &self.rated_speeds);
        if q.iter().chain(qd.iter()).any(|x| !x.is_finite()) {
            return Err(Stop::NonFiniteState { t });
        }
        match (0..6).find(|&j| qd[j].abs() > rated[j]) {
            Some(j) => {
                Err(Stop::Overspeed { joint: j + 1, speed_rad_s: qd[j].abs(), max_rad_s: rated[j], t })
            }
            None => Ok(()),
        }
    }

    /// The controller's gains at the configuration `q` (at the law's rate).
    pub fn update_gains(&mut self, run: &RunSetup, q: &JointVector) {
        self.controller.update_gains(&run.controller_model, q);
    }

    /// A new torque command tracking `qd_r` with acceleration `qdd_r`.
    pub fn update(
        &mut self,
        run: &RunSetup,
        rates: &Rates,
        now: &Instant,
        (qd_r, qdd_r): (JointVector, JointVector),
    ) -> std::result::Result<(), Stop> {
        let dt = rates.control_dt_s();
        let out = self.controller.torque(&run.controller_model, &now.q, &now.qd, &qd_r, &qdd_r, dt);
        if out.tau.iter().any(|x| !x.is_finite()) {
            return Err(Stop::NonFiniteTorque { t: now.t });
        }
        self.tau_command = out.tau;
        self.s_q_norm = out.s_q_norm;
        Ok(())
    }

    /// Step `plant` under the torque command; sustained saturation or a position limit
    /// ends the run. Gives the step's events (a saturation's start, a limit hit) and whether
    /// it ended the run; an event comes with the stop it explains.
    pub fn advance(
        &mut self,
        plant: &mut Plant,
        run: &RunSetup,
        rates: &Rates,
        now: &Instant,
    ) -> (Vec<Event>, std::result::Result<(), Stop>) {
        let mut events = Vec::new();
        let stop = self.step_plant(plant, run, rates, now, &mut events);
        (events, stop)
    }

    fn step_plant(
        &mut self,
        plant: &mut Plant,
        run: &RunSetup,
        rates: &Rates,
        now: &Instant,
        events: &mut Vec<Event>,
    ) -> std::result::Result<(), Stop> {
        let (k, t) = (now.k, now.t);
        // The world's inputs are no motor's torques: past saturation, and not what the trips read.
        let external = crate::effect::world_torques(&run.effects, &now.world(&run.plant_model));
        let report = plant.step_with_external(&self.tau_command, external.as_ref());
        if report.any_saturated() {
            let since = *self.saturated_since.get_or_insert_with(|| {
                let detail = format!("torque saturated on joints {:?}", joints(&report.saturated));
                events.push(Event { t, kind: EventKind::Saturation, detail });
                k
            });
            if rates.time(k - since) > run.plant.saturation_limit_s {
                return Err(Stop::Saturation {
                    limit_s: run.plant.saturation_limit_s,
                    joints: joints(&report.saturated),
                });
            }
        } else {
            self.saturated_since = None;
        }
        if report.any_at_limit() {
            let hit = joints(&report.at_limit);
            let detail = format!("joints {hit:?} at a position limit");
            events.push(Event { t, kind: EventKind::LimitHit, detail });
            return Err(Stop::JointLimit { joints: hit, t });
        }
        Ok(())
    }

    /// The torque command in force (N·m).
    pub fn tau_command(&self) -> JointVector {
        self.tau_command
    }

    /// ‖S_q‖ = ‖q̇ − q̇_r‖ at the last control update (rad/s).
    pub fn s_q_norm(&self) -> f64 {
        self.s_q_norm
    }

    /// ‖θ̂ − θ̂(0)‖ / ‖θ̂(0)‖, how far adaptation moved the parameters.
    pub fn theta_drift(&self) -> f64 {
        (self.controller.theta_hat() - self.theta0).norm() / self.theta0.norm()
    }

    /// θ̂ now (link inertials, then armatures).
    pub fn theta_hat(&self) -> Vec<f64> {
        self.controller.theta_hat().as_slice().to_vec()
    }
}

fn joints(flags: &[bool; 6]) -> Vec<usize> {
    flags.iter().enumerate().filter(|(_, f)| **f).map(|(i, _)| i + 1).collect()
}
