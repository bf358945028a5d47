//! A scenario as Python gives it: a path, TOML text, or a dict (sent as JSON), each loaded as
//! the CLI loads a file, with errors that name the file, line and field.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use vs6d_sim::scenario::{load, load_text, Scenario};

use crate::errors::{argument, to_py};

/// The file a scenario given as text or a dict stands for when the caller names none: errors
/// name it and its relative paths (include, URDF) resolve against the working directory.
const UNNAMED: &str = "scenario.toml";

/// The scenario's TOML text and the file it stands for, when it is a kinematic scenario
/// (`[plant] kind = "kinematic"`, run by `crate::kinematic`); None otherwise, or when the text
/// cannot be had here (the arm loader then reports why).
pub fn kinematic_text(kind: &str, value: &str, base: Option<&str>) -> Option<(PathBuf, String)> {
    let stands_for = || Some(std::env::current_dir().ok()?.join(base.unwrap_or(UNNAMED)));
    let (path, text) = match kind {
        "path" => (PathBuf::from(value), std::fs::read_to_string(value).ok()?),
        "toml" => (stands_for()?, value.to_string()),
        "json" => (stands_for()?, toml::to_string(&serde_json::from_str::<toml::Table>(value).ok()?).ok()?),
        _ => return None,
    };
    vs6d_sim::scenario::is_kinematic(&text).then_some((path, text))
}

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
