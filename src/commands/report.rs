//! `sheepdog report`: figures and tables from batch results.

use crate::analysis::report::write_report_with;
use crate::experiment::baseline_file::load_baselines;
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A study (`sheepdog batch --out`), one experiment's run-<k>/ directories, or one run
    /// (`sheepdog evolve --out`).
    dir: PathBuf,
    /// Where to write REPORT.md and the figures [default: DIR/report].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Baselines file (RON) with the yardsticks' parameters [default: the shipped
    /// scenes/baselines.ron].
    #[arg(long)]
    baselines: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let out = args.out.unwrap_or_else(|| args.dir.join("report"));
    let baselines = load_baselines(args.baselines.as_deref())?;
    let report = write_report_with(&args.dir, &out, &baselines)?;
    outln!(
        "{} ({} figures)",
        report.markdown.display(),
        report.figures.len()
    );
    if !report.missing.is_empty() {
        eprintln!("missing experiments: {}", report.missing.join(", "));
    }
    Ok(())
}
