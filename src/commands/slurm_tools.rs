//! Slurm's command-line tools, run and read: what `sheepdog slurm` submits with (`sbatch`),
//! and what Slurm's queue holds of a study's jobs (`squeue`), which `slurm` and `status`
//! both ask.

use anyhow::{Context, Result, bail};
use std::process::{Command, Stdio};

/// What `name` (a Slurm tool, `command` its invocation) printed, or why it could not run or
/// failed. `hint` follows the question of whether this is a Slurm login node when it could
/// not run at all.
pub fn tool_output(name: &str, command: &mut Command, hint: &str) -> Result<String> {
    let output = command
        .stdin(Stdio::null())
        .output()
        .with_context(|| format!("cannot run {name}: is this a Slurm login node?{hint}"))?;
    if !output.status.success() {
        bail!(
            "{name} failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

/// A task of a job, or a job, still in the queue.
#[derive(Clone, Debug, PartialEq)]
pub struct Queued {
    /// The job ID (an array's, for its tasks).
    pub job: String,
    /// Slurm's state: PENDING, RUNNING, …
    pub state: String,
}

/// Every job and array task in the queue that `jobs` (job IDs) submitted; `hint` as for
/// `tool_output`.
pub fn queued(jobs: &[String], hint: &str) -> Result<Vec<Queued>> {
    // Listed in full and filtered, since `squeue --jobs` refuses IDs that have left the
    // queue.
    let listed = tool_output(
        "squeue",
        Command::new("squeue").args(["--noheader", "--array", "--format=%F %T"]),
        hint,
    )?;
    Ok(listed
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
