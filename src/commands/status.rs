//! `sheepdog status`: per experiment of a study, finished, started and missing runs.

use anyhow::Result;
use sheepdog::experiment::study::slurm::scripts::slurm_dir;
use sheepdog::experiment::study::slurm::submission::recorded_jobs;
use sheepdog::experiment::study::status::{RunState, study_status};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A study's directory, as `sheepdog batch --out` or `sheepdog slurm --out` fills it.
    dir: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let status = study_status(&args.dir)?;
    let width = status
        .experiments
        .iter()
        .map(|e| e.name.len())
        .max()
        .unwrap_or(0)
        .max("experiment".len());
    outln!("{:width$}  finished  started  missing", "experiment");
    let (mut finished, mut started, mut missing, mut total) = (0, 0, 0, 0);
    let mut damaged = Vec::new();
    let mut details = Vec::new();
    for e in &status.experiments {
        let f = e.count(|s| *s == RunState::Finished);
        let s = e.count(|s| matches!(s, RunState::Started { .. }));
        let m = e.count(|s| *s == RunState::Missing);
        outln!(
            "{:width$}  {:>8}  {:>7}  {:>7}",
            e.name,
            format!("{f}/{}", e.runs.len()),
            s,
            m
        );
        for (k, state) in &e.runs {
            match state {
                RunState::Started {
                    generation,
                    generations,
                } => details.push(format!(
                    "  {} run {k}: generation {generation} of {generations}",
                    e.name
                )),
                RunState::Damaged(why) => damaged.push(format!("  {} run {k}: {why}", e.name)),
                _ => {}
            }
        }
        let missing_runs: Vec<String> = e
            .runs
            .iter()
            .filter(|(_, s)| *s == RunState::Missing)
            .map(|(k, _)| k.to_string())
            .collect();
        if !missing_runs.is_empty() && missing_runs.len() < e.runs.len() {
            details.push(format!(
                "  {} missing runs: {}",
                e.name,
                missing_runs.join(", ")
            ));
        }
        finished += f;
        started += s;
        missing += m;
        total += e.runs.len();
    }
    outln!(
        "{finished} of {total} runs finished, {started} started, {missing} missing{}",
        if damaged.is_empty() {
            String::new()
        } else {
            format!(", {} damaged", damaged.len())
        }
    );
    if !status.planned {
        outln!(
            "(no plan/study.ron here, so runs never started are not known: only those found are counted)"
        );
    }
    if !details.is_empty() {
        outln!("started and missing:");
        for d in &details {
            outln!("{d}");
        }
    }
    let ids = recorded_jobs(&slurm_dir(&args.dir))?;
    if !ids.is_empty() {
        outln!(
            "submitted to Slurm: jobs {} (`squeue -j {}` shows those queued or running)",
            ids.join(", "),
            ids.join(",")
        );
    }
    if !damaged.is_empty() {
        outln!("damaged (a command reading them refuses them, and says how to recover):");
        for d in &damaged {
            outln!("{d}");
        }
        anyhow::bail!("{} damaged runs in {}", damaged.len(), args.dir.display());
    }
    Ok(())
}
