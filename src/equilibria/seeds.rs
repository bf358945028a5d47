//! Where the search starts: the goal, its planar flips and half turns, and random poses
//! in view.
//!
//! The planar flip about a camera's ray is the classic ambiguity of a plane seen in
//! perspective: keep the position, and turn the marker so its normal n becomes its mirror
//! image about the line of sight d (n' = 2(n·d)d − n), by the smallest rotation taking n to
//! n'. One camera sees almost the same quadrilateral; IBVS's minima sit near such poses.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::flow::unbounded_pixels;
use crate::rng::Rng;
use crate::vision::{Camera, Marker, StereoRig};

/// One starting pose, with its name.
#[derive(Debug, Clone)]
pub struct Seed {
    /// How it was made (`goal`, `flip_left`, `turn180_normal`, `random_7`, …).
    pub name: String,
    /// The pose.
    pub base_from_marker: Isometry3<f64>,
}

/// How many seeds [`seeds`] makes before the random ones.
pub const SYSTEMATIC_SEEDS: usize = 10;

/// Random seeds lie within this of the goal's position (m, per axis).
pub const RANDOM_BOX_M: f64 = 0.15;

/// The optical centre of a camera (its rotation is a rotation: the true rig's).
fn centre(cam: &Camera) -> Vector3<f64> {
    cam.centre_in_base().expect("a true camera's rotation is invertible")
}

/// The goal flipped about the line of sight from `eye` to the marker centre.
pub fn planar_flip(goal: &Isometry3<f64>, eye: &Vector3<f64>) -> Isometry3<f64> {
    let d = (goal.translation.vector - eye).normalize();
    let n = goal.rotation * Vector3::z();
    let mirrored = 2.0 * n.dot(&d) * d - n;
    let turn = UnitQuaternion::rotation_between(&n, &mirrored)
        // n = −d exactly (facing the camera head on): the flip is the pose itself.
        .unwrap_or_else(UnitQuaternion::identity);
    Isometry3::from_parts(goal.translation, turn * goal.rotation)
}

/// The goal turned by 180° about `axis` (base frame) through its centre.
fn half_turn(goal: &Isometry3<f64>, axis: Vector3<f64>) -> Isometry3<f64> {
    let q = UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), std::f64::consts::PI);
    Isometry3::from_parts(goal.translation, q * goal.rotation)
}

/// Whether every corner is in front of both cameras, inside both images, and the marker
/// shows both cameras its front.
pub fn in_view(rig: &StereoRig, marker: &Marker, x: &Isometry3<f64>) -> bool {
    let Some(obs) = unbounded_pixels(rig, marker, x) else { return false };
    let inside = |cam: &Camera, px: &[Option<nalgebra::Vector2<f64>>; 4]| {
        px.iter().all(|p| p.is_some_and(|p| cam.contains(&p)))
    };
    let n = x.rotation * Vector3::z();
    let front = |cam: &Camera| (centre(cam) - x.translation.vector).dot(&n) > 0.0;
    inside(&rig.left, &obs.left) && inside(&rig.right, &obs.right) && front(&rig.left) && front(&rig.right)
}

/// A rotation drawn uniformly on SO(3) (a normalised Gaussian quaternion).
fn random_rotation(rng: &mut Rng) -> UnitQuaternion<f64> {
    loop {
        let q = nalgebra::Quaternion::new(rng.gaussian(), rng.gaussian(), rng.gaussian(), rng.gaussian());
        if q.norm() > 1e-6 {
            return UnitQuaternion::from_quaternion(q);
        }
    }
}

/// The systematic seeds of `goal`, then `random` poses in view (within [`RANDOM_BOX_M`] of
/// it, any orientation), drawn from `seed`; fewer if 1000 draws per pose find none.
pub fn seeds(rig: &StereoRig, marker: &Marker, goal: &Isometry3<f64>, random: usize, seed: u64) -> Vec<Seed> {
    let mk = |name: &str, p: Isometry3<f64>| Seed { name: name.to_string(), base_from_marker: p };
    let n = goal.rotation * Vector3::z();
    let (l, r) = (centre(&rig.left), centre(&rig.right));
    let optical = |cam: &Camera| cam.rotation.transpose() * Vector3::z();
    let flip_l = planar_flip(goal, &l);
    let flip_r = planar_flip(goal, &r);
    let mut out = vec![
        mk("goal", *goal),
        mk("flip_left", flip_l),
        mk("flip_right", flip_r),
        mk("flip_left_turn180_normal", half_turn(&flip_l, flip_l.rotation * Vector3::z())),
        mk("flip_right_turn180_normal", half_turn(&flip_r, flip_r.rotation * Vector3::z())),
        mk("turn180_normal", half_turn(goal, n)),
        mk("turn180_optical_left", half_turn(goal, optical(&rig.left))),
        mk("turn180_optical_right", half_turn(goal, optical(&rig.right))),
        mk("turn180_marker_x", half_turn(goal, goal.rotation * Vector3::x())),
        mk("turn180_marker_y", half_turn(goal, goal.rotation * Vector3::y())),
    ];
    debug_assert_eq!(out.len(), SYSTEMATIC_SEEDS);
    let mut rng = Rng::seeded(seed);
    let mut draws = 0;
    let mut k = 0;
    while k < random && draws < 1000 * random {
        draws += 1;
        let offset = Vector3::from_fn(|_, _| RANDOM_BOX_M * (2.0 * rng.uniform() - 1.0));
        let rotation = random_rotation(&mut rng);
        let p = Isometry3::from_parts(Translation3::from(goal.translation.vector + offset), rotation);
        if in_view(rig, marker, &p) {
            out.push(mk(&format!("random_{k}"), p));
            k += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_planar_flip_mirrors_the_normal_about_the_line_of_sight_and_keeps_the_position() {
        let eye = Vector3::new(1.5, 0.25, 0.2);
        let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 1.2);
        let goal = Isometry3::from_parts(Translation3::new(0.1, -0.05, 0.02), tilt);
        let flip = planar_flip(&goal, &eye);
        assert_eq!(flip.translation, goal.translation);
        let d = (goal.translation.vector - eye).normalize();
        let (n, n2) = (goal.rotation * Vector3::z(), flip.rotation * Vector3::z());
        // Same angle to the ray, on the other side of it, in the plane of n and the ray.
        assert!((n.dot(&d) - n2.dot(&d)).abs() < 1e-12);
        assert!((n + n2 - 2.0 * n.dot(&d) * d).norm() < 1e-12);
        // Flipping twice gives the goal back.
        assert!(planar_flip(&flip, &eye).rotation.angle_to(&goal.rotation) < 1e-9);
    }
}
