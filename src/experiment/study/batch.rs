//! A study as a batch: every experiment's runs in `OUT/<experiment>/run-<k>/`, the
//! allocation experiments of a scene after the runs their reference archive is merged from.
//! A batch started again skips finished runs and resumes unfinished ones.

use crate::evo::Evolution;
use crate::evo::genome::GenomeKind;
use crate::experiment::experiment_file::Experiment;
use crate::experiment::run::archive::write_archive_if_changed;
use crate::experiment::run::dir::{RunDir, RunStatus};
use crate::experiment::run::merge::merge_runs;
use crate::experiment::run::metrics::MetricsRow;
use crate::experiment::run::reference::REFERENCE;
use crate::experiment::run::running::{RunControl, RunOptions, RunOutcome};
use crate::experiment::study_file::{Study, StudyExperiment};
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Clone, Debug, Default)]
pub struct BatchOptions {
    pub runs: Option<u32>,
    pub generations: Option<u32>,
    pub population: Option<u32>,
    /// Only these experiments (by name).
    pub only: Option<Vec<String>>,
    /// Only run k of each experiment (a cluster's array task runs one).
    pub run: Option<u32>,
}

/// One run of the batch, in the order they are done.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedRun {
    pub experiment: Experiment,
    pub dir: PathBuf,
    pub run: u32,
    /// For allocation runs: the finished runs whose archives make the reference.
    pub reference_runs: Vec<PathBuf>,
}

/// The study with the options' overrides (runs, generations, population) applied.
pub fn effective_study(study: &Study, options: &BatchOptions) -> Result<Study> {
    let mut study = study.clone();
    if let Some(r) = options.runs {
        study.runs = r;
    }
    if let Some(g) = options.generations {
        study.settings.generations = g;
    }
    if let Some(p) = options.population {
        study.settings.population = p;
    }
    if let Some(problem) = study.settings.problems().first() {
        bail!("settings.{}: {}", problem.0, problem.1);
    }
    if study.runs == 0 {
        bail!("--runs must be at least 1");
    }
    if let Some(k) = options.run
        && k >= study.runs
    {
        bail!(
            "--run {k}: the study has runs 0 to {} of each experiment",
            study.runs - 1
        );
    }
    Ok(study)
}

/// Applies the overrides and orders the runs: per phase (evolved controllers, then
/// allocations), in the study's order of experiments, run 0 first.
pub fn plan(study: &Study, out: &Path, options: &BatchOptions) -> Result<Vec<PlannedRun>> {
    let study = effective_study(study, options)?;
    let selected: Vec<&StudyExperiment> = match &options.only {
        None => study.experiments.iter().collect(),
        Some(names) => {
            for n in names {
                if !study.experiments.iter().any(|e| &e.name == n) {
                    let known: Vec<&str> =
                        study.experiments.iter().map(|e| e.name.as_str()).collect();
                    bail!(
                        "--only: the study has no experiment `{n}` (it has {})",
                        known.join(", ")
                    );
                }
            }
            study
                .experiments
                .iter()
                .filter(|e| names.contains(&e.name))
                .collect()
        }
    };
    let runs_of = |e: &StudyExperiment| -> Vec<PathBuf> {
        (0..study.runs)
            .map(|k| out.join(&e.name).join(format!("run-{k}")))
            .collect()
    };
    let mut planned = Vec::new();
    for allocation_phase in [false, true] {
        for e in selected
            .iter()
            .filter(|e| (e.algorithm.genome_kind() == GenomeKind::Allocation) == allocation_phase)
        {
            let reference_runs = match e.algorithm.reference_source() {
                None => Vec::new(),
                Some(source) => {
                    let s = study
                        .experiments
                        .iter()
                        // The thesis' source: plain MAP-Elites in one scene, not a re-sampling
                        // variant nor one trained for robustness.
                        .find(|o| {
                            o.algorithm == source
                                && o.resampling.is_never()
                                && o.training.is_fixed()
                                && o.scene == e.scene
                        })
                        .with_context(|| format!("{} allocates {source} controllers, but the study has no {source} experiment on its scene", e.name))?;
                    runs_of(s)
                }
            };
            for (k, dir) in runs_of(e).into_iter().enumerate() {
                if options.run.is_some_and(|only| only != k as u32) {
                    continue;
                }
                planned.push(PlannedRun {
                    experiment: study.run_experiment(e, k as u32),
                    dir,
                    run: k as u32,
                    reference_runs: reference_runs.clone(),
                });
            }
        }
    }
    Ok(planned)
}

/// What the batch tells whoever watches it.
pub trait BatchObserver {
    fn run_started(&mut self, index: usize, total: usize, run: &PlannedRun, status: &RunStatus);
    fn generation(&mut self, row: &MetricsRow, evolution: &Evolution, run: &PlannedRun);
    fn run_ended(&mut self, index: usize, total: usize, run: &PlannedRun, skipped: bool);
    /// Once the run is finished (now, or by an earlier batch), before the next starts: where
    /// the command measures it, so that a finished run is measured as soon as it is.
    fn run_finished(&mut self, _run: &PlannedRun) -> Result<()> {
        Ok(())
    }
}

/// What the planned run's directory holds: an error when it is damaged or holds a run of
/// another experiment.
pub fn checked_status(p: &PlannedRun) -> Result<RunStatus> {
    let dir = RunDir::new(&p.dir);
    let status = dir.status().map_err(|e| {
        anyhow::anyhow!(
            "{} holds a damaged run, and nothing in it was changed.\n{e}\nTo recover, put back an intact copy of the file named above, or delete {} to run it again from the start",
            p.dir.display(),
            p.dir.display()
        )
    })?;
    if status != RunStatus::Empty && dir.experiment()? != p.experiment {
        bail!(
            "{} holds a run of a different experiment than this batch asks for (other settings, seed or scene): use another --out, or remove it",
            p.dir.display()
        );
    }
    Ok(status)
}

/// How a batch ended.
#[derive(Clone, Debug, PartialEq)]
pub enum BatchOutcome {
    Finished,
    /// Stopped through the control (a signal) after a generation's checkpoint.
    Stopped {
        run: PathBuf,
        generation: u32,
    },
    /// Stopped through the control once this run was finished, and what of its measuring
    /// the signal left undone stays for the next batch.
    StoppedAfter {
        run: PathBuf,
    },
}

/// Runs the plan; finished runs of the same experiment are skipped, others resumed. The
/// control, when given, can stop it between two generations.
pub fn run_batch(
    plan: &[PlannedRun],
    observer: &mut dyn BatchObserver,
    control: Option<Arc<RunControl>>,
) -> Result<BatchOutcome> {
    let total = plan.len();
    let mut references: Vec<(Vec<PathBuf>, crate::evo::Archive)> = Vec::new();
    for (index, p) in plan.iter().enumerate() {
        let dir = RunDir::new(&p.dir);
        let status = checked_status(p)?;
        observer.run_started(index, total, p, &status);
        if status == RunStatus::Finished {
            observer.run_ended(index, total, p, true);
            observer.run_finished(p)?;
            if stopped(&control) {
                return Ok(BatchOutcome::StoppedAfter { run: p.dir.clone() });
            }
            continue;
        }
        let reference = if p.reference_runs.is_empty() {
            None
        } else {
            // Merged once per set of source runs, shared by all runs allocating from it.
            if !references.iter().any(|(runs, _)| runs == &p.reference_runs) {
                let merged = merge_runs(&p.reference_runs).with_context(|| {
                    format!(
                        "{} needs the finished runs its reference archive is merged from",
                        p.experiment.name
                    )
                })?;
                let experiment_dir = p.dir.parent().unwrap_or(Path::new("."));
                std::fs::create_dir_all(experiment_dir)
                    .with_context(|| format!("cannot create {}", experiment_dir.display()))?;
                // The same for every run allocating from it: written only if it changed, so
                // that the tasks of a cluster study never write the same file.
                write_archive_if_changed(&experiment_dir.join(REFERENCE), &merged)?;
                references.push((p.reference_runs.clone(), merged));
            }
            references
                .iter()
                .find(|(runs, _)| runs == &p.reference_runs)
                .map(|(_, a)| a)
        };
        let options = RunOptions {
            resume: true,
            control: control.clone(),
            ..Default::default()
        };
        let outcome = dir.run(Some(&p.experiment), reference, &options, |row, evo| {
            observer.generation(row, evo, p)
        })?;
        if let RunOutcome::Stopped { generation } = outcome {
            return Ok(BatchOutcome::Stopped {
                run: p.dir.clone(),
                generation,
            });
        }
        observer.run_ended(index, total, p, false);
        observer.run_finished(p)?;
        if stopped(&control) {
            return Ok(BatchOutcome::StoppedAfter { run: p.dir.clone() });
        }
    }
    Ok(BatchOutcome::Finished)
}

fn stopped(control: &Option<Arc<RunControl>>) -> bool {
    control
        .as_ref()
        .is_some_and(|c| c.stopped.load(std::sync::atomic::Ordering::Relaxed))
}
