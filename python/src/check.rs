//! `check`: a scenario validated, solved and planned without simulating, as
//! `vs6d-sim check --json` reports it (endpoints, run names, the resolved scenario).

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use serde_json::json;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::{plan, run_stem};

use crate::arg;
use crate::errors::{argument, to_py};
use crate::scenario_input::{kinematic_text, load_given};

/// The scenario checked, as JSON text; raises the scenario's error otherwise.
/// Arguments: kind, value, base (as for `run`).
pub fn check(py: Python<'_>, args: &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>> {
    let (kind, value, base): (String, String, Option<String>) = (arg(args, 0)?, arg(args, 1)?, arg(args, 2)?);
    if let Some((path, text)) = kinematic_text(&kind, &value, base.as_deref()) {
        let spec = vs6d_sim::kinematic::load_kinematic(&path, &text).map_err(to_py)?;
        let text = serde_json::to_string(&spec.check_report()).map_err(|e| argument("check", e))?;
        return Ok(text.into_pyobject(py)?.into_any().unbind());
    }
    let scenario = load_given(py, &kind, &value, base.as_deref())?;
    let (solved, runs) = py
        .detach(|| -> vs6d_sim::Result<_> {
            let solved = solve(&scenario)?;
            let runs = plan(&scenario, &solved)?;
            Ok((solved, runs))
        })
        .map_err(to_py)?;
    let px = |p: &[nalgebra::Vector2<f64>; 4]| p.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>();
    let endpoints: Vec<_> = solved
        .endpoints
        .iter()
        .map(|e| {
            let m = e.base_from_marker.to_homogeneous();
            json!({
                "name": e.name,
                "q": e.q.as_slice(),
                "base_from_marker": (0..4).map(|r| (0..4).map(|c| m[(r, c)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "left_px": px(&e.left_px),
                "right_px": px(&e.right_px),
                "table_px": e.table_px,
                "max_reprojection_error_px": e.max_reprojection_error_px,
                "min_border_margin_px": e.min_border_margin_px,
            })
        })
        .collect();
    let out = json!({
        "scenario": scenario.spec.name,
        "endpoints": endpoints,
        "runs": runs.iter().map(|r| run_stem(&r.law, &r.variant)).collect::<Vec<_>>(),
        "resolved": scenario.spec,
    });
    let text = serde_json::to_string(&out).map_err(|e| argument("check", e))?;
    Ok(text.into_pyobject(py)?.into_any().unbind())
}
