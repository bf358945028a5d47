//! `vs6d-sim report`: one page (HTML or Markdown) that opens on a verdict matrix (claims ×
//! laws) and a headline figure, then gives every scenario's claims, runs and figures, the
//! sweeps and what produced them. Reading files is in [`load`]; everything
//! else builds the page from data and is pure.

pub mod base64;
pub mod columns;
pub mod document;
pub mod figures;
pub mod html;
pub mod input;
pub mod load;
pub mod markdown;
pub mod matrix;
pub mod values;

pub use document::{build, Block, Document};
pub use input::{ClaimRow, ReportInput, RunRow, ScenarioResult, SweepResult, Verdict};
pub use load::load;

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
