//! Documents whose numbers come from runs: templates with `{{…}}` placeholders filled from
//! JSON (summaries, bench records), generated blocks, and the check that a file in the
//! repository is what its generator writes, with a bless path that rewrites it.
//!
//! A placeholder is `{{key}}`, `{{key:N}}` (a number to N decimals) or `{{a / b:N}}` (the
//! ratio of two numbers). What a key means is the caller's lookup: `scenario/law/variant/metric`
//! for a run's summary line, `bench/physics_step_us` for a bench record.

use serde_json::Value;

/// What a lookup gives for a key: a JSON value (a number is formatted by the placeholder's
/// decimals) or text put in as it is (a generated block).
pub enum Filled {
    /// A value from JSON.
    Json(Value),
    /// Text inserted verbatim.
    Text(String),
}

/// The template with every placeholder replaced, or the first one that could not be filled
/// (its line and why).
pub fn fill(template: &str, lookup: &dyn Fn(&str) -> Result<Filled, String>) -> Result<String, String> {
    let mut out = String::with_capacity(template.len());
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push_str(&rest[..open]);
        let line = template[..template.len() - rest.len() + open].matches('\n').count() + 1;
        let after = &rest[open + 2..];
        let close = after.find("}}").ok_or_else(|| format!("line {line}: `{{{{` without `}}}}`"))?;
        let expr = after[..close].trim();
        out.push_str(&placeholder(expr, lookup).map_err(|e| format!("line {line}: {{{{{expr}}}}}: {e}"))?);
        rest = &after[close + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

fn placeholder(expr: &str, lookup: &dyn Fn(&str) -> Result<Filled, String>) -> Result<String, String> {
    let (body, decimals) = match expr.rsplit_once(':') {
        Some((body, d)) if d.trim().chars().all(|c| c.is_ascii_digit()) && !d.trim().is_empty() => {
            (body.trim(), Some(d.trim().parse::<usize>().map_err(|e| e.to_string())?))
        }
        _ => (expr, None),
    };
    if let Some((a, b)) = body.split_once(" / ") {
        let (a, b) = (number(a.trim(), lookup)?, number(b.trim(), lookup)?);
        return Ok(format_number(a / b, decimals));
    }
    match lookup(body)? {
        Filled::Text(t) => Ok(t),
        Filled::Json(Value::Null) => Ok("—".into()),
        Filled::Json(Value::Number(n)) => Ok(format_number(n.as_f64().expect("a JSON number"), decimals)),
        Filled::Json(Value::String(s)) => Ok(s),
        Filled::Json(Value::Bool(b)) => Ok(b.to_string()),
        Filled::Json(v) => Err(format!("is not a number or text: {v}")),
    }
}

fn number(key: &str, lookup: &dyn Fn(&str) -> Result<Filled, String>) -> Result<f64, String> {
    match lookup(key)? {
        Filled::Json(Value::Number(n)) => Ok(n.as_f64().expect("a JSON number")),
        Filled::Json(v) => Err(format!("{key} is not a number: {v}")),
        Filled::Text(_) => Err(format!("{key} is a block, not a number")),
    }
}

fn format_number(x: f64, decimals: Option<usize>) -> String {
    match decimals {
        Some(d) => format!("{x:.d$}"),
        None if x.fract() == 0.0 && x.abs() < 1e15 => format!("{}", x as i64),
        None => format!("{x}"),
    }
}

/// `value` at a `/`-separated path of object keys and array indices (`bench/law_update_us/6dvs`).
pub fn at_path<'a>(value: &'a Value, path: &str) -> Result<&'a Value, String> {
    path.split('/').try_fold(value, |v, key| {
        match v {
            Value::Object(m) => m.get(key),
            Value::Array(a) => key.parse::<usize>().ok().and_then(|i| a.get(i)),
            _ => None,
        }
        .ok_or_else(|| format!("no {key:?} in {path}"))
    })
}

/// Whether `var` is set to 1 (the bless path).
pub fn blessing(var: &str) -> bool {
    std::env::var(var).is_ok_and(|v| v == "1")
}

/// Fails unless the file at `path` (relative to the repository root) is `expected`; with the
/// bless variable `var` set to 1 it rewrites the file instead. The failure names the first line
/// that differs, both versions of it, and the command that rewrites the file; `why` says what
/// the file is generated from.
pub fn check_file(path: &str, expected: &str, var: &str, test: &str, why: &str) {
    let full = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let found = std::fs::read_to_string(&full).unwrap_or_default();
    if found == expected {
        return;
    }
    if blessing(var) {
        std::fs::write(&full, expected).unwrap_or_else(|e| panic!("{path}: {e}"));
        eprintln!("{path}: rewritten ({why})");
        return;
    }
    let at = found
        .lines()
        .zip(expected.lines())
        .position(|(a, b)| a != b)
        .unwrap_or(found.lines().count().min(expected.lines().count()));
    panic!(
        "{path} is not what {why} gives: first difference at its line {}\n  in {path}: {:?}\n  generated: {:?}\n\
         If the change is meant, rewrite it with {var}=1 cargo test --release --test {test}",
        at + 1,
        found.lines().nth(at).unwrap_or("(end of file)"),
        expected.lines().nth(at).unwrap_or("(end of file)"),
    );
}

/// The text from `begin` to `end` (both included), and where it starts.
pub fn block<'a>(text: &'a str, begin: &str, end: &str) -> Option<(usize, &'a str)> {
    let start = text.find(begin)?;
    let stop = text[start..].find(end)? + start + end.len();
    Some((start, &text[start..stop]))
}
