//! `sheepdog export`: an archive or a population as CSV.

use crate::experiment::atomic::write_atomic;
use crate::experiment::export::Exported;
use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// An archive (archive.ron of a run, a reference archive) or a population
    /// (population.ron of a run) (required).
    file: PathBuf,
    /// Write CSV: one row per elite (or individual) with its cell, fitness, descriptors,
    /// trial seeds and genome (required: the only format, named so that others can follow).
    #[arg(long, required = true)]
    csv: bool,
    /// Write the CSV here (atomically) [default: standard output].
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let exported = Exported::load(&args.file)?;
    let bytes = exported
        .csv()
        .with_context(|| format!("cannot export {}", args.file.display()))?;
    match &args.out {
        Some(path) => {
            write_atomic(path, &bytes).with_context(|| format!("cannot write {}", path.display()))
        }
        None => super::output::write_stdout(&bytes),
    }
}
