//! `vs6d-sim report`: one page of a results directory's claims, runs, figures, sweeps and
//! provenance, as self-contained HTML or as Markdown.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};
use vs6d_sim::provenance;
use vs6d_sim::record::write_atomically;
use vs6d_sim::report::{self, Format};

/// The page's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// One self-contained HTML file (figures embedded, no scripts, printable).
    Html,
    /// Markdown, figures linked relative to the page.
    Markdown,
}

/// Arguments of `vs6d-sim report`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  vs6d-sim report\n  \
                        vs6d-sim report results --format markdown --out results/report.md\n  \
                        vs6d-sim report results --format markdown --out -")]
pub struct ReportArgs {
    /// The results directory (default: results): its summary.json files, figures/ and sweeps.
    pub results_dir: Option<PathBuf>,
    /// The page to write (default: RESULTS_DIR/report.html, or report.md for Markdown); `-`
    /// for standard output (figure links then relative to RESULTS_DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The format.
    #[arg(long, value_enum, default_value = "html")]
    pub format: FormatArg,
}

/// Run the subcommand.
pub fn run(args: &ReportArgs) -> anyhow::Result<()> {
    let dir = args.results_dir.clone().unwrap_or_else(|| PathBuf::from("results"));
    let format = match args.format {
        FormatArg::Html => Format::Html,
        FormatArg::Markdown => Format::Markdown,
    };
    let out = args.out.clone().unwrap_or_else(|| {
        dir.join(match format {
            Format::Html => "report.html",
            Format::Markdown => "report.md",
        })
    });
    let mut input = report::load(&dir)?;
    input.made_by = vec![
        ("vs6d-sim".into(), env!("CARGO_PKG_VERSION").into()),
        ("git revision".into(), provenance::git_revision()),
        (
            "tree".into(),
            match provenance::git_dirty() {
                Some(true) => "with uncommitted changes".into(),
                Some(false) => "clean".into(),
                None => "not a git checkout".into(),
            },
        ),
        ("date".into(), provenance::utc_now()),
        ("cores".into(), provenance::cores().to_string()),
        ("command".into(), std::env::args().collect::<Vec<_>>().join(" ")),
    ];
    let to_stdout = out.as_os_str() == "-";
    // Figure links are relative to where the page goes (the results directory for stdout).
    let page_dir = if to_stdout { dir.clone() } else { out.parent().map(PathBuf::from).unwrap_or_default() };
    let page_dir = if page_dir.as_os_str().is_empty() { PathBuf::from(".") } else { page_dir };
    if !to_stdout {
        std::fs::create_dir_all(&page_dir)
            .with_context(|| format!("{}: cannot create the directory", page_dir.display()))?;
    }
    let page_dir =
        page_dir.canonicalize().with_context(|| format!("{}: cannot resolve", page_dir.display()))?;
    let doc = report::build(&input, &page_dir);
    let text = report::render(&doc, format);
    let claims: usize = input.scenarios.iter().map(|s| s.claims.len()).sum();
    let missing = doc.missing_figures().len();
    if to_stdout {
        print!("{text}");
    } else {
        write_atomically(&out, text.as_bytes())
            .with_context(|| format!("{}: cannot write", out.display()))?;
        println!(
            "report: {} ({} bytes): {} scenarios, {claims} claims, {} sweeps, {} figures{}",
            out.display(),
            text.len(),
            input.scenarios.len(),
            input.sweeps.len(),
            input.figures.len() + input.sweeps.iter().map(|s| s.figures.len()).sum::<usize>(),
            if missing > 0 { format!(", {missing} figures missing") } else { String::new() }
        );
    }
    if missing > 0 {
        eprintln!("report: {missing} figure panels are missing (`make figures` draws them)");
    }
    Ok(())
}
