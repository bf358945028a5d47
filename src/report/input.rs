//! What the report is made of, parsed from the results files' text: each scenario's
//! `summary.json`, each sweep's `sweep_summary.json`, the figure files found. Parsing is
//! strict about the fields the report needs (a one-line error names the file and field) and
//! keeps every other run field as it is, so fields added later still show.

use std::path::{Path, PathBuf};

use serde_json::{Map, Value};

use crate::error::{Error, Result};

/// A claim's verdict, as `summary.json`'s `reproduced` says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// `true`.
    Reproduced,
    /// `false`.
    NotReproduced,
    /// `null`: some run it needs was not made.
    NotEvaluated,
}

impl Verdict {
    /// The verdict of `reproduced`.
    pub fn of(reproduced: Option<bool>) -> Self {
        match reproduced {
            Some(true) => Self::Reproduced,
            Some(false) => Self::NotReproduced,
            None => Self::NotEvaluated,
        }
    }

    /// In words, as the report prints it.
    pub fn label(self) -> &'static str {
        match self {
            Self::Reproduced => "reproduced",
            Self::NotReproduced => "not reproduced",
            Self::NotEvaluated => "not evaluated",
        }
    }

    /// A CSS class name.
    pub fn class(self) -> &'static str {
        match self {
            Self::Reproduced => "reproduced",
            Self::NotReproduced => "not-reproduced",
            Self::NotEvaluated => "not-evaluated",
        }
    }
}

/// One claim of a summary.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimRow {
    /// The finding.
    pub text: String,
    /// The law it concerns (`all` for every law).
    pub law: String,
    /// The variant it concerns (None: every variant, or a summary that does not say).
    pub variant: Option<String>,
    /// The criterion in words (None in a summary written before it was recorded).
    pub criterion: Option<String>,
    /// The verdict.
    pub verdict: Verdict,
    /// The numbers behind it.
    pub evidence: String,
    /// A claim asked of a law beyond the paper (false in a summary that does not say).
    pub beyond_paper: bool,
}

/// One run of a summary: its identity and status, and every field as written.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// Law.
    pub law: String,
    /// Variant.
    pub variant: String,
    /// Status.
    pub status: String,
    /// Every field of the run's object (including the three above).
    pub fields: Map<String, Value>,
}

/// One scenario's results: its `summary.json`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioResult {
    /// The results directory's name (the scenario file stem, by `run`'s default).
    pub stem: String,
    /// The summary file.
    pub path: PathBuf,
    /// The scenario's name.
    pub scenario: String,
    /// Its runs, in the file's order.
    pub runs: Vec<RunRow>,
    /// Its claims, in the file's order.
    pub claims: Vec<ClaimRow>,
    /// The `provenance` object, when the summary has one.
    pub provenance: Option<Map<String, Value>>,
    /// The name of the kinematic scenario run beside it (`kinematic_twin`), when it has one.
    pub kinematic_twin: Option<String>,
}

/// One merged sweep: its `sweep_summary.json` and figures.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The sweep directory.
    pub dir: PathBuf,
    /// The sweep's name.
    pub sweep: String,
    /// Samples.
    pub samples: Option<u64>,
    /// Shards merged.
    pub shards: Option<u64>,
    /// Per law (or law-variant), the summary object.
    pub laws: Vec<(String, Map<String, Value>)>,
    /// Its figure files, sorted.
    pub figures: Vec<FigureFile>,
    /// The first shard record (`shard-K-of-N.json`: crate version, git revision, sweep file
    /// hash), when the directory still has one.
    pub shard_record: Option<Map<String, Value>>,
    /// `coverage`: accepted pairs per 10° bin of relative rotation, per axis class (None in
    /// summaries made before it existed).
    pub coverage: Option<Map<String, Value>>,
}

/// A figure file found under the results directory.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureFile {
    /// The file.
    pub path: PathBuf,
    /// Its bytes.
    pub bytes: Vec<u8>,
}

/// Everything the report shows, read from a results directory.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReportInput {
    /// The results directory.
    pub results_dir: PathBuf,
    /// The scenarios, sorted by stem.
    pub scenarios: Vec<ScenarioResult>,
    /// The sweeps, sorted by directory.
    pub sweeps: Vec<SweepResult>,
    /// The figure PNGs found (the figure directories of the results and of each scenario).
    pub figures: Vec<FigureFile>,
    /// The report's own provenance rows (what made the page), as (key, value).
    pub made_by: Vec<(String, String)>,
}

impl ReportInput {
    /// The bytes of the figure named `file_name` (first found), if any.
    pub fn figure(&self, file_name: &str) -> Option<&FigureFile> {
        self.figures.iter().find(|f| f.path.file_name().is_some_and(|n| n == file_name))
    }
}

fn bad(path: &Path, field: &str, reason: &str) -> Error {
    Error::Report { path: path.to_path_buf(), field: field.to_string(), reason: reason.to_string() }
}

const OLD: &str = "missing (not a vs6d-sim summary, or one of an older format: rerun `vs6d-sim run`)";

fn string(path: &Path, obj: &Map<String, Value>, field: &str, at: &str) -> Result<String> {
    match obj.get(field) {
        Some(Value::String(s)) => Ok(s.clone()),
        Some(other) => Err(bad(path, &format!("{at}{field}"), &format!("expected text, found {other}"))),
        None => Err(bad(path, &format!("{at}{field}"), OLD)),
    }
}

fn array<'a>(path: &Path, obj: &'a Map<String, Value>, field: &str) -> Result<&'a Vec<Value>> {
    match obj.get(field) {
        Some(Value::Array(a)) => Ok(a),
        Some(_) => Err(bad(path, field, "expected a list")),
        None => Err(bad(path, field, OLD)),
    }
}

fn object<'a>(path: &Path, v: &'a Value, at: &str) -> Result<&'a Map<String, Value>> {
    v.as_object().ok_or_else(|| bad(path, at, "expected an object"))
}

fn parse_json(path: &Path, text: &str) -> Result<Value> {
    serde_json::from_str(text).map_err(|e| bad(path, "", &format!("not JSON: {e}")))
}

/// Parse a scenario's `summary.json` (`text`, read from `path`, in a directory named
/// `stem`). Every field the report needs must be there with its type; `criterion`,
/// `variant` of a claim and `provenance` may be missing (older summaries).
pub fn parse_summary(path: &Path, stem: &str, text: &str) -> Result<ScenarioResult> {
    let v = parse_json(path, text)?;
    let top = object(path, &v, "")?;
    let scenario = string(path, top, "scenario", "")?;
    let mut runs = Vec::new();
    for (i, r) in array(path, top, "runs")?.iter().enumerate() {
        let at = format!("runs[{i}].");
        let obj = object(path, r, &at[..at.len() - 1])?;
        runs.push(RunRow {
            law: string(path, obj, "law", &at)?,
            variant: string(path, obj, "variant", &at)?,
            status: string(path, obj, "status", &at)?,
            fields: obj.clone(),
        });
    }
    let mut claims = Vec::new();
    for (i, c) in array(path, top, "claims")?.iter().enumerate() {
        let at = format!("claims[{i}].");
        let obj = object(path, c, &at[..at.len() - 1])?;
        let verdict = match obj.get("reproduced") {
            Some(Value::Bool(b)) => Verdict::of(Some(*b)),
            Some(Value::Null) => Verdict::NotEvaluated,
            Some(other) => {
                return Err(bad(
                    path,
                    &format!("{at}reproduced"),
                    &format!("expected true, false or null, found {other}"),
                ))
            }
            None => return Err(bad(path, &format!("{at}reproduced"), OLD)),
        };
        let optional = |field: &str| obj.get(field).and_then(Value::as_str).map(String::from);
        claims.push(ClaimRow {
            text: string(path, obj, "text", &at)?,
            law: string(path, obj, "law", &at)?,
            variant: optional("variant"),
            criterion: optional("criterion"),
            verdict,
            evidence: string(path, obj, "evidence", &at)?,
            beyond_paper: obj.get("beyond_paper").and_then(Value::as_bool).unwrap_or(false),
        });
    }
    let provenance = top.get("provenance").and_then(Value::as_object).cloned();
    Ok(ScenarioResult {
        stem: stem.to_string(),
        path: path.to_path_buf(),
        scenario,
        runs,
        claims,
        provenance,
        kinematic_twin: top.get("kinematic_twin").and_then(Value::as_str).map(String::from),
    })
}

/// Parse a sweep's `sweep_summary.json` (`text`, read from `path` in `dir`) with its
/// figure files.
pub fn parse_sweep(path: &Path, dir: &Path, text: &str, figures: Vec<FigureFile>) -> Result<SweepResult> {
    let v = parse_json(path, text)?;
    let top = object(path, &v, "")?;
    let sweep = string(path, top, "sweep", "")?;
    let laws = match top.get("laws") {
        Some(Value::Object(m)) => m
            .iter()
            .map(|(k, v)| Ok((k.clone(), object(path, v, &format!("laws.{k}"))?.clone())))
            .collect::<Result<Vec<_>>>()?,
        Some(_) => return Err(bad(path, "laws", "expected an object")),
        None => return Err(bad(path, "laws", "missing (not a vs6d-sim sweep summary)")),
    };
    let count = |k: &str| top.get(k).and_then(Value::as_u64);
    Ok(SweepResult {
        dir: dir.to_path_buf(),
        sweep,
        samples: count("samples"),
        shards: count("shards"),
        laws,
        figures,
        shard_record: None,
        coverage: top.get("coverage").and_then(Value::as_object).cloned(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"{"scenario": "s", "runs": [{"law": "6dvs", "variant": "nominal",
        "status": "converged", "final_error_px": 0.1, "tracking_rms_mm": null}],
        "claims": [{"text": "t", "law": "all", "reproduced": null, "evidence": "e"},
                   {"text": "u", "law": "6dvs", "variant": "v", "criterion": "status = converged",
                    "reproduced": false, "evidence": "f"}]}"#;

    #[test]
    fn a_summary_keeps_every_run_field_and_each_verdict() {
        let s = parse_summary(Path::new("x/summary.json"), "x", GOOD).unwrap();
        assert_eq!(s.runs[0].status, "converged");
        assert!(s.runs[0].fields.contains_key("tracking_rms_mm"));
        assert_eq!(s.claims[0].verdict, Verdict::NotEvaluated);
        assert_eq!(s.claims[0].criterion, None);
        assert_eq!(s.claims[1].verdict, Verdict::NotReproduced);
        assert_eq!(s.claims[1].criterion.as_deref(), Some("status = converged"));
        assert_eq!(s.provenance, None);
    }

    #[test]
    fn a_missing_field_is_one_line_naming_file_and_field() {
        for (from, to, field) in [
            (r#""status": "converged","#, "", "runs[0].status"),
            (r#""scenario": "s","#, "", "scenario"),
            (r#""reproduced": false,"#, "", "claims[1].reproduced"),
            (r#""reproduced": false,"#, r#""reproduced": "yes","#, "claims[1].reproduced"),
        ] {
            let text = GOOD.replace(from, to);
            let e = parse_summary(Path::new("x/summary.json"), "x", &text).unwrap_err().to_string();
            assert!(e.starts_with(&format!("x/summary.json: {field}: ")), "{e}");
            assert!(!e.contains('\n'), "{e}");
        }
        let e = parse_summary(Path::new("x/summary.json"), "x", "{").unwrap_err().to_string();
        assert!(e.starts_with("x/summary.json: not JSON"), "{e}");
        let no_claims = r#"{"scenario": "s", "runs": []}"#;
        let e = parse_summary(Path::new("y.json"), "y", no_claims).unwrap_err().to_string();
        assert!(e.contains("claims: missing"), "{e}");
    }

    #[test]
    fn a_sweep_summary_lists_its_laws() {
        let text = r#"{"sweep": "smoke", "samples": 4, "shards": 2,
            "laws": {"6dvs": {"runs": 4, "success_rate": 0.5}}}"#;
        let s = parse_sweep(Path::new("d/sweep_summary.json"), Path::new("d"), text, vec![]).unwrap();
        assert_eq!((s.sweep.as_str(), s.samples, s.shards), ("smoke", Some(4), Some(2)));
        assert_eq!(s.laws[0].0, "6dvs");
        let e = parse_sweep(Path::new("d/s.json"), Path::new("d"), r#"{"sweep": "x"}"#, vec![]).unwrap_err();
        assert!(e.to_string().contains("laws: missing"), "{e}");
    }
}
