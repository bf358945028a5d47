//! What the camera looks at: the tag on its plate over the background, in the tag's cell
//! coordinates, and how a pixel's footprint there meets its shades.

use nalgebra::{Matrix3, Vector2, Vector3};

use super::noise::SensorNoise;
use super::spec::SensingSpec;
use super::tag::{TagPattern, TAG_BLACK_CELLS, TAG_CELLS};
use crate::vision::Marker;

/// What the camera looks at: the tag on its plate, in the marker's frame, and the grey levels.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The shade of each cell of the tag (row-major, the white ring's cells included).
    pub(super) cells: [f32; TAG_CELLS * TAG_CELLS],
    /// The marker's plane (x, y, 1) to the tag's cell coordinates (homogeneous): columns and
    /// rows of cells from the white ring's top-left corner, along the tag's columns (corner
    /// 1 → 2) and rows (corner 1 → 4).
    pub(super) plane_to_cells: Matrix3<f64>,
    /// Half the plate's side, in cells.
    pub(super) half_plate_cells: f64,
    /// The plate's four corners in the marker frame (m).
    pub(super) plate_corners: [Vector3<f64>; 4],
    /// The sensor's noise.
    pub(super) noise: SensorNoise,
    pub(super) white: f32,
    pub(super) background: f32,
}

/// The plate's centre in the tag's cell coordinates: the tag's middle, five cells from its
/// top-left corner (the white ring's) along each axis.
const CENTRE_CELLS: f64 = TAG_CELLS as f64 / 2.0;

impl Scene {
    /// The tag `pattern` printed so that its outer black square's corners are `marker`'s
    /// corners 1–4 (top-left, top-right, bottom-right, bottom-left seen from the front), on
    /// a plate of `spec`'s side.
    pub fn new(pattern: TagPattern, marker: &Marker, spec: &SensingSpec) -> Scene {
        let c = marker.corners.map(|c| c.xy());
        let side = marker.side;
        let (col_axis, row_axis) = ((c[1] - c[0]) / side, (c[3] - c[0]) / side);
        let half = spec.plate_side(side) / 2.0;
        let centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
        let corner = |s: f64, t: f64| {
            let p = centre + col_axis * (s * half) + row_axis * (t * half);
            Vector3::new(p.x, p.y, 0.0)
        };
        let plate_corners = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)];
        let (black, white) = (f32::from(spec.black), f32::from(spec.white));
        let mut cells = [white; TAG_CELLS * TAG_CELLS];
        for (k, shade) in cells.iter_mut().enumerate() {
            if pattern.black[k / TAG_CELLS][k % TAG_CELLS] {
                *shade = black;
            }
        }
        let cell_m = side / TAG_BLACK_CELLS as f64;
        let background = f32::from(spec.background);
        // The tag's top-left outer black corner (the marker's corner 1) is at cell (1, 1).
        let (a, b) = (col_axis / cell_m, row_axis / cell_m);
        let plane_to_cells =
            Matrix3::new(a.x, a.y, 1.0 - a.dot(&c[0]), b.x, b.y, 1.0 - b.dot(&c[0]), 0.0, 0.0, 1.0);
        Scene {
            cells,
            plane_to_cells,
            half_plate_cells: half / cell_m,
            plate_corners,
            noise: SensorNoise::new(spec, &[background, white, black]),
            white,
            background,
        }
    }

    /// The shade at the point `a` of the tag's cell coordinates: a tag cell's, the plate's
    /// white around the tag, or the background off the plate.
    pub(super) fn shade_at(&self, a: Vector2<f64>) -> f32 {
        if (a.x - CENTRE_CELLS).abs() > self.half_plate_cells
            || (a.y - CENTRE_CELLS).abs() > self.half_plate_cells
        {
            return self.background;
        }
        let cells = 0.0..TAG_CELLS as f64;
        if cells.contains(&a.x) && cells.contains(&a.y) {
            // (Through i32: one instruction on this target, and exact here, 0 ≤ a < 10.)
            self.cells[a.y as i32 as usize * TAG_CELLS + a.x as i32 as usize]
        } else {
            self.white
        }
    }
}

/// ⌊x⌋ for |x| < 2³¹, without the call `floor` is on this target.
fn floor(x: f64) -> i64 {
    let t = x as i32;
    i64::from(if f64::from(t) > x { t - 1 } else { t })
}

/// How one sub-pose's footprint of a pixel meets the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Meets {
    /// One shade.
    Whole(f32),
    /// Two shades on either side of one straight line.
    Split(Split),
    /// Anything else: every sample looks the scene up.
    Mixed,
}

/// Two shades on either side of a line of the tag's cell coordinates: `below` where the
/// coordinate `axis` (0: columns, 1: rows) is below `at`, `above` from it on (a grid line
/// between two cells, or the plate's edge with the background beyond).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Split {
    pub(super) axis: usize,
    pub(super) at: f64,
    pub(super) below: f32,
    pub(super) above: f32,
}

impl Scene {
    /// How the box `lo`–`hi` of the tag's cell coordinates (a footprint's bounds) meets the
    /// scene: one shade, two on either side of one line, or more.
    #[inline]
    pub(super) fn meets(&self, lo: Vector2<f64>, hi: Vector2<f64>) -> Meets {
        let (c, h) = (CENTRE_CELLS, self.half_plate_cells);
        if hi.x < c - h || lo.x > c + h || hi.y < c - h || lo.y > c + h {
            return Meets::Whole(self.background);
        }
        let on_plate = |a: usize| lo[a] >= c - h && hi[a] <= c + h;
        match (on_plate(0), on_plate(1)) {
            (true, true) => self.cells_meet(lo, hi),
            (false, true) => self.edge_meets(0, lo, hi),
            (true, false) => self.edge_meets(1, lo, hi),
            (false, false) => Meets::Mixed,
        }
    }

    /// How the box `lo`–`hi`, on the plate, meets the tag's cells (white around them).
    fn cells_meet(&self, lo: Vector2<f64>, hi: Vector2<f64>) -> Meets {
        let n = TAG_CELLS as f64;
        let (a0, a1) = (floor(lo.x.max(-1.0)), floor(hi.x.min(n)));
        let (b0, b1) = (floor(lo.y.max(-1.0)), floor(hi.y.min(n)));
        let s = self.cell_shade(a0, b0);
        let split = |axis: usize, at: i64, t: f32| {
            if t == s {
                Meets::Whole(s)
            } else {
                Meets::Split(Split { axis, at: at as f64, below: s, above: t })
            }
        };
        match (a1 - a0, b1 - b0) {
            (0, 0) => Meets::Whole(s),
            (1, 0) => split(0, a1, self.cell_shade(a1, b0)),
            (0, 1) => split(1, b1, self.cell_shade(a0, b1)),
            (da, db) if (da + 1) * (db + 1) <= 16 => {
                let one = (b0..=b1).all(|r| (a0..=a1).all(|col| self.cell_shade(col, r) == s));
                if one {
                    Meets::Whole(s)
                } else {
                    Meets::Mixed
                }
            }
            _ => Meets::Mixed,
        }
    }

    /// How the box `lo`–`hi`, across the plate's edge along `axis` and on the plate the
    /// other way, meets the scene: the background and one shade, or more.
    fn edge_meets(&self, axis: usize, lo: Vector2<f64>, hi: Vector2<f64>) -> Meets {
        let (c, h) = (CENTRE_CELLS, self.half_plate_cells);
        let (mut plo, mut phi) = (lo, hi);
        let low = lo[axis] < c - h && hi[axis] <= c + h;
        if low {
            plo[axis] = c - h;
        } else if hi[axis] > c + h && lo[axis] >= c - h {
            phi[axis] = c + h;
        } else {
            return Meets::Mixed;
        }
        match (self.cells_meet(plo, phi), low) {
            (Meets::Whole(inside), true) => {
                Meets::Split(Split { axis, at: c - h, below: self.background, above: inside })
            }
            (Meets::Whole(inside), false) => {
                Meets::Split(Split { axis, at: c + h, below: inside, above: self.background })
            }
            _ => Meets::Mixed,
        }
    }

    /// The shade of cell (column, row), white outside the tag (on the plate).
    fn cell_shade(&self, col: i64, row: i64) -> f32 {
        let inside = |i: i64| (0..TAG_CELLS as i64).contains(&i);
        if inside(row) && inside(col) {
            self.cells[row as usize * TAG_CELLS + col as usize]
        } else {
            self.white
        }
    }

    /// The shade under `split` of a point whose coordinate along the split's axis is `a`.
    pub(super) fn split_shade(&self, split: &Split, a: f64) -> f32 {
        if a >= split.at {
            split.above
        } else {
            split.below
        }
    }
}
