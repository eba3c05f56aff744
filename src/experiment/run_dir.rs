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
use super::metrics_file::read_metrics;
use super::ron_file::{FileError, read_ron};
use super::run_checks::{
    RunShape, SeedIndex, archive_digest, archive_problems, checkpoint_problems,
    experiment_problems, located, metrics_agreement, population_problems, reference_problems,
};
use crate::evo::algorithm::GenomeKind;
use crate::evo::{Archive, Evolution, GenerationMetrics, Genome, Individual, Setup, trial_seed};
use crate::sim::network::{GENES, Weights};
use crate::sim::{SIMULATION_VERSION, Simulator};
use anyhow::{Context, Result, anyhow, bail};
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

/// What a run directory holds, every file checked on its own and against the others.
struct Stored {
    experiment: Experiment,
    reference: Option<Archive>,
    checkpoint: Checkpoint,
    /// Rows of `metrics.csv`: the checkpoint's generations, one fewer where a run stopped
    /// between writing the two, one more where another process is running the run.
    metrics_rows: usize,
    /// `archive.ron` is written (and agrees with the checkpoint).
    finished: bool,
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

    /// What the run is at. Every file is checked on its own and against the others: a
    /// damaged file is an error, not a status.
    pub fn status(&self) -> Result<RunStatus, FileError> {
        Ok(match self.stored()? {
            None => RunStatus::Empty,
            Some(s) if s.finished => RunStatus::Finished,
            Some(s) => RunStatus::InProgress {
                generation: s.checkpoint.evolution.generation,
                generations: s.experiment.settings.generations,
            },
        })
    }

    /// Everything the directory holds, every file checked; None when it holds no
    /// checkpoint (no run, or one killed before its first generation was saved).
    fn stored(&self) -> Result<Option<Stored>, FileError> {
        if !self.file(CHECKPOINT).exists() {
            return Ok(None);
        }
        let experiment = self.experiment()?;
        let reference = match experiment.algorithm.genome_kind() {
            GenomeKind::Allocation => Some(self.reference()?),
            _ => None,
        };
        let shape = RunShape {
            experiment: &experiment,
            reference: reference.as_ref(),
        };
        let checkpoint = read_checkpoint(&self.file(CHECKPOINT), &shape)?;
        if let Some(started) = &checkpoint.started {
            if let Some(parts) = difference(&started.experiment, &experiment) {
                return Err(FileError::whole(
                    &self.file(EXPERIMENT),
                    format!(
                        "is not the experiment the run was started on ({parts} differ from what checkpoint.ron records): it was edited since"
                    ),
                ));
            }
            if started.reference_digest != reference.as_ref().map(archive_digest) {
                return Err(FileError::whole(
                    &self.file(REFERENCE),
                    "is not the reference archive the run was started on (its digest differs from what checkpoint.ron records): it was edited since",
                ));
            }
        }
        let evolution = &checkpoint.evolution;
        let at_end = experiment
            .settings
            .finished_after(evolution.generation, evolution.evaluations);
        let finished = self.file(ARCHIVE).exists();
        if finished {
            let archive = self.checked_archive(&shape)?;
            let path = self.file(ARCHIVE);
            if !at_end {
                return Err(FileError::whole(
                    &path,
                    format!(
                        "a finished run's archive, but the checkpoint is at generation {} of {} ({} evaluations)",
                        evolution.generation,
                        experiment.settings.generations,
                        evolution.evaluations
                    ),
                ));
            }
            if archive != evolution.archive {
                return Err(FileError::whole(
                    &path,
                    "is not the final archive that checkpoint.ron holds",
                ));
            }
            let path = self.file(POPULATION);
            if !path.exists() {
                return Err(FileError::whole(
                    &path,
                    "is missing: a finished run writes it before archive.ron",
                ));
            }
            if self.checked_population(&shape)? != evolution.population {
                return Err(FileError::whole(
                    &path,
                    "is not the final population that checkpoint.ron holds",
                ));
            }
        }
        let path = self.file(METRICS);
        let rows = if path.exists() {
            read_metrics(&path)?
        } else {
            Vec::new()
        };
        let problems = metrics_agreement(&rows, &checkpoint.history, finished);
        if !problems.is_empty() {
            return Err(FileError { path, problems });
        }
        let metrics_rows = rows.len();
        Ok(Some(Stored {
            experiment,
            reference,
            checkpoint,
            metrics_rows,
            finished,
        }))
    }

    pub fn experiment(&self) -> Result<Experiment, FileError> {
        load_run_experiment(&self.file(EXPERIMENT))
    }

    /// The checkpoint, checked against the run's experiment and reference archive.
    pub fn checkpoint(&self) -> Result<Checkpoint, FileError> {
        self.with_shape(|shape| read_checkpoint(&self.file(CHECKPOINT), shape))
    }

    /// The final archive, checked against the run's experiment and reference archive.
    pub fn archive(&self) -> Result<Archive, FileError> {
        self.with_shape(|shape| self.checked_archive(shape))
    }

    /// The final population, checked against the run's experiment and reference archive.
    pub fn population(&self) -> Result<Vec<Individual>, FileError> {
        self.with_shape(|shape| self.checked_population(shape))
    }

    /// `read` given what the run's files must fit: its experiment, and the size of its
    /// reference archive (allocation runs).
    fn with_shape<T>(
        &self,
        read: impl FnOnce(&RunShape) -> Result<T, FileError>,
    ) -> Result<T, FileError> {
        let experiment = self.experiment()?;
        let reference = match experiment.algorithm.genome_kind() {
            GenomeKind::Allocation => Some(self.reference()?),
            _ => None,
        };
        read(&RunShape {
            experiment: &experiment,
            reference: reference.as_ref(),
        })
    }

    pub fn reference(&self) -> Result<Archive, FileError> {
        load_reference(&self.file(REFERENCE))
    }

    fn checked_archive(&self, shape: &RunShape) -> Result<Archive, FileError> {
        load_run_archive(&self.file(ARCHIVE), shape)
    }

    fn checked_population(&self, shape: &RunShape) -> Result<Vec<Individual>, FileError> {
        let path = self.file(POPULATION);
        let (population, text): (Vec<Individual>, String) = read_ron(&path)?;
        let found =
            population_problems(&population, "", shape, final_generation(shape, &population));
        located(&path, &text, found, population)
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
            let state = match self.status() {
                Ok(RunStatus::Finished) => "a finished run".to_string(),
                Ok(RunStatus::InProgress {
                    generation,
                    generations,
                }) => format!("a run at generation {generation} of {generations}"),
                Ok(RunStatus::Empty) => "a run".to_string(),
                Err(e) => format!("a damaged run ({e})"),
            };
            bail!(
                "{shown} already holds {state}: pass --resume to continue it or --force to replace it"
            );
        }
        let resuming = existing && options.resume && !options.force;
        let stored = if resuming {
            let stored = self
                .stored()
                .map_err(|e| {
                    anyhow!(
                        "cannot resume {shown}: it holds a damaged run, and nothing in it was changed.\n{e}\nTo recover, put back an intact copy of the file named above, or pass --force to start the run again from generation 1 (which deletes what {shown} holds)"
                    )
                })?
                .with_context(|| format!("{shown} holds no checkpoint to resume"))?;
            let version = stored.checkpoint.simulation_version;
            if version != SIMULATION_VERSION {
                bail!(
                    "{shown} holds a run of simulation version {version}, and this build simulates version {SIMULATION_VERSION}, whose trials come out differently: resuming would mix the two in one run. Finish it with the build that started it, or pass --force to start it again"
                );
            }
            if let Some(diff) = experiment.and_then(|given| difference(&stored.experiment, given)) {
                bail!(
                    "{shown} holds a run of a different experiment ({diff} differ); resume it without changing it, or pass --force to replace it"
                );
            }
            Some(stored)
        } else {
            None
        };
        let (experiment, reference) = match &stored {
            Some(s) => (s.experiment.clone(), s.reference.clone()),
            None => {
                let given = experiment.with_context(|| {
                    format!("{shown} holds no run to resume: give an experiment")
                })?;
                if let Some(r) = reference
                    && let Some((field, message)) = reference_problems(r).first()
                {
                    bail!("the reference archive cannot be used: `{field}`: {message}");
                }
                (given.clone(), reference.cloned())
            }
        };
        let shape = RunShape {
            experiment: &experiment,
            reference: reference.as_ref(),
        };
        let found = experiment_problems(&experiment);
        if let Some((field, message)) = found.first() {
            bail!("the experiment cannot be run: `{field}`: {message}");
        }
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
            resampling: experiment.resampling,
            sim: &sim,
            reference: &controllers,
        };
        if let Some(problem) = setup.problem() {
            bail!("{problem}");
        }

        let clock = Instant::now();
        let (mut evolution, mut history, base_elapsed) = match stored {
            Some(s) => {
                let c = s.checkpoint;
                if s.metrics_rows > c.history.len() {
                    bail!(
                        "{shown} is running elsewhere: its metrics.csv is a generation ahead of its checkpoint.ron. Stop the other process (or wait for it to finish) before resuming"
                    );
                }
                if s.metrics_rows < c.history.len() {
                    // Stopped between the checkpoint and metrics.csv: catch the file up.
                    self.write_metrics(&c.history)?;
                }
                let base = c.history.last().map_or(0.0, |r| r.elapsed_s);
                (c.evolution, c.history, base)
            }
            None => {
                std::fs::create_dir_all(&self.path)
                    .with_context(|| format!("cannot create {shown}"))?;
                for stale in [CHECKPOINT, METRICS, ARCHIVE, POPULATION, REFERENCE] {
                    let _ = std::fs::remove_file(self.file(stale));
                }
                self.write_ron(EXPERIMENT, &experiment)?;
                if let Some(r) = &reference {
                    self.write_ron(REFERENCE, r)?;
                }
                let evolution = Evolution::start(&setup);
                let row = MetricsRow {
                    metrics: evolution.metrics(&setup),
                    elapsed_s: clock.elapsed().as_secs_f64(),
                };
                observe(&row, &evolution);
                let history = vec![row];
                self.save(&evolution, &history, &shape)?;
                (evolution, history, 0.0)
            }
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
            self.save(&evolution, &history, &shape)?;
        }
        if !self.file(ARCHIVE).exists() || !self.file(POPULATION).exists() {
            self.write_ron(POPULATION, &evolution.population)?;
            self.write_ron(ARCHIVE, &evolution.archive)?;
        }
        Ok(RunOutcome::Finished)
    }

    fn save(&self, evolution: &Evolution, history: &[MetricsRow], shape: &RunShape) -> Result<()> {
        let checkpoint = Checkpoint {
            simulation_version: SIMULATION_VERSION,
            started: Some(Started {
                experiment: shape.experiment.clone(),
                reference_digest: shape.reference.map(archive_digest),
            }),
            evolution: evolution.clone(),
            history: history.to_vec(),
        };
        let found = checkpoint_problems(&checkpoint, shape);
        if !found.is_empty() {
            let listed: Vec<String> = found.iter().map(|(f, m)| format!("`{f}`: {m}")).collect();
            bail!(
                "a bug: the state after generation {} is not a valid checkpoint, so it was not written ({})",
                evolution.generation,
                listed.join("; ")
            );
        }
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
    // Destructured, so that a field added to experiments cannot be left out here.
    let Experiment {
        name,
        algorithm,
        resampling,
        seed,
        settings,
        scene,
    } = a;
    let parts: Vec<&str> = [
        (name != &b.name, "name"),
        (algorithm != &b.algorithm, "algorithm"),
        (resampling != &b.resampling, "resampling"),
        (seed != &b.seed, "seed"),
        (settings != &b.settings, "settings"),
        (scene != &b.scene, "scene"),
    ]
    .into_iter()
    .filter_map(|(differs, part)| differs.then_some(part))
    .collect();
    (!parts.is_empty()).then(|| parts.join(", "))
}

/// Reads and checks an archive file that may belong to no run (an export, a replay of an
/// archive given by path): its grid, cells and elites.
pub fn load_archive(path: &Path) -> Result<Archive, FileError> {
    let (archive, text): (Archive, String) = read_ron(path)?;
    let found = archive_problems(&archive, "", None);
    located(path, &text, found, archive)
}

/// The generation a run's final population is of: the last, unless a budget of
/// evaluations ended the run before it; then the one whose trial seeds its first
/// individual has (the last when none has, for the check to name).
fn final_generation(shape: &RunShape, population: &[Individual]) -> u32 {
    let e = shape.experiment;
    let last = e.settings.generations;
    let first_seed = population.first().and_then(|i| i.seeds.first());
    match (e.settings.evaluations, first_seed) {
        (Some(_), Some(&seed)) => (1..=last)
            .find(|&g| trial_seed(e.seed, g as u64, 0, 0) == seed)
            .unwrap_or(last),
        _ => last,
    }
}

/// Reads and checks a reference archive: an archive of single controllers.
pub fn load_reference(path: &Path) -> Result<Archive, FileError> {
    let (archive, text): (Archive, String) = read_ron(path)?;
    let found = reference_problems(&archive);
    located(path, &text, found, archive)
}

/// Reads and checks a run's final archive against the run.
fn load_run_archive(path: &Path, shape: &RunShape) -> Result<Archive, FileError> {
    let (archive, text): (Archive, String) = read_ron(path)?;
    let index = SeedIndex::new(shape.experiment, shape.experiment.settings.generations);
    let found = archive_problems(&archive, "", Some((shape, &index)));
    located(path, &text, found, archive)
}

/// Reads and checks a checkpoint against its run.
fn read_checkpoint(path: &Path, shape: &RunShape) -> Result<Checkpoint, FileError> {
    let (checkpoint, text): (Checkpoint, String) = read_ron(path)?;
    let found = checkpoint_problems(&checkpoint, shape);
    located(path, &text, found, checkpoint)
}

/// Reads and checks the experiment a run directory stores, its scene included.
pub fn load_run_experiment(path: &Path) -> Result<Experiment, FileError> {
    let (experiment, text): (Experiment, String) = read_ron(path)?;
    let found = experiment_problems(&experiment);
    located(path, &text, found, experiment)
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
    let merged = merged.context("no run directories given")?;
    if let Some((field, message)) = reference_problems(&merged).first() {
        bail!(
            "a bug: the merged reference archive is not valid, so it was not written: `{field}`: {message}"
        );
    }
    Ok(merged)
}
