//! Running a run in its directory: open it (start it afresh, or resume it from its
//! checkpoint once that is told to be the same run, unharmed), then the generation loop,
//! every generation checkpointed; a finished run writes its final population and archive.
//! A run is a pure function of the files it writes first (`experiment.ron`, and
//! `reference.ron` for allocations), so a resumed run ends exactly as an uninterrupted one.

use super::archive::{ARCHIVE, write_archive};
use super::checkpoint::{CHECKPOINT, Checkpoint, Started, write_checkpoint};
use super::dir::{RunDir, RunStatus, Stored};
use super::experiment::{EXPERIMENT, difference, experiment_problems};
use super::metrics::{METRICS, MetricsRow, write_metrics};
use super::population::{POPULATION, write_population};
use super::reference::{REFERENCE, archive_digest, reference_controllers, reference_problems};
use super::shape::RunShape;
use crate::evo::{Archive, Evolution, Setup};
use crate::experiment::atomic::write_ron_atomic;
use crate::experiment::experiment_file::Experiment;
use crate::sim::SIMULATION_VERSION;
use crate::sim::environment::TrialScenes;
use anyhow::{Context, Result, anyhow, bail};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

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

impl RunDir {
    /// Runs (or resumes) `experiment` here. `observe` sees every generation as it ends.
    pub fn run(
        &self,
        experiment: Option<&Experiment>,
        reference: Option<&Archive>,
        options: &RunOptions,
        mut observe: impl FnMut(&MetricsRow, &Evolution),
    ) -> Result<RunOutcome> {
        let shown = self.path.display();
        let (experiment, reference, stored) = self.open(experiment, reference, options)?;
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
        let scenes = TrialScenes::new(&experiment.scene, &experiment.training);
        let setup = Setup {
            algorithm: experiment.algorithm,
            settings: &experiment.settings,
            seed: experiment.seed,
            resampling: experiment.resampling,
            objective: experiment.objective,
            scenes: &scenes,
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
                    write_metrics(&self.file(METRICS), &c.history)?;
                }
                let base = c.history.last().map_or(0.0, |r| r.elapsed_s);
                (c.evolution, c.history, base)
            }
            None => {
                self.write_start(&experiment, reference.as_ref())?;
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
            write_population(&self.file(POPULATION), &evolution.population)?;
            write_archive(&self.file(ARCHIVE), &evolution.archive)?;
        }
        Ok(RunOutcome::Finished)
    }

    /// The experiment and reference archive to run, and what the directory holds when the
    /// run is resumed. Refused: a directory holding a run that is neither to be resumed
    /// nor replaced, a damaged run, or a run of another simulation version or experiment;
    /// an experiment to start but none given, or an unusable reference archive.
    fn open(
        &self,
        experiment: Option<&Experiment>,
        reference: Option<&Archive>,
        options: &RunOptions,
    ) -> Result<(Experiment, Option<Archive>, Option<Stored>)> {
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
        Ok((experiment, reference, stored))
    }

    /// The run this directory holds, to go on with outside `run` (the Python package): its
    /// experiment, reference archive, state and history, every file checked and the
    /// simulation version matched as `run` checks them on resuming.
    pub fn resumed(&self) -> Result<(Experiment, Option<Archive>, Evolution, Vec<MetricsRow>)> {
        if !self.file(CHECKPOINT).exists() {
            bail!(
                "{} holds no run to resume: it has no {CHECKPOINT}",
                self.path.display()
            );
        }
        let options = RunOptions {
            resume: true,
            ..RunOptions::default()
        };
        let (experiment, reference, stored) = self.open(None, None, &options)?;
        let checkpoint = stored
            .with_context(|| format!("{} holds no checkpoint to resume", self.path.display()))?
            .checkpoint;
        Ok((
            experiment,
            reference,
            checkpoint.evolution,
            checkpoint.history,
        ))
    }

    /// Writes a run driven from outside `run` (the Python package) as `run` leaves it: its
    /// experiment (and reference archive), checkpoint and metrics, and once finished its
    /// final population and archive. Whatever run the directory held is replaced.
    pub fn write_run(
        &self,
        experiment: &Experiment,
        reference: Option<&Archive>,
        evolution: &Evolution,
        history: &[MetricsRow],
    ) -> Result<()> {
        self.write_start(experiment, reference)?;
        let shape = RunShape {
            experiment,
            reference,
        };
        self.save(evolution, history, &shape)?;
        let settings = &experiment.settings;
        if settings.finished_after(evolution.generation, evolution.evaluations) {
            write_population(&self.file(POPULATION), &evolution.population)?;
            write_archive(&self.file(ARCHIVE), &evolution.archive)?;
        }
        Ok(())
    }

    /// A run's first files, in place of whatever run the directory held: the experiment
    /// and, for allocations, the reference archive.
    fn write_start(&self, experiment: &Experiment, reference: Option<&Archive>) -> Result<()> {
        let shown = self.path.display();
        std::fs::create_dir_all(&self.path).with_context(|| format!("cannot create {shown}"))?;
        for stale in [CHECKPOINT, METRICS, ARCHIVE, POPULATION, REFERENCE] {
            let _ = std::fs::remove_file(self.file(stale));
        }
        write_ron_atomic(&self.file(EXPERIMENT), experiment)?;
        if let Some(r) = reference {
            write_archive(&self.file(REFERENCE), r)?;
        }
        Ok(())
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
        write_checkpoint(&self.file(CHECKPOINT), &checkpoint, shape)?;
        write_metrics(&self.file(METRICS), history)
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
