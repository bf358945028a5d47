//! The simulated arm (the TX90 by default; any chain of N revolute joints): a rapier
//! reduced-coordinates multibody driven by joint torques.
//!
//! Built by hand from the project's [`RobotModel`], so the plant and the controller's model
//! share every frame, axis and inertial. rapier has no generalized-force API (0.36.1): joint
//! i's torque τᵢ is applied as the pure-torque pair +τᵢ·aᵢ on link i and −τᵢ·aᵢ on its parent
//! (aᵢ the joint axis in world coordinates). The pair cancels in every upstream joint and gives
//! exactly τᵢ on joint i.
//!
//! [`Plant::step`] drives the multibody's own stages (`PlantRoute::Direct`, the default) in
//! the order rapier's pipeline runs them for a multibody without contacts, skipping what a
//! world with no colliders does not need (collision detection, CCD, islands, events, the staged
//! solver, the second forward kinematics per step, and a limit row for every limited joint
//! whether or not it is at its limit); q and q̇ come out bit-identical to
//! `PlantRoute::Pipeline`, which is kept to measure against. Contact with the scene (a table
//! top, say) would need colliders and goes back through the pipeline.

// Per-joint arrays (bodies, axes, ids, limits) are walked together by joint index.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Const, DimMin};
use rapier3d_f64::dynamics::{Multibody, MultibodyIndex, RigidBodyHandle};
use rapier3d_f64::math::Vector;
use rapier3d_f64::pipeline::PhysicsWorld;

use super::assembly::{assemble, multibody, multibody_index, Assembly, ANG_X};
use super::config::{Coriolis, PlantConfig, PlantRoute};
use super::crba;
use super::friction::JointFriction;
use super::limit_rows::{JointLimit, LimitRows};
use crate::error::{Error, Result};
use crate::robot::SpatialInertia;
use crate::robot::{JointVectorN, RobotModel, DOF};

/// A joint counts as "at its limit" within this distance of it (rad). rapier's limit is a
/// constraint that engages once the joint is past the limit, so a joint driven into its stop
/// settles a hair beyond it.
pub const LIMIT_BAND_RAD: f64 = 1e-3;

/// What happened to each joint during one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepReport<const N: usize = DOF> {
    /// The command exceeded the joint's torque limit and was clipped.
    pub saturated: [bool; N],
    /// At the end of the step the joint is within [`LIMIT_BAND_RAD`] of, or past, a position
    /// limit (always `false` when limits are disabled).
    pub at_limit: [bool; N],
}

impl<const N: usize> Default for StepReport<N> {
    fn default() -> Self {
        StepReport { saturated: [false; N], at_limit: [false; N] }
    }
}

impl<const N: usize> StepReport<N> {
    /// Whether any joint saturated.
    pub fn any_saturated(&self) -> bool {
        self.saturated.iter().any(|&s| s)
    }

    /// Whether any joint is at a limit.
    pub fn any_at_limit(&self) -> bool {
        self.at_limit.iter().any(|&s| s)
    }
}

/// The simulated robot. One world per plant; `Send`, so one plant per parallel job.
///
/// What it exposes is what a real robot controller measures: q, q̇, and the torque actually
/// applied. rapier's state stays private.
pub struct Plant<const N: usize = DOF> {
    world: PhysicsWorld,
    /// Rigid bodies of the N moving links, base to tip.
    links: [RigidBodyHandle; N],
    /// Each link's id inside the multibody.
    link_ids: [usize; N],
    /// Each joint's index in the multibody's generalized vectors.
    dofs: [usize; N],
    /// Joint axes in their child link frames.
    axes_in_link: [Vector; N],
    lower: JointVectorN<N>,
    upper: JointVectorN<N>,
    max_torque: JointVectorN<N>,
    friction: [JointFriction; N],
    config: PlantConfig,
    applied: JointVectorN<N>,
    /// The plant's own model (with its payload): M, C q̇ and g of the explicit Coriolis step.
    model: RobotModel,
    /// Its links' spatial inertias, for M(q).
    inertias: [SpatialInertia; N],
    /// The joints' position limits as rapier holds them, base to tip (empty when limits are off).
    limits: Vec<JointLimit>,
    /// Scratch of the direct step's limit rows.
    rows: LimitRows<N>,
}

/// The square joint dimensions nalgebra's LU (the explicit Coriolis step) factorises: every
/// N a robot has (nalgebra implements it for N ≤ 127).
impl<const N: usize> Plant<N>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    /// Build the plant from the robot model (N joints): a fixed base, N dynamic links with the
    /// model's mass, centre of mass and full inertia tensor, N revolute multibody joints with
    /// the model's frames, axes and (if enabled) position limits; no colliders, no sleeping, no
    /// rapier default joint damping. The arm starts at q = 0, at rest.
    pub fn new(model: &RobotModel, config: &PlantConfig, dt: f64) -> Result<Self> {
        check_config(config, dt)?;
        let with_payload;
        let model = if config.payload_kg > 0.0 {
            with_payload = model.with_payload("marker", config.payload_kg).ok_or_else(|| Error::Config {
                what: "plant config".into(),
                field: "payload_kg".into(),
                reason: "the robot has no marker frame to carry it".into(),
            })?;
            &with_payload
        } else {
            model
        };
        if model.joints.len() != N {
            return Err(Error::SizeMismatch {
                what: "robot model joints".into(),
                input: model.joints.len(),
                required: N,
            });
        }
        let Assembly { world, links, link_ids, dofs, axes_in_link, friction, limits } =
            assemble(model, config, dt)?;
        Ok(Plant {
            world,
            links,
            link_ids,
            dofs,
            axes_in_link,
            lower: JointVectorN::<N>::from_iterator(model.joints.iter().map(|j| j.lower)),
            upper: JointVectorN::<N>::from_iterator(model.joints.iter().map(|j| j.upper)),
            max_torque: JointVectorN::<N>::from_iterator(model.joints.iter().map(|j| j.max_torque)),
            friction,
            config: *config,
            applied: JointVectorN::<N>::zeros(),
            model: model.clone(),
            inertias: crba::link_inertias(model),
            limits,
            rows: LimitRows::default(),
        })
    }

    /// The settings the plant was built with.
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// Joint positions (rad), read from the multibody's generalized coordinates.
    #[inline]
    pub fn q(&self) -> JointVectorN<N> {
        let mb = self.multibody();
        JointVectorN::<N>::from_fn(|k, _| {
            mb.link(self.link_ids[k]).expect("link id read from the multibody").joint().coords()[ANG_X]
        })
    }

    /// Joint velocities (rad/s), read from the multibody's generalized velocities.
    #[inline]
    pub fn qd(&self) -> JointVectorN<N> {
        let v = self.multibody().generalized_velocity();
        JointVectorN::<N>::from_fn(|k, _| v[self.dofs[k]])
    }

    /// The generalized torque (N·m) the last step applied to each joint: the command after
    /// saturation, minus friction (evaluated, as the step did, linearly implicitly at the
    /// end-of-step velocity). Zero before the first step.
    pub fn applied_torque(&self) -> JointVectorN<N> {
        self.applied
    }

    /// Place the arm at joint positions `q` (within the limits) with joint velocities `qd`.
    pub fn set_state(&mut self, q: &JointVectorN<N>, qd: &JointVectorN<N>) -> Result<()> {
        for k in 0..N {
            if !q[k].is_finite() || q[k] < self.lower[k] || q[k] > self.upper[k] {
                return Err(Error::JointLimit {
                    what: "plant state q".into(),
                    joint: k + 1,
                    value: q[k],
                    lower: self.lower[k],
                    upper: self.upper[k],
                });
            }
            if !qd[k].is_finite() {
                return Err(Error::Numerical {
                    what: "plant state q̇".into(),
                    reason: format!("joint {} velocity is {}", k + 1, qd[k]),
                });
            }
        }
        let q_now = self.q();
        let mut displacement = [0.0; N];
        for k in 0..N {
            displacement[self.dofs[k]] = q[k] - q_now[k];
        }
        let dofs = self.dofs;
        let mb_index = self.multibody_index();
        let PhysicsWorld { bodies, multibody_joints, .. } = &mut self.world;
        let mb = multibody_joints.get_multibody_mut(mb_index).expect("the plant's multibody exists");
        mb.apply_displacements(&displacement);
        let mut v = mb.generalized_velocity_mut();
        for k in 0..N {
            v[dofs[k]] = qd[k];
        }
        mb.forward_kinematics(bodies, false);
        mb.update_rigid_bodies(bodies, true);
        self.applied = JointVectorN::<N>::zeros();
        Ok(())
    }

    /// Advance one `dt` under the commanded joint torques (N·m): clip at ±`max_torque` (if
    /// enabled), subtract friction (if enabled), apply, integrate. Reports which joints
    /// saturated and which are at a position limit.
    #[inline]
    pub fn step(&mut self, tau_command: &JointVectorN<N>) -> StepReport<N> {
        self.step_with_external(tau_command, None)
    }

    /// Like [`Plant::step`], with generalized torques `external` (N·m) from forces the world
    /// exerts on the arm added after saturation and friction: they are no motor's, so no
    /// drive clips them, and [`Plant::applied_torque`] leaves them out. None steps exactly as
    /// [`Plant::step`].
    #[inline]
    pub fn step_with_external(
        &mut self,
        tau_command: &JointVectorN<N>,
        external: Option<&JointVectorN<N>>,
    ) -> StepReport<N> {
        assert!(
            tau_command.iter().all(|t| t.is_finite()),
            "torque command must be finite, got {:?}",
            tau_command.as_slice()
        );
        let mut report = StepReport::default();
        let qd0 = self.qd();
        let mut tau_sat = *tau_command;
        let mut explicit = JointVectorN::<N>::zeros();
        let mut damping = JointVectorN::<N>::zeros();
        for k in 0..N {
            if self.config.torque_saturation && tau_sat[k].abs() > self.max_torque[k] {
                tau_sat[k] = tau_sat[k].clamp(-self.max_torque[k], self.max_torque[k]);
                report.saturated[k] = true;
            }
            (explicit[k], damping[k]) = self.friction[k].linearised(qd0[k]);
        }
        let mut tau = tau_sat - explicit;
        if let Some(external) = external {
            tau += external;
        }

        match (self.config.route, self.config.coriolis) {
            (PlantRoute::Pipeline, _) => self.step_pipeline(&tau, &damping),
            (PlantRoute::Direct, Coriolis::Implicit) => self.step_direct_implicit(&tau, &damping),
            (PlantRoute::Direct, Coriolis::Explicit) => self.step_direct_explicit(&tau, &damping),
        }

        let q1 = self.q();
        let qd1 = self.qd();
        for k in 0..N {
            self.applied[k] = tau_sat[k] - (explicit[k] + damping[k] * qd1[k]);
            report.at_limit[k] = self.config.joint_limits
                && (q1[k] <= self.lower[k] + LIMIT_BAND_RAD || q1[k] >= self.upper[k] - LIMIT_BAND_RAD);
        }
        report
    }

    /// The joint axes in world coordinates, from the links' current poses.
    fn joint_axes(&self) -> [Vector; N] {
        let mb = self.multibody();
        let mut axes = [Vector::ZERO; N];
        for k in 0..N {
            let rot =
                mb.link(self.link_ids[k]).expect("link id read from the multibody").local_to_world().rotation;
            axes[k] = rot * self.axes_in_link[k];
        }
        axes
    }

    /// The pure torque on link k that, with its opposite on the parent, gives τₖ on joint k:
    /// τₖ·aₖ − τₖ₊₁·aₖ₊₁ (the fixed base would take −τ₁·a₁ and ignores it).
    fn link_torques(tau: &JointVectorN<N>, axes: &[Vector; N]) -> [Vector; N] {
        let mut torques = [Vector::ZERO; N];
        for k in 0..N {
            torques[k] = tau[k] * axes[k];
            if k + 1 < N {
                torques[k] -= tau[k + 1] * axes[k + 1];
            }
        }
        torques
    }

    /// The step through rapier's whole pipeline (the route before issue 22).
    fn step_pipeline(&mut self, tau: &JointVectorN<N>, damping: &JointVectorN<N>) {
        let torques = Self::link_torques(tau, &self.joint_axes());
        let mb_index = self.multibody_index();
        let mb =
            self.world.multibody_joints.get_multibody_mut(mb_index).expect("the plant's multibody exists");
        mb.damping_mut().copy_from(damping);
        for k in 0..N {
            let rb = self.world.bodies.get_mut(self.links[k]).expect("the plant's link bodies exist");
            // User torques persist across steps: replace, do not accumulate.
            rb.reset_torques(false);
            rb.add_torque(torques[k], false);
        }
        self.world.step();
    }

    /// The step through the multibody's own stages, in the pipeline's order (rapier 0.36.1,
    /// `init_solver_buffers_and_multibodies`, the staged solver's substep loop and
    /// `integrate_multibody_positions`), with the implicit Coriolis term: bit-identical q and q̇.
    #[inline]
    fn step_direct_implicit(&mut self, tau: &JointVectorN<N>, damping: &JointVectorN<N>) {
        let torques = Self::link_torques(tau, &self.joint_axes());
        let substeps = self.config.solver_iterations;
        let params = self.world.integration_parameters;
        let h = params.dt / substeps as f64;
        let gravity = self.world.gravity;
        let mb_index = self.multibody_index();
        let PhysicsWorld { bodies, multibody_joints, .. } = &mut self.world;
        for k in 0..N {
            let rb = bodies.get_mut(self.links[k]).expect("the plant's link bodies exist");
            // What a pipeline step makes of a user torque added to a zero one and of gravity
            // (`add_torque`, `compute_effective_force_and_torque`), operation for operation.
            let torque = if torques[k] != Vector::ZERO { Vector::ZERO + torques[k] } else { Vector::ZERO };
            let force = Vector::ZERO + gravity * rb.mass_properties().effective_mass() * rb.gravity_scale();
            rb.set_effective_force_and_torque(force, torque);
        }
        let mb = multibody_joints.get_multibody_mut(mb_index).expect("the plant's multibody exists");
        mb.damping_mut().copy_from(damping);
        mb.update_velocities(bodies);
        mb.update_mass_matrix(h, bodies);
        mb.update_acceleration(h, bodies);
        let mut increment = JointVectorN::<N>::zeros();
        increment.axpy(h, &mb.generalized_acceleration(), 0.0);
        let mut v = JointVectorN::<N>::zeros();
        v.copy_from(&mb.generalized_velocity());
        for substep in 0..substeps {
            let last = substep + 1 == substeps;
            v += increment;
            let q = coordinates(mb, &self.link_ids);
            self.rows.build(&self.limits, &q, |e| {
                mb.inv_augmented_mass().solve_mut(e);
            });
            if !self.rows.is_empty() {
                for _ in 0..params.num_internal_pgs_iterations {
                    self.rows.solve(&mut v, false);
                }
            }
            mb.generalized_velocity_mut().copy_from(&v);
            mb.integrate(h);
            mb.forward_kinematics(bodies, false);
            // The pipeline writes the next positions between substeps and the positions after
            // the last; the world mass properties follow the links each time.
            mb.update_rigid_bodies_internal(bodies, true, !last, false);
            if !last {
                mb.update_velocities(bodies);
                mb.update_mass_matrix(h, bodies);
                mb.update_acceleration(h, bodies);
                increment.axpy(h, &mb.generalized_acceleration(), 0.0);
            }
            if !self.rows.is_empty() {
                for _ in 0..params.num_internal_stabilization_iterations {
                    self.rows.solve(&mut v, true);
                }
            }
        }
        mb.generalized_velocity_mut().copy_from(&v);
    }

    /// The step with the explicit Coriolis term: per substep of length h,
    /// q̈ = (M + armature + h·D)⁻¹(τ − C(q, q̇)q̇ − g(q) − D q̇) from the plant model's RNEA
    /// (M by the composite-rigid-body algorithm, one LU of a 6×6), the limit rows on that
    /// matrix, and rapier's semi-implicit Euler update of the joint coordinates. No forward
    /// kinematics: nothing here reads the link poses (q and q̇ are the joint coordinates, and
    /// `set_state` runs it), so the rapier bodies keep the pose of the last `set_state`.
    #[inline]
    fn step_direct_explicit(&mut self, tau: &JointVectorN<N>, damping: &JointVectorN<N>) {
        let substeps = self.config.solver_iterations;
        let params = self.world.integration_parameters;
        let h = params.dt / substeps as f64;
        let mb_index = self.multibody_index();
        let mb =
            self.world.multibody_joints.get_multibody_mut(mb_index).expect("the plant's multibody exists");
        mb.damping_mut().copy_from(damping);
        let mut v = JointVectorN::<N>::zeros();
        v.copy_from(&mb.generalized_velocity());
        for _ in 0..substeps {
            let q = coordinates(mb, &self.link_ids);
            let (mut m, bias) = crba::mass_and_bias(&self.model, &self.inertias, &q, &v);
            for k in 0..N {
                m[(k, k)] += h * damping[k];
            }
            let lu = m.lu();
            let mut qdd = tau - bias - damping.component_mul(&v);
            lu.solve_mut(&mut qdd);
            v += h * qdd;
            self.rows.build(&self.limits, &q, |e| {
                lu.solve_mut(e);
            });
            if !self.rows.is_empty() {
                for _ in 0..params.num_internal_pgs_iterations {
                    self.rows.solve(&mut v, false);
                }
            }
            mb.generalized_velocity_mut().copy_from(&v);
            mb.integrate(h);
            if !self.rows.is_empty() {
                for _ in 0..params.num_internal_stabilization_iterations {
                    self.rows.solve(&mut v, true);
                }
            }
        }
        mb.generalized_velocity_mut().copy_from(&v);
    }

    fn multibody_index(&self) -> MultibodyIndex {
        multibody_index(&self.world, self.links[0]).expect("link 1 is in the multibody")
    }

    fn multibody(&self) -> &Multibody {
        multibody(&self.world, self.links[0])
    }
}

/// The joint coordinates (rad), generalized order, read from the links' joints.
#[inline]
fn coordinates<const N: usize>(mb: &Multibody, link_ids: &[usize; N]) -> JointVectorN<N> {
    JointVectorN::<N>::from_fn(|k, _| {
        mb.link(link_ids[k]).expect("link id read from the multibody").joint().coords()[ANG_X]
    })
}

fn check_config(config: &PlantConfig, dt: f64) -> Result<()> {
    let bad = |field: &str, reason: String| {
        Err(Error::Config { what: "plant config".into(), field: field.into(), reason })
    };
    if config.coriolis == Coriolis::Explicit && config.route == PlantRoute::Pipeline {
        return bad(
            "coriolis",
            "\"explicit\" needs route = \"direct\" (the pipeline has only rapier's implicit term)".into(),
        );
    }
    if !(dt.is_finite() && dt > 0.0) {
        return bad("dt", format!("must be a positive time step (s), got {dt}"));
    }
    if config.solver_iterations == 0 {
        return bad("solver_iterations", "must be at least 1".into());
    }
    if !(config.friction_scale.is_finite() && config.friction_scale >= 0.0) {
        return bad(
            "friction_scale",
            format!("must be finite and non-negative, got {}", config.friction_scale),
        );
    }
    if let Some(f) = config.coulomb_fraction_of_max_torque {
        if !(f.is_finite() && f >= 0.0) {
            return bad(
                "coulomb_fraction_of_max_torque",
                format!("must be finite and non-negative, got {f}"),
            );
        }
    }
    if !(config.coulomb_smoothing_rad_s.is_finite() && config.coulomb_smoothing_rad_s > 0.0) {
        return bad(
            "coulomb_smoothing_rad_s",
            format!("must be a positive velocity (rad/s), got {}", config.coulomb_smoothing_rad_s),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, UnitQuaternion, Vector3};

    use super::*;
    use crate::physics::DEFAULT_DT_S;
    use crate::robot::link_poses;
    use crate::robot::JointVector;

    fn model() -> RobotModel {
        RobotModel::from_urdf_file(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/urdf/tx90.urdf"
        )))
        .expect("the project URDF loads")
    }

    fn to_na(v: Vector) -> Vector3<f64> {
        Vector3::new(v.x, v.y, v.z)
    }

    #[test]
    fn rapier_bodies_sit_where_the_model_puts_the_links() {
        let model = model();
        let mut plant = Plant::<DOF>::new(&model, &PlantConfig::default(), DEFAULT_DT_S).unwrap();
        let q = JointVector::from([0.3, -0.5, 1.2, 0.4, -0.7, 0.2]);
        plant.set_state(&q, &JointVector::zeros()).unwrap();
        assert!((plant.q() - q).amax() < 1e-12);
        let poses = link_poses(&model, &q);
        for k in 0..DOF {
            let rb = &plant.world.bodies[plant.links[k]];
            let pose = rb.position();
            let expected = &poses[k];
            assert!(
                (to_na(pose.translation) - expected.translation.vector).norm() < 1e-12,
                "link {k} origin"
            );
            let rot = UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
                pose.rotation.w,
                pose.rotation.x,
                pose.rotation.y,
                pose.rotation.z,
            ));
            assert!(rot.angle_to(&expected.rotation) < 1e-12, "link {k} orientation");
            let com = expected * nalgebra::Point3::from(model.joints[k].inertial.com);
            assert!((to_na(rb.center_of_mass()) - com.coords).norm() < 1e-12, "link {k} centre of mass");
        }
    }

    #[test]
    fn rapier_mass_properties_are_the_models() {
        let model = model();
        let plant = Plant::<DOF>::new(&model, &PlantConfig::default(), DEFAULT_DT_S).unwrap();
        for k in 0..DOF {
            let mprops = &plant.world.bodies[plant.links[k]].mass_properties().local_mprops;
            let inertial = &model.joints[k].inertial;
            assert!(
                (mprops.mass() - inertial.mass).abs() < 1e-12 * inertial.mass,
                "{} vs {}",
                mprops.mass(),
                inertial.mass
            );
            assert!((to_na(mprops.local_com) - inertial.com).norm() < 1e-15);
            let i = mprops.reconstruct_inertia_matrix();
            let i = Matrix3::from_fn(|r, c| i.col(c)[r]);
            assert!(
                (i - inertial.inertia).norm() < 1e-12 * inertial.inertia.norm(),
                "link {k}: {i} vs {}",
                inertial.inertia
            );
        }
    }

    #[test]
    fn generalized_vectors_are_six_joints_without_default_damping() {
        let model = model();
        let plant = Plant::<DOF>::new(&model, &PlantConfig::default(), DEFAULT_DT_S).unwrap();
        let mb = plant.multibody();
        assert_eq!(mb.ndofs(), DOF);
        assert_eq!(plant.dofs, [0, 1, 2, 3, 4, 5]);
        assert!(mb.damping().iter().all(|&d| d == 0.0));
    }

    #[test]
    fn joint_axes_in_world_match_the_model_jacobian() {
        let model = model();
        let mut plant = Plant::<DOF>::new(&model, &PlantConfig::default(), DEFAULT_DT_S).unwrap();
        let q = JointVector::from([-1.0, 0.6, -0.4, 1.5, 1.0, -2.0]);
        plant.set_state(&q, &JointVector::zeros()).unwrap();
        let poses = link_poses(&model, &q);
        let mb = plant.multibody();
        for k in 0..DOF {
            let link = mb.link(plant.link_ids[k]).unwrap();
            let axis = link.local_to_world().rotation * plant.axes_in_link[k];
            let expected = poses[k].rotation * model.joints[k].axis.into_inner();
            assert!((to_na(axis) - expected).norm() < 1e-12, "joint {k}");
        }
    }
}
