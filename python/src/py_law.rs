//! A law written in Python behind the library's [`Law`] trait: the loop calls its `set_goal`
//! at each goal and its `evaluate` every law tick, with the GIL taken for just that call.
//!
//! The Python side sees the controller's rig and the marker as a dict of numpy arrays
//! ([`context`]) and an observation as a (2, 4, 2) array: camera (left, right), corner 1–4,
//! (u, v) in px, NaN where the corner is not seen. `evaluate` returns (s, e, J_img) or
//! (s, e, J_img, unused_corners), J_img = ∂e/∂V of shape (dim, 6), V = [v; ω] of the marker
//! centre in the base frame. Raising `LawUnavailable` is the law having no usable output (the
//! loop holds); any other exception stops the batch and is raised from `run`.

use std::sync::{Arc, Mutex};

use nalgebra::{DMatrix, DVector};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArray3, PyArrayLike1, PyArrayLike2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use vs6d_sim::laws::{Law, LawContext, LawEval};
use vs6d_sim::vision::{Camera, Marker, StereoObservation, StereoRig};
use vs6d_sim::{Error, Result};

use crate::errors::LawUnavailable;
use crate::interrupt::StopFlag;

/// A Python object with the `vs6d_sim.Law` shape, as a library law.
pub struct PyLaw {
    /// The name it was given in `extra_laws` (leaked once per `run` call: the trait hands
    /// out `&'static str`).
    name: &'static str,
    object: Py<PyAny>,
    dim: usize,
    units: DVector<f64>,
    stop: Arc<StopFlag>,
    /// The last rig and marker handed to Python, and their dict (rebuilt when the rig
    /// changes, e.g. under online calibration).
    context: Mutex<Option<(StereoRig, Marker, Py<PyDict>)>>,
}

impl PyLaw {
    /// Wrap `object` (checked for `dim`, `set_goal`, `evaluate`, `units`) as the law `name`.
    pub fn new(py: Python<'_>, name: &str, object: Bound<'_, PyAny>, stop: Arc<StopFlag>) -> PyResult<Self> {
        let bad = |why: String| pyo3::exceptions::PyTypeError::new_err(format!("extra_laws[{name:?}]: {why}"));
        for method in ["set_goal", "evaluate", "units"] {
            if !object.hasattr(method)? {
                return Err(bad(format!("has no {method}(); subclass vs6d_sim.Law")));
            }
        }
        let dim: usize = object
            .getattr("dim")
            .and_then(|d| d.extract())
            .map_err(|_| bad("dim must be a positive int (the number of features)".into()))?;
        if dim == 0 {
            return Err(bad("dim must be a positive int (the number of features)".into()));
        }
        let units = object.call_method0("units")?;
        let units: PyArrayLike1<f64, AllowTypeChange> = units.extract()?;
        let units = DVector::from_column_slice(units.as_slice()?);
        if units.len() != dim {
            return Err(bad(format!("units() has {} values, dim is {dim}", units.len())));
        }
        let _ = py;
        Ok(Self {
            name: Box::leak(name.to_string().into_boxed_str()),
            object: object.unbind(),
            dim,
            units,
            stop,
            context: Mutex::new(None),
        })
    }

    /// The context dict of `ctx`, from the cache when the rig and marker are the same.
    fn context<'py>(&self, py: Python<'py>, ctx: &LawContext) -> PyResult<Bound<'py, PyDict>> {
        let mut cache = self.context.lock().expect("no panic while holding the cache");
        if let Some((rig, marker, dict)) = cache.as_ref() {
            if rig == ctx.rig && marker == ctx.marker {
                return Ok(dict.bind(py).clone());
            }
        }
        let dict = context(py, ctx.rig, ctx.marker)?;
        *cache = Some((*ctx.rig, *ctx.marker, dict.clone().unbind()));
        Ok(dict)
    }

    /// Call `method(ctx, observation)` on the Python object.
    fn call<'py>(
        &self,
        py: Python<'py>,
        method: &str,
        ctx: &LawContext,
        obs: &StereoObservation,
    ) -> PyResult<Bound<'py, PyAny>> {
        let args = (self.context(py, ctx)?, observation(py, obs));
        self.object.bind(py).call_method1(method, args)
    }

    /// A Python exception as the library's error: `LawUnavailable` is a hold; anything else
    /// also stops the batch, to be raised from `run`.
    fn fail(&self, py: Python<'_>, method: &str, e: PyErr) -> Error {
        let reason = e.value(py).to_string();
        if !e.is_instance_of::<LawUnavailable>(py) {
            self.stop.set(e);
        }
        Error::Numerical { what: format!("{} ({method})", self.name), reason }
    }

    fn parse_eval(&self, result: &Bound<'_, PyAny>) -> PyResult<LawEval> {
        let bad = |why: String| {
            pyo3::exceptions::PyValueError::new_err(format!("law {:?}: evaluate: {why}", self.name))
        };
        let tuple = result
            .downcast::<PyTuple>()
            .map_err(|_| bad("must return (s, e, J_img) or (s, e, J_img, unused_corners)".into()))?;
        if !(3..=4).contains(&tuple.len()) {
            return Err(bad(format!("returned {} values; expected 3 or 4", tuple.len())));
        }
        let vector = |i: usize, what: &str| -> PyResult<DVector<f64>> {
            let a: PyArrayLike1<f64, AllowTypeChange> = tuple.get_item(i)?.extract()?;
            let v = DVector::from_column_slice(a.as_slice()?);
            if v.len() != self.dim {
                return Err(bad(format!("{what} has {} values, dim is {}", v.len(), self.dim)));
            }
            Ok(v)
        };
        let (s, e) = (vector(0, "s")?, vector(1, "e")?);
        let j: PyArrayLike2<f64, AllowTypeChange> = tuple.get_item(2)?.extract()?;
        let view = j.as_array();
        if view.shape() != [self.dim, 6] {
            return Err(bad(format!("J_img is {:?}, expected [{}, 6]", view.shape(), self.dim)));
        }
        let j_img = DMatrix::from_fn(self.dim, 6, |r, c| view[[r, c]]);
        let unused_corners: Vec<usize> = match tuple.len() {
            4 => tuple.get_item(3)?.extract()?,
            _ => Vec::new(),
        };
        if let Some(c) = unused_corners.iter().find(|c| **c > 3) {
            return Err(bad(format!("unused corner {c} is not 0–3")));
        }
        Ok(LawEval { s, e, j_img, unused_corners })
    }
}

impl Clone for PyLaw {
    /// A deep copy of the Python object (`copy.deepcopy`), so a run's goal is its own.
    fn clone(&self) -> Self {
        let object = Python::attach(|py| {
            let copied = py.import("copy").and_then(|m| m.call_method1("deepcopy", (self.object.bind(py),)));
            match copied {
                Ok(o) => o.unbind(),
                Err(e) => {
                    self.stop.set(e);
                    self.object.clone_ref(py)
                }
            }
        });
        Self {
            name: self.name,
            object,
            dim: self.dim,
            units: self.units.clone(),
            stop: self.stop.clone(),
            context: Mutex::new(None),
        }
    }
}

impl Law for PyLaw {
    fn name(&self) -> &'static str {
        self.name
    }

    fn dim(&self) -> usize {
        self.dim
    }

    fn set_goal(&mut self, ctx: &LawContext, desired: &StereoObservation) -> Result<()> {
        Python::attach(|py| self.call(py, "set_goal", ctx, desired).map(|_| ()).map_err(|e| self.fail(py, "set_goal", e)))
    }

    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        Python::attach(|py| {
            self.call(py, "evaluate", ctx, current)
                .and_then(|r| self.parse_eval(&r))
                .map_err(|e| self.fail(py, "evaluate", e))
        })
    }

    fn units(&self) -> DVector<f64> {
        self.units.clone()
    }
}

/// A camera as a dict: K (3×3), R and t of X_cam = R·X_base + t, width and height (px).
fn camera<'py>(py: Python<'py>, c: &Camera) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let rows = |m: nalgebra::Matrix3<f64>| (0..3).map(|r| (0..3).map(|k| m[(r, k)]).collect()).collect::<Vec<Vec<f64>>>();
    d.set_item("K", PyArray2::from_vec2(py, &rows(c.intrinsic_matrix())).expect("3×3"))?;
    d.set_item("R", PyArray2::from_vec2(py, &rows(c.rotation)).expect("3×3"))?;
    d.set_item("t", PyArray1::from_slice(py, c.translation.as_slice()))?;
    d.set_item("width", c.width)?;
    d.set_item("height", c.height)?;
    Ok(d)
}

/// The context a Python law sees: `left`, `right` ([`camera`] dicts of the controller's rig)
/// and `marker_corners` (4×3, the corners in the marker frame, m).
pub fn context<'py>(py: Python<'py>, rig: &StereoRig, marker: &Marker) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("left", camera(py, &rig.left)?)?;
    d.set_item("right", camera(py, &rig.right)?)?;
    let corners: Vec<Vec<f64>> = marker.corners.iter().map(|p| vec![p.x, p.y, p.z]).collect();
    d.set_item("marker_corners", PyArray2::from_vec2(py, &corners).expect("4×3"))?;
    Ok(d)
}

/// An observation as a (2, 4, 2) array, NaN where a corner is not seen.
pub fn observation<'py>(py: Python<'py>, obs: &StereoObservation) -> Bound<'py, PyArray3<f64>> {
    let mut v = Vec::with_capacity(16);
    for side in [&obs.left, &obs.right] {
        for p in side {
            match p {
                Some(p) => v.extend([p.x, p.y]),
                None => v.extend([f64::NAN, f64::NAN]),
            }
        }
    }
    PyArray1::from_vec(py, v).reshape([2, 4, 2]).expect("16 values")
}
