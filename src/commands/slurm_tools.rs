//! What Slurm's queue holds of a study's jobs, from `squeue`: each task still queued or
//! running, by the job that submitted it.

use anyhow::{Context, Result, bail};
use std::process::{Command, Stdio};

/// A task of a job, or a job, still in the queue.
#[derive(Clone, Debug, PartialEq)]
pub struct Queued {
    /// The job ID (an array's, for its tasks).
    pub job: String,
    /// Slurm's state: PENDING, RUNNING, …
    pub state: String,
}

/// Every job and array task in the queue that `jobs` (job IDs) submitted.
pub fn queued(jobs: &[String]) -> Result<Vec<Queued>> {
    // Listed in full and filtered, since `squeue --jobs` refuses IDs that have left the
    // queue.
    let output = Command::new("squeue")
        .args(["--noheader", "--array", "--format=%F %T"])
        .stdin(Stdio::null())
        .output()
        .context("cannot run squeue: is this a Slurm login node?")?;
    if !output.status.success() {
        bail!(
            "squeue failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    Ok(String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|l| {
            let (job, state) = l.trim().split_once(' ')?;
            jobs.iter().any(|j| j == job).then(|| Queued {
                job: job.to_string(),
                state: state.trim().to_string(),
            })
        })
        .collect())
}
