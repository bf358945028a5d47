//! The scenario's `[safety]` table: which constraints are measured, and each field's
//! influence distance ρ₀, gain η and clearance.
//!
//! Every sub-table is optional; an absent one is not measured at all. A present one is
//! always measured (its margin is reported); `enabled = false` only switches its field off.

use serde::{Deserialize, Serialize};

use crate::field_check::{finite, non_negative, positive};

/// Potential fields added after the law (scenario `[safety]` table). Default: nothing measured.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SafetySpec {
    /// The elbow singularity q3 = 0 (`[safety.singularity]`). Default: absent.
    pub singularity: Option<SingularitySpec>,
    /// The table top, a horizontal plane every moving link except the turret stays above
    /// (`[safety.table]`). Default: absent.
    pub table: Option<TableSpec>,
    /// Clearance between non-adjacent link capsules (`[safety.self_collision]`). Default: absent.
    pub self_collision: Option<SelfCollisionSpec>,
    /// Obstacles, each a sphere or an axis-aligned box (`[[safety.obstacle]]`). Default: none.
    pub obstacle: Vec<ObstacleSpec>,
    /// Also run every law with every field switched off (variant `fields_off`, the margins
    /// still measured), to show what the fields prevent. Default: false.
    pub compare_fields_off: bool,
}

impl SafetySpec {
    /// The same constraints, measured, with every field switched off.
    pub fn fields_off(&self) -> SafetySpec {
        let mut off = self.clone();
        if let Some(s) = &mut off.singularity {
            s.enabled = false;
        }
        if let Some(t) = &mut off.table {
            t.enabled = false;
        }
        if let Some(c) = &mut off.self_collision {
            c.enabled = false;
        }
        for o in &mut off.obstacle {
            o.enabled = false;
        }
        off.compare_fields_off = false;
        off
    }
}

/// The elbow singularity as a joint-space constraint: margin = |q3| − `clearance_rad`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SingularitySpec {
    /// Whether the field acts (the margin is measured either way). Default: true.
    pub enabled: bool,
    /// ρ₀: the field acts while the margin is below this (rad). Default: 0.3.
    pub influence_rad: f64,
    /// η: field gain (rad⁴/s, so that q̇ is in rad/s). Default: 0.001.
    pub gain: f64,
    /// |q3| below this counts as reaching the singularity (rad). Default: 0.1.
    pub clearance_rad: f64,
}

impl Default for SingularitySpec {
    fn default() -> Self {
        Self { enabled: true, influence_rad: 0.3, gain: 1e-3, clearance_rad: 0.1 }
    }
}

/// The table top: the plane z = `height_m` in the base frame, the arm above it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TableSpec {
    /// Whether the field acts (the margin is measured either way). Default: true.
    pub enabled: bool,
    /// Height of the table top in the base frame (m). Default: 0.0 (the base stands on it).
    pub height_m: f64,
    /// ρ₀: the field acts while the margin is below this (m). Default: 0.15.
    pub influence_m: f64,
    /// η: field gain (m²·rad²/s, so that q̇ is in rad/s). Default: 0.002.
    pub gain: f64,
    /// Distance to the table below which it counts as touched (m). Default: 0.02.
    pub clearance_m: f64,
}

impl Default for TableSpec {
    fn default() -> Self {
        Self { enabled: true, height_m: 0.0, influence_m: 0.15, gain: 2e-3, clearance_m: 0.02 }
    }
}

/// Clearance between the non-adjacent link capsules (the pairs in
/// [`super::capsules::SELF_COLLISION_PAIRS`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SelfCollisionSpec {
    /// Whether the field acts (the margin is measured either way). Default: true.
    pub enabled: bool,
    /// ρ₀: the field acts while the margin is below this (m). Default: 0.1.
    pub influence_m: f64,
    /// η: field gain (m²·rad²/s). Default: 0.001.
    pub gain: f64,
    /// Distance between capsules below which they count as touching (m). Default: 0.02.
    pub clearance_m: f64,
}

impl Default for SelfCollisionSpec {
    fn default() -> Self {
        Self { enabled: true, influence_m: 0.1, gain: 1e-3, clearance_m: 0.02 }
    }
}

/// The obstacle's shape, centred on its (possibly moving) centre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
pub enum ObstacleShapeSpec {
    /// A sphere (`shape = { kind = "sphere", radius_m = 0.1 }`).
    Sphere {
        /// Radius (m).
        radius_m: f64,
    },
    /// A box with its edges along the base axes (`shape = { kind = "box", half_extents_m = [..] }`).
    Box {
        /// Half-lengths along x, y, z (m).
        half_extents_m: [f64; 3],
    },
}

/// One obstacle (`[[safety.obstacle]]`). Its centre moves as
/// c(t) = `center_m` + `velocity_m_s`·t + `amplitude_m`·sin(2π t / `period_s`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObstacleSpec {
    /// Name of its reading. Default: `obstacle_<k>`, k its 1-based position in the list.
    pub name: Option<String>,
    /// Shape. Default: a sphere of radius 0.1 m.
    pub shape: ObstacleShapeSpec,
    /// Centre at t = 0 in the base frame (m). Default: [0.6, 0.0, 0.6].
    pub center_m: [f64; 3],
    /// Constant velocity of the centre (m/s). Default: [0, 0, 0].
    pub velocity_m_s: [f64; 3],
    /// Amplitude of the sinusoidal motion of the centre (m). Default: [0, 0, 0].
    pub amplitude_m: [f64; 3],
    /// Period of the sinusoidal motion (s). Default: 4.0.
    pub period_s: f64,
    /// Whether the field acts (the margin is measured either way). Default: true.
    pub enabled: bool,
    /// ρ₀: the field acts while the margin is below this (m). Default: 0.15.
    pub influence_m: f64,
    /// η: field gain (m²·rad²/s). Default: 0.002.
    pub gain: f64,
    /// Distance to the obstacle below which it counts as touched (m). Default: 0.02.
    pub clearance_m: f64,
}

impl Default for ObstacleSpec {
    fn default() -> Self {
        Self {
            name: None,
            shape: ObstacleShapeSpec::Sphere { radius_m: 0.1 },
            center_m: [0.6, 0.0, 0.6],
            velocity_m_s: [0.0; 3],
            amplitude_m: [0.0; 3],
            period_s: 4.0,
            enabled: true,
            influence_m: 0.15,
            gain: 2e-3,
            clearance_m: 0.02,
        }
    }
}

impl ObstacleSpec {
    /// The name of this obstacle's reading, given its 0-based index in the list.
    pub fn reading_name(&self, index: usize) -> String {
        self.name.clone().unwrap_or_else(|| format!("obstacle_{}", index + 1))
    }
}

/// ρ₀ > 0, η ≥ 0, clearance ≥ 0, for the table `at` (e.g. `safety.table`).
fn check_field(
    at: &str,
    unit: &str,
    influence: f64,
    gain: f64,
    clearance: f64,
) -> Result<(), (String, String)> {
    positive(&format!("{at}.influence_{unit}"), influence)?;
    non_negative(&format!("{at}.gain"), gain)?;
    non_negative(&format!("{at}.clearance_{unit}"), clearance)
}

impl SafetySpec {
    /// Check every field; the error names it (e.g. `safety.table.influence_m`).
    pub fn check(&self) -> Result<(), (String, String)> {
        if let Some(s) = &self.singularity {
            check_field("safety.singularity", "rad", s.influence_rad, s.gain, s.clearance_rad)?;
            if s.clearance_rad >= std::f64::consts::PI {
                return Err((
                    "safety.singularity.clearance_rad".into(),
                    format!("must be below π (|q3| ≤ π), got {}", s.clearance_rad),
                ));
            }
        }
        if let Some(t) = &self.table {
            finite("safety.table.height_m", t.height_m)?;
            check_field("safety.table", "m", t.influence_m, t.gain, t.clearance_m)?;
        }
        if let Some(c) = &self.self_collision {
            check_field("safety.self_collision", "m", c.influence_m, c.gain, c.clearance_m)?;
        }
        let mut names = std::collections::BTreeSet::new();
        for (k, o) in self.obstacle.iter().enumerate() {
            let at = format!("safety.obstacle.{k}");
            let name = o.reading_name(k);
            if name.is_empty() || !names.insert(name.clone()) {
                return Err((format!("{at}.name"), format!("must be non-empty and unique, got \"{name}\"")));
            }
            if ["singularity", "table", "self_collision"].contains(&name.as_str()) {
                return Err((format!("{at}.name"), format!("\"{name}\" is the name of another constraint")));
            }
            match &o.shape {
                ObstacleShapeSpec::Sphere { radius_m } => {
                    positive(&format!("{at}.shape.radius_m"), *radius_m)?
                }
                ObstacleShapeSpec::Box { half_extents_m } => {
                    for (i, h) in half_extents_m.iter().enumerate() {
                        positive(&format!("{at}.shape.half_extents_m.{i}"), *h)?;
                    }
                }
            }
            for i in 0..3 {
                finite(&format!("{at}.center_m.{i}"), o.center_m[i])?;
                finite(&format!("{at}.velocity_m_s.{i}"), o.velocity_m_s[i])?;
                finite(&format!("{at}.amplitude_m.{i}"), o.amplitude_m[i])?;
            }
            positive(&format!("{at}.period_s"), o.period_s)?;
            check_field(&at, "m", o.influence_m, o.gain, o.clearance_m)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_measures_nothing_and_passes() {
        let s = SafetySpec::default();
        assert!(s.singularity.is_none() && s.table.is_none() && s.self_collision.is_none());
        assert!(s.obstacle.is_empty());
        assert_eq!(s.check(), Ok(()));
    }

    #[test]
    fn toml_tables_parse_with_defaults_filled_in() {
        let text = r#"
            [singularity]
            gain = 0.01
            [table]
            height_m = -0.1
            [[obstacle]]
            shape = { kind = "box", half_extents_m = [0.1, 0.2, 0.3] }
            center_m = [0.5, 0.1, 0.4]
            [[obstacle]]
            name = "person"
        "#;
        let s: SafetySpec = toml::from_str(text).unwrap();
        assert_eq!(s.singularity.as_ref().unwrap().gain, 0.01);
        assert_eq!(s.singularity.as_ref().unwrap().influence_rad, 0.3);
        assert_eq!(s.table.as_ref().unwrap().height_m, -0.1);
        assert!(s.self_collision.is_none());
        assert_eq!(s.obstacle[0].reading_name(0), "obstacle_1");
        assert_eq!(s.obstacle[1].reading_name(1), "person");
        assert_eq!(s.check(), Ok(()));
    }

    #[test]
    fn unknown_fields_are_rejected() {
        assert!(toml::from_str::<SafetySpec>("[table]\nheight = 0.1").is_err());
        assert!(toml::from_str::<SafetySpec>("[tabel]").is_err());
    }

    #[test]
    fn errors_name_the_field() {
        let field = |s: SafetySpec| s.check().unwrap_err().0;
        let mut s = SafetySpec {
            table: Some(TableSpec { influence_m: 0.0, ..Default::default() }),
            ..Default::default()
        };
        assert_eq!(field(s.clone()), "safety.table.influence_m");
        s.table = Some(TableSpec { height_m: f64::NAN, ..Default::default() });
        assert_eq!(field(s.clone()), "safety.table.height_m");
        let s = SafetySpec {
            singularity: Some(SingularitySpec { gain: -1.0, ..Default::default() }),
            ..Default::default()
        };
        assert_eq!(field(s), "safety.singularity.gain");
        let s = SafetySpec {
            self_collision: Some(SelfCollisionSpec { clearance_m: -0.1, ..Default::default() }),
            ..Default::default()
        };
        assert_eq!(field(s), "safety.self_collision.clearance_m");
        let s = SafetySpec {
            obstacle: vec![ObstacleSpec::default(), ObstacleSpec { period_s: 0.0, ..Default::default() }],
            ..Default::default()
        };
        assert_eq!(field(s), "safety.obstacle.1.period_s");
        let s = SafetySpec {
            obstacle: vec![ObstacleSpec {
                shape: ObstacleShapeSpec::Box { half_extents_m: [0.1, 0.0, 0.1] },
                ..Default::default()
            }],
            ..Default::default()
        };
        assert_eq!(field(s), "safety.obstacle.0.shape.half_extents_m.1");
        let named = |n: &str| ObstacleSpec { name: Some(n.into()), ..Default::default() };
        let s = SafetySpec { obstacle: vec![named("a"), named("a")], ..Default::default() };
        assert_eq!(field(s), "safety.obstacle.1.name");
        let s = SafetySpec { obstacle: vec![named("table")], ..Default::default() };
        assert_eq!(field(s), "safety.obstacle.0.name");
    }
}
