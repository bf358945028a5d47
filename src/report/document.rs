//! The report as a list of blocks (headings, paragraphs, tables, figures), built from the
//! results once and rendered as HTML or Markdown, so both formats say the same.

use std::path::{Component, Path, PathBuf};

use serde_json::{Map, Value};

use super::columns::{columns_for, TableColumn, COLUMNS};
use super::figures::{caption_of, figure_of, source_of_file};
use super::input::{FigureFile, ReportInput, ScenarioResult, SweepResult, Verdict};
use super::matrix::{verdict_matrix, VerdictMatrix};
use super::values::{cell, NONE};

/// The comment lines around the part of the page README.md holds a copy of: the claims
/// table (docs/findings.md holds it too).
pub const README_BEGIN: &str = "<!-- report:begin -->";
/// See [`README_BEGIN`].
pub const README_END: &str = "<!-- report:end -->";
/// The comment lines around the table of every run, which docs/findings.md holds a copy of
/// after the claims table.
pub const RUNS_BEGIN: &str = "<!-- runs:begin -->";
/// See [`RUNS_BEGIN`].
pub const RUNS_END: &str = "<!-- runs:end -->";

/// A row of a table, with a class naming what it is (`claim reproduced`, `run`).
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    /// Class names, space-separated.
    pub class: String,
    /// Cells, as text.
    pub cells: Vec<String>,
}

/// A table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Class name of the table (`claims`, `runs`, `sweep`, `provenance`).
    pub class: &'static str,
    /// Header cells.
    pub headers: Vec<String>,
    /// Rows.
    pub rows: Vec<TableRow>,
}

/// A figure panel: its image, or a mark that it is missing.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The file name.
    pub name: String,
    /// The file relative to the page's directory (the Markdown link).
    pub link: String,
    /// The caption: the paper's figure and panel, or the file name.
    pub caption: String,
    /// The PNG's bytes; None when the file is missing or not a PNG.
    pub png: Option<Vec<u8>>,
    /// Why it is not shown, when `png` is None.
    pub missing: Option<String>,
}

/// One piece of the page.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A heading of level 1–3 with an anchor id.
    Heading {
        /// 1 (title) to 3.
        level: u8,
        /// Its text.
        text: String,
        /// Anchor id.
        id: String,
    },
    /// A paragraph of plain text.
    Paragraph(String),
    /// A table.
    Table(Table),
    /// A set of figure panels shown side by side.
    Figures(Vec<Figure>),
    /// A comment line (the README markers).
    Comment(&'static str),
    /// What a reader sees first: the verdict matrix and, beside it, the headline figure.
    FirstScreen {
        /// Claims × laws.
        matrix: VerdictMatrix,
        /// The headline figure (None when no figure has been drawn).
        headline: Option<Figure>,
    },
    /// The table of contents (the page's sections; HTML only).
    Contents,
}

/// The whole page.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    /// The title.
    pub title: String,
    /// The blocks, in order.
    pub blocks: Vec<Block>,
}

impl Document {
    /// The names of the figure panels the page marks as missing.
    pub fn missing_figures(&self) -> Vec<&str> {
        self.blocks
            .iter()
            .filter_map(|b| match b {
                Block::Figures(fs) => Some(fs),
                _ => None,
            })
            .flatten()
            .filter(|f| f.png.is_none())
            .map(|f| f.name.as_str())
            .collect()
    }
}

/// `to` relative to directory `from` (both absolute, or both relative to one place):
/// `results/figures/a.png` from `results` is `figures/a.png`.
pub fn relative_path(from: &Path, to: &Path) -> String {
    let a: Vec<Component> = from.components().filter(|c| *c != Component::CurDir).collect();
    let b: Vec<Component> = to.components().filter(|c| *c != Component::CurDir).collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..a.len() {
        out.push("..");
    }
    for c in &b[common..] {
        out.push(c.as_os_str());
    }
    out.to_string_lossy().replace('\\', "/")
}

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

fn figure(page_dir: &Path, name: &str, file: Option<&FigureFile>) -> Figure {
    let caption = caption_of(name).unwrap_or_else(|| name.to_string());
    let (link, png, missing) = match file {
        None => (format!("figures/{name}"), None, Some(format!("missing: {name}"))),
        Some(f) => {
            let link = relative_path(page_dir, &f.path);
            if f.bytes.starts_with(PNG_SIGNATURE) {
                (link, Some(f.bytes.clone()), None)
            } else {
                (link, None, Some(format!("missing: {name} (not a PNG file)")))
            }
        }
    };
    Figure { name: name.to_string(), link, caption, png, missing }
}

fn file_name(p: &Path) -> String {
    p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

/// A run's name in the report's tables: `<law>`, or `<law>-<variant>` for a variant.
pub(super) fn run_name(fields: &Map<String, Value>) -> String {
    let get = |k: &str| fields.get(k).and_then(Value::as_str).unwrap_or(NONE);
    match get("variant") {
        "nominal" => get("law").to_string(),
        v => format!("{}-{v}", get("law")),
    }
}

fn heading(level: u8, text: impl Into<String>, id: impl Into<String>) -> Block {
    Block::Heading { level, text: text.into(), id: id.into() }
}

fn count(input: &ReportInput, v: Verdict) -> usize {
    input.scenarios.iter().flat_map(|s| &s.claims).filter(|c| c.verdict == v).count()
}

/// The claims of every scenario, one row each.
pub fn claims_table(scenarios: &[ScenarioResult]) -> Table {
    let headers = ["scenario", "claim", "law/variant", "criterion", "verdict", "evidence"];
    let rows = scenarios
        .iter()
        .flat_map(|s| s.claims.iter().map(move |c| (s, c)))
        .map(|(s, c)| TableRow {
            class: format!(
                "claim {}{}",
                c.verdict.class(),
                if c.beyond_paper { " beyond-paper" } else { "" }
            ),
            cells: vec![
                s.stem.clone(),
                if c.beyond_paper { format!("{} (beyond the paper)", c.text) } else { c.text.clone() },
                match &c.variant {
                    Some(v) => format!("{}/{v}", c.law),
                    None => c.law.clone(),
                },
                c.criterion.clone().unwrap_or_else(|| format!("{NONE} (not recorded)")),
                c.verdict.label().to_string(),
                c.evidence.clone(),
            ],
        })
        .collect();
    Table { class: "claims", headers: headers.map(String::from).to_vec(), rows }
}

/// The glance table: every run of every scenario with its status and final errors.
pub fn glance_table(scenarios: &[ScenarioResult]) -> Table {
    let keys = [
        "status",
        "convergence_time_s",
        "final_error_px",
        "final_position_error_mm",
        "final_orientation_error_deg",
        "max_line_deviation_mm",
    ];
    let cols: Vec<TableColumn> = keys
        .iter()
        .map(|k| TableColumn::Known(*COLUMNS.iter().find(|c| c.key == *k).expect("a known column")))
        .collect();
    let mut headers = vec!["scenario".to_string(), "run".to_string()];
    headers.extend(cols.iter().map(TableColumn::header));
    let rows = scenarios
        .iter()
        .flat_map(|s| s.runs.iter().map(move |r| (s, r)))
        .map(|(s, r)| {
            let mut cells = vec![s.stem.clone(), run_name(&r.fields)];
            cells.extend(cols.iter().map(|c| c.cell(&r.fields)));
            TableRow { class: "run".into(), cells }
        })
        .collect();
    Table { class: "runs", headers, rows }
}

/// A scenario's full runs table: every field some run has.
pub fn runs_table(s: &ScenarioResult) -> Table {
    let fields: Vec<&Map<String, Value>> = s.runs.iter().map(|r| &r.fields).collect();
    let cols = columns_for(&fields);
    let mut headers = vec!["run".to_string()];
    headers.extend(cols.iter().map(TableColumn::header));
    let rows = fields
        .iter()
        .map(|f| {
            let mut cells = vec![run_name(f)];
            cells.extend(cols.iter().map(|c| c.cell(f)));
            TableRow { class: "run".into(), cells }
        })
        .collect();
    Table { class: "runs", headers, rows }
}

fn scenario_figures(input: &ReportInput, page_dir: &Path, s: &ScenarioResult) -> Vec<Block> {
    let Some(source) = figure_of(&s.stem) else {
        return vec![Block::Paragraph("The paper has no figure for this scenario.".into())];
    };
    let mut out = Vec::new();
    let mut shown: Vec<String> = Vec::new();
    for p in source.panels {
        let mut panels: Vec<Figure> =
            p.files.iter().map(|name| figure(page_dir, name, input.figure(name))).collect();
        shown.extend(p.files.iter().map(|n| n.to_string()));
        // Files of this panel that the table does not list (a law added, a figure new).
        for f in &input.figures {
            let name = file_name(&f.path);
            if name.starts_with(p.prefix) && !shown.contains(&name) {
                shown.push(name.clone());
                panels.push(figure(page_dir, &name, Some(f)));
            }
        }
        if !panels.is_empty() {
            out.push(Block::Paragraph(format!("{} {}", source.figure, p.caption)));
            out.push(Block::Figures(panels));
        }
    }
    let rest: Vec<Figure> = input
        .figures
        .iter()
        .filter(|f| {
            let name = file_name(&f.path);
            // A file of another figure whose prefix extends this one's is not this one's.
            source_of_file(&name) == Some(source) && !shown.contains(&name)
        })
        .map(|f| figure(page_dir, &file_name(&f.path), Some(f)))
        .collect();
    if !rest.is_empty() {
        out.push(Block::Paragraph(format!("{}, other panels", source.figure)));
        out.push(Block::Figures(rest));
    }
    if out.is_empty() {
        out.push(Block::Paragraph(format!(
            "{}: no panel drawn yet (`vs6d-sim plot` draws them from the recordings).",
            source.figure
        )));
    }
    out
}

/// The columns of a sweep's table: each law's fields, nested objects flattened with dots.
fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(m) => {
            for (k, v) in m {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                flatten(&key, v, out);
            }
        }
        _ => out.push((prefix.to_string(), v.clone())),
    }
}

/// A sweep's coverage: one row per axis class, one column per 10° bin.
pub fn coverage_table(c: &Map<String, Value>) -> Table {
    let pairs = c.get("pairs").and_then(Value::as_object);
    let bins = pairs.and_then(|p| p.values().next()).and_then(Value::as_array).map_or(0, Vec::len);
    let width = c.get("bin_deg").and_then(Value::as_f64).unwrap_or(10.0);
    let mut headers = vec!["axis class".to_string()];
    headers.extend((0..bins).map(|b| format!("{}–{}°", b as f64 * width, (b + 1) as f64 * width)));
    // Then, where the summary has them, the pairs needing an IK branch change.
    let changes = c.get("branch_change_pairs").and_then(Value::as_object);
    let named = |suffix: &'static str| {
        move |(class, counts): (&String, &Value)| (format!("{class}{suffix}"), counts.clone())
    };
    let rows = pairs
        .into_iter()
        .flatten()
        .map(named(""))
        .chain(changes.into_iter().flatten().map(named(", branch change")))
        .map(|(class, counts)| {
            let mut cells = vec![class];
            cells.extend(counts.as_array().into_iter().flatten().map(|v| cell(v, 0)));
            TableRow { class: "sweep-coverage".into(), cells }
        })
        .collect();
    Table { class: "sweep", headers, rows }
}

/// A sweep's table: one row per law (or law-variant), one column per field.
pub fn sweep_table(s: &SweepResult) -> Table {
    let flat: Vec<(String, Vec<(String, Value)>)> = s
        .laws
        .iter()
        .map(|(law, m)| {
            let mut f = Vec::new();
            flatten("", &Value::Object(m.clone()), &mut f);
            (law.clone(), f)
        })
        .collect();
    let mut keys: Vec<String> = Vec::new();
    for (_, f) in &flat {
        for (k, _) in f {
            if !keys.contains(k) {
                keys.push(k.clone());
            }
        }
    }
    // The reading order of `merge`'s fields; any other field after them, as found.
    const ORDER: [&str; 11] = [
        "runs",
        "success_rate",
        "success_ci95",
        "converged",
        "local_minimum",
        "not_converged",
        "diverged",
        "convergence_time_s.p50",
        "convergence_time_s.p90",
        "max_line_deviation_mm.p50",
        "max_line_deviation_mm.p90",
    ];
    keys.sort_by_key(|k| ORDER.iter().position(|o| o == k).unwrap_or(ORDER.len()));
    let mut headers = vec!["law".to_string()];
    headers.extend(keys.iter().cloned());
    let rows = flat
        .iter()
        .map(|(law, f)| {
            let mut cells = vec![law.clone()];
            cells.extend(
                keys.iter()
                    .map(|k| f.iter().find(|(fk, _)| fk == k).map_or(NONE.to_string(), |(_, v)| cell(v, 3))),
            );
            TableRow { class: "sweep-law".into(), cells }
        })
        .collect();
    Table { class: "sweep", headers, rows }
}

fn provenance_table(input: &ReportInput) -> Table {
    let keys = [
        "crate_version",
        "git_revision",
        "git_dirty",
        "scenario_files",
        "command_line",
        "date_utc",
        "cores",
        "threads",
    ];
    let mut headers = vec!["scenario".to_string()];
    headers.extend(keys.iter().map(|k| k.to_string()));
    let rows = input
        .scenarios
        .iter()
        .map(|s| {
            let mut cells = vec![s.stem.clone()];
            match &s.provenance {
                None => cells.extend(
                    std::iter::once("not recorded (a summary older than its provenance)".to_string())
                        .chain(keys[1..].iter().map(|_| NONE.to_string())),
                ),
                Some(p) => cells.extend(keys.iter().map(|k| {
                    match (k, p.get(*k)) {
                        (_, None) => NONE.to_string(),
                        (&"scenario_files", Some(Value::Array(files))) => files
                            .iter()
                            .map(|f| format!("{} (fnv1a {})", cell(&f["path"], 0), cell(&f["fnv1a"], 0)))
                            .collect::<Vec<_>>()
                            .join(", "),
                        (&"command_line", Some(Value::Array(args))) => {
                            args.iter().map(|a| cell(a, 0)).collect::<Vec<_>>().join(" ")
                        }
                        (_, Some(v)) => cell(v, 3),
                    }
                })),
            }
            TableRow { class: "provenance".into(), cells }
        })
        .collect();
    Table { class: "provenance", headers, rows }
}

/// Build the page from `input`; figure links are relative to `page_dir`, the directory the
/// page is written to (in the same terms as the figure paths).
pub fn build(input: &ReportInput, page_dir: &Path) -> Document {
    let title = "vs6d-sim: reproduction report".to_string();
    let mut b = vec![heading(1, title.clone(), "top")];
    b.push(overview(input));
    b.push(Block::FirstScreen {
        matrix: verdict_matrix(&input.scenarios),
        headline: headline(input, page_dir),
    });
    b.push(Block::Contents);
    b.extend(at_a_glance(input));
    for s in &input.scenarios {
        b.extend(scenario_section(input, page_dir, s));
    }
    b.extend(super::twins::twin_sections(input));
    b.extend(other_figures(input, page_dir));
    b.push(heading(2, "Sweeps", "sweeps"));
    if input.sweeps.is_empty() {
        b.push(Block::Paragraph(
            "No merged sweep (sweep_summary.json) under the results directory: `vs6d-sim sweep` then `vs6d-sim merge`."
                .into(),
        ));
    }
    for s in &input.sweeps {
        b.extend(sweep_section(page_dir, s));
    }
    b.push(heading(2, "Provenance", "provenance"));
    b.push(Block::Paragraph("What produced each summary (written by `vs6d-sim run`):".into()));
    b.push(Block::Table(provenance_table(input)));
    if !input.made_by.is_empty() {
        b.push(Block::Paragraph(format!(
            "This page: {}.",
            input.made_by.iter().map(|(k, v)| format!("{k} {v}")).collect::<Vec<_>>().join(", ")
        )));
    }
    Document { title, blocks: b }
}

/// The figure the report opens with: Fig. 3 (1), every law's marker path in Test 1 (the
/// paper's first result), else the first figure drawn (a scenario's, else a sweep's).
pub const HEADLINE: &str = "fig3_1_cartesian_3d.png";

/// The headline figure, if any is drawn.
fn headline(input: &ReportInput, page_dir: &Path) -> Option<Figure> {
    let is_png = |f: &&FigureFile| f.bytes.starts_with(PNG_SIGNATURE);
    let file = input
        .figure(HEADLINE)
        .filter(is_png)
        .or_else(|| input.figures.iter().find(is_png))
        .or_else(|| input.sweeps.iter().flat_map(|s| &s.figures).find(is_png))?;
    let name = file_name(&file.path);
    let f = figure(page_dir, &name, Some(file));
    Some(Figure { caption: format!("Headline: {}", f.caption), ..f })
}

/// The opening paragraph: what the results directory holds and how many claims hold.
fn overview(input: &ReportInput) -> Block {
    let claims: usize = input.scenarios.iter().map(|s| s.claims.len()).sum();
    Block::Paragraph(format!(
        "Results in {}: {} scenarios, {} runs, {} claims ({} reproduced, {} not reproduced, {} not evaluated), \
         {} sweeps. Verdicts are those of each summary.json; regenerate with `make report`.",
        input.results_dir.display(),
        input.scenarios.len(),
        input.scenarios.iter().map(|s| s.runs.len()).sum::<usize>(),
        claims,
        count(input, Verdict::Reproduced),
        count(input, Verdict::NotReproduced),
        count(input, Verdict::NotEvaluated),
        input.sweeps.len(),
    ))
}

/// The claims and every run in two tables, each between the marks of the part README.md
/// (the claims) and docs/findings.md (both) copy.
fn at_a_glance(input: &ReportInput) -> Vec<Block> {
    vec![
        heading(2, "Claims and results at a glance", "claims"),
        Block::Comment(README_BEGIN),
        Block::Paragraph(
            "Each paper claim as `vs6d-sim run` judges it over the runs its scenario file plans (criterion and \
             evidence from summary.json); a claim marked \"beyond the paper\" asks a law the paper does not have \
             (G6DVS) what the paper claims of 6DVS:"
                .into(),
        ),
        Block::Table(claims_table(&input.scenarios)),
        Block::Comment(README_END),
        Block::Comment(RUNS_BEGIN),
        Block::Paragraph(
            "Every run: status, convergence time, final errors (max |pixel error| over both images; the true \
             marker pose) and the Cartesian path's largest deviation from the straight line:"
                .into(),
        ),
        Block::Table(glance_table(&input.scenarios)),
        Block::Comment(RUNS_END),
    ]
}

/// One scenario's heading, its runs and its figure panels.
fn scenario_section(input: &ReportInput, page_dir: &Path, s: &ScenarioResult) -> Vec<Block> {
    let fig = figure_of(&s.stem).map_or(String::new(), |f| format!(" ({})", f.figure));
    let mut b = vec![
        heading(2, format!("{}{fig}", s.stem), format!("scenario-{}", s.stem)),
        Block::Paragraph(format!(
            "Scenario {}, {} runs, {} claims; from {}.",
            s.scenario,
            s.runs.len(),
            s.claims.len(),
            relative_path(page_dir, &s.path)
        )),
        Block::Table(runs_table(s)),
    ];
    b.extend(scenario_figures(input, page_dir, s));
    b
}

/// The figure files of no scenario in the results (nothing when there are none).
fn other_figures(input: &ReportInput, page_dir: &Path) -> Vec<Block> {
    let claimed =
        |name: &str| source_of_file(name).is_some_and(|f| input.scenarios.iter().any(|s| f.is_of(&s.stem)));
    let others: Vec<Figure> = input
        .figures
        .iter()
        .filter(|f| !claimed(&file_name(&f.path)))
        .map(|f| figure(page_dir, &file_name(&f.path), Some(f)))
        .collect();
    if others.is_empty() {
        return Vec::new();
    }
    vec![
        heading(2, "Other figures", "other-figures"),
        Block::Paragraph("Figure files of no scenario present in the results:".into()),
        Block::Figures(others),
    ]
}

/// One merged sweep: where it is, what made it, its success rates, coverage and figures.
fn sweep_section(page_dir: &Path, s: &SweepResult) -> Vec<Block> {
    let mut b = vec![heading(3, format!("Sweep {}", s.sweep), format!("sweep-{}", s.sweep))];
    let n = |x: Option<u64>| x.map_or(NONE.to_string(), |x| x.to_string());
    b.push(Block::Paragraph(format!(
        "{}: {} samples from {} shards.",
        relative_path(page_dir, &s.dir),
        n(s.samples),
        n(s.shards)
    )));
    if let Some(r) = &s.shard_record {
        let get = |k: &str| r.get(k).map_or(NONE.to_string(), |v| cell(v, 0));
        b.push(Block::Paragraph(format!(
            "Made by vs6d-sim {} at git revision {}; sweep file hash (fnv1a) {}.",
            get("crate_version"),
            get("git_revision"),
            get("sweep_hash")
        )));
    }
    if s.laws.iter().any(|(_, m)| m.contains_key("branch_change")) {
        b.push(Block::Paragraph(
            "`same_branch` is each law's own region: the pairs whose goal has a configuration in the start's IK branch. \
             `branch_change` holds the pairs reachable only in another branch (a wrist flip, an elbow or shoulder change), \
             which a continuous motion makes only through a singularity or past a joint limit, with their failure mechanisms."
                .into(),
        ));
    }
    b.push(Block::Table(sweep_table(s)));
    if let Some(c) = &s.coverage {
        let changes = if c.contains_key("branch_change_pairs") {
            ", then those of them needing an IK branch change"
        } else {
            ""
        };
        b.push(Block::Paragraph(format!(
            "What the sampler covered: accepted start/goal pairs per 10° bin of the relative rotation angle, \
             by the class of its axis (within 30° of the start's marker normal, of the left optical axis, or other){changes}."
        )));
        b.push(Block::Table(coverage_table(c)));
    }
    let figs: Vec<Figure> = s
        .figures
        .iter()
        .map(|f| {
            let name = file_name(&f.path);
            let stem = name.strip_suffix(".png").unwrap_or(&name).replace('_', " ");
            Figure { caption: format!("Sweep {}: {stem}", s.sweep), ..figure(page_dir, &name, Some(f)) }
        })
        .collect();
    if !figs.is_empty() {
        b.push(Block::Figures(figs));
    }
    b
}
