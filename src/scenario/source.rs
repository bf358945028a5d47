//! A loaded scenario and the files it came from, with errors located at a field's line:
//! the value `load` produces and `validate` and `solve` read.

use std::path::PathBuf;

use super::spec::ScenarioSpec;
use crate::error::Error;

/// One source file of a scenario: its path, text and parsed spans.
#[derive(Debug, Clone)]
pub struct Source {
    /// Path as given (scenario) or resolved (include).
    pub path: PathBuf,
    /// The file's text.
    pub text: String,
}

impl Source {
    /// 1-based line of the key at a dotted `field` path (e.g. `table_px.initial`), if present.
    /// Array indices in the path (`laws.2`) locate the array itself.
    pub fn line_of(&self, field: &str) -> Option<usize> {
        let doc = toml_edit::ImDocument::parse(self.text.as_str()).ok()?;
        let mut item = doc.as_item();
        for key in field.split('.').take_while(|k| k.parse::<usize>().is_err()) {
            item = item.get(key)?;
        }
        let span = item.span().or_else(|| item.as_value().and_then(|v| v.span()))?;
        Some(line_at(&self.text, span.start))
    }

    /// Whether this file defines `field` (a top-level key).
    pub fn defines(&self, key: &str) -> bool {
        toml_edit::ImDocument::parse(self.text.as_str()).map(|d| d.contains_key(key)).unwrap_or(false)
    }

    /// An error located at `field` in this file.
    pub fn error(&self, field: &str, reason: impl Into<String>) -> Error {
        let top = field.split('.').next().unwrap_or(field);
        let line = self.line_of(field).or_else(|| self.line_of(top));
        Error::Scenario { file: self.path.clone(), line, field: field.to_string(), reason: reason.into() }
    }
}

/// A loaded, validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario file.
    pub source: Source,
    /// Its include, if any.
    pub include: Option<Source>,
    /// The merged spec with defaults filled in and relative paths resolved.
    pub spec: ScenarioSpec,
    /// The URDF path, resolved against the file that names it.
    pub urdf_path: PathBuf,
}

impl Scenario {
    /// The file that defines the top-level table `key` (the scenario wins over its include).
    pub fn source_of(&self, key: &str) -> &Source {
        match &self.include {
            Some(inc) if !self.source.defines(key) && inc.defines(key) => inc,
            _ => &self.source,
        }
    }

    /// An error at `field`, located in whichever file defines it.
    pub fn error(&self, field: &str, reason: impl Into<String>) -> Error {
        let top = field.split('.').next().unwrap_or(field);
        self.source_of(top).error(field, reason)
    }
}

/// The 1-based line of byte `offset` in `text`.
pub(crate) fn line_at(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|b| *b == b'\n').count() + 1
}
