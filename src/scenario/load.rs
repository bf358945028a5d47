//! Reading a scenario file and its include into a [`ScenarioSpec`], with errors that name
//! the file, the line and the field.

use std::path::{Path, PathBuf};

use super::spec::{ScenarioFileSpec, ScenarioSpec};
use super::validate::validate;
use crate::error::{Error, Result};

// The file's default law list is every registered law, in the paper's order.
use crate::laws::registry::NAMES as ALL_LAWS;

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

fn line_at(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|b| *b == b'\n').count() + 1
}

fn read(path: &Path) -> Result<Source> {
    let text =
        std::fs::read_to_string(path).map_err(|cause| Error::Io { path: path.to_path_buf(), cause })?;
    Ok(Source { path: path.to_path_buf(), text })
}

fn parse(source: &Source) -> Result<ScenarioFileSpec> {
    toml::from_str(&source.text).map_err(|e| {
        let line = e.span().map(|s| line_at(&source.text, s.start));
        let field = field_at(&source.text, e.span()).unwrap_or_else(|| "<file>".to_string());
        Error::Scenario {
            file: source.path.clone(),
            line,
            field,
            reason: e.message().trim().replace('\n', " "),
        }
    })
}

/// The key on the line of an error span, for naming the field in the message.
fn field_at(text: &str, span: Option<std::ops::Range<usize>>) -> Option<String> {
    let span = span?;
    let start = text[..span.start.min(text.len())].rfind('\n').map(|i| i + 1).unwrap_or(0);
    let line = text[start..].lines().next()?.trim();
    let table = text[..start]
        .lines()
        .rev()
        .find_map(|l| {
            let l = l.trim();
            (l.starts_with('[') && l.ends_with(']'))
                .then(|| l.trim_matches(|c| c == '[' || c == ']').to_string())
        })
        .filter(|_| !line.starts_with('['));
    let key = if line.starts_with('[') {
        line.trim_matches(|c| c == '[' || c == ']').to_string()
    } else {
        line.split('=').next()?.trim().to_string()
    };
    if key.is_empty() {
        return None;
    }
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{key}"),
        _ => key,
    })
}

/// Load, merge with the include, fill defaults and validate a scenario file.
pub fn load(path: &Path) -> Result<Scenario> {
    let source = read(path)?;
    let file = parse(&source)?;
    let (include, inc_spec) = match &file.include {
        Some(rel) => {
            let inc_path = path.parent().unwrap_or(Path::new(".")).join(rel);
            let inc = read(&inc_path).map_err(|e| {
                let why = match &e {
                    Error::Io { cause, .. } => cause.to_string(),
                    other => other.to_string(),
                };
                source.error("include", format!("{}: cannot read: {why}", inc_path.display()))
            })?;
            let spec = parse(&inc)?;
            if spec.include.is_some() {
                return Err(inc.error("include", "an included file cannot include another"));
            }
            (Some(inc), spec)
        }
        None => (None, ScenarioFileSpec::default()),
    };
    // Relative paths resolve against the file that states them.
    let urdf_base =
        if file.robot.is_some() { path } else { include.as_ref().map(|i| i.path.as_path()).unwrap_or(path) };
    let missing = |key: &str| Error::Scenario {
        file: path.to_path_buf(),
        line: None,
        field: key.to_string(),
        reason: format!(
            "missing: give a [{key}] table here{}",
            if include.is_some() { " or in the included file" } else { " or include a shared file" }
        ),
    };
    let robot = file.robot.or(inc_spec.robot).ok_or_else(|| missing("robot"))?;
    let urdf_path = urdf_base.parent().unwrap_or(Path::new(".")).join(&robot.urdf);
    let spec = ScenarioSpec {
        name: file.name.or(inc_spec.name).unwrap_or_else(|| {
            path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
        }),
        description: file.description.or(inc_spec.description).unwrap_or_default(),
        duration_s: file.duration_s.or(inc_spec.duration_s).ok_or_else(|| missing("duration_s"))?,
        laws: file.laws.or(inc_spec.laws).unwrap_or_else(|| ALL_LAWS.iter().map(|s| s.to_string()).collect()),
        robot,
        marker: file.marker.or(inc_spec.marker).ok_or_else(|| missing("marker"))?,
        rig: file.rig.or(inc_spec.rig).ok_or_else(|| missing("rig"))?,
        table_px: file.table_px.or(inc_spec.table_px).ok_or_else(|| missing("table_px"))?,
        timing: file.timing.or(inc_spec.timing).unwrap_or_default(),
        noise: file.noise.or(inc_spec.noise).unwrap_or_default(),
        faults: file.faults.or(inc_spec.faults).unwrap_or_default(),
        camera_error: file.camera_error.or(inc_spec.camera_error),
        setpoint_change: file.setpoint_change.or(inc_spec.setpoint_change),
        controller: file.controller.or(inc_spec.controller).unwrap_or_default(),
        law_settings: file.law_settings.or(inc_spec.law_settings).unwrap_or_default(),
        law_variants: file.law_variants.or(inc_spec.law_variants).unwrap_or_default(),
        filter: file.filter.or(inc_spec.filter).unwrap_or_default(),
        convergence: file.convergence.or(inc_spec.convergence).unwrap_or_default(),
        plant: file.plant.or(inc_spec.plant).unwrap_or_default(),
        claims: file.claims.or(inc_spec.claims).unwrap_or_default(),
    };
    let scenario = Scenario { source, include, spec, urdf_path };
    validate(&scenario)?;
    Ok(scenario)
}
