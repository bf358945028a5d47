//! The sweep's CSV: one row per (sample, law, variant), written with fixed formatting so the
//! merged file is byte-identical however the samples were sharded.

use std::cmp::Ordering;

use super::sample::SamplePoses;
use super::variant::Variant;
use crate::sim::metrics::Metrics;

/// The columns, in order: the sample, the run's metrics, the swept parameters, then the
/// sample's IK branches (added last, so that a reader by position keeps its columns).
pub const COLUMNS: [&str; 26] = [
    "sample",
    "law",
    "variant",
    "seed",
    "translation_m",
    "rotation_deg",
    "optical_axis_rotation_deg",
    "axis_class",
    "status",
    "reason",
    "failure",
    "convergence_time_s",
    "final_error_px",
    "final_position_error_mm",
    "final_orientation_error_deg",
    "max_line_deviation_mm",
    "min_border_margin_px",
    "error_decay_per_s",
    "final_command_ratio",
    "camera_error_scale",
    "noise_px",
    "lambda_m",
    "latency_s",
    "start_branch",
    "goal_branch",
    "branch_change",
];

/// The columns that are fields of a run's metrics (`summary.json`'s run fields, docs/outputs.md; by the same
/// names), from `status` to `final_command_ratio`.
pub const METRIC_COLUMNS: std::ops::Range<usize> = 8..19;

/// The cell of metric field `name` in a run's serialized metrics: a word as it is (quoted
/// if it needs to be), a number with fixed formatting, empty for a field the run has no
/// value for. The metrics are serialized through TOML, which keeps a NaN a number (JSON
/// would make it a null).
fn metric_cell(fields: &toml_edit::DocumentMut, name: &str) -> String {
    match fields.get(name).and_then(toml_edit::Item::as_value) {
        Some(toml_edit::Value::String(t)) => quote(t.value()),
        Some(toml_edit::Value::Float(x)) => num(*x.value()),
        Some(toml_edit::Value::Integer(i)) => i.value().to_string(),
        _ => String::new(),
    }
}

/// One run's line.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvRow {
    /// The CSV cells, formatted.
    pub cells: Vec<String>,
}

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.6}")
    } else if v.is_nan() {
        "nan".into()
    } else if v > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "))
    } else {
        s.to_string()
    }
}

impl CsvRow {
    /// The row of one run: the sample's cells, the run's metric columns read by name from
    /// its serialized metrics ([`METRIC_COLUMNS`]), then the variant's parameters.
    pub fn new(s: &SamplePoses, law: &str, v: &Variant, m: &Metrics) -> CsvRow {
        let sample = [
            s.index.to_string(),
            law.to_string(),
            v.name(),
            s.seed.to_string(),
            num(s.translation_m),
            num(s.rotation_deg),
            num(s.optical_axis_rotation_deg),
            s.axis_class.as_str().to_string(),
        ];
        let fields = toml_edit::ser::to_document(m).expect("a run's metrics serialize");
        let metrics = COLUMNS[METRIC_COLUMNS].iter().map(|name| metric_cell(&fields, name));
        let variant = [
            num(v.camera_error_scale),
            num(v.noise_px),
            v.lambda_m.map(num).unwrap_or_default(),
            v.latency_s.map(num).unwrap_or_default(),
        ];
        let branches = [s.start_branch.to_string(), s.goal_branch.to_string(), s.branch_change().to_string()];
        CsvRow { cells: sample.into_iter().chain(metrics).chain(variant).chain(branches).collect() }
    }

    /// The line as written.
    pub fn line(&self) -> String {
        self.cells.join(",")
    }

    /// Parse a written line (the inverse of [`CsvRow::line`]).
    pub fn parse(line: &str) -> Option<CsvRow> {
        let mut cells = Vec::new();
        let mut cur = String::new();
        let mut chars = line.chars().peekable();
        let mut quoted = false;
        while let Some(c) = chars.next() {
            match (c, quoted) {
                ('"', false) if cur.is_empty() => {
                    quoted = true;
                    cur.push('"');
                }
                ('"', true) if chars.peek() == Some(&'"') => {
                    chars.next();
                    cur.push_str("\"\"");
                }
                ('"', true) => {
                    quoted = false;
                    cur.push('"');
                }
                (',', false) => cells.push(std::mem::take(&mut cur)),
                (c, _) => cur.push(c),
            }
        }
        cells.push(cur);
        (cells.len() == COLUMNS.len()).then_some(CsvRow { cells })
    }

    /// A cell by column name.
    pub fn get(&self, column: &str) -> &str {
        let i = COLUMNS.iter().position(|c| *c == column).expect("a known column");
        &self.cells[i]
    }

    /// Whether the row's pair needs an IK branch change (its `branch_change` cell).
    pub fn branch_change(&self) -> bool {
        self.get("branch_change") == "true"
    }

    /// A numeric cell (None when empty or not a number).
    pub fn number(&self, column: &str) -> Option<f64> {
        self.get(column).parse().ok()
    }

    /// Sort order: sample (numerically), law, variant.
    pub fn order(a: &CsvRow, b: &CsvRow) -> Ordering {
        let sample = |r: &CsvRow| r.cells[0].parse::<usize>().unwrap_or(usize::MAX);
        sample(a)
            .cmp(&sample(b))
            .then_with(|| a.cells[1].cmp(&b.cells[1]))
            .then_with(|| a.cells[2].cmp(&b.cells[2]))
    }
}

/// The header line.
pub fn header() -> String {
    COLUMNS.join(",")
}

/// A whole CSV text: the header and the rows.
pub fn csv_text(rows: &[CsvRow]) -> String {
    let mut out = header();
    out.push('\n');
    for r in rows {
        out.push_str(&r.line());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_metric_columns_are_fields_of_the_metrics() {
        let mut m = Metrics::failed("could not start: x, y".into());
        m.convergence_time_s = Some(1.5);
        let fields = toml_edit::ser::to_document(&m).unwrap();
        let json = serde_json::to_value(&m).unwrap();
        for name in &COLUMNS[METRIC_COLUMNS] {
            assert!(json.get(name).is_some(), "{name} is not a field of the metrics");
        }
        assert_eq!(metric_cell(&fields, "status"), "diverged");
        assert_eq!(metric_cell(&fields, "reason"), "\"could not start: x, y\"");
        assert_eq!(metric_cell(&fields, "failure"), "numerical");
        assert_eq!(metric_cell(&fields, "convergence_time_s"), "1.500000");
        assert_eq!(metric_cell(&fields, "final_error_px"), "nan");
        assert_eq!(metric_cell(&fields, "error_decay_per_s"), "");
    }

    #[test]
    fn quoted_reasons_round_trip() {
        let mut cells: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
        cells[9] = quote("time ran out, with \"2 px\" error");
        let row = CsvRow { cells };
        assert_eq!(CsvRow::parse(&row.line()), Some(row.clone()));
        assert_eq!(row.get("reason"), "\"time ran out, with \"\"2 px\"\" error\"");
    }
}
