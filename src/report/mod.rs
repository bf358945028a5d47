//! `vs6d-sim report`: one page (HTML or Markdown) that opens on a verdict matrix (claims ×
//! laws) and a headline figure, then gives every scenario's claims, runs and figures, the
//! sweeps and what produced them. Reading files is in [`load`]; everything
//! else builds the page from data and is pure.

mod columns;
mod document;
mod figures;
mod html;
mod input;
mod load;
mod markdown;
mod matrix;
mod twins;
mod values;

pub use crate::base64::decode;
pub use document::{build, Block, Document, Table, TableRow};
pub use document::{claims_table, README_BEGIN, README_END, RUNS_BEGIN, RUNS_END};
pub use input::{ClaimRow, ReportInput, RunRow, ScenarioResult, SweepResult, Verdict};
pub use load::load;
pub use markdown::table as markdown_table;
pub use twins::{twin_findings, twin_table};

/// The two page formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// One self-contained HTML file, figures embedded.
    Html,
    /// Markdown with figures linked relative to the page.
    Markdown,
}

/// Render `doc` in `format`.
pub fn render(doc: &Document, format: Format) -> String {
    match format {
        Format::Html => html::render(doc),
        Format::Markdown => markdown::render(doc),
    }
}
