//! A pixel's footprint on the marker's plane: the image-to-cells maps of an exposure's
//! sub-poses, the cell coordinates of pixel corners, and the sums of point samples.

use nalgebra::{Isometry3, Matrix3, Vector2, Vector3};

use super::scene::{Meets, Scene, Split};
use crate::vision::Camera;

/// G = H⁻¹, with H the homography from the marker plane (x, y, 1) to the camera's ideal
/// normalised image: H = [r₁ r₂ t] of `camera`·`base_from_marker`. G of a normalised point
/// gives the plane point in homogeneous form, third entry positive in front of the camera.
fn image_to_plane(camera: &Camera, base_from_marker: &Isometry3<f64>) -> Option<Matrix3<f64>> {
    let a = camera.rotation * base_from_marker.rotation.to_rotation_matrix().into_inner();
    let b = camera.rotation * base_from_marker.translation.vector + camera.translation;
    Matrix3::from_columns(&[a.column(0).into_owned(), a.column(1).into_owned(), b]).try_inverse()
}

/// The image-to-cells maps of an exposure's sub-poses and how a pixel ray meets the tag.
pub(super) struct Footprints<'a> {
    pub(super) camera: &'a Camera,
    pub(super) scene: &'a Scene,
    /// Per sub-pose, the ideal normalised image (x, y, 1) to the tag's cell coordinates
    /// (homogeneous, third entry positive in front of the camera); None when degenerate.
    pub(super) maps: Vec<Option<Matrix3<f64>>>,
    /// Without a lens, the same maps from pixel coordinates (u, v, 1).
    pub(super) pixel_maps: Option<Vec<Option<Matrix3<f64>>>>,
}

impl<'a> Footprints<'a> {
    pub(super) fn new(camera: &'a Camera, scene: &'a Scene, poses: &[Isometry3<f64>]) -> Footprints<'a> {
        let maps: Vec<Option<Matrix3<f64>>> =
            poses.iter().map(|p| image_to_plane(camera, p).map(|g| scene.plane_to_cells * g)).collect();
        let k_inv = Matrix3::new(
            1.0 / camera.fx,
            0.0,
            -camera.cx / camera.fx,
            0.0,
            1.0 / camera.fy,
            -camera.cy / camera.fy,
            0.0,
            0.0,
            1.0,
        );
        let pixel_maps =
            camera.distortion.is_none().then(|| maps.iter().map(|m| m.map(|m| m * k_inv)).collect());
        Footprints { camera, scene, maps, pixel_maps }
    }

    /// Where the ray through the (distorted) pixel point `px` meets the marker's plane at
    /// sub-pose `m`, in the tag's cell coordinates; None when not in front of the camera.
    pub(super) fn cells_at(&self, m: usize, px: Vector2<f64>) -> Option<Vector2<f64>> {
        let h = match &self.pixel_maps {
            Some(maps) => maps[m]? * Vector3::new(px.x, px.y, 1.0),
            None => {
                let ideal = self.camera.distortion.undistort(&self.camera.normalise(&px));
                self.maps[m]? * Vector3::new(ideal.x, ideal.y, 1.0)
            }
        };
        (h.z > 0.0).then(|| h.xy() / h.z)
    }

    /// The mean shade of pixel (u, v) over the point samples `offsets` and the sub-poses,
    /// every sample looked up (the reference the renderer's tests hold it to).
    #[cfg(test)]
    pub(super) fn sampled(&self, u: u32, v: u32, offsets: &[(f64, f64)]) -> f32 {
        let weight = 1.0 / offsets.len() as f32 / self.maps.len() as f32;
        (0..self.maps.len()).map(|m| self.sample_sum(m, u, v, offsets, None)).sum::<f32>() * weight
    }

    /// The cell coordinates of every pixel corner (u ± ½, v ± ½) of the `size` grid from
    /// pixel `origin`, at every sub-pose (sub-pose-major, then rows), into `corners`.
    pub(super) fn corners_into(
        &self,
        origin: [u32; 2],
        size: [usize; 2],
        corners: &mut Vec<Option<Vector2<f64>>>,
    ) {
        let [cw, ch] = size;
        corners.clear();
        corners.resize(cw * ch * self.maps.len(), None);
        for j in 0..ch {
            for i in 0..cw {
                let px = Vector2::new(
                    f64::from(origin[0]) + i as f64 - 0.5,
                    f64::from(origin[1]) + j as f64 - 0.5,
                );
                for m in 0..self.maps.len() {
                    corners[(m * ch + j) * cw + i] = self.cells_at(m, px);
                }
            }
        }
    }

    /// How a sub-pose's footprint of the pixel rectangle whose corners (cell coordinates,
    /// None where not in front of the camera) are `corners` meets the scene
    /// ([`Meets::Mixed`] when a corner is not in front).
    #[inline]
    pub(super) fn meets(&self, corners: [Option<Vector2<f64>>; 4]) -> Meets {
        let [Some(a), Some(b), Some(c), Some(d)] = corners else { return Meets::Mixed };
        self.scene.meets(a.inf(&b).inf(&c).inf(&d), a.sup(&b).sup(&c).sup(&d))
    }

    /// Σ over the point samples `offsets` of pixel (u, v) of their shades at sub-pose `m`,
    /// looked up under `split` when the footprint is split (exact: the shades are whole
    /// numbers).
    pub(super) fn sample_sum(
        &self,
        m: usize,
        u: u32,
        v: u32,
        offsets: &[(f64, f64)],
        split: Option<&Split>,
    ) -> f32 {
        let centre = Vector2::new(f64::from(u), f64::from(v));
        let shade = |h: Vector3<f64>| match split {
            _ if h.z <= 0.0 => self.scene.background,
            Some(s) => self.scene.split_shade(s, h[s.axis] / h.z),
            None => self.scene.shade_at(h.xy() / h.z),
        };
        let mut sum = 0.0f32;
        match &self.pixel_maps {
            // Without a lens a sample's ray is the centre's plus the offsets' (no division
            // but the perspective one).
            Some(maps) => {
                let Some(map) = maps[m] else { return self.scene.background * offsets.len() as f32 };
                let h0 = map * Vector3::new(centre.x, centre.y, 1.0);
                let (du, dv) = (map.column(0).into_owned(), map.column(1).into_owned());
                for (ou, ov) in offsets {
                    sum += shade(h0 + du * *ou + dv * *ov);
                }
            }
            None => {
                for (du, dv) in offsets {
                    let px = centre + Vector2::new(*du, *dv);
                    let ideal = self.camera.distortion.undistort(&self.camera.normalise(&px));
                    sum += match self.maps[m] {
                        Some(map) => shade(map * Vector3::new(ideal.x, ideal.y, 1.0)),
                        None => self.scene.background,
                    };
                }
            }
        }
        sum
    }

    /// The line of `split` at sub-pose `m` in pixel coordinates: (a, b, c) with
    /// a·u + b·v + c ≥ 0 on its `above` side; None with a lens (the line is not straight).
    pub(super) fn split_line(&self, m: usize, split: &Split) -> Option<[f64; 3]> {
        let map = self.pixel_maps.as_ref()?[m]?;
        // a ≥ at ⟺ h[axis] − at·h_z ≥ 0 (h_z > 0 in front): a line in pixel coordinates.
        let line = map.row(split.axis) - map.row(2) * split.at;
        Some([line[0], line[1], line[2]])
    }

    /// The share of pixel (u, v)'s area on the `above` side of `split` at sub-pose `m`,
    /// exactly (the line is straight in the image without a lens); None with a lens.
    pub(super) fn split_share(&self, m: usize, u: u32, v: u32, split: &Split) -> Option<f64> {
        let [a, b, c] = self.split_line(m, split)?;
        Some(half_plane_share(a, b, c, f64::from(u), f64::from(v)))
    }
}

/// The area of the pixel square [u − ½, u + ½] × [v − ½, v + ½] where a·x + b·y + c ≥ 0:
/// the square clipped by the half-plane (Sutherland–Hodgman), then the shoelace formula.
pub(super) fn half_plane_share(a: f64, b: f64, c: f64, u: f64, v: f64) -> f64 {
    let square = [(u - 0.5, v - 0.5), (u + 0.5, v - 0.5), (u + 0.5, v + 0.5), (u - 0.5, v + 0.5)];
    let f = |p: (f64, f64)| a * p.0 + b * p.1 + c;
    let mut poly = [(0.0, 0.0); 8];
    let mut n = 0;
    for (i, &p) in square.iter().enumerate() {
        let q = square[(i + 1) % 4];
        let (fp, fq) = (f(p), f(q));
        if fp >= 0.0 {
            poly[n] = p;
            n += 1;
        }
        if (fp >= 0.0) != (fq >= 0.0) {
            let t = fp / (fp - fq);
            poly[n] = (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
            n += 1;
        }
    }
    let twice: f64 = (0..n)
        .map(|i| {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            p.0 * q.1 - q.0 * p.1
        })
        .sum();
    (twice / 2.0).abs().min(1.0)
}
