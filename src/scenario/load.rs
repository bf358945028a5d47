//! Reading a scenario file and its include into a [`ScenarioSpec`], with errors that name
//! the file, the line and the field.

use std::ops::Range;
use std::path::Path;

use serde::de::IntoDeserializer;
use serde::Deserialize;
use toml_edit::{DocumentMut, ImDocument, Item, Table, TableLike, Value};

use super::source::{dotted, line_at, Scenario, Source, Step};
use super::spec::ScenarioSpec;
use super::validate::validate;
use crate::error::{Error, Result};

fn read(path: &Path) -> Result<Source> {
    let text =
        std::fs::read_to_string(path).map_err(|cause| Error::Io { path: path.to_path_buf(), cause })?;
    Ok(Source { path: path.to_path_buf(), text })
}

/// An error of the toml crate at `span` of `source`, named by the field the span falls in.
fn toml_error(source: &Source, doc: Option<&Table>, span: Option<Range<usize>>, message: &str) -> Error {
    let field = span.as_ref().and_then(|s| match doc {
        Some(doc) => key_path_at(doc, s.start),
        None => table_before(&source.text, s.start),
    });
    Error::Scenario {
        file: source.path.clone(),
        line: span.map(|s| line_at(&source.text, s.start)),
        field: field.unwrap_or_else(|| "<file>".to_string()),
        reason: message.trim().replace('\n', " "),
    }
}

/// Parse one file and check it against [`ScenarioSpec`] (types, unknown fields), so every
/// mistake is reported in the file that makes it, even in a table the scenario overrides.
/// Returns the parsed document for the merge.
fn parse(source: &Source) -> Result<ImDocument<String>> {
    let doc = ImDocument::parse(source.text.clone())
        .map_err(|e| toml_error(source, None, e.span(), e.message()))?;
    match ScenarioSpec::deserialize(doc.clone().into_deserializer()) {
        Err(e) if !left_to_the_other_file(&e, &doc) => {
            Err(toml_error(source, Some(doc.as_table()), e.span(), e.message()))
        }
        _ => Ok(doc),
    }
}

/// Whether `e`, from one file read alone, is only a required top-level entry missing, which
/// the other file may give (the merge checks that one of them does). serde reports a missing
/// field after every entry present has deserialised, so nothing else is wrong in the file;
/// toml_edit locates a missing field at the table that lacks it, so a nested one
/// (`target.duration_s`) has its table's span, a top-level one the document's.
fn left_to_the_other_file(e: &toml_edit::de::Error, doc: &ImDocument<String>) -> bool {
    e.message().starts_with("missing field `") && e.span() == doc.as_item().span()
}

fn holds(span: Option<Range<usize>>, pos: usize) -> bool {
    span.is_some_and(|s| s.contains(&pos))
}

/// The path, array indices included, of the innermost entry whose key or value holds byte
/// `pos`, or of the table whose header holds it.
fn key_path_at(table: &dyn TableLike, pos: usize) -> Option<String> {
    let mut path = Vec::new();
    in_table(table, pos, &mut path).then(|| dotted(&path))
}

/// Push onto `path` the steps from `table` to what holds `pos`; false (path as it was) if
/// nothing in it does.
fn in_table(table: &dyn TableLike, pos: usize, path: &mut Vec<Step>) -> bool {
    for (key, item) in table.iter() {
        path.push(Step::Key(key.to_string()));
        let deeper = match item {
            Item::Table(t) => in_table(t, pos, path),
            Item::Value(v) => in_value(v, pos, path),
            Item::ArrayOfTables(a) => a.iter().enumerate().any(|(i, t)| {
                path.push(Step::Index(i));
                let found = in_table(t, pos, path) || holds(t.span(), pos);
                if !found {
                    path.pop();
                }
                found
            }),
            Item::None => false,
        };
        if deeper || holds(table.key(key).and_then(|k| k.span()), pos) || holds(item.span(), pos) {
            return true;
        }
        path.pop();
    }
    false
}

/// [`in_table`] for a value: into inline tables and array elements.
fn in_value(value: &Value, pos: usize, path: &mut Vec<Step>) -> bool {
    match value {
        Value::InlineTable(t) => in_table(t, pos, path),
        Value::Array(a) => a.iter().enumerate().any(|(i, v)| {
            path.push(Step::Index(i));
            let found = in_value(v, pos, path) || holds(v.span(), pos);
            if !found {
                path.pop();
            }
            found
        }),
        _ => false,
    }
}

/// The path of the field at byte `pos` of a TOML `text`: from its document, or, when the
/// text does not parse, the table in force there ([`table_before`]).
pub(crate) fn field_at(text: &str, pos: usize) -> Option<String> {
    match ImDocument::parse(text) {
        Ok(doc) => key_path_at(doc.as_table(), pos),
        Err(_) => table_before(text, pos),
    }
}

/// For a syntax error at byte `pos`: the table in force there (the last header before the
/// error's line), from the spans of the longest run of whole lines before it that is still
/// TOML. A syntax error has no document to name the key on its line from.
fn table_before(text: &str, pos: usize) -> Option<String> {
    fn walk(table: &dyn TableLike, path: &mut Vec<Step>, best: &mut Option<(usize, String)>) {
        for (key, item) in table.iter() {
            path.push(Step::Key(key.to_string()));
            let tables: Vec<(Option<usize>, &Table)> = match item {
                Item::Table(t) => vec![(None, t)],
                Item::ArrayOfTables(a) => a.iter().enumerate().map(|(i, t)| (Some(i), t)).collect(),
                _ => Vec::new(),
            };
            for (index, t) in tables {
                path.extend(index.map(Step::Index));
                if let Some(start) = t.span().map(|s| s.start) {
                    if best.as_ref().is_none_or(|(b, _)| start > *b) {
                        *best = Some((start, dotted(path)));
                    }
                }
                walk(t, path, best);
                if index.is_some() {
                    path.pop();
                }
            }
            path.pop();
        }
    }
    let before = &text[..pos.min(text.len())];
    let line_starts = before.match_indices('\n').map(|(i, _)| i + 1).rev();
    let doc = line_starts.filter_map(|end| ImDocument::parse(&text[..end]).ok()).next()?;
    let mut best = None;
    walk(doc.as_table(), &mut Vec::new(), &mut best);
    best.map(|(_, path)| path)
}

/// Load, merge with the include, fill defaults and validate a scenario file.
pub fn load(path: &Path) -> Result<Scenario> {
    load_source(read(path)?)
}

/// [`load`] of a scenario given as TOML `text` (from a binding: a dict or a string) that
/// stands for the file `path`: errors name it, its relative paths (include, URDF) resolve
/// against its folder, and its stem is the default name.
pub fn load_text(path: &Path, text: String) -> Result<Scenario> {
    load_source(Source { path: path.to_path_buf(), text })
}

fn load_source(source: Source) -> Result<Scenario> {
    let path = source.path.clone();
    let path = path.as_path();
    let doc = parse(&source)?;
    let include = match doc.get("include").and_then(Item::as_str) {
        Some(rel) => {
            let inc_path = path.parent().unwrap_or(Path::new(".")).join(rel);
            let inc = read(&inc_path).map_err(|e| {
                let why = match &e {
                    Error::Io { cause, .. } => cause.to_string(),
                    other => other.to_string(),
                };
                source.error("include", format!("{}: cannot read: {why}", inc_path.display()))
            })?;
            let inc_doc = parse(&inc)?;
            if inc_doc.contains_key("include") {
                return Err(inc.error("include", "an included file cannot include another"));
            }
            Some((inc, inc_doc))
        }
        None => None,
    };
    // The scenario's top-level entries win over the include's, whole tables at a time.
    let mut merged = DocumentMut::new();
    for d in include.iter().map(|(_, d)| d).chain([&doc]) {
        for (key, item) in d.iter() {
            merged.insert(key, item.clone());
        }
    }
    merged.remove("include");
    let missing = |key: &str| Error::Scenario {
        file: path.to_path_buf(),
        line: None,
        field: key.to_string(),
        reason: format!(
            "missing: give a [{key}] table here{}",
            if include.is_some() { " or in the included file" } else { " or include a shared file" }
        ),
    };
    for key in ["robot", "duration_s", "marker", "rig", "table_px"] {
        if !merged.contains_key(key) {
            return Err(missing(key));
        }
    }
    if !merged.contains_key("name") {
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        merged.insert("name", toml_edit::value(stem));
    }
    // Each file passed `parse` alone, so the merge of their entries deserialises.
    let spec: ScenarioSpec =
        toml_edit::de::from_document(merged).expect("entries that deserialise alone deserialise together");
    // Relative paths resolve against the file that states them.
    let include = include.map(|(inc, _)| inc);
    let urdf_base = match &include {
        Some(inc) if !doc.contains_key("robot") => inc.path.as_path(),
        _ => path,
    };
    let urdf_path = urdf_base.parent().unwrap_or(Path::new(".")).join(&spec.robot.urdf);
    let scenario = Scenario { source, include, spec, urdf_path };
    validate(&scenario)?;
    Ok(scenario)
}
