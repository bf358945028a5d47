//! Signed distances between a link capsule and the table, another capsule or an obstacle,
//! with their witness points, computed by parry3d-f64.
//!
//! Every query returns d = (p_b − p_a)·n with n the unit normal pointing from shape a
//! (always the link capsule) towards shape b; d < 0 when they overlap. Moving p_a by δ changes
//! d by −n·δ, which is what the field's gradient uses.
//!
//! parry quirks that bite here:
//! - its GJK converges on rounded shapes (capsule against capsule or box) only to a tolerance,
//!   which spoils finite-difference checks of the gradient; so those pairs are solved on the
//!   cores (segment–segment, exact; segment–box, GJK on polytopes, exact) and the radius is
//!   subtracted. When the cores themselves touch, a box falls back to `contact` (EPA) on
//!   the rounded shapes; two crossing axes are handled by `crossed_axes` (EPA gives 0);
//! - capsule–half-space and capsule–ball use `contact`, which is exact for those (support
//!   point; projection onto the capsule);
//! - parry 0.31.1's capsule–half-space `contact` takes the half-space's pose for its inverse,
//!   so the table is queried with the half-space first (see [`capsule_table`]);
//! - parry 0.31 speaks glam (`DVec3`, `Pose3`), not nalgebra: the two helpers below convert.

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::{self, ClosestPoints, Contact};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, HalfSpace, Segment, Shape};

use super::capsules::PlacedCapsule;

/// How far apart two cores may be and still get closest points (m): beyond any workspace.
const FAR_M: f64 = 1e3;

/// The closest approach between a link capsule (a) and another shape (b).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proximity {
    /// Signed distance (m): positive apart, negative overlapping.
    pub distance_m: f64,
    /// Witness point on the capsule, base frame.
    pub point_a: Point3<f64>,
    /// Witness point on the other shape, base frame.
    pub point_b: Point3<f64>,
    /// Unit normal from a towards b.
    pub normal: Vector3<f64>,
}

fn to_parry(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

fn to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn from_contact(c: Contact) -> Proximity {
    Proximity {
        distance_m: c.dist,
        point_a: Point3::from(to_na(c.point1)),
        point_b: Point3::from(to_na(c.point2)),
        normal: to_na(c.normal1),
    }
}

/// `contact` with no prediction limit; both shapes placed by `pos_a`, `pos_b`. The
/// [`Proximity`]'s a is the first shape.
fn contact(pos_a: &Pose, a: &dyn Shape, pos_b: &Pose, b: &dyn Shape) -> Proximity {
    let c = query::contact(pos_a, a, pos_b, b, FAR_M)
        .expect("parry supports contacts between these convex shapes")
        .expect("the prediction distance covers the whole workspace");
    from_contact(c)
}

/// Distance of two rounded shapes from their cores' closest points (`core_a`, `core_b`) and
/// radii, or `None` when the cores touch (no normal).
fn rounded(core_a: Vector, core_b: Vector, radius_a: f64, radius_b: f64) -> Option<Proximity> {
    let d = to_na(core_b - core_a);
    let len = d.norm();
    if len < 1e-9 {
        return None;
    }
    let n = d / len;
    let pa = Point3::from(to_na(core_a)) + n * radius_a;
    let pb = Point3::from(to_na(core_b)) - n * radius_b;
    Some(Proximity { distance_m: len - radius_a - radius_b, point_a: pa, point_b: pb, normal: n })
}

fn core_points(pos_a: &Pose, a: &dyn Shape, pos_b: &Pose, b: &dyn Shape) -> Option<(Vector, Vector)> {
    match query::closest_points(pos_a, a, pos_b, b, FAR_M).expect("parry supports these core shapes") {
        ClosestPoints::WithinMargin(pa, pb) => Some((pa, pb)),
        ClosestPoints::Intersecting | ClosestPoints::Disjoint => None,
    }
}

fn capsule_shape(c: &PlacedCapsule) -> Capsule {
    Capsule::new(to_parry(&c.a), to_parry(&c.b), c.radius_m)
}

fn segment(c: &PlacedCapsule) -> Segment {
    Segment::new(to_parry(&c.a), to_parry(&c.b))
}

/// Capsule ↔ capsule.
pub fn capsule_capsule(a: &PlacedCapsule, b: &PlacedCapsule) -> Proximity {
    let id = Pose::IDENTITY;
    let (pa, pb) =
        core_points(&id, &segment(a), &id, &segment(b)).expect("segments always have closest points");
    rounded(pa, pb, a.radius_m, b.radius_m).unwrap_or_else(|| crossed_axes(a, b, pa))
}

/// Two capsules whose axes cross at `at`: parry's EPA returns a zero depth for this flat
/// configuration space, so the depth r_a + r_b is taken along the common perpendicular of the
/// axes (along any perpendicular of a's axis when they are parallel).
fn crossed_axes(a: &PlacedCapsule, b: &PlacedCapsule, at: Vector) -> Proximity {
    let (da, db) = (a.b - a.a, b.b - b.a);
    let n = da.cross(&db).try_normalize(1e-12).unwrap_or_else(|| {
        let any = if da.x.abs() < 0.9 * da.norm() { Vector3::x() } else { Vector3::y() };
        da.cross(&any).normalize()
    });
    let c = Point3::from(to_na(at));
    Proximity {
        distance_m: -(a.radius_m + b.radius_m),
        point_a: c + n * a.radius_m,
        point_b: c - n * b.radius_m,
        normal: n,
    }
}

/// Capsule ↔ the half-space z ≤ `height_m` (the table and everything under its top).
pub fn capsule_table(a: &PlacedCapsule, height_m: f64) -> Proximity {
    // Table first: parry 0.31.1's support-map–half-space contact (the other order) uses the
    // half-space's pose where it needs the inverse one, and gets the distance wrong as soon
    // as the plane is off the origin.
    let table = HalfSpace::new(Vector::Z);
    let p = contact(&Pose::translation(0.0, 0.0, height_m), &table, &Pose::IDENTITY, &capsule_shape(a));
    Proximity { distance_m: p.distance_m, point_a: p.point_b, point_b: p.point_a, normal: -p.normal }
}

/// Capsule ↔ a sphere of radius `radius_m` centred on `center`.
pub fn capsule_ball(a: &PlacedCapsule, center: &Point3<f64>, radius_m: f64) -> Proximity {
    let pos = Pose::translation(center.x, center.y, center.z);
    contact(&Pose::IDENTITY, &capsule_shape(a), &pos, &Ball::new(radius_m))
}

/// Capsule ↔ a box centred on `center`, edges along the base axes, half-lengths `half_extents_m`.
pub fn capsule_box(a: &PlacedCapsule, center: &Point3<f64>, half_extents_m: &[f64; 3]) -> Proximity {
    let id = Pose::IDENTITY;
    let pos = Pose::translation(center.x, center.y, center.z);
    let [hx, hy, hz] = *half_extents_m;
    let cuboid = Cuboid::new(Vector::new(hx, hy, hz));
    core_points(&id, &segment(a), &pos, &cuboid)
        .and_then(|(pa, pb)| rounded(pa, pb, a.radius_m, 0.0))
        .unwrap_or_else(|| contact(&id, &capsule_shape(a), &pos, &cuboid))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn capsule(a: [f64; 3], b: [f64; 3], r: f64) -> PlacedCapsule {
        PlacedCapsule { a: Point3::from(a), b: Point3::from(b), radius_m: r }
    }

    fn consistent(p: &Proximity) {
        assert!((p.normal.norm() - 1.0).abs() < 1e-9);
        assert!(((p.point_b - p.point_a).dot(&p.normal) - p.distance_m).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn crossed_capsules_are_apart_by_the_gap_between_their_axes() {
        let a = capsule([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.1);
        let b = capsule([0.0, -1.0, 0.5], [0.0, 1.0, 0.5], 0.2);
        let p = capsule_capsule(&a, &b);
        consistent(&p);
        assert!((p.distance_m - 0.2).abs() < 1e-12);
        assert!((p.normal - Vector3::z()).norm() < 1e-12);
        assert!((p.point_a - Point3::new(0.0, 0.0, 0.1)).norm() < 1e-12);
    }

    #[test]
    fn overlapping_capsules_have_a_negative_distance() {
        let a = capsule([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.1);
        let b = capsule([0.0, -1.0, 0.15], [0.0, 1.0, 0.15], 0.1);
        let p = capsule_capsule(&a, &b);
        consistent(&p);
        assert!((p.distance_m + 0.05).abs() < 1e-12);
        // Cores crossing: the fallback still gives a penetration depth.
        let c = capsule([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], 0.1);
        let p = capsule_capsule(&a, &c);
        consistent(&p);
        assert!((p.distance_m + 0.2).abs() < 1e-12, "{p:?}");
    }

    #[test]
    fn the_table_is_below_its_top_and_pushes_up() {
        let a = capsule([0.0, 0.0, 0.5], [0.3, 0.0, 0.2], 0.05);
        let p = capsule_table(&a, 0.1);
        consistent(&p);
        assert!((p.distance_m - 0.05).abs() < 1e-12);
        assert!((p.normal + Vector3::z()).norm() < 1e-12);
        assert!((p.point_a - Point3::new(0.3, 0.0, 0.15)).norm() < 1e-12);
        assert!((capsule_table(&a, 0.3).distance_m + 0.15).abs() < 1e-12);
    }

    #[test]
    fn ball_and_box_obstacles() {
        let a = capsule([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.1);
        let p = capsule_ball(&a, &Point3::new(0.5, 0.0, 0.5), 0.2);
        consistent(&p);
        assert!((p.distance_m - 0.2).abs() < 1e-12);
        let p = capsule_box(&a, &Point3::new(0.5, 0.0, 0.5), &[0.1, 0.1, 0.1]);
        consistent(&p);
        assert!((p.distance_m - 0.3).abs() < 1e-12);
        let p = capsule_box(&a, &Point3::new(0.15, 0.0, 0.5), &[0.1, 0.1, 0.1]);
        assert!((p.distance_m + 0.05).abs() < 1e-9, "{p:?}");
    }
}
