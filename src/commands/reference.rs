//! `sheepdog reference`: the reference archive for allocation runs, merged from runs.

use crate::experiment::run::archive::write_archive;
use crate::experiment::run::merge::merge_runs;
use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Where to write the merged archive (RON) (required).
    #[arg(long)]
    out: PathBuf,
    /// Finished SHOM or MHOM run directories (at least one).
    #[arg(required = true)]
    runs: Vec<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let merged = merge_runs(&args.runs)?;
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    write_archive(&args.out, &merged)?;
    eprintln!(
        "{}: {} elites from {} runs (best fitness {:.3})",
        args.out.display(),
        merged.size(),
        args.runs.len(),
        merged.best().map_or(0.0, |e| e.fitness)
    );
    Ok(())
}
