//! The page as Markdown: the same blocks, figures as links relative to the page, for a
//! repository or a supplement.

use super::document::{Block, Document, Figure, Table};
use super::matrix::{mark, VerdictMatrix, KEY};

/// A table cell: `|` escaped and line breaks folded, so a cell stays in its column.
pub fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// A table in GitHub's pipe syntax.
pub fn table(t: &Table) -> String {
    let line =
        |cells: &[String]| format!("| {} |\n", cells.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | "));
    let mut out = line(&t.headers);
    out.push_str(&format!("|{}\n", "---|".repeat(t.headers.len())));
    for r in &t.rows {
        out.push_str(&line(&r.cells));
    }
    out
}

/// The verdict matrix as a pipe table (a mark per cell), with its key.
pub fn verdicts(m: &VerdictMatrix) -> String {
    let mut headers = vec!["scenario".to_string(), "claim".to_string()];
    headers.extend(m.columns.iter().map(|c| c.header.clone()));
    let rows = m
        .rows
        .iter()
        .map(|r| {
            let mut cells = vec![r.scenario.clone(), r.claim.clone()];
            cells.extend(r.cells.iter().map(|c| mark(c.as_ref()).to_string()));
            super::document::TableRow { class: "verdict-row".into(), cells }
        })
        .collect();
    format!("{}\n{KEY}\n", table(&Table { class: "verdicts", headers, rows }))
}

fn figure(f: &Figure) -> String {
    match &f.png {
        Some(_) => format!("![{}]({})\n*{}* (`{}`)\n", f.caption, f.link, f.caption, f.name),
        None => format!("**{}** — *{}*\n", f.missing.as_deref().unwrap_or("missing"), f.caption),
    }
}

/// The page as Markdown.
pub fn render(doc: &Document) -> String {
    let mut parts: Vec<String> = Vec::new();
    for b in &doc.blocks {
        parts.push(match b {
            Block::Heading { level, text, .. } => format!("{} {text}\n", "#".repeat(usize::from(*level))),
            Block::Paragraph(p) => format!("{p}\n"),
            Block::Table(t) => table(t),
            Block::Figures(fs) => fs.iter().map(figure).collect::<Vec<_>>().join("\n"),
            Block::Comment(c) => format!("{c}\n"),
            Block::FirstScreen { matrix, headline } => {
                verdicts(matrix) + &headline.as_ref().map(|f| format!("\n{}", figure(f))).unwrap_or_default()
            }
            Block::Contents => continue,
        });
    }
    parts.join("\n")
}
