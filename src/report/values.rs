//! JSON values as table cells: numbers to a fixed number of decimals, null as "—", lists
//! and objects (such as `constraints`) spelled out so a field added later still reads.

use serde_json::Value;

/// What a null (or absent) value shows.
pub const NONE: &str = "—";

/// A number with `decimals` decimals; integers as integers.
pub fn number(x: &serde_json::Number, decimals: usize) -> String {
    if x.is_i64() || x.is_u64() {
        return x.to_string();
    }
    x.as_f64().map_or_else(|| x.to_string(), |f| format!("{f:.decimals$}"))
}

/// Any value as text: numbers with `decimals` decimals, null as [`NONE`], lists as
/// `[a, b]`, objects as `key: value` pairs (nested objects in parentheses).
pub fn cell(v: &Value, decimals: usize) -> String {
    match v {
        Value::Null => NONE.to_string(),
        Value::Bool(b) => if *b { "yes" } else { "no" }.to_string(),
        Value::Number(x) => number(x, decimals),
        Value::String(s) => s.clone(),
        Value::Array(a) => {
            format!("[{}]", a.iter().map(|x| cell(x, decimals)).collect::<Vec<_>>().join(", "))
        }
        Value::Object(m) => m
            .iter()
            .map(|(k, v)| match v {
                Value::Object(_) => format!("{k} ({})", cell(v, decimals)),
                _ => format!("{k}: {}", cell(v, decimals)),
            })
            .collect::<Vec<_>>()
            .join("; "),
    }
}

/// The largest number of a list (per-joint peaks), with the joint (1-based) it is at, as
/// `12.3 (j2)`; [`NONE`] when the list has no number.
pub fn peak(v: &Value, decimals: usize) -> String {
    let Some(list) = v.as_array() else { return cell(v, decimals) };
    let best = list
        .iter()
        .enumerate()
        .filter_map(|(i, x)| x.as_f64().map(|x| (i, x)))
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    best.map_or(NONE.to_string(), |(i, x)| format!("{:.decimals$} (j{})", x.abs(), i + 1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn cells_read_as_a_person_would_write_them() {
        assert_eq!(cell(&json!(null), 2), "—");
        assert_eq!(cell(&json!(1.23456), 2), "1.23");
        assert_eq!(cell(&json!(7), 2), "7");
        assert_eq!(cell(&json!("converged"), 2), "converged");
        assert_eq!(cell(&json!([1.0, null]), 1), "[1.0, —]");
        let constraints = json!({"table": {"min_distance_m": 0.05, "violations": 0, "active_s": null}});
        assert_eq!(cell(&constraints, 2), "table (active_s: —; min_distance_m: 0.05; violations: 0)");
    }

    #[test]
    fn a_peak_names_its_joint() {
        assert_eq!(peak(&json!([1.0, -3.5, 2.0, null]), 1), "3.5 (j2)");
        assert_eq!(peak(&json!([null, null]), 1), "—");
        assert_eq!(peak(&json!(null), 1), "—");
    }
}
