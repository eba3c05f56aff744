//! One run of an experiment in its own directory: started, checkpointed after every
//! generation, resumed, finished. A run is a pure function of the files it writes first
//! (`experiment.ron`, and `reference.ron` for allocations), so a resumed run ends exactly
//! as an uninterrupted one.
//!
//! ```text
//! experiment.ron   the experiment, its scene included
//! reference.ron    allocation runs: the reference archive the genomes index
//! checkpoint.ron   the whole state after the last complete generation, and the
//!                  simulation version that computed it
//! metrics.csv      one row per generation so far
//! archive.ron      when finished: the final archive (SSGA: the final population's projection)
//! population.ron   when finished: the final population (MAP-Elites: the last offspring)
//! ```

use super::atomic::{write_atomic, write_ron_atomic};
use super::experiment_file::Experiment;
use super::metrics_file::metrics_csv;
use super::ron_file::{FileError, read_ron};
use crate::evo::algorithm::GenomeKind;
use crate::evo::{Archive, Evolution, GenerationMetrics, Genome, Individual, Setup};
use crate::sim::network::{GENES, Weights};
use crate::sim::{SIMULATION_VERSION, Simulator};
use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

pub const EXPERIMENT: &str = "experiment.ron";
pub const REFERENCE: &str = "reference.ron";
pub const CHECKPOINT: &str = "checkpoint.ron";
pub const METRICS: &str = "metrics.csv";
pub const ARCHIVE: &str = "archive.ron";
pub const POPULATION: &str = "population.ron";

/// A generation's metrics with the wall time the run had taken by then.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricsRow {
    pub metrics: GenerationMetrics,
    pub elapsed_s: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The `SIMULATION_VERSION` of the build that wrote it (1 where none is recorded).
    #[serde(default = "unrecorded_version")]
    pub simulation_version: u32,
    pub evolution: Evolution,
    pub history: Vec<MetricsRow>,
}

/// The version of checkpoints written before versions were recorded.
fn unrecorded_version() -> u32 {
    1
}

/// Pausing and stopping a run from another thread (the workbench's buttons).
#[derive(Debug, Default)]
pub struct RunControl {
    pub paused: AtomicBool,
    pub stopped: AtomicBool,
}

#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Continue from the directory's checkpoint.
    pub resume: bool,
    /// Replace whatever run the directory holds.
    pub force: bool,
    /// Stop (as if killed) once this many generations are done: for tests and for
    /// splitting a run across jobs.
    pub stop_after: Option<u32>,
    /// Checked between generations: while paused the run waits; once stopped it returns
    /// as if killed after its last checkpoint.
    pub control: Option<Arc<RunControl>>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum RunOutcome {
    Finished,
    Stopped { generation: u32 },
}

/// What a run in a directory is at.
#[derive(Clone, Debug, PartialEq)]
pub enum RunStatus {
    Empty,
    InProgress { generation: u32, generations: u32 },
    Finished,
}

pub struct RunDir {
    pub path: PathBuf,
}

impl RunDir {
    pub fn new(path: &Path) -> Self {
        RunDir {
            path: path.to_path_buf(),
        }
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    pub fn status(&self) -> Result<RunStatus> {
        if !self.file(CHECKPOINT).exists() {
            return Ok(RunStatus::Empty);
        }
        let experiment = self.experiment()?;
        let checkpoint = self.checkpoint()?;
        let (g, total) = (
            checkpoint.evolution.generation,
            experiment.settings.generations,
        );
        Ok(if g >= total && self.file(ARCHIVE).exists() {
            RunStatus::Finished
        } else {
            RunStatus::InProgress {
                generation: g,
                generations: total,
            }
        })
    }

    pub fn experiment(&self) -> Result<Experiment, FileError> {
        Ok(read_ron(&self.file(EXPERIMENT))?.0)
    }

    pub fn checkpoint(&self) -> Result<Checkpoint, FileError> {
        Ok(read_ron(&self.file(CHECKPOINT))?.0)
    }

    pub fn archive(&self) -> Result<Archive, FileError> {
        load_archive(&self.file(ARCHIVE))
    }

    pub fn population(&self) -> Result<Vec<Individual>, FileError> {
        Ok(read_ron(&self.file(POPULATION))?.0)
    }

    pub fn reference(&self) -> Result<Archive, FileError> {
        load_archive(&self.file(REFERENCE))
    }

    fn write_ron<T: Serialize>(&self, name: &str, value: &T) -> Result<()> {
        write_ron_atomic(&self.file(name), value)
    }

    fn write_metrics(&self, history: &[MetricsRow]) -> Result<()> {
        let path = self.file(METRICS);
        write_atomic(&path, &metrics_csv(history)?)
            .with_context(|| format!("cannot write {}", path.display()))
    }

    /// Runs (or resumes) `experiment` here. `observe` sees every generation as it ends.
    pub fn run(
        &self,
        experiment: Option<&Experiment>,
        reference: Option<&Archive>,
        options: &RunOptions,
        mut observe: impl FnMut(&MetricsRow, &Evolution),
    ) -> Result<RunOutcome> {
        let shown = self.path.display();
        let existing = self.file(CHECKPOINT).exists();
        if existing && !options.resume && !options.force {
            let state = match self.status()? {
                RunStatus::Finished => "a finished run".to_string(),
                RunStatus::InProgress {
                    generation,
                    generations,
                } => format!("a run at generation {generation} of {generations}"),
                RunStatus::Empty => "a run".to_string(),
            };
            bail!(
                "{shown} already holds {state}: pass --resume to continue it or --force to replace it"
            );
        }
        let resuming = existing && options.resume && !options.force;
        let (experiment, reference) = if resuming {
            let version = self.checkpoint()?.simulation_version;
            if version != SIMULATION_VERSION {
                bail!(
                    "{shown} holds a run of simulation version {version}, and this build simulates version {SIMULATION_VERSION}, whose trials come out differently: resuming would mix the two in one run. Finish it with the build that started it, or pass --force to start it again"
                );
            }
            let stored = self.experiment()?;
            if let Some(diff) = experiment.and_then(|given| difference(&stored, given)) {
                bail!(
                    "{shown} holds a run of a different experiment ({diff} differ); resume it without changing it, or pass --force to replace it"
                );
            }
            let reference = match stored.algorithm.genome_kind() {
                GenomeKind::Allocation => Some(self.reference()?),
                _ => None,
            };
            (stored, reference)
        } else {
            let experiment = experiment
                .with_context(|| format!("{shown} holds no run to resume: give an experiment"))?
                .clone();
            std::fs::create_dir_all(&self.path)
                .with_context(|| format!("cannot create {shown}"))?;
            for stale in [CHECKPOINT, METRICS, ARCHIVE, POPULATION, REFERENCE] {
                let _ = std::fs::remove_file(self.file(stale));
            }
            self.write_ron(EXPERIMENT, &experiment)?;
            if let Some(r) = reference {
                self.write_ron(REFERENCE, r)?;
            }
            (experiment, reference.cloned())
        };
        let controllers = match &reference {
            Some(r) => reference_controllers(r)
                .with_context(|| format!("the reference archive of {shown}"))?,
            None => Vec::new(),
        };
        let sim = Simulator::new(&experiment.scene);
        let setup = Setup {
            algorithm: experiment.algorithm,
            settings: &experiment.settings,
            seed: experiment.seed,
            sim: &sim,
            reference: &controllers,
        };
        if let Some(problem) = setup.problem() {
            bail!("{problem}");
        }

        let clock = Instant::now();
        let (mut evolution, mut history, base_elapsed) = if resuming {
            let c = self.checkpoint()?;
            let base = c.history.last().map_or(0.0, |r| r.elapsed_s);
            (c.evolution, c.history, base)
        } else {
            let evolution = Evolution::start(&setup);
            let row = MetricsRow {
                metrics: evolution.metrics(&setup),
                elapsed_s: clock.elapsed().as_secs_f64(),
            };
            observe(&row, &evolution);
            let history = vec![row];
            self.save(&evolution, &history)?;
            (evolution, history, 0.0)
        };
        while !evolution.finished(&setup) {
            let stop_here = options
                .stop_after
                .is_some_and(|k| evolution.generation >= k);
            if stop_here || wait_while_paused(options) {
                return Ok(RunOutcome::Stopped {
                    generation: evolution.generation,
                });
            }
            evolution.advance(&setup);
            let row = MetricsRow {
                metrics: evolution.metrics(&setup),
                elapsed_s: base_elapsed + clock.elapsed().as_secs_f64(),
            };
            observe(&row, &evolution);
            history.push(row);
            self.save(&evolution, &history)?;
        }
        if !self.file(ARCHIVE).exists() || !self.file(POPULATION).exists() {
            self.write_ron(POPULATION, &evolution.population)?;
            self.write_ron(ARCHIVE, &evolution.archive)?;
        }
        Ok(RunOutcome::Finished)
    }

    fn save(&self, evolution: &Evolution, history: &[MetricsRow]) -> Result<()> {
        let checkpoint = Checkpoint {
            simulation_version: SIMULATION_VERSION,
            evolution: evolution.clone(),
            history: history.to_vec(),
        };
        self.write_ron(CHECKPOINT, &checkpoint)?;
        self.write_metrics(history)
    }
}

/// Waits while the run is paused; true once it is stopped.
fn wait_while_paused(options: &RunOptions) -> bool {
    let Some(control) = &options.control else {
        return false;
    };
    while control.paused.load(Ordering::Relaxed) && !control.stopped.load(Ordering::Relaxed) {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    control.stopped.load(Ordering::Relaxed)
}

/// Which parts of two experiments differ, if any.
fn difference(a: &Experiment, b: &Experiment) -> Option<String> {
    let mut parts = Vec::new();
    if a.name != b.name {
        parts.push("name");
    }
    if a.algorithm != b.algorithm {
        parts.push("algorithm");
    }
    if a.seed != b.seed {
        parts.push("seed");
    }
    if a.settings != b.settings {
        parts.push("settings");
    }
    if a.scene != b.scene {
        parts.push("scene");
    }
    (!parts.is_empty()).then(|| parts.join(", "))
}

/// Reads and checks an archive file.
pub fn load_archive(path: &Path) -> Result<Archive, FileError> {
    let (archive, _): (Archive, String) = read_ron(path)?;
    let problems = archive.problems();
    if problems.is_empty() {
        Ok(archive)
    } else {
        Err(FileError::whole(path, problems.join("; ")))
    }
}

/// The controllers of a reference archive, in cell order: every elite must be one
/// homogeneous controller.
pub fn reference_controllers(archive: &Archive) -> Result<Vec<Weights>> {
    if archive.size() == 0 {
        bail!("the reference archive is empty");
    }
    archive
        .elites()
        .iter()
        .map(|e| match &e.genome {
            Genome::Weights(w) if w.len() == GENES => Ok(w.as_chunks::<GENES>().0[0]),
            Genome::Weights(w) => bail!("elite in cell {:?} has {} weights; a reference archive holds single controllers of {GENES} (from SHOM or MHOM runs)", e.cell, w.len()),
            Genome::Allocation(_) => bail!("elite in cell {:?} is an allocation; a reference archive holds controllers (from SHOM or MHOM runs)", e.cell),
        })
        .collect()
}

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
    merged.context("no run directories given")
}
