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
    /// 1-based line of the value at a `field` path (e.g. `table_px.initial`,
    /// `claims[2].below`), if present; the line of the deepest part of the path found.
    pub fn line_of(&self, field: &str) -> Option<usize> {
        let doc = toml_edit::ImDocument::parse(self.text.as_str()).ok()?;
        let mut item = doc.as_item();
        let mut span = None;
        for step in steps(field) {
            let next = match step {
                Step::Key(k) => item.get(k),
                Step::Index(i) => item.get(i),
            };
            let Some(next) = next else { break };
            item = next;
            span = item.span().or_else(|| item.as_value().and_then(|v| v.span())).or(span);
        }
        Some(line_at(&self.text, span?.start))
    }

    /// Whether this file defines `field` (a top-level key).
    pub fn defines(&self, key: &str) -> bool {
        toml_edit::ImDocument::parse(self.text.as_str()).map(|d| d.contains_key(key)).unwrap_or(false)
    }

    /// An error located at `field` in this file. Indices may be written as keys
    /// (`claims.2.below`); the error writes them as indices (`claims[2].below`).
    pub fn error(&self, field: &str, reason: impl Into<String>) -> Error {
        let field = bracketed(field);
        let line = self.line_of(&field);
        Error::Scenario { file: self.path.clone(), line, field, reason: reason.into() }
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
        let top = field.split(['.', '[']).next().unwrap_or(field);
        self.source_of(top).error(field, reason)
    }
}

/// The 1-based line of byte `offset` in `text`.
pub(crate) fn line_at(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|b| *b == b'\n').count() + 1
}

/// One step of a field's path: a key, or an index into an array (of tables or values).
pub(crate) enum Step {
    Key(String),
    Index(usize),
}

/// The steps of `claims[2].below` (or `claims.2.below`): keys, and indices where a part is
/// a number or in brackets.
fn steps(field: &str) -> Vec<Step> {
    let mut out = Vec::new();
    for part in field.split('.') {
        let (key, indices) = part.split_once('[').map_or((part, ""), |(k, rest)| (k, rest));
        match key.parse::<usize>() {
            Ok(i) => out.push(Step::Index(i)),
            Err(_) if !key.is_empty() => out.push(Step::Key(key.to_string())),
            Err(_) => {}
        }
        for i in indices.split('[').filter_map(|i| i.trim_end_matches(']').parse().ok()) {
            out.push(Step::Index(i));
        }
    }
    out
}

/// The path as errors write it: `claims[2].below`, `target.segment[1].move_mm`.
pub(crate) fn dotted(path: &[Step]) -> String {
    let mut out = String::new();
    for step in path {
        match step {
            Step::Key(k) if out.is_empty() => out.push_str(k),
            Step::Key(k) => {
                out.push('.');
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// `field` with its numeric parts written as indices: `claims.2.below` → `claims[2].below`.
fn bracketed(field: &str) -> String {
    dotted(&steps(field))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numeric_parts_are_written_as_indices() {
        assert_eq!(bracketed("claims.2.below_factor_of.law"), "claims[2].below_factor_of.law");
        assert_eq!(bracketed("target.segment[1].move_mm"), "target.segment[1].move_mm");
        assert_eq!(bracketed("table_px.initial"), "table_px.initial");
        assert_eq!(bracketed("faults.occlusions_s.0.1"), "faults.occlusions_s[0][1]");
    }

    #[test]
    fn a_path_with_indices_finds_its_line() {
        let text = "laws = [\"a\",\n \"b\"]\n[[claims]]\nx = 1\n[[claims]]\nx = 2\ny = { z = 3 }\n";
        let s = Source { path: "f.toml".into(), text: text.into() };
        assert_eq!(s.line_of("laws[1]"), Some(2));
        assert_eq!(s.line_of("claims[1]"), Some(5));
        assert_eq!(s.line_of("claims[1].x"), Some(6));
        assert_eq!(s.line_of("claims.1.y.z"), Some(7));
        assert_eq!(s.line_of("claims[1].nothing"), Some(5), "the deepest part found");
        assert_eq!(s.line_of("nothing"), None);
    }
}
