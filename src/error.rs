//! The library's one error type: every failure carries the context a user needs to fix it.

use std::path::PathBuf;

/// Result alias for the library.
pub type Result<T> = std::result::Result<T, Error>;

/// Every way the library can fail, each with the file, element or field involved.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: cannot read: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error (shown in the message, not chained, so it prints once).
        cause: std::io::Error,
    },
    /// The URDF is malformed or does not describe the expected robot.
    #[error("{path}: {element}: {reason}")]
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// The element (link or joint name, or the XML part) at fault.
        element: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A vector has the wrong number of entries.
    #[error("{what}: expected {required} values, got {input}")]
    SizeMismatch {
        /// What the vector is.
        what: String,
        /// Entries given.
        input: usize,
        /// Entries required.
        required: usize,
    },
    /// A joint value is outside its limits.
    #[error("{what}: joint {joint} = {value} is outside its limits [{lower}, {upper}]")]
    JointLimit {
        /// What the vector is.
        what: String,
        /// Joint number, 1-based.
        joint: usize,
        /// The offending value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A matrix that must be invertible or positive definite is not.
    #[error("{what} is singular or not positive definite{detail}")]
    Singular {
        /// Which matrix.
        what: String,
        /// Extra context (may be empty).
        detail: String,
    },
    /// A numerical procedure failed (did not converge, produced a non-finite value).
    #[error("{what}: {reason}")]
    Numerical {
        /// Which procedure.
        what: String,
        /// Why it failed.
        reason: String,
    },
    /// A law name that is neither registered nor given with the run.
    #[error("unknown law {name:?}; known: {known}")]
    UnknownLaw {
        /// The name asked for.
        name: String,
        /// The names that are known, comma-separated.
        known: String,
    },
    /// A geometric estimate (triangulation, rigid fit, PnP) cannot be made from the data.
    #[error("{what}: {reason}")]
    Estimation {
        /// Which estimate.
        what: String,
        /// Why the data do not determine it.
        reason: String,
    },
    /// An image point an estimate needs was not observed.
    #[error("{what}: corner {corner} is not visible")]
    NotVisible {
        /// Which estimate and camera.
        what: String,
        /// Corner number, 1-based.
        corner: usize,
    },
    /// A settings struct has a field with an invalid value.
    #[error("{what}: {field}: {reason}")]
    Config {
        /// Which settings.
        what: String,
        /// The field at fault.
        field: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The physics engine could not be set up as required.
    #[error("physics: {what}: {reason}")]
    Physics {
        /// The part of the plant involved (link, joint, multibody).
        what: String,
        /// What went wrong.
        reason: String,
    },
    /// A scenario file is malformed or asks for something impossible.
    #[error("{}: {field}: {reason}", location(file, *line))]
    Scenario {
        /// The file at fault (the scenario or its include).
        file: PathBuf,
        /// 1-based line of the field, when known.
        line: Option<usize>,
        /// Dotted field path, e.g. `table_px.initial`.
        field: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A figure could not be drawn or written.
    #[error("{what}: cannot draw: {reason}")]
    Plot {
        /// The figure file or panel.
        what: String,
        /// What went wrong.
        reason: String,
    },
    /// A run recording (MCAP) could not be written or read back.
    #[error("{}: {reason}", path.display())]
    Record {
        /// The recording file.
        path: PathBuf,
        /// What went wrong.
        reason: String,
    },
    /// A golden trajectory file is malformed.
    #[error("{}: {reason}", location(path, *line))]
    Golden {
        /// The golden file.
        path: PathBuf,
        /// 1-based line at fault, when known.
        line: Option<usize>,
        /// Why it is rejected.
        reason: String,
    },
    /// A results file the report reads (`summary.json`, `sweep_summary.json`) is not of the
    /// expected format, or a results directory has nothing to report.
    #[error("{}: {reason}", at_field(path, field))]
    Report {
        /// The file (or directory) at fault.
        path: PathBuf,
        /// Dotted field path, e.g. `runs[2].status`; empty for the whole file.
        field: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The caller asked the batch to stop (Ctrl-C in a binding); no summary was made.
    #[error("interrupted")]
    Interrupted,
}

fn location(file: &std::path::Path, line: Option<usize>) -> String {
    match line {
        Some(l) => format!("{}:{l}", file.display()),
        None => file.display().to_string(),
    }
}

fn at_field(path: &std::path::Path, field: &str) -> String {
    match field {
        "" => path.display().to_string(),
        f => format!("{}: {f}", path.display()),
    }
}
