//! A law written in Python behind the library's [`Law`] trait: the loop calls its `set_goal`
//! at each goal and its `evaluate` every law tick, taking the GIL for just that call.
//!
//! What the Python side sees (`vs6d_sim.Law`'s docs): the controller's rig and the marker as a
//! dict of numpy arrays, an observation as a (2, 4, 2) array, NaN where a corner is not seen;
//! `vs6d_sim/law_adapter.py` makes them and checks the shapes of what comes back. Raising
//! `LawUnavailable` is the law having no usable output (the loop holds); any other exception
//! stops the batch and is raised from `run`.

use std::sync::{Arc, Mutex};

use nalgebra::{DMatrix, DVector};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes};
use vs6d_sim::laws::{Law, LawContext, LawEval};
use vs6d_sim::vision::{Camera, Marker, StereoObservation, StereoRig};
use vs6d_sim::{Error, Result};

use crate::arrays::{f64_bytes, f64_values};
use crate::errors::LawUnavailable;
use crate::interrupt::StopFlag;

/// A Python object with the `vs6d_sim.Law` shape, as a library law.
pub struct PyLaw {
    /// The name it was given in `extra_laws` (leaked once per `run` call: the trait hands
    /// out `&'static str`).
    name: &'static str,
    object: Py<PyAny>,
    /// `vs6d_sim.law_adapter`.
    adapter: Py<PyModule>,
    dim: usize,
    units: DVector<f64>,
    stop: Arc<StopFlag>,
    /// The last rig and marker handed to Python, and their dict (rebuilt when the rig
    /// changes, e.g. under online calibration).
    context: Mutex<Option<(StereoRig, Marker, Py<PyAny>)>>,
}

impl PyLaw {
    /// Wrap `object` (checked for `dim`, `set_goal`, `evaluate`, `units`) as the law `name`.
    pub fn new(py: Python<'_>, name: &str, object: Bound<'_, PyAny>, stop: Arc<StopFlag>) -> PyResult<Self> {
        let bad = |why: &str| pyo3::exceptions::PyTypeError::new_err(format!("extra_laws[{name:?}]: {why}"));
        for method in ["set_goal", "evaluate", "units"] {
            if !object.hasattr(method)? {
                return Err(bad(&format!("has no {method}(); subclass vs6d_sim.Law")));
            }
        }
        let dim = object.getattr("dim").and_then(|d| d.extract::<usize>()).ok().filter(|d| *d > 0);
        let dim = dim.ok_or_else(|| bad("dim must be a positive int (the number of features)"))?;
        let adapter = py.import("vs6d_sim.law_adapter")?;
        let units = adapter.call_method1("units", (&object, name, dim))?;
        let units = f64_values(units.cast::<PyBytes>()?.as_bytes()).expect("float64 bytes");
        Ok(Self {
            name: Box::leak(name.to_string().into_boxed_str()),
            object: object.unbind(),
            adapter: adapter.unbind(),
            dim,
            units: DVector::from_vec(units),
            stop,
            context: Mutex::new(None),
        })
    }

    /// The context dict of `ctx`, from the cache when the rig and marker are the same.
    fn context<'py>(&self, py: Python<'py>, ctx: &LawContext) -> PyResult<Bound<'py, PyAny>> {
        let mut cache = self.context.lock().expect("no panic while holding the cache");
        if let Some((rig, marker, dict)) = cache.as_ref() {
            if rig == ctx.rig && marker == ctx.marker {
                return Ok(dict.bind(py).clone());
            }
        }
        let corners: Vec<f64> = ctx.marker.corners.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
        let dict = self
            .adapter
            .bind(py)
            .call_method1("context", (camera(&ctx.rig.left), camera(&ctx.rig.right), corners))?;
        *cache = Some((*ctx.rig, *ctx.marker, dict.clone().unbind()));
        Ok(dict)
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

    fn evaluate_py(&self, py: Python<'_>, ctx: &LawContext, obs: &StereoObservation) -> PyResult<LawEval> {
        let args = (self.object.bind(py), self.name, self.dim, self.context(py, ctx)?, observation(py, obs));
        let out = self.adapter.bind(py).call_method1("evaluate", args)?;
        let (s, e, j, unused_corners): (
            Bound<'_, PyBytes>,
            Bound<'_, PyBytes>,
            Bound<'_, PyBytes>,
            Vec<usize>,
        ) = out.extract()?;
        let values = |b: &Bound<'_, PyBytes>| f64_values(b.as_bytes()).expect("float64 bytes");
        // numpy's C order is row-major; nalgebra's storage is column-major.
        let j_img = DMatrix::from_row_slice(self.dim, 6, &values(&j));
        Ok(LawEval {
            s: DVector::from_vec(values(&s)),
            e: DVector::from_vec(values(&e)),
            j_img,
            unused_corners,
        })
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
        Python::attach(|py| Self {
            name: self.name,
            object,
            adapter: self.adapter.clone_ref(py),
            dim: self.dim,
            units: self.units.clone(),
            stop: self.stop.clone(),
            context: Mutex::new(None),
        })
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
        Python::attach(|py| {
            let set = |py: Python<'_>| -> PyResult<()> {
                let args = (self.object.bind(py), self.context(py, ctx)?, observation(py, desired));
                self.adapter.bind(py).call_method1("set_goal", args).map(|_| ())
            };
            set(py).map_err(|e| self.fail(py, "set_goal", e))
        })
    }

    fn evaluate(&self, ctx: &LawContext, current: &StereoObservation) -> Result<LawEval> {
        Python::attach(|py| self.evaluate_py(py, ctx, current).map_err(|e| self.fail(py, "evaluate", e)))
    }

    fn units(&self) -> DVector<f64> {
        self.units.clone()
    }
}

/// A camera's parameters: fx, fy, cx, cy, width, height, R (row-major), t.
fn camera(c: &Camera) -> Vec<f64> {
    let mut p = vec![c.fx, c.fy, c.cx, c.cy, f64::from(c.width), f64::from(c.height)];
    p.extend((0..3).flat_map(|r| (0..3).map(move |k| (r, k))).map(|(r, k)| c.rotation[(r, k)]));
    p.extend(c.translation.iter());
    p
}

/// An observation's 16 values (left corners 1–4 (u, v), then right), NaN where unseen, as a
/// bytearray (so the array over it is writable).
fn observation<'py>(py: Python<'py>, obs: &StereoObservation) -> Bound<'py, PyByteArray> {
    let mut v = Vec::with_capacity(16);
    for side in [&obs.left, &obs.right] {
        for p in side {
            match p {
                Some(p) => v.extend([p.x, p.y]),
                None => v.extend([f64::NAN, f64::NAN]),
            }
        }
    }
    PyByteArray::new(py, &f64_bytes(&v))
}
