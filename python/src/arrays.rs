//! A trajectory's samples as named numeric arrays (row-major, one row per recorded instant),
//! made without the GIL and handed over as (bytearray of native-endian f64, shape), which
//! `vs6d_sim.result.Run` views as numpy arrays without another copy.

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};
use vs6d_sim::sim::Trajectory;

/// One array: its values and shape.
pub struct Array {
    values: Vec<f64>,
    shape: Vec<usize>,
}

/// A run's arrays, by name, in the order `vs6d_sim.Run` documents them.
pub struct RunArrays {
    /// Law and variant of the run.
    pub law: String,
    /// Variant.
    pub variant: String,
    arrays: Vec<(&'static str, Array)>,
}

fn column<const N: usize>(traj: &Trajectory, f: impl Fn(&vs6d_sim::sim::Sample) -> [f64; N]) -> Array {
    let values = traj.samples.iter().flat_map(&f).collect();
    Array { values, shape: vec![traj.samples.len(), N] }
}

/// A vector per sample (s, e, ẋ_r), NaN-padded to the longest (empty before the first law
/// update).
fn ragged(traj: &Trajectory, f: impl Fn(&vs6d_sim::sim::Sample) -> &[f64]) -> Array {
    let width = traj.samples.iter().map(|s| f(s).len()).max().unwrap_or(0);
    let mut values = Vec::with_capacity(traj.samples.len() * width);
    for s in &traj.samples {
        let v = f(s);
        values.extend_from_slice(v);
        values.extend(std::iter::repeat_n(f64::NAN, width - v.len()));
    }
    Array { values, shape: vec![traj.samples.len(), width] }
}

/// Four corners' pixels as u1 v1 … u4 v4, NaN for a corner not seen.
pub fn pixels(px: &[Option<nalgebra::Vector2<f64>>; 4]) -> [f64; 8] {
    let mut out = [f64::NAN; 8];
    for (i, p) in px.iter().enumerate() {
        if let Some(p) = p {
            out[2 * i] = p.x;
            out[2 * i + 1] = p.y;
        }
    }
    out
}

impl RunArrays {
    /// The arrays of `traj`.
    pub fn of(traj: &Trajectory) -> Self {
        let n = traj.samples.len();
        let six = |f: fn(&vs6d_sim::sim::Sample) -> &vs6d_sim::robot::JointVector| {
            column::<6>(traj, move |s| {
                let v = f(s);
                [v[0], v[1], v[2], v[3], v[4], v[5]]
            })
        };
        let pixel_array = |left: bool| {
            let mut a = column::<8>(traj, |s| pixels(if left { &s.left_px } else { &s.right_px }));
            a.shape = vec![n, 4, 2];
            a
        };
        let (left, right) = (pixel_array(true), pixel_array(false));
        let arrays = vec![
            ("t", Array { values: traj.samples.iter().map(|s| s.t).collect(), shape: vec![n] }),
            ("q", six(|s| &s.q)),
            ("qd", six(|s| &s.qd)),
            ("tau", six(|s| &s.tau)),
            ("tau_command", six(|s| &s.tau_command)),
            ("qd_r", six(|s| &s.qd_r)),
            ("left_px", left),
            ("right_px", right),
            (
                "marker_position",
                column::<3>(traj, |s| {
                    let p = s.base_from_marker.translation.vector;
                    [p.x, p.y, p.z]
                }),
            ),
            (
                "marker_orientation",
                column::<4>(traj, |s| {
                    let q = s.base_from_marker.rotation;
                    [q.i, q.j, q.k, q.w]
                }),
            ),
            ("twist", column::<6>(traj, |s| std::array::from_fn(|i| s.twist[i]))),
            ("s", ragged(traj, |s| s.s.as_slice())),
            ("e", ragged(traj, |s| s.e.as_slice())),
            ("xdot_r", ragged(traj, |s| s.xdot_r.as_slice())),
            (
                "command_ratio",
                Array { values: traj.samples.iter().map(|s| s.command_ratio).collect(), shape: vec![n] },
            ),
            ("goal", Array { values: traj.samples.iter().map(|s| s.goal as f64).collect(), shape: vec![n] }),
        ];
        Self { law: traj.law.clone(), variant: traj.variant.clone(), arrays }
    }

    /// The arrays as a dict name → (bytearray, shape), plus `law` and `variant`.
    pub fn into_py(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("law", &self.law)?;
        d.set_item("variant", &self.variant)?;
        for (name, a) in self.arrays {
            d.set_item(name, (PyByteArray::new(py, &f64_bytes(&a.values)), a.shape))?;
        }
        Ok(d)
    }
}

/// `values` as native-endian bytes (numpy's float64 on this machine).
pub fn f64_bytes(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_ne_bytes()).collect()
}

/// Native-endian f64 bytes back as values; None when the length is not a multiple of 8.
pub fn f64_values(bytes: &[u8]) -> Option<Vec<f64>> {
    (bytes.len() % 8 == 0)
        .then(|| bytes.chunks_exact(8).map(|c| f64::from_ne_bytes(c.try_into().expect("8 bytes"))).collect())
}
