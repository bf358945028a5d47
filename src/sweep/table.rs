//! The sweep's CSV: one row per (sample, law, variant), written with fixed formatting so the
//! merged file is byte-identical however the samples were sharded.

use std::cmp::Ordering;

use super::sample::SamplePoses;
use super::variant::Variant;
use crate::sim::metrics::Metrics;

/// The columns, in order (the swept parameters last).
pub const COLUMNS: [&str; 23] = [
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
];

/// One run's line.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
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

impl Row {
    /// The row of one run.
    pub fn new(s: &SamplePoses, law: &str, v: &Variant, m: &Metrics) -> Row {
        let cells = vec![
            s.index.to_string(),
            law.to_string(),
            v.name(),
            s.seed.to_string(),
            num(s.translation_m),
            num(s.rotation_deg),
            num(s.optical_axis_rotation_deg),
            s.axis_class.as_str().to_string(),
            m.status.as_str().to_string(),
            quote(&m.reason),
            m.failure.map(|f| f.as_str()).unwrap_or_default().to_string(),
            m.convergence_time_s.map(num).unwrap_or_default(),
            num(m.final_error_px),
            num(m.final_position_error_mm),
            num(m.final_orientation_error_deg),
            num(m.max_line_deviation_mm),
            num(m.min_border_margin_px),
            m.error_decay_per_s.map(num).unwrap_or_default(),
            num(m.final_command_ratio),
            num(v.camera_error_scale),
            num(v.noise_px),
            v.lambda_m.map(num).unwrap_or_default(),
            v.latency_s.map(num).unwrap_or_default(),
        ];
        Row { cells }
    }

    /// The line as written.
    pub fn line(&self) -> String {
        self.cells.join(",")
    }

    /// Parse a written line (the inverse of [`Row::line`]).
    pub fn parse(line: &str) -> Option<Row> {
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
        (cells.len() == COLUMNS.len()).then_some(Row { cells })
    }

    /// A cell by column name.
    pub fn get(&self, column: &str) -> &str {
        let i = COLUMNS.iter().position(|c| *c == column).expect("a known column");
        &self.cells[i]
    }

    /// A numeric cell (None when empty or not a number).
    pub fn number(&self, column: &str) -> Option<f64> {
        self.get(column).parse().ok()
    }

    /// Sort order: sample (numerically), law, variant.
    pub fn order(a: &Row, b: &Row) -> Ordering {
        let sample = |r: &Row| r.cells[0].parse::<usize>().unwrap_or(usize::MAX);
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
pub fn csv_text(rows: &[Row]) -> String {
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
    fn quoted_reasons_round_trip() {
        let mut cells: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
        cells[9] = quote("time ran out, with \"2 px\" error");
        let row = Row { cells };
        assert_eq!(Row::parse(&row.line()), Some(row.clone()));
        assert_eq!(row.get("reason"), "\"time ran out, with \"\"2 px\"\" error\"");
    }
}
