//! `vs6d_sim._native`: the Rust side of the `vs6d_sim` Python package. Each function takes
//! plain positional Python values (the package's `api.py` is the only caller), runs the
//! library with the GIL released, and hands back plain data (JSON text, f64 bytes) that
//! `vs6d_sim/` shapes into the public API.
//!
//! The module is made by hand (`PyInit__native`, closures) rather than with pyo3's proc
//! macros: see Cargo.toml for why.

mod arrays;
mod check;
mod errors;
mod interrupt;
mod kinematic;
mod lens;
mod py_law;
mod recording;
mod run;
mod scenario_input;
mod sweep;

use pyo3::prelude::*;
use pyo3::types::{PyCFunction, PyDict, PyModule, PyTuple};

/// A module function: positional arguments in, a Python value out.
type Function = fn(Python<'_>, &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>>;

/// Positional argument `i` of a module function, converted.
pub fn arg<T: for<'a, 'py> FromPyObject<'a, 'py>>(args: &Bound<'_, PyTuple>, i: usize) -> PyResult<T> {
    args.get_item(i)?.extract().map_err(Into::into)
}

fn registered_laws(py: Python<'_>, _args: &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>> {
    Ok(vs6d_sim::laws::registry::names().into_pyobject(py)?.into_any().unbind())
}

/// The scenario files directly in a folder (the `*.toml` files no other file there includes:
/// the arm scenarios `make` and the golden test find, and the kinematic ones), sorted: list
/// of paths.
fn scenario_files(py: Python<'_>, args: &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>> {
    let dir: std::path::PathBuf = arg(args, 0)?;
    let mut files = vs6d_sim::scenario::scenario_files(&dir).map_err(errors::to_py)?;
    // The kinematic scenarios ([plant] kind = "kinematic") run by name too.
    files.extend(vs6d_sim::scenario::kinematic_files(&dir).map_err(errors::to_py)?);
    files.sort();
    let files: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    Ok(files.into_pyobject(py)?.into_any().unbind())
}

/// The module's definition: CPython takes only a module made from one as an extension's.
static mut MODULE_DEF: pyo3::ffi::PyModuleDef = pyo3::ffi::PyModuleDef {
    m_base: pyo3::ffi::PyModuleDef_HEAD_INIT,
    m_name: c"vs6d_sim._native".as_ptr(),
    m_doc: std::ptr::null(),
    m_size: -1,
    m_methods: std::ptr::null_mut(),
    m_slots: std::ptr::null_mut(),
    m_traverse: None,
    m_clear: None,
    m_free: None,
};

fn module(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    // SAFETY: the definition lives for the whole process and CPython calls this once per
    // import, with the GIL held.
    let m = unsafe {
        let ptr = pyo3::ffi::PyModule_Create(std::ptr::addr_of_mut!(MODULE_DEF));
        Bound::from_owned_ptr_or_err(py, ptr)?.cast_into::<PyModule>()?
    };
    errors::register(&m)?;
    let functions: [(&'static std::ffi::CStr, Function); 8] = [
        (c"run", run::run),
        (c"check", check::check),
        (c"sweep", sweep::sweep),
        (c"read_recording", recording::read_recording),
        (c"registered_laws", registered_laws),
        (c"scenario_files", scenario_files),
        (c"project_points", lens::project_points),
        (c"undistort_points", lens::undistort_points),
    ];
    for (name, f) in functions {
        let closure = move |args: &Bound<'_, PyTuple>, _kw: Option<&Bound<'_, PyDict>>| f(args.py(), args);
        let function = PyCFunction::new_closure(py, Some(name), None, closure)?;
        m.add(name.to_str().expect("ASCII names"), function)?;
    }
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(m)
}

/// The module's entry point, which CPython calls on `import vs6d_sim._native`.
///
/// # Safety
/// Called by the interpreter, with the GIL held, once per import.
#[no_mangle]
pub unsafe extern "C" fn PyInit__native() -> *mut pyo3::ffi::PyObject {
    Python::attach(|py| match module(py) {
        Ok(m) => m.into_ptr(),
        Err(e) => {
            e.restore(py);
            std::ptr::null_mut()
        }
    })
}
