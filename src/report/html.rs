//! The page as one self-contained HTML file: figures embedded as `data:` URIs, styles inline,
//! no script and nothing fetched, readable on a laptop and printable to PDF.

use super::document::{Block, Document, Figure, Table};
use super::figures::figure_of;
use super::matrix::{mark, VerdictMatrix, KEY};
use crate::base64;

/// Text with `&`, `<`, `>` and `"` escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// Text escaped, with `code` spans (between backticks) set in <code>.
pub fn inline(text: &str) -> String {
    let paired = text.matches('`').count() / 2 * 2;
    let mut out = String::new();
    for (i, part) in text.split('`').enumerate() {
        if i > paired {
            // The last of an odd number of backticks is a backtick.
            out.push('`');
            out.push_str(&escape(part));
        } else if i % 2 == 1 {
            out.push_str(&format!("<code>{}</code>", escape(part)));
        } else {
            out.push_str(&escape(part));
        }
    }
    out
}

const STYLE: &str = "\
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;margin:0 auto;\
max-width:1400px;padding:1em 2em;color:#222;background:#fff;line-height:1.4}\
h1{font-size:1.6em}h2{font-size:1.3em;border-bottom:1px solid #ccc;margin-top:2em}h3{font-size:1.1em}\
nav ul{columns:3;font-size:.9em}\
.table{overflow-x:auto;margin:.5em 0 1em}\
table{border-collapse:collapse;font-size:.8em}\
th,td{border:1px solid #bbb;padding:.2em .4em;vertical-align:top;text-align:left}\
th{background:#eee}\
tr.reproduced td.verdict{background:#d7f5d7}\
tr.not-reproduced td.verdict{background:#f8d0d0;font-weight:bold}\
tr.not-evaluated td.verdict{background:#e6e6e6;font-style:italic}\
td.evidence{max-width:40em}\
.figures{display:flex;flex-wrap:wrap;gap:1em;margin:.5em 0 1.5em}\
figure{margin:0;max-width:48%;flex:1 1 30em}\
figure img{max-width:100%;height:auto;border:1px solid #ddd}\
figcaption{font-size:.8em;color:#444}code{background:#f3f3f3;padding:0 .2em}\
.missing{border:2px dashed #c00;color:#c00;padding:2em 1em;font-weight:bold}\
.first-screen{display:flex;gap:1.5em;align-items:flex-start;margin:.5em 0 1em}\
.first-screen .verdicts{flex:1 1 60%;min-width:0;overflow-x:auto}\
table.verdicts{font-size:.72em;line-height:1.25}\
table.verdicts td.claim{min-width:18em}table.verdicts th.law{white-space:nowrap}\
table.verdicts tr.scenario-row th{background:#f4f4f4;font-weight:normal;text-align:left;padding-top:.35em}\
td.v{text-align:center;font-weight:bold;min-width:2.4em}\
td.v.reproduced{background:#2e8b57;color:#fff}\
td.v.not-reproduced{background:#d43c3c;color:#fff}\
td.v.not-evaluated{background:#b4b4b4;color:#222}\
td.v.na{background:#fbfbfb;color:#c8c8c8;font-weight:normal}\
p.key{font-size:.75em;color:#444;margin:.3em 0}\
figure.headline{flex:0 1 40%;max-width:40%}\
@media (max-width:1000px){.first-screen{flex-direction:column}figure.headline{max-width:100%}}\
@page{size:A4 landscape;margin:12mm}\
@media print{body{max-width:none;padding:0;font-size:9pt}nav{display:none}.table{overflow:visible}\
figure{break-inside:avoid}h2,h3,p{break-after:avoid}tr{break-inside:avoid}}";

fn table(t: &Table, out: &mut String) {
    out.push_str(&format!("<div class=\"table\"><table class=\"{}\">\n<thead><tr>", t.class));
    for h in &t.headers {
        out.push_str(&format!("<th>{}</th>", escape(h)));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for r in &t.rows {
        out.push_str(&format!("<tr class=\"{}\">", escape(&r.class)));
        for (h, c) in t.headers.iter().zip(&r.cells) {
            // The verdict and evidence cells are styled by their column.
            let class = match h.as_str() {
                "verdict" | "evidence" => format!(" class=\"{h}\""),
                _ => String::new(),
            };
            out.push_str(&format!("<td{class}>{}</td>", escape(c)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody></table></div>\n");
}

/// The verdict matrix: a row per claim, a coloured cell per law, each cell's claim and
/// evidence in its tooltip; each scenario's rows under a line naming it, which links to its
/// section.
fn verdicts(m: &VerdictMatrix, out: &mut String) {
    out.push_str("<div class=\"verdicts\"><table class=\"verdicts\">\n<thead><tr><th>claim</th>");
    for c in &m.columns {
        out.push_str(&format!("<th class=\"law\">{}</th>", escape(&c.header)));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for (i, r) in m.rows.iter().enumerate() {
        if i == 0 || m.rows[i - 1].scenario != r.scenario {
            let figure = figure_of(&r.scenario).map_or(String::new(), |f| format!(" ({})", f.figure));
            out.push_str(&format!(
                "<tr class=\"scenario-row\"><th colspan=\"{}\"><a href=\"#scenario-{}\">{}</a>{}</th></tr>\n",
                m.columns.len() + 1,
                escape(&r.scenario),
                escape(&r.scenario),
                escape(&figure)
            ));
        }
        out.push_str(&format!("<tr class=\"verdict-row\"><td class=\"claim\">{}</td>", escape(&r.claim)));
        for c in &r.cells {
            match c {
                Some(c) => out.push_str(&format!(
                    "<td class=\"v {}\" title=\"{}: {}\">{}</td>",
                    c.verdict.class(),
                    escape(&c.claim),
                    escape(&c.evidence),
                    mark(Some(c))
                )),
                None => out.push_str(&format!("<td class=\"v na\">{}</td>", mark(None))),
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str(&format!("</tbody></table>\n<p class=\"key\">{}</p></div>\n", escape(KEY)));
}

fn contents(doc: &Document, out: &mut String) {
    out.push_str("<nav><ul>");
    for b in &doc.blocks {
        if let Block::Heading { level: 2, text, id } = b {
            out.push_str(&format!("<li><a href=\"#{}\">{}</a></li>", escape(id), escape(text)));
        }
    }
    out.push_str("</ul></nav>\n");
}

fn figure(f: &Figure, out: &mut String) {
    figure_of_class(f, None, out)
}

fn figure_of_class(f: &Figure, class: Option<&str>, out: &mut String) {
    match class {
        Some(c) => out.push_str(&format!("<figure class=\"{c}\">")),
        None => out.push_str("<figure>"),
    }
    match (&f.png, &f.missing) {
        (Some(png), _) => out.push_str(&format!(
            "<img src=\"data:image/png;base64,{}\" alt=\"{}\">",
            base64::encode(png),
            escape(&f.caption)
        )),
        (None, why) => out.push_str(&format!(
            "<div class=\"missing\">{}</div>",
            escape(why.as_deref().unwrap_or("missing"))
        )),
    }
    out.push_str(&format!(
        "<figcaption>{} — {}</figcaption></figure>\n",
        escape(&f.caption),
        escape(&f.name)
    ));
}

/// The page as HTML.
pub fn render(doc: &Document) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
        escape(&doc.title)
    );
    for b in &doc.blocks {
        match b {
            Block::Heading { level, text, id } => {
                out.push_str(&format!("<h{level} id=\"{}\">{}</h{level}>\n", escape(id), escape(text)));
            }
            Block::FirstScreen { matrix, headline } => {
                out.push_str("<div class=\"first-screen\">\n");
                verdicts(matrix, &mut out);
                if let Some(f) = headline {
                    figure_of_class(f, Some("headline"), &mut out);
                }
                out.push_str("</div>\n");
            }
            Block::Contents => contents(doc, &mut out),
            Block::Paragraph(p) => out.push_str(&format!("<p>{}</p>\n", inline(p))),
            Block::Table(t) => table(t, &mut out),
            Block::Figures(fs) => {
                out.push_str("<div class=\"figures\">\n");
                for f in fs {
                    figure(f, &mut out);
                }
                out.push_str("</div>\n");
            }
            Block::Comment(c) => {
                out.push_str(c);
                out.push('\n');
            }
        }
    }
    out.push_str("</body>\n</html>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_code_marked() {
        assert_eq!(escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
        assert_eq!(inline("run `make <x>` now"), "run <code>make &lt;x&gt;</code> now");
        assert_eq!(inline("one ` tick"), "one ` tick");
        assert_eq!(inline("`a` and ` b"), "<code>a</code> and ` b");
    }
}
