//! A scenario as Python gives it: a path, TOML text, or a dict (sent as JSON), each loaded as
//! the CLI loads a file, with errors that name the file, line and field.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use vs6d_sim::scenario::{load, load_text, Scenario};

use crate::errors::{argument, to_py};

/// The file a scenario given as text or a dict stands for when the caller names none: errors
/// name it and its relative paths (include, URDF) resolve against the working directory.
const UNNAMED: &str = "scenario.toml";

/// Load a scenario: `kind` is `path`, `toml` or `json` (a dict, serialised by the Python
/// side); `base` is the file text or a dict stands for (None: `./scenario.toml`).
pub fn load_given(py: Python<'_>, kind: &str, value: &str, base: Option<&str>) -> PyResult<Scenario> {
    let _ = py;
    let stands_for = || -> PyResult<PathBuf> {
        let cwd = std::env::current_dir().map_err(|e| argument("scenario", e))?;
        Ok(cwd.join(base.unwrap_or(UNNAMED)))
    };
    match kind {
        "path" => load(Path::new(value)).map_err(to_py),
        "toml" => load_text(&stands_for()?, value.to_string()).map_err(to_py),
        "json" => {
            let table: toml::Table = serde_json::from_str(value).map_err(|e| {
                argument("scenario dict", format!("not expressible as TOML ({e}; None has no TOML form)"))
            })?;
            let text = toml::to_string(&table).map_err(|e| argument("scenario dict", e))?;
            load_text(&stands_for()?, text).map_err(to_py)
        }
        other => Err(argument("scenario", format!("unknown kind {other:?}"))),
    }
}
