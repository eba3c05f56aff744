//! `checkpoint.ron`: the whole state of a run after its last complete generation, the
//! history of its metrics, the simulation version that computed them, and what the run was
//! started on. Written after every generation and read back to resume; held to the run's
//! settings, its history to its state (docs/MODEL.md §17).

use super::archive::archive_problems;
use super::budget::EvaluationBudget;
use super::metrics::MetricsRow;
use super::population::population_problems;
use super::shape::{RunShape, SeedIndex};
use crate::evo::Evolution;
use crate::experiment::atomic::write_ron_atomic_unescaped;
use crate::experiment::checks::{Found, located, shown};
use crate::experiment::experiment_file::Experiment;
use crate::experiment::ron_file::{FileError, read_ron};
use anyhow::{Result, bail};
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const CHECKPOINT: &str = "checkpoint.ron";

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The `SIMULATION_VERSION` of the build that wrote it (1 where none is recorded).
    #[serde(default = "unrecorded_version")]
    pub simulation_version: u32,
    /// What the run was started on: its experiment and the digest of its reference archive
    /// (`archive_digest`), so that an `experiment.ron` or `reference.ron` edited since is
    /// told. None in checkpoints written before they were recorded.
    #[serde(default)]
    pub started: Option<Started>,
    pub evolution: Evolution,
    pub history: Vec<MetricsRow>,
}

/// What a run was started on, as its checkpoints record it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Started {
    pub experiment: Experiment,
    pub reference_digest: Option<u64>,
}

/// The version of checkpoints written before versions were recorded.
fn unrecorded_version() -> u32 {
    1
}

/// Reads and checks a checkpoint against its run.
pub fn read_checkpoint(path: &Path, shape: &RunShape) -> Result<Checkpoint, FileError> {
    let (checkpoint, text): (Checkpoint, String) = read_ron(path)?;
    let found = checkpoint_problems(&checkpoint, shape);
    located(path, &text, found, checkpoint)
}

/// Writes a checkpoint of its run, atomically, once it passes the checks it will be read
/// back with: one that does not is a bug, and is not written.
pub fn write_checkpoint(path: &Path, checkpoint: &Checkpoint, shape: &RunShape) -> Result<()> {
    let found = checkpoint_problems(checkpoint, shape);
    if !found.is_empty() {
        let listed: Vec<String> = found.iter().map(|(f, m)| format!("`{f}`: {m}")).collect();
        bail!(
            "a bug: the state after generation {} is not a valid checkpoint, so it was not written ({})",
            checkpoint.evolution.generation,
            listed.join("; ")
        );
    }
    write_ron_atomic_unescaped(path, checkpoint)
}

/// Problems with a checkpoint of a run: its state against the settings, and its history
/// against its state.
pub fn checkpoint_problems(c: &Checkpoint, shape: &RunShape) -> Vec<Found> {
    let mut found = Vec::new();
    let settings = &shape.experiment.settings;
    let evolution = &c.evolution;
    let g = evolution.generation;
    if !(1..=settings.generations).contains(&g) {
        found.push((
            "evolution.generation".into(),
            format!(
                "generation {g} of a run of {} generations",
                settings.generations
            ),
        ));
        // Nothing else can be held to a generation the run never reaches.
        return found;
    }
    let budget = EvaluationBudget::of(shape.experiment);
    if let Some(message) = budget.problem(g, evolution.evaluations) {
        found.push(("evolution.evaluations".into(), message));
    }
    if evolution.rng.is_degenerate() {
        found.push((
            "evolution.rng".into(),
            "the generator's state is all zeros, which it never reaches".into(),
        ));
    }
    found.extend(population_problems(
        &evolution.population,
        "evolution.population",
        shape,
        g,
    ));
    let index = SeedIndex::new(shape.experiment, g);
    let archive = archive_problems(
        &evolution.archive,
        "evolution.archive",
        Some((shape, &index)),
    );
    let archive_ok = archive.is_empty();
    found.extend(archive);
    let algorithm = shape.experiment.algorithm;
    if archive_ok {
        let state = algorithm
            .search()
            .state_problems(evolution.held(), settings, shape.genes());
        found.extend(
            state
                .into_iter()
                .map(|(field, message)| (format!("evolution.{field}"), message)),
        );
    }
    found.extend(history_problems(&c.history, g, &budget));
    if found.is_empty()
        && let Some(last) = c.history.last()
        && last.metrics != evolution.metrics_of(algorithm.keeps())
    {
        found.push((
            format!("history[{}].metrics", c.history.len() - 1),
            "the last generation's metrics are not those of the state the checkpoint holds".into(),
        ));
    }
    found
}

/// Problems with a run's history of `generations` generations.
fn history_problems(
    history: &[MetricsRow],
    generations: u32,
    budget: &EvaluationBudget,
) -> Vec<Found> {
    let mut found = Vec::new();
    if history.len() != generations as usize {
        found.push((
            "history".into(),
            format!(
                "{} generations of metrics for a state after {generations}",
                history.len()
            ),
        ));
    }
    let mut elapsed = 0.0;
    let mut before = 0;
    for (k, row) in history.iter().enumerate() {
        let at = format!("history[{k}]");
        let m = &row.metrics;
        let g = k as u32 + 1;
        if m.generation != g {
            found.push((
                format!("{at}.metrics.generation"),
                format!("generation {} where generation {g} belongs", m.generation),
            ));
        }
        let problem = budget.problem(g, m.evaluations).or_else(|| {
            (k > 0)
                .then(|| {
                    budget
                        .step_problem(before, m.evaluations)
                        .or(budget.exhausted(before))
                })
                .flatten()
        });
        if let Some(message) = problem {
            found.push((format!("{at}.metrics.evaluations"), message));
        }
        before = m.evaluations;
        for (name, v) in [
            ("max_fitness", m.max_fitness),
            ("mean_fitness", m.mean_fitness),
        ] {
            if !(0.0..=1.0).contains(&v) {
                found.push((
                    format!("{at}.metrics.{name}"),
                    format!("{} is not a fitness in [0, 1]", shown(v)),
                ));
            }
        }
        if !(m.qd_score.is_finite() && m.qd_score >= 0.0 && m.qd_score <= m.archive_size as f64) {
            found.push((
                format!("{at}.metrics.qd_score"),
                format!(
                    "{} is not a QD score of {} cells",
                    m.qd_score, m.archive_size
                ),
            ));
        }
        if !(row.elapsed_s.is_finite() && row.elapsed_s >= elapsed) {
            found.push((
                format!("{at}.elapsed_s"),
                format!(
                    "{} s is not a time since the start that follows {elapsed} s",
                    row.elapsed_s
                ),
            ));
        } else {
            elapsed = row.elapsed_s;
        }
    }
    found
}
