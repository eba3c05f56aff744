//! The reference archive of an allocation experiment, merged from the finished runs of its
//! source experiment.

use super::archive::ARCHIVE;
use super::dir::{RunDir, RunStatus};
use super::reference::{reference_controllers, reference_problems};
use crate::evo::Archive;
use anyhow::{Context, Result, bail};
use std::path::PathBuf;

/// The reference archive of several finished runs: their final archives (SSGA: projected
/// final populations) merged cell by cell, the best kept.
pub fn merge_runs(dirs: &[PathBuf]) -> Result<Archive> {
    let mut merged: Option<Archive> = None;
    for dir in dirs {
        let run = RunDir::new(dir);
        if run.status()? != RunStatus::Finished {
            bail!(
                "{} is not a finished run (no {ARCHIVE} after its last generation)",
                dir.display()
            );
        }
        let archive = run.archive()?;
        reference_controllers(&archive)
            .with_context(|| format!("{}", run.file(ARCHIVE).display()))?;
        match &mut merged {
            None => merged = Some(archive),
            Some(m) => m
                .merge(&archive)
                .map_err(anyhow::Error::msg)
                .with_context(|| format!("{}", dir.display()))?,
        }
    }
    let merged = merged.context("no run directories given")?;
    if let Some((field, message)) = reference_problems(&merged).first() {
        bail!(
            "a bug: the merged reference archive is not valid, so it was not written: `{field}`: {message}"
        );
    }
    Ok(merged)
}
