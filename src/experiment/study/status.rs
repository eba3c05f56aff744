//! Where a study stands, per experiment: which runs are finished, which started (and how
//! far), which missing. The runs are read from their directories; which are missing, from
//! the plan a batch or a cluster submission wrote.

use super::plan::load_plan;
use crate::experiment::run::dir::{RunDir, RunStatus};
use anyhow::{Result, bail};
use std::path::Path;

#[derive(Clone, Debug, PartialEq)]
pub enum RunState {
    Finished,
    Started {
        generation: u32,
        generations: u32,
    },
    /// Not begun, or killed before its first checkpoint.
    Missing,
    /// A file is damaged: what reading it said.
    Damaged(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct ExperimentStatus {
    pub name: String,
    /// Run k and its state, run 0 first.
    pub runs: Vec<(u32, RunState)>,
}

impl ExperimentStatus {
    pub fn count(&self, pick: fn(&RunState) -> bool) -> usize {
        self.runs.iter().filter(|(_, s)| pick(s)).count()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct StudyStatus {
    /// Whether a plan says which runs the study has (without one, missing runs are not
    /// known).
    pub planned: bool,
    pub experiments: Vec<ExperimentStatus>,
}

fn state(dir: &Path) -> RunState {
    match RunDir::new(dir).status() {
        Ok(RunStatus::Finished) => RunState::Finished,
        Ok(RunStatus::InProgress {
            generation,
            generations,
        }) => RunState::Started {
            generation,
            generations,
        },
        Ok(RunStatus::Empty) => RunState::Missing,
        Err(e) => RunState::Damaged(e.to_string()),
    }
}

/// The run numbers of an experiment's `run-<k>/` directories, in order.
fn run_numbers(experiment_dir: &Path) -> Vec<u32> {
    let mut runs: Vec<u32> = std::fs::read_dir(experiment_dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|d| d.path().is_dir())
        .filter_map(|d| d.file_name().to_str()?.strip_prefix("run-")?.parse().ok())
        .collect();
    runs.sort_unstable();
    runs
}

/// The status of the study in `out`: the plan's experiments and runs, then any other
/// experiment directories found there.
pub fn study_status(out: &Path) -> Result<StudyStatus> {
    if !out.is_dir() {
        bail!("{} is not a directory", out.display());
    }
    let plan = load_plan(out)?;
    let mut experiments = Vec::new();
    if let Some(study) = &plan {
        for e in &study.experiments {
            let dir = out.join(&e.name);
            let mut numbers: Vec<u32> = (0..study.runs).collect();
            numbers.extend(run_numbers(&dir).into_iter().filter(|k| *k >= study.runs));
            experiments.push(ExperimentStatus {
                name: e.name.clone(),
                runs: numbers
                    .into_iter()
                    .map(|k| (k, state(&dir.join(format!("run-{k}")))))
                    .collect(),
            });
        }
    }
    let mut found: Vec<(String, Vec<u32>)> = std::fs::read_dir(out)?
        .flatten()
        .filter(|d| d.path().is_dir())
        .filter_map(|d| Some((d.file_name().to_str()?.to_string(), run_numbers(&d.path()))))
        .filter(|(name, runs)| !runs.is_empty() && !experiments.iter().any(|e| &e.name == name))
        .collect();
    found.sort();
    for (name, numbers) in found {
        let dir = out.join(&name);
        experiments.push(ExperimentStatus {
            runs: numbers
                .into_iter()
                .map(|k| (k, state(&dir.join(format!("run-{k}")))))
                .collect(),
            name,
        });
    }
    if experiments.is_empty() {
        bail!(
            "{} holds no study: no plan/study.ron (batch and slurm write one) and no <experiment>/run-<k>/ directories",
            out.display()
        );
    }
    Ok(StudyStatus {
        planned: plan.is_some(),
        experiments,
    })
}
