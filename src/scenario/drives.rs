//! `[robot.drives]`: what a URDF does not say about an arm's drives (gear ratios, rotor
//! inertia, rated torques and speeds, friction), given per joint in the scenario, and where each
//! value of the arm's model came from (the URDF, the table, or the default 0), as `check --json`
//! states. The plant's `[plant]` friction settings (`friction`, `friction_scale`,
//! `coulomb_fraction_of_max_torque`) act on these values, as on the URDF's.

use serde::{Deserialize, Serialize};

use super::source::Scenario;
use crate::error::Result;
use crate::robot::{Joint, RobotModel};

/// The scenario's drive table: one value per joint, base to tip, for each key given; a key not
/// given keeps the URDF's value (or its default).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrivesSpec {
    /// Gear ratio N of each drive (> 0); with `rotor_inertia_kg_m2`, the armature J_m·N²
    /// replaces the URDF's `<transmission>` one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gear_ratio: Option<Vec<f64>>,
    /// Rotor inertia J_m of each drive (kg·m², ≥ 0), motor side; given with `gear_ratio`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_inertia_kg_m2: Option<Vec<f64>>,
    /// Rated joint torque (N·m, > 0), replacing `<limit effort>`: the plant clips at it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque_nm: Option<Vec<f64>>,
    /// Rated joint speed (rad/s, > 0), replacing `<limit velocity>`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed_rad_s: Option<Vec<f64>>,
    /// Viscous friction (N·m·s/rad, ≥ 0), replacing `<dynamics damping>`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscous_nm_s_per_rad: Option<Vec<f64>>,
    /// Coulomb friction (N·m, ≥ 0), replacing `<dynamics friction>`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coulomb_nm: Option<Vec<f64>>,
}

/// One joint's drive data in the arm's model (the plant's and the controller's), each value with
/// where it came from; `[plant]`'s friction settings then act on the friction values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveRow {
    /// The joint's URDF name.
    pub joint: String,
    /// Rated torque (N·m).
    pub max_torque_nm: Sourced,
    /// Rated speed (rad/s).
    pub max_speed_rad_s: Sourced,
    /// Reflected rotor inertia J_m·N² (kg·m²), on M(q)'s diagonal.
    pub armature_kg_m2: Sourced,
    /// Viscous friction (N·m·s/rad).
    pub viscous_nm_s_per_rad: Sourced,
    /// Coulomb friction (N·m).
    pub coulomb_nm: Sourced,
}

/// A value and its source.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sourced {
    /// The value.
    pub value: f64,
    /// `urdf <…>`, `scenario robot.drives.<key>` or `default 0 (…)`.
    pub from: String,
}

/// The table's keys, checked against the arm: each `Some` has one valid value per joint.
struct Checked {
    gear: Option<Vec<f64>>,
    rotor: Option<Vec<f64>>,
    torque: Option<Vec<f64>>,
    speed: Option<Vec<f64>>,
    viscous: Option<Vec<f64>>,
    coulomb: Option<Vec<f64>>,
}

/// Read and check the scenario's table. An error names the key and why (a count that is not
/// the arm's joints, a value out of range, a gear ratio without a rotor inertia, a Coulomb
/// friction that `[plant]` would override).
fn checked(scenario: &Scenario, model: &RobotModel) -> Result<Checked> {
    let table = scenario.spec.robot.drives.clone().unwrap_or_default();
    let n = model.dof();
    let read = |key: &str, values: &Option<Vec<f64>>, positive: bool| -> Result<Option<Vec<f64>>> {
        let Some(v) = values else { return Ok(None) };
        let field = format!("robot.drives.{key}");
        if v.len() != n {
            return Err(
                scenario.error(&field, format!("{} values for the {n} joints of {}", v.len(), model.name))
            );
        }
        let ok = |x: f64| x.is_finite() && if positive { x > 0.0 } else { x >= 0.0 };
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !ok(**x)) {
            let need = if positive { "finite and positive" } else { "finite and non-negative" };
            return Err(scenario.error(&field, format!("joint {} is {x}; it must be {need}", i + 1)));
        }
        Ok(Some(v.clone()))
    };
    let c = Checked {
        gear: read("gear_ratio", &table.gear_ratio, true)?,
        rotor: read("rotor_inertia_kg_m2", &table.rotor_inertia_kg_m2, false)?,
        torque: read("max_torque_nm", &table.max_torque_nm, true)?,
        speed: read("max_speed_rad_s", &table.max_speed_rad_s, true)?,
        viscous: read("viscous_nm_s_per_rad", &table.viscous_nm_s_per_rad, false)?,
        coulomb: read("coulomb_nm", &table.coulomb_nm, false)?,
    };
    if c.coulomb.is_some() && scenario.spec.plant.coulomb_fraction_of_max_torque.is_some() {
        return Err(scenario.error(
            "robot.drives.coulomb_nm",
            "plant.coulomb_fraction_of_max_torque sets the plant's Coulomb friction instead; give one of them",
        ));
    }
    if c.gear.is_some() != c.rotor.is_some() {
        let (given, missing) = if c.gear.is_some() {
            ("gear_ratio", "rotor_inertia_kg_m2")
        } else {
            ("rotor_inertia_kg_m2", "gear_ratio")
        };
        return Err(scenario.error(
            &format!("robot.drives.{given}"),
            format!("the armature J_m·N² needs robot.drives.{missing} too"),
        ));
    }
    Ok(c)
}

/// Apply the scenario's `[robot.drives]` to `model` and say where every joint's drive values
/// come from; an error as [`checked`] gives it.
pub fn apply(scenario: &Scenario, model: &mut RobotModel) -> Result<Vec<DriveRow>> {
    let c = checked(scenario, model)?;
    let mut rows = Vec::with_capacity(model.dof());
    for (i, j) in model.joints.iter_mut().enumerate() {
        let row = row_of(&c, i, j);
        j.max_torque = row.max_torque_nm.value;
        j.max_speed = row.max_speed_rad_s.value;
        j.armature = row.armature_kg_m2.value;
        j.viscous = row.viscous_nm_s_per_rad.value;
        j.coulomb = row.coulomb_nm.value;
        rows.push(row);
    }
    Ok(rows)
}

/// Joint `i`'s row: the table's value where it has one, else the URDF's (or its default).
fn row_of(c: &Checked, i: usize, j: &Joint) -> DriveRow {
    let pick = |values: &Option<Vec<f64>>, key: &str, urdf: f64, urdf_from: String| match values {
        Some(v) => Sourced { value: v[i], from: format!("scenario robot.drives.{key}") },
        None => Sourced { value: urdf, from: urdf_from },
    };
    let dynamics = |tag: &str| {
        if j.sources.dynamics {
            format!("urdf <dynamics {tag}> (0 where the attribute is absent)")
        } else {
            "default 0 (no <dynamics>)".to_string()
        }
    };
    let armature = |from: &str| Sourced { value: j.armature, from: from.into() };
    DriveRow {
        joint: j.name.clone(),
        max_torque_nm: pick(&c.torque, "max_torque_nm", j.max_torque, "urdf <limit effort>".into()),
        max_speed_rad_s: pick(&c.speed, "max_speed_rad_s", j.max_speed, "urdf <limit velocity>".into()),
        armature_kg_m2: match (&c.gear, &c.rotor) {
            (Some(g), Some(r)) => Sourced {
                value: r[i] * g[i] * g[i],
                from: "scenario robot.drives.rotor_inertia_kg_m2 × gear_ratio²".into(),
            },
            _ if j.sources.transmission && j.sources.rotor_inertia => armature("urdf <transmission>"),
            _ if j.sources.transmission => armature("default 0 (<transmission> without <rotorInertia>)"),
            _ => armature("default 0 (no <transmission>)"),
        },
        viscous_nm_s_per_rad: pick(&c.viscous, "viscous_nm_s_per_rad", j.viscous, dynamics("damping")),
        coulomb_nm: pick(&c.coulomb, "coulomb_nm", j.coulomb, dynamics("friction")),
    }
}
