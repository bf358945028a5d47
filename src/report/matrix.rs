//! The verdict matrix the report opens on: one row per claim, one column per law, each cell
//! the claim's verdict for that law (or nothing, where the claim is not asked of it). Claims
//! that differ only by the law they name ("6DVS reaches the goal", "G6DVS reaches the goal")
//! share a row, so a reader sees at a glance which laws a finding holds for. Scenarios come in
//! the order of the paper's figures (Test 1 first), then those without a figure.

use super::figures::{figure_of, FIGURES};
use super::input::{ScenarioResult, Verdict};
use crate::laws::registry;

/// The column of claims about every law (`law = "all"`: the paper's laws together).
pub const ALL: &str = "all";

/// What the name of a claim's own law is replaced by in the text of a row that several laws
/// share.
pub const LAW_PLACEHOLDER: &str = "‹law›";

/// One column: a law, or [`ALL`].
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixColumn {
    /// The law's name (`6dvs`), or `all`.
    pub law: String,
    /// The header: the paper's name of the law (`6DVS`), `all laws`, with `†` for a law
    /// beyond the paper.
    pub header: String,
}

/// One cell: a claim's verdict for one law.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixCell {
    /// The verdict.
    pub verdict: Verdict,
    /// The claim as written (for the cell's tooltip).
    pub claim: String,
    /// The numbers behind it.
    pub evidence: String,
}

/// One row: a claim of one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixRow {
    /// The scenario's results directory (its stem).
    pub scenario: String,
    /// The claim as written when it is asked of one law; when several laws share the row,
    /// with the law's name replaced by [`LAW_PLACEHOLDER`].
    pub claim: String,
    /// One per column; None: not asked of that law.
    pub cells: Vec<Option<MatrixCell>>,
}

/// Claims × laws.
#[derive(Debug, Clone, PartialEq)]
pub struct VerdictMatrix {
    /// The columns: `all` first when some claim is about all laws, then the laws in the
    /// registry's order, then laws the registry does not know, as met.
    pub columns: Vec<MatrixColumn>,
    /// The rows, scenario by scenario, in the order of their first claim.
    pub rows: Vec<MatrixRow>,
}

/// `text` with every whole-word `word` replaced by `by` ("G6DVS" is not "6DVS"; "6DVS's" is).
pub fn replace_word(text: &str, word: &str, by: &str) -> String {
    if word.is_empty() {
        return text.to_string();
    }
    let boundary = |c: Option<char>| c.is_none_or(|c| !c.is_alphanumeric());
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(word) {
        let before = if i > 0 { rest[..i].chars().last() } else { out.chars().last() };
        let after = rest[i + word.len()..].chars().next();
        out.push_str(&rest[..i]);
        if boundary(before) && boundary(after) {
            out.push_str(by);
        } else {
            out.push_str(word);
        }
        rest = &rest[i + word.len()..];
    }
    out.push_str(rest);
    out
}

fn columns(scenarios: &[ScenarioResult]) -> Vec<MatrixColumn> {
    let laws: Vec<&str> = scenarios.iter().flat_map(|s| &s.claims).map(|c| c.law.as_str()).collect();
    let mut names: Vec<&str> = Vec::new();
    if laws.contains(&ALL) {
        names.push(ALL);
    }
    names.extend(registry::LAWS.iter().map(|l| l.name).filter(|n| laws.contains(n)));
    for l in &laws {
        if !names.contains(l) {
            names.push(l);
        }
    }
    names
        .into_iter()
        .map(|law| {
            let header = match law {
                ALL => "all laws".to_string(),
                l if registry::is_beyond_paper(l) => format!("{}†", registry::label(l)),
                l => registry::label(l).to_string(),
            };
            MatrixColumn { law: law.to_string(), header }
        })
        .collect()
}

/// Where a scenario's rows go: by its paper figure (Fig. 3 first), those without a figure
/// last; then by name.
fn scenario_order(s: &ScenarioResult) -> (usize, &str) {
    let figure = figure_of(&s.stem).and_then(|f| FIGURES.iter().position(|g| g == f));
    (figure.unwrap_or(FIGURES.len()), s.stem.as_str())
}

/// The matrix of every claim of `scenarios`.
pub fn verdict_matrix(scenarios: &[ScenarioResult]) -> VerdictMatrix {
    let columns = columns(scenarios);
    let mut rows: Vec<MatrixRow> = Vec::new();
    let mut ordered: Vec<&ScenarioResult> = scenarios.iter().collect();
    ordered.sort_by(|a, b| scenario_order(a).cmp(&scenario_order(b)));
    for s in ordered {
        let first = rows.len();
        for c in &s.claims {
            let col = columns.iter().position(|k| k.law == c.law).expect("every claim's law is a column");
            let text = if c.law == ALL {
                c.text.clone()
            } else {
                replace_word(&c.text, registry::label(&c.law), LAW_PLACEHOLDER)
            };
            let cell = MatrixCell { verdict: c.verdict, claim: c.text.clone(), evidence: c.evidence.clone() };
            // A second claim of the same text and law (a repeat) gets a row of its own.
            match rows[first..].iter_mut().find(|r| r.claim == text && r.cells[col].is_none()) {
                Some(row) => row.cells[col] = Some(cell),
                None => {
                    let mut cells = vec![None; columns.len()];
                    cells[col] = Some(cell);
                    rows.push(MatrixRow { scenario: s.stem.clone(), claim: text, cells });
                }
            }
        }
    }
    for r in &mut rows {
        let mut filled = r.cells.iter().flatten();
        if let (Some(only), None) = (filled.next(), filled.next()) {
            r.claim = only.claim.clone();
        }
    }
    VerdictMatrix { columns, rows }
}

/// The text of a cell: a mark per verdict, `·` where the claim is not asked of the law.
pub fn mark(cell: Option<&MatrixCell>) -> &'static str {
    match cell.map(|c| c.verdict) {
        Some(Verdict::Reproduced) => "✓",
        Some(Verdict::NotReproduced) => "✗",
        Some(Verdict::NotEvaluated) => "?",
        None => "·",
    }
}

/// The key under the matrix.
pub const KEY: &str = "✓ reproduced · ✗ not reproduced · ? not evaluated (a run it needs was not made) · \
     \u{b7} not asked of this law · † beyond the paper (asked what the paper claims of 6DVS). \
     The claims table below gives each criterion and its evidence.";

#[cfg(test)]
mod tests {
    use super::super::input::ClaimRow;
    use super::*;

    fn claim(text: &str, law: &str, verdict: Verdict) -> ClaimRow {
        ClaimRow {
            text: text.into(),
            law: law.into(),
            variant: None,
            criterion: None,
            verdict,
            evidence: format!("{law}: evidence"),
            beyond_paper: law == "g6dvs",
        }
    }

    fn scenario(stem: &str, claims: Vec<ClaimRow>) -> ScenarioResult {
        ScenarioResult {
            stem: stem.into(),
            path: format!("{stem}/summary.json").into(),
            scenario: stem.into(),
            runs: Vec::new(),
            claims,
            provenance: None,
            kinematic_twin: None,
        }
    }

    #[test]
    fn a_law_name_is_replaced_only_as_a_whole_word() {
        assert_eq!(replace_word("6DVS's path, not G6DVS's", "6DVS", "X"), "X's path, not G6DVS's");
        assert_eq!(replace_word("G6DVS reaches the goal", "G6DVS", "X"), "X reaches the goal");
        assert_eq!(replace_word("2.5DVS and 2.5DVS", "2.5DVS", "X"), "X and X");
        assert_eq!(replace_word("IBVSx", "IBVS", "X"), "IBVSx");
    }

    #[test]
    fn claims_differing_only_by_their_law_share_a_row() {
        let s = vec![
            scenario(
                "test3_local_minima",
                vec![
                    claim("IBVS stalls in a local minimum", "ibvs", Verdict::Reproduced),
                    claim("6DVS reaches the goal", "6dvs", Verdict::Reproduced),
                    claim("G6DVS reaches the goal", "g6dvs", Verdict::NotReproduced),
                ],
            ),
            scenario(
                "test1_large_motion",
                vec![claim("All four laws converge", "all", Verdict::NotEvaluated)],
            ),
        ];
        let m = verdict_matrix(&s);
        let headers: Vec<&str> = m.columns.iter().map(|c| c.header.as_str()).collect();
        assert_eq!(headers, ["all laws", "6DVS", "IBVS", "G6DVS†"]);
        // Test 1 (Fig. 3) before Test 3 (Fig. 5); a claim of one law as written.
        let texts: Vec<&str> = m.rows.iter().map(|r| r.claim.as_str()).collect();
        assert_eq!(
            texts,
            ["All four laws converge", "IBVS stalls in a local minimum", "‹law› reaches the goal"]
        );
        let marks: Vec<Vec<&str>> =
            m.rows.iter().map(|r| r.cells.iter().map(|c| mark(c.as_ref())).collect()).collect();
        assert_eq!(marks, [["?", "·", "·", "·"], ["·", "·", "✓", "·"], ["·", "✓", "·", "✗"]]);
        assert_eq!(m.rows[2].cells[3].as_ref().unwrap().claim, "G6DVS reaches the goal");
        // Every claim is in exactly one cell.
        let cells = m.rows.iter().flat_map(|r| r.cells.iter().flatten()).count();
        assert_eq!(cells, 4);
    }
}
