//! `--report DIR` of `avi sweep` and `avi suite summarize`: the report of
//! `avi_playground::sweep::report` written to a folder (`index.html` with the
//! figures inline, and each figure as its own SVG file).

use crate::cli::Fail;
use avi_playground::sweep::report::{base_versions, build, ReportMeta};
use avi_playground::sweep::rows::Row;
use avi_playground::sweep::summary::{Summary, SUMMARY_SCHEMA};
use std::path::Path;

/// The command line as typed (arguments with spaces or quotes quoted).
fn command_line() -> String {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .map(|a| if a.contains([' ', '"', '\'']) || a.is_empty() { format!("{a:?}") } else { a })
        .collect();
    format!("avi {}", args.join(" "))
}

/// Writes the report of `rows` (summarised as `summary`) to `dir`, with
/// `versions` beyond the tool's and the schemas'; says where on stderr
/// unless `quiet`.
pub fn write(
    dir: &Path,
    rows: &[Row],
    summary: &Summary,
    title: &str,
    versions: Vec<(String, String)>,
    quiet: bool,
) -> Result<(), Fail> {
    let started = std::time::Instant::now();
    let mut all = base_versions();
    all.push(("summary schema".into(), SUMMARY_SCHEMA.to_string()));
    all.extend(versions);
    let meta = ReportMeta { title: title.into(), command: command_line(), versions: all };
    let report = build(rows, summary, &meta).map_err(|e| Fail(1, format!("--report: {e}")))?;
    let fail = |e: std::io::Error| Fail(1, format!("--report {}: {e}", dir.display()));
    std::fs::create_dir_all(dir).map_err(fail)?;
    for f in &report.figures {
        std::fs::write(dir.join(&f.file), &f.svg).map_err(fail)?;
    }
    std::fs::write(dir.join("index.html"), &report.html).map_err(fail)?;
    if !quiet {
        eprintln!(
            "avi: report in {} ({} figures), made in {:.2} s",
            dir.join("index.html").display(),
            report.figures.len(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
