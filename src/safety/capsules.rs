//! The arm as capsules: a segment fixed to a link plus a radius, the set of points within
//! the radius of the segment.
//!
//! A table here, not `<collision>` elements in the URDF: [`RobotModel`] keeps no link
//! geometry and [`super::Safety::new`] is given only the model, so reading the URDF again
//! would need its path threaded through. The segments are derived from the URDF's joint
//! origins (a test pins them against the model), the radii are plausible for a TX90
//! (arm 0.10–0.12 m, forearm 0.08 m, wrist 0.06 m):
//!
//! | name        | link      | a (m, link frame)  | b (m, link frame)    | r (m) |
//! |-------------|-----------|--------------------|----------------------|-------|
//! | `base`      | base_link | (0, 0, 0)          | (0, 0, 0.22)         | 0.12  |
//! | `turret`    | link_1    | (0, 0, −0.2)       | (0.05, 0, 0)         | 0.12  |
//! | `upper_arm` | link_2    | (0, 0, 0)          | (0, 0.05, 0.425)     | 0.10  |
//! | `forearm`   | link_4    | (0, 0, 0)          | (0, 0, 0.33)         | 0.08  |
//! | `wrist`     | link_5    | (0, 0, 0)          | (0, 0, 0.1)          | 0.06  |
//! | `marker`    | marker    | (−0.03, 0, 0)      | (0.03, 0, 0)         | 0.055 |
//!
//! link_1's frame is on the shoulder's height (0.478 m), link_2's on the shoulder axis, the
//! upper arm ends on the elbow origin (0, 0.05, 0.425), link_4's frame is on the elbow and
//! the forearm stops 0.095 m short of the wrist centre (link_5's origin), where the wrist
//! capsule begins and runs to the flange. The marker capsule lies in the marker frame and
//! contains its 0.1 m × 0.1 m plate (the corners are 0.054 m from the segment).

use nalgebra::{Isometry3, Point3};

use crate::robot::{RobotModel, DOF};

/// Which body a capsule is fixed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    /// The fixed base.
    Base,
    /// Moving link `i` (0-based: 0 is link_1, 5 is link_6).
    Link(usize),
}

/// A capsule fixed to a body: segment `a`–`b` in that body's frame, radius `radius_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkCapsule {
    /// Name used in readings (e.g. `forearm`).
    pub name: &'static str,
    /// The body it moves with.
    pub body: Body,
    /// Segment start in the body frame (m).
    pub a: Point3<f64>,
    /// Segment end in the body frame (m).
    pub b: Point3<f64>,
    /// Radius (m).
    pub radius_m: f64,
}

/// A capsule placed in the base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedCapsule {
    /// Segment start in the base frame (m).
    pub a: Point3<f64>,
    /// Segment end in the base frame (m).
    pub b: Point3<f64>,
    /// Radius (m).
    pub radius_m: f64,
}

/// Index of each capsule in [`arm_capsules`]'s list.
pub const BASE: usize = 0;
/// Turret (link_1).
pub const TURRET: usize = 1;
/// Upper arm (link_2).
pub const UPPER_ARM: usize = 2;
/// Forearm (link_4).
pub const FOREARM: usize = 3;
/// Wrist (link_5).
pub const WRIST: usize = 4;
/// Marker plate (link_6, through the `marker` frame).
pub const MARKER: usize = 5;

/// Capsules that must stay above the table: every one except the base and the turret, which
/// stand on it (the base column goes through the table top; the turret turns on it).
pub const TABLE_CAPSULES: [usize; 4] = [UPPER_ARM, FOREARM, WRIST, MARKER];

/// Capsules checked against obstacles: every moving one (the base cannot move away).
pub const OBSTACLE_CAPSULES: [usize; 5] = [TURRET, UPPER_ARM, FOREARM, WRIST, MARKER];

/// The pairs checked for self-collision: the distal capsules (forearm, wrist, marker) against
/// the proximal ones (base, turret, upper arm), and the marker against the forearm. Left out:
/// neighbours in the chain (they touch at their joint), and base–upper arm, whose closest
/// approach is at the shoulder joint whatever q2.
pub const SELF_COLLISION_PAIRS: [(usize, usize); 9] = [
    (FOREARM, BASE),
    (FOREARM, TURRET),
    (WRIST, BASE),
    (WRIST, TURRET),
    (WRIST, UPPER_ARM),
    (MARKER, BASE),
    (MARKER, TURRET),
    (MARKER, UPPER_ARM),
    (MARKER, FOREARM),
];

/// The table above, with the marker capsule moved from the marker frame into link_6's frame.
/// `None` if the model has no `marker` frame.
pub fn arm_capsules(model: &RobotModel) -> Option<Vec<LinkCapsule>> {
    let marker = model.frame("marker")?;
    let p = Point3::new;
    Some(vec![
        LinkCapsule {
            name: "base",
            body: Body::Base,
            a: p(0.0, 0.0, 0.0),
            b: p(0.0, 0.0, 0.22),
            radius_m: 0.12,
        },
        LinkCapsule {
            name: "turret",
            body: Body::Link(0),
            a: p(0.0, 0.0, -0.2),
            b: p(0.05, 0.0, 0.0),
            radius_m: 0.12,
        },
        LinkCapsule {
            name: "upper_arm",
            body: Body::Link(1),
            a: p(0.0, 0.0, 0.0),
            b: p(0.0, 0.05, 0.425),
            radius_m: 0.10,
        },
        LinkCapsule {
            name: "forearm",
            body: Body::Link(3),
            a: p(0.0, 0.0, 0.0),
            b: p(0.0, 0.0, 0.33),
            radius_m: 0.08,
        },
        LinkCapsule {
            name: "wrist",
            body: Body::Link(4),
            a: p(0.0, 0.0, 0.0),
            b: p(0.0, 0.0, 0.1),
            radius_m: 0.06,
        },
        LinkCapsule {
            name: "marker",
            body: Body::Link(marker.link),
            a: marker.link_from_frame * p(-0.03, 0.0, 0.0),
            b: marker.link_from_frame * p(0.03, 0.0, 0.0),
            radius_m: 0.055,
        },
    ])
}

impl LinkCapsule {
    /// The body's pose in the base frame, given the link poses.
    pub fn base_from_body(&self, poses: &[Isometry3<f64>; DOF]) -> Isometry3<f64> {
        match self.body {
            Body::Base => Isometry3::identity(),
            Body::Link(i) => poses[i],
        }
    }

    /// The capsule in the base frame.
    pub fn placed(&self, poses: &[Isometry3<f64>; DOF]) -> PlacedCapsule {
        let pose = self.base_from_body(poses);
        PlacedCapsule { a: pose * self.a, b: pose * self.b, radius_m: self.radius_m }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::link_poses;
    use crate::robot::JointVector;

    fn model() -> RobotModel {
        RobotModel::from_urdf_file(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/urdf/tx90.urdf"
        )))
        .expect("the project URDF loads")
    }

    #[test]
    fn segments_follow_the_urdf_joint_origins() {
        let model = model();
        let caps = arm_capsules(&model).unwrap();
        let poses = link_poses(&model, &JointVector::zeros());
        let at = |i: usize| caps[i].placed(&poses);
        // The turret ends on the shoulder axis, the upper arm runs shoulder → elbow, the wrist
        // starts on the wrist centre.
        assert!((at(TURRET).b - poses[1].translation.vector).coords.norm() < 1e-12);
        assert!((at(UPPER_ARM).a - poses[1].translation.vector).coords.norm() < 1e-12);
        assert!((at(UPPER_ARM).b - poses[2].translation.vector).coords.norm() < 1e-12);
        assert!((at(FOREARM).a - poses[3].translation.vector).coords.norm() < 1e-12);
        assert!((at(WRIST).a - poses[4].translation.vector).coords.norm() < 1e-12);
        // The marker capsule is centred on the marker frame: (0.05, 0.05, 1.478) at q = 0.
        let mid = nalgebra::center(&at(MARKER).a, &at(MARKER).b);
        assert!((mid - Point3::new(0.05, 0.05, 1.478)).norm() < 1e-12);
    }

    #[test]
    fn pairs_are_distinct_and_not_neighbours() {
        for (i, j) in SELF_COLLISION_PAIRS {
            assert!(i != j && i.abs_diff(j) > 1, "({i}, {j})");
        }
    }
}
