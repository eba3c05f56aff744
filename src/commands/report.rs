//! `sheepdog report`: figures and tables from batch results.

use anyhow::Result;
use sheepdog::analysis::write_report;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A directory of runs, as `sheepdog batch` writes it.
    dir: PathBuf,
    /// Where to write REPORT.md and the figures [default: DIR/report].
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let out = args.out.unwrap_or_else(|| args.dir.join("report"));
    let report = write_report(&args.dir, &out)?;
    println!(
        "{} ({} figures)",
        report.markdown.display(),
        report.figures.len()
    );
    if !report.missing.is_empty() {
        eprintln!("missing experiments: {}", report.missing.join(", "));
    }
    Ok(())
}
