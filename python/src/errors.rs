//! The package's exceptions: the library's one-line error message (file:line: field: reason,
//! as the CLI prints it after `error: `) in a Python exception.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(_native, Vs6dError, PyException, "An error of the vs6d-sim library (the CLI's message).");
create_exception!(
    _native,
    ScenarioError,
    Vs6dError,
    "A scenario or sweep file is malformed or asks for something impossible: file:line: field: reason."
);
create_exception!(
    _native,
    LawUnavailable,
    PyException,
    "Raised by a Python law's evaluate (or set_goal) when it has no usable output now: the loop \
     holds as it does for a built-in law that lost its corners."
);

/// Add the exception types to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Vs6dError", py.get_type::<Vs6dError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("LawUnavailable", py.get_type::<LawUnavailable>())?;
    Ok(())
}

/// A library error as the matching Python exception.
pub fn to_py(e: vs6d_sim::Error) -> PyErr {
    match e {
        vs6d_sim::Error::Scenario { .. } => ScenarioError::new_err(e.to_string()),
        vs6d_sim::Error::Interrupted => pyo3::exceptions::PyKeyboardInterrupt::new_err("interrupted"),
        other => Vs6dError::new_err(other.to_string()),
    }
}

/// A binding-side problem with an argument, in the CLI's `flag: reason` form.
pub fn argument(what: &str, reason: impl std::fmt::Display) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(format!("{what}: {reason}"))
}
