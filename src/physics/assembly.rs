//! The plant's rapier world, assembled from the project's model: a fixed base, n dynamic
//! links with the model's inertials, n revolute multibody joints with the model's frames,
//! axes and (if enabled) limits, and the ids the plant steps the multibody by.

// Per-joint arrays (bodies, axes, ids, limits) are walked together by joint index.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rapier3d_f64::dynamics::{
    GenericJointBuilder, JointAxesMask, JointAxis, MassProperties, Multibody, MultibodyIndex,
    RigidBodyBuilder, RigidBodyHandle,
};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::pipeline::PhysicsWorld;

use super::config::PlantConfig;
use super::friction::JointFriction;
use super::limit_rows::JointLimit;
use crate::error::{Error, Result};
use crate::robot::{Inertial, Joint, RobotModel};

/// Index of a revolute joint's angle in rapier's per-joint spatial coordinates: the angular
/// X coordinate, since a rapier revolute joint turns about its local frames' X axis.
pub(super) const ANG_X: usize = 3;

/// The assembled world and what the plant needs to step it.
pub(super) struct Assembly<const N: usize> {
    /// The world: the base, the links and the multibody joining them.
    pub world: PhysicsWorld,
    /// Rigid bodies of the N moving links, base to tip.
    pub links: [RigidBodyHandle; N],
    /// Each link's id inside the multibody.
    pub link_ids: [usize; N],
    /// Each joint's index in the multibody's generalized vectors (0 to N − 1, in order).
    pub dofs: [usize; N],
    /// Joint axes in their child link frames.
    pub axes_in_link: [Vector; N],
    /// Each joint's friction (none when friction is off).
    pub friction: [JointFriction; N],
    /// The joints' position limits as rapier holds them, base to tip (empty when limits are off).
    pub limits: Vec<JointLimit>,
}

/// Assemble the world of `model` (N joints, checked by the caller) for steps of `dt`.
pub(super) fn assemble<const N: usize>(
    model: &RobotModel,
    config: &PlantConfig,
    dt: f64,
) -> Result<Assembly<N>> {
    let mut world = new_world(model, config, dt);
    let (links, axes_in_link, friction) = insert_chain(&mut world, model, config)?;
    settle(&mut world, &links)?;
    let link_ids = link_ids(&world, &links)?;
    let mb = multibody(&world, links[0]);
    let dofs = link_ids.map(|id| mb.link(id).expect("link id read from the multibody").assembly_id());
    // The direct step indexes q, q̇ and τ in one order: the model's joints are the
    // multibody's generalized coordinates, in order.
    if dofs.iter().enumerate().any(|(k, &d)| d != k) {
        return Err(Error::Physics {
            what: "multibody".into(),
            reason: format!("generalized coordinates {dofs:?} are not the joints in order"),
        });
    }
    let mut limits = Vec::with_capacity(N);
    if config.joint_limits {
        let substep_dt = dt / config.solver_iterations as f64;
        for k in 0..N {
            let data = &mb.link(link_ids[k]).expect("link id read from the multibody").joint().data;
            let bounds = [data.limits[ANG_X].min, data.limits[ANG_X].max];
            limits.push(JointLimit::new(dofs[k], bounds, &data.softness, substep_dt));
        }
    }
    // The drives' reflected rotor inertia (the model's `armature`) on each joint's DoF:
    // rapier adds it to the augmented mass's diagonal, as the model adds it to M(q).
    let mb_index = multibody_index(&world, links[0]).expect("the plant's multibody exists");
    let mb = world.multibody_joints.get_multibody_mut(mb_index).expect("the plant's multibody exists");
    for (k, joint) in model.joints.iter().enumerate() {
        mb.armature_mut()[dofs[k]] = joint.armature;
    }
    Ok(Assembly { world, links, link_ids, dofs, axes_in_link, friction, limits })
}

/// An empty world with the model's gravity and the configured step.
fn new_world(model: &RobotModel, config: &PlantConfig, dt: f64) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = vec_to_rapier(&model.gravity);
    world.integration_parameters.dt = dt;
    world.integration_parameters.num_solver_iterations = config.solver_iterations;
    // No colliders: CCD has nothing to do.
    world.integration_parameters.max_ccd_substeps = 0;
    world
}

/// Insert the fixed base and, base to tip, each link and the multibody joint to its parent;
/// the links, their joint axes and the joints' friction.
fn insert_chain<const N: usize>(
    world: &mut PhysicsWorld,
    model: &RobotModel,
    config: &PlantConfig,
) -> Result<([RigidBodyHandle; N], [Vector; N], [JointFriction; N])> {
    let base = world.insert_body(RigidBodyBuilder::fixed().can_sleep(false));
    let mut parent = base;
    let mut base_from_link = nalgebra::Isometry3::identity();
    let mut links = [base; N];
    let mut axes_in_link = [Vector::X; N];
    let mut friction = [JointFriction::NONE; N];
    for (k, joint) in model.joints.iter().enumerate() {
        base_from_link *= joint.parent_from_joint;
        let body = RigidBodyBuilder::dynamic()
            .pose(iso_to_rapier(&base_from_link))
            .additional_mass_properties(mass_properties(&joint.name, &joint.inertial)?)
            .can_sleep(false);
        let child = world.insert_body(body);

        // rapier's revolute joint turns about the X axis of its two local frames. Frame 1 sits
        // at the joint frame in the parent, frame 2 at the child's origin; both carry a rotation
        // taking X onto the joint axis, so body_to_parent = parent_from_joint · Rot(axis, q).
        let x_to_axis = pose_from_rotation(&rotation_x_to(&joint.axis));
        let mut data = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
            .local_frame1(iso_to_rapier(&joint.parent_from_joint) * x_to_axis)
            .local_frame2(x_to_axis)
            .contacts_enabled(false);
        if config.joint_limits {
            data = data.limits(JointAxis::AngX, [joint.lower, joint.upper]);
        }
        world.multibody_joints.insert(parent, child, data.build(), true).ok_or_else(|| Error::Physics {
            what: format!("joint {}", joint.name),
            reason: "rapier refused the multibody joint".into(),
        })?;

        links[k] = child;
        axes_in_link[k] = vec_to_rapier(&joint.axis);
        if config.friction {
            friction[k] = joint_friction(joint, config);
        }
        parent = child;
    }
    Ok((links, axes_in_link, friction))
}

/// A joint's friction as configured: the URDF's (or a fraction of its torque limit, for
/// Coulomb), times the scale.
fn joint_friction(joint: &Joint, config: &PlantConfig) -> JointFriction {
    JointFriction {
        viscous: config.friction_scale * joint.viscous,
        coulomb: config.friction_scale
            * config.coulomb_fraction_of_max_torque.map_or(joint.coulomb, |f| f * joint.max_torque),
        smoothing: config.coulomb_smoothing_rad_s,
    }
}

/// Bring the new multibody to its final state at q = 0: the links' mass properties folded in,
/// forward kinematics run, N DoFs, rapier's default joint damping removed.
fn settle<const N: usize>(world: &mut PhysicsWorld, links: &[RigidBodyHandle; N]) -> Result<()> {
    // Until forward kinematics runs, rapier counts the fixed root as a free joint (6 extra
    // DoFs); the ids below are only final afterwards.
    let PhysicsWorld { bodies, colliders, multibody_joints, .. } = world;
    // rapier folds the additional mass properties in at the first step only; do it now so
    // the links' mass properties (and rapier's CoM offsets below) are right from the start.
    for &link in links {
        bodies
            .get_mut(link)
            .expect("link body just inserted")
            .recompute_mass_properties_from_colliders(colliders);
    }
    let mb_index = multibody_joints
        .rigid_body_link(links[0])
        .ok_or_else(|| Error::Physics {
            what: "multibody".into(),
            reason: "link 1 is not in a multibody".into(),
        })?
        .multibody;
    let mb = multibody_joints
        .get_multibody_mut(mb_index)
        .ok_or_else(|| Error::Physics { what: "multibody".into(), reason: "multibody not found".into() })?;
    mb.forward_kinematics(bodies, true);
    if mb.ndofs() != N {
        return Err(Error::Physics {
            what: "multibody".into(),
            reason: format!("has {} degrees of freedom after assembly, expected {N}", mb.ndofs()),
        });
    }
    // rapier gives every angular DoF a damping of 0.1 N·m·s/rad by default; the plant's
    // friction is its own.
    mb.damping_mut().fill(0.0);
    mb.update_rigid_bodies(bodies, true);
    Ok(())
}

/// Each link's id inside the multibody.
fn link_ids<const N: usize>(world: &PhysicsWorld, links: &[RigidBodyHandle; N]) -> Result<[usize; N]> {
    let mut ids = [0; N];
    for k in 0..N {
        ids[k] = world
            .multibody_joints
            .rigid_body_link(links[k])
            .ok_or_else(|| Error::Physics {
                what: format!("link {}", k + 1),
                reason: "not in the multibody".into(),
            })?
            .id;
    }
    Ok(ids)
}

/// The index of the multibody that `link` belongs to.
pub(super) fn multibody_index(world: &PhysicsWorld, link: RigidBodyHandle) -> Option<MultibodyIndex> {
    world.multibody_joints.rigid_body_link(link).map(|l| l.multibody)
}

/// The multibody that `link` belongs to.
pub(super) fn multibody(world: &PhysicsWorld, link: RigidBodyHandle) -> &Multibody {
    let index = multibody_index(world, link).expect("link 1 is in the multibody");
    world.multibody_joints.get_multibody(index).expect("the plant's multibody exists")
}

/// rapier mass properties of a link: mass, centre of mass and the inertia tensor about it,
/// diagonalised here (nalgebra's symmetric eigensolver, f64) into principal moments and a
/// right-handed principal frame.
fn mass_properties(name: &str, inertial: &Inertial) -> Result<MassProperties> {
    let eigen = inertial.inertia.symmetric_eigen();
    let mut axes: Matrix3<f64> = eigen.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    let moments = eigen.eigenvalues;
    if !(inertial.mass.is_finite() && inertial.mass > 0.0)
        || moments.iter().any(|m| !(m.is_finite() && *m > 0.0))
    {
        return Err(Error::Physics {
            what: format!("link of joint {name}"),
            reason: format!(
                "rapier needs a positive mass and principal moments, got mass {} and moments {:?}",
                inertial.mass,
                moments.as_slice()
            ),
        });
    }
    let frame = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(axes));
    Ok(MassProperties::with_principal_inertia_frame(
        vec_to_rapier(&inertial.com),
        inertial.mass,
        Vector::new(moments[0], moments[1], moments[2]),
        quat_to_rapier(&frame),
    ))
}

/// The rotation taking the X axis onto `axis` (a half turn about Z when `axis` is −X).
fn rotation_x_to(axis: &nalgebra::Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI))
}

fn vec_to_rapier(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn quat_to_rapier(q: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(q.i, q.j, q.k, q.w)
}

fn pose_from_rotation(q: &UnitQuaternion<f64>) -> Pose {
    Pose::from_rotation(quat_to_rapier(q))
}

fn iso_to_rapier(iso: &nalgebra::Isometry3<f64>) -> Pose {
    Pose::from_parts(vec_to_rapier(&iso.translation.vector), quat_to_rapier(&iso.rotation))
}
