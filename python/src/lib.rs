//! `vs6d_sim._native`: the Rust side of the `vs6d_sim` Python package. Each function takes
//! plain Python values, runs the library with the GIL released, and hands back plain data
//! (JSON text, numpy arrays) that `vs6d_sim/__init__.py` shapes into the public API.

mod arrays;
mod check;
mod errors;
mod interrupt;
mod py_law;
mod recording;
mod run;
mod scenario_input;
mod sweep;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(check::check, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(recording::read_recording, m)?)?;
    m.add_function(wrap_pyfunction!(registered_laws, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// The registered law names, in the paper's order.
#[pyfunction]
fn registered_laws() -> Vec<&'static str> {
    vs6d_sim::laws::registry::names()
}
