//! A scenario that starts near an equilibrium: the start pose 10 mm / 10° from it, and the
//! text of a scenario file whose Table I pixels are that start's and the goal's.

use nalgebra::{Isometry3, Vector3, Vector6};

use super::flow::{retract, unbounded_pixels};
use super::report::Reach;
use super::seeds::in_view;
use crate::laws::Interaction;
use crate::robot::{solve_all, IkBranch};
use crate::scenario::{DesiredPoseChoice, Quad, ScenarioSpec};
use crate::vision::{Marker, StereoRig};

/// How far the start is from the equilibrium: 10 mm and 10°.
pub const START_OFFSET_M: f64 = 0.010;
/// See [`START_OFFSET_M`].
pub const START_OFFSET_DEG: f64 = 10.0;

/// The IK branches that reach `x`.
fn branches(reach: Reach, x: &Isometry3<f64>) -> Vec<IkBranch> {
    solve_all(reach.model, reach.frame, x)
        .map(|s| s.into_iter().map(|s| s.branch).collect())
        .unwrap_or_default()
}

/// A start [`START_OFFSET_M`] / [`START_OFFSET_DEG`] from `x`, in view, in an IK branch that
/// also reaches `goal` (the scenario's branch `preferred` if it can): the first of the
/// offsets along and about the signed base axes that qualifies.
pub fn start_near(
    rig: &StereoRig,
    marker: &Marker,
    reach: Reach,
    x: &Isometry3<f64>,
    goal: &Isometry3<f64>,
    preferred: IkBranch,
) -> Option<(Isometry3<f64>, IkBranch)> {
    let axes: Vec<Vector3<f64>> =
        [Vector3::x(), Vector3::y(), Vector3::z()].iter().flat_map(|a| [*a, -*a]).collect();
    let goal_branches = branches(reach, goal);
    let mut fallback = None;
    for v in &axes {
        for w in &axes {
            if v.dot(w).abs() > 0.5 {
                continue;
            }
            let dv = v * START_OFFSET_M;
            let dw = w * START_OFFSET_DEG.to_radians();
            let start = retract(x, &Vector6::new(dv.x, dv.y, dv.z, dw.x, dw.y, dw.z));
            if !in_view(rig, marker, &start) {
                continue;
            }
            let common: Vec<IkBranch> =
                branches(reach, &start).into_iter().filter(|b| goal_branches.contains(b)).collect();
            if common.contains(&preferred) {
                return Some((start, preferred));
            }
            if fallback.is_none() {
                fallback = common.first().map(|b| (start, *b));
            }
        }
    }
    fallback
}

/// The left-camera pixels of the marker at `x` (Table I's convention).
pub fn left_pixels(rig: &StereoRig, marker: &Marker, x: &Isometry3<f64>) -> Option<Quad> {
    let obs = unbounded_pixels(rig, marker, x)?;
    let mut q = [[0.0; 2]; 4];
    for (out, p) in q.iter_mut().zip(obs.left) {
        let p = p?;
        *out = [p.x, p.y];
    }
    Some(q)
}

/// What a written start file holds besides its base scenario.
#[derive(Debug, Clone)]
pub struct StartFile<'a> {
    /// Scenario name.
    pub name: &'a str,
    /// Its description.
    pub description: &'a str,
    /// The start's left pixels.
    pub initial: Quad,
    /// The goal's left pixels.
    pub desired: Quad,
    /// Which PnP pose of the desired pixels is the goal.
    pub desired_pose: DesiredPoseChoice,
    /// The IK branch both endpoints are solved in.
    pub branch: IkBranch,
    /// The URDF path as the written file must name it.
    pub urdf: &'a str,
    /// IBVS's interaction matrix.
    pub ibvs_interaction: Interaction,
}

/// The text of a self-contained scenario: the resolved `base` with the start file's
/// endpoints, branch, URDF and IBVS matrix, and without the parts that belong to the base
/// scenario's own story (claims, variants, setpoint changes, targets).
pub fn scenario_text(base: &ScenarioSpec, f: &StartFile) -> Result<String, toml::ser::Error> {
    let mut spec = base.clone();
    spec.name = f.name.to_string();
    spec.description = f.description.to_string();
    spec.robot.urdf = f.urdf.into();
    spec.robot.ik_branch = f.branch;
    spec.table_px.initial = f.initial;
    spec.table_px.desired = f.desired;
    spec.table_px.desired_pose = f.desired_pose;
    spec.law_settings.ibvs_interaction = f.ibvs_interaction;
    spec.claims.clear();
    spec.law_variants = Default::default();
    spec.setpoint_change = None;
    spec.target = None;
    // Pixels printed to full precision (shortest round trip), so the start and the goal are
    // the poses they were computed from.
    toml::to_string(&spec)
}
