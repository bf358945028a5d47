//! The JSON form of a rigid pose as recordings spell it (Foxglove's `Pose`, `Vector3`,
//! `Quaternion`), shared by the sample types that carry a pose and by the recorder.
//!
//! It sits below every module that records, so a sample type can say how its pose is
//! written (`#[serde(with = "crate::wire::isometry")]`) without depending on the recorder.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A point or vector in 3-D, as Foxglove spells it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.Vector3")]
pub struct Vector3Msg {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// z (m).
    pub z: f64,
}

impl From<&Vector3<f64>> for Vector3Msg {
    fn from(v: &Vector3<f64>) -> Vector3Msg {
        Vector3Msg { x: v.x, y: v.y, z: v.z }
    }
}

/// A unit quaternion, as Foxglove spells it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.Quaternion")]
pub struct QuaternionMsg {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w (scalar part).
    pub w: f64,
}

/// A rigid pose: position and orientation (foxglove.Pose).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.Pose")]
pub struct PoseMsg {
    /// Position (m).
    pub position: Vector3Msg,
    /// Orientation.
    pub orientation: QuaternionMsg,
}

impl PoseMsg {
    /// The message form of an isometry.
    pub fn from_isometry(pose: &Isometry3<f64>) -> PoseMsg {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion();
        PoseMsg {
            position: Vector3Msg::from(&t),
            orientation: QuaternionMsg { x: q.i, y: q.j, z: q.k, w: q.w },
        }
    }

    /// The isometry the message was made from. The quaternion is taken as written (not
    /// normalised again), so a pose reads back bit for bit.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let (t, o) = (&self.position, &self.orientation);
        Isometry3::from_parts(
            Translation3::new(t.x, t.y, t.z),
            UnitQuaternion::new_unchecked(Quaternion::new(o.w, o.x, o.y, o.z)),
        )
    }
}

/// Serde for an `Isometry3<f64>` field written as a [`PoseMsg`] (with
/// `#[schemars(with = "PoseMsg")]` for its schema).
pub mod isometry {
    use nalgebra::Isometry3;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::PoseMsg;

    /// Write the pose as a [`PoseMsg`].
    pub fn serialize<S: Serializer>(pose: &Isometry3<f64>, serializer: S) -> Result<S::Ok, S::Error> {
        PoseMsg::from_isometry(pose).serialize(serializer)
    }

    /// Read a [`PoseMsg`] back into the isometry it was written from.
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Isometry3<f64>, D::Error> {
        PoseMsg::deserialize(deserializer).map(|p| p.to_isometry())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn a_pose_reads_back_bit_for_bit() {
        let pose = Isometry3::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.4, 0.5, -0.6));
        let back = PoseMsg::from_isometry(&pose).to_isometry();
        assert_eq!(back.translation, pose.translation);
        assert_eq!(back.rotation.quaternion().coords, pose.rotation.quaternion().coords);
    }
}
