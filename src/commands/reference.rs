//! `sheepdog reference`: the reference archive for allocation runs, merged from runs.

use anyhow::{Context, Result};
use sheepdog::experiment::atomic::write_atomic;
use sheepdog::experiment::run_dir::merge_runs;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Where to write the merged archive (RON).
    #[arg(long)]
    out: PathBuf,
    /// Finished SHOM or MHOM run directories.
    #[arg(required = true)]
    runs: Vec<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let merged = merge_runs(&args.runs)?;
    let text = ron::ser::to_string_pretty(
        &merged,
        ron::ser::PrettyConfig::default().compact_arrays(true),
    )?;
    write_atomic(&args.out, text.as_bytes())
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    eprintln!(
        "{}: {} elites from {} runs (best fitness {:.3})",
        args.out.display(),
        merged.size(),
        args.runs.len(),
        merged.best().map_or(0.0, |e| e.fitness)
    );
    Ok(())
}
