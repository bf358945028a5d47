//! The drives of a URDF: each joint's `<transmission>` (ROS format) with its gear ratio
//! (`<mechanicalReduction>`) and this project's `<rotorInertia>` (kg·m², the motor's rotor
//! on the motor side), which urdf-rs does not read. The reflected rotor inertia, the
//! *armature* J_m·N², adds to the joint's diagonal of M(q) in the model and in the plant.
//!
//! ```xml
//! <transmission name="transmission_1">
//!   <type>transmission_interface/SimpleTransmission</type>
//!   <joint name="joint_1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
//!   <actuator name="motor_1">
//!     <mechanicalReduction>62.6111</mechanicalReduction>
//!     <rotorInertia>200e-6</rotorInertia>
//!   </actuator>
//! </transmission>
//! ```

use std::collections::BTreeMap;

use quick_xml::events::Event;
use quick_xml::Reader;

/// One joint's drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointDrive {
    /// Gear ratio N (motor turns per joint turn; its sign is the motor's direction).
    pub reduction: f64,
    /// Rotor inertia J_m of the motor about its own axis (kg·m²).
    pub rotor_inertia_kg_m2: f64,
    /// Whether the transmission has a `<rotorInertia>` (without one, J_m is 0).
    pub rotor_inertia_given: bool,
}

impl JointDrive {
    /// The reflected rotor inertia at the joint, J_m·N² (kg·m²).
    pub fn armature_kg_m2(&self) -> f64 {
        self.rotor_inertia_kg_m2 * self.reduction * self.reduction
    }
}

/// A transmission being read: its name, joint, reduction and rotor inertia so far.
type Partial = (String, Option<String>, Option<f64>, Option<f64>);

/// The drives of a URDF text, by joint name. A transmission without a rotor inertia has
/// none (armature 0); the error names the transmission and what is wrong.
pub fn read_drives(text: &str) -> Result<BTreeMap<String, JointDrive>, String> {
    let mut reader = Reader::from_str(text);
    let mut path: Vec<String> = Vec::new();
    let mut drives = BTreeMap::new();
    let mut current: Option<Partial> = None;
    loop {
        let event = reader.read_event().map_err(|e| format!("XML: {e}"))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
                if name == "transmission" {
                    let t = attribute(e, "name").unwrap_or_default();
                    current = Some((t, None, None, None));
                }
                if name == "joint" && path.last().is_some_and(|p| p == "transmission") {
                    if let Some(c) = current.as_mut() {
                        c.1 = attribute(e, "name");
                    }
                }
                if matches!(event, Event::Start(_)) {
                    path.push(name);
                }
            }
            Event::Text(t) => {
                let value = t.decode().map_err(|e| format!("XML: {e}"))?.trim().to_string();
                if let (Some(c), Some(tag)) = (current.as_mut(), path.last()) {
                    let number = || {
                        value.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                            format!("transmission {}: {tag} {value:?} is not a finite number", c.0)
                        })
                    };
                    match tag.as_str() {
                        "mechanicalReduction" => c.2 = Some(number()?),
                        "rotorInertia" => c.3 = Some(number()?),
                        _ => {}
                    }
                }
            }
            Event::End(e) => {
                let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
                path.pop();
                if name == "transmission" {
                    let (t, joint, reduction, rotor) = current.take().expect("inside a transmission");
                    let joint = joint.ok_or_else(|| format!("transmission {t}: no <joint name=…>"))?;
                    let reduction = reduction.unwrap_or(1.0);
                    let rotor_inertia_kg_m2 = rotor.unwrap_or(0.0);
                    if rotor_inertia_kg_m2 < 0.0 {
                        return Err(format!("transmission {t}: rotorInertia must not be negative"));
                    }
                    drives.insert(
                        joint,
                        JointDrive { reduction, rotor_inertia_kg_m2, rotor_inertia_given: rotor.is_some() },
                    );
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(drives)
}

fn attribute(e: &quick_xml::events::BytesStart<'_>, key: &str) -> Option<String> {
    e.try_get_attribute(key).ok().flatten().and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_reduction_and_rotor_inertia() {
        let text = r#"<robot name="r">
          <transmission name="t1"><type>x</type>
            <joint name="joint_1"><hardwareInterface>E</hardwareInterface></joint>
            <actuator name="m1"><mechanicalReduction>100</mechanicalReduction>
              <rotorInertia>2e-4</rotorInertia></actuator>
          </transmission>
          <transmission name="t2"><joint name="joint_2"/><actuator name="m2"/></transmission>
          <joint name="joint_1" type="revolute"/>
        </robot>"#;
        let d = read_drives(text).unwrap();
        assert_eq!(d.len(), 2);
        assert!((d["joint_1"].armature_kg_m2() - 2.0).abs() < 1e-12);
        assert_eq!(
            d["joint_2"],
            JointDrive { reduction: 1.0, rotor_inertia_kg_m2: 0.0, rotor_inertia_given: false }
        );
    }

    #[test]
    fn bad_numbers_name_the_transmission() {
        let text = r#"<robot><transmission name="t9"><joint name="j"/><actuator name="m">
            <rotorInertia>heavy</rotorInertia></actuator></transmission></robot>"#;
        let e = read_drives(text).unwrap_err();
        assert!(e.contains("t9") && e.contains("rotorInertia"), "{e}");
        let text = r#"<robot><transmission name="t3"><actuator name="m"/></transmission></robot>"#;
        assert!(read_drives(text).unwrap_err().contains("t3"));
    }
}
