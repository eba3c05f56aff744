//! `sheepdog batch`: the whole study, run after run, resumable.

use super::progress::{RunBar, StudyBar};
use crate::analysis::measure::corrected::{self, Outcome};
use crate::analysis::measure::robustness::measure::Measure;
use crate::analysis::measure::robustness::table::CSV;
use crate::analysis::measure::robustness::{RunRows, measure_one};
use crate::analysis::runs::version_warning;
use crate::evo::Evolution;
use crate::experiment::baseline_file::load_baselines;
use crate::experiment::run::metrics::MetricsRow;
use crate::experiment::run::running::RunControl;
use crate::experiment::study::batch::{
    BatchObserver, BatchOutcome, PlannedRun, checked_status, effective_study, plan, run_batch,
};
use crate::experiment::study::plan::write_plan;
use crate::experiment::{RunStatus, load_study};
use crate::sim::Scene;
use anyhow::{Result, bail};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Study file (RON), e.g. scenes/study.ron or scenes/study-quick.ron (required).
    #[arg(long)]
    study: PathBuf,
    /// Where the runs go: OUT/<experiment>/run-<k>/ (required).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    overrides: super::study_overrides::StudyOverrides,
    /// Only run K (0-based) of each experiment, as a cluster's array task does [default:
    /// every run].
    #[arg(long, value_name = "K")]
    run: Option<u32>,
    /// Skip the robustness phase the study file asks for: each finished run's champion
    /// under the perturbations, then all runs' rows merged into OUT/robustness.csv.
    #[arg(long)]
    no_robustness: bool,
    /// Skip the corrected metrics of each finished run (its final elites re-evaluated on
    /// the study's `corrected_trials` fresh trials).
    #[arg(long)]
    no_corrected: bool,
    /// Evolve nothing: only measure the selected runs, which must be finished (a cluster's
    /// measurement task). With --run, nothing is merged.
    #[arg(long)]
    measure_only: bool,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
}

struct Progress<'a> {
    quiet: bool,
    study: StudyBar,
    bar: Option<RunBar>,
    measuring: Measuring<'a>,
}

/// What is measured of each run as soon as it is finished.
struct Measuring<'a> {
    corrected_trials: Option<u32>,
    robustness: Option<(Option<&'a Path>, Measure)>,
    control: &'a RunControl,
}

impl Measuring<'_> {
    /// The run's corrected metrics and its robustness rows, in its own files; what is
    /// measured already is kept, and a stop signal leaves the rest for the next batch.
    fn measure(&self, run: &PlannedRun, say: &dyn Fn(&str)) -> Result<()> {
        let label = format!("{} run {}", run.experiment.name, run.run);
        // Said once, with what was measured of a run of another simulation version.
        let warned = std::cell::Cell::new(false);
        let warn = || -> Result<()> {
            if !warned.replace(true)
                && let Some(warning) = version_warning(&run.dir)?
            {
                say(&format!("warning: {warning}"));
            }
            Ok(())
        };
        if let Some(trials) = self.corrected_trials {
            if super::signals::stopped(self.control) {
                return Ok(());
            }
            if let Outcome::Measured(m) = corrected::measure(&run.dir, trials, false)? {
                warn()?;
                say(&format!(
                    "{label}: corrected metrics on {trials} trials: archive size {}, max fitness {:.3}, QD score {:.2}",
                    m.archive_size, m.max_fitness, m.qd_score
                ));
            }
        }
        if let Some((perturbations, how)) = &self.robustness {
            if super::signals::stopped(self.control) {
                return Ok(());
            }
            if let RunRows::Measured(rows) = measure_one(&run.dir, *perturbations, how)? {
                warn()?;
                let worst = rows
                    .iter()
                    .map(|r| r.fault_impact())
                    .fold(f64::NEG_INFINITY, f64::max);
                say(&format!(
                    "{label}: robustness: nominal {:.3}, largest fault impact {worst:.3} over {} perturbations",
                    rows.first().map_or(0.0, |r| r.nominal),
                    rows.len()
                ));
            }
        }
        Ok(())
    }
}

impl BatchObserver for Progress<'_> {
    fn run_started(&mut self, index: usize, total: usize, run: &PlannedRun, status: &RunStatus) {
        let generations = run.experiment.settings.expected_generations();
        let (state, already) = match status {
            RunStatus::Finished => ("finished, skipped".to_string(), generations),
            RunStatus::InProgress { generation, .. } => (
                format!("resuming after generation {generation}"),
                *generation,
            ),
            RunStatus::Empty => ("starting".to_string(), 0),
        };
        self.study.println(&format!(
            "[{}/{total}] {} run {}: {state}",
            index + 1,
            run.experiment.name,
            run.run
        ));
        self.study.run_started(already as u64);
        let label = format!("{} run {}", run.experiment.name, run.run);
        self.bar = Some(RunBar::new(
            self.quiet,
            generations,
            &label,
            Some(self.study.multi()),
        ));
    }

    fn generation(&mut self, row: &MetricsRow, _: &Evolution, run: &PlannedRun) {
        if let Some(bar) = &mut self.bar {
            bar.update(row);
        }
        let label = format!("{} run {}", run.experiment.name, run.run);
        self.study.generation(
            &label,
            row.metrics.generation,
            run.experiment.settings.expected_generations(),
        );
    }

    fn run_ended(&mut self, _: usize, _: usize, _: &PlannedRun, _skipped: bool) {
        if let Some(bar) = self.bar.take() {
            bar.finish();
        }
        self.study.run_ended();
    }

    fn run_finished(&mut self, run: &PlannedRun) -> Result<()> {
        let (quiet, study) = (self.quiet, &self.study);
        self.measuring.measure(run, &|line| {
            if !quiet {
                study.println(line);
            }
        })
    }
}

pub fn run(args: Args) -> Result<()> {
    let start = Instant::now();
    let study = load_study(&args.study)?;
    let options = args.overrides.options(args.run);
    let planned = plan(&study, &args.out, &options)?;
    write_plan(&effective_study(&study, &options)?, &args.out)?;
    let control = super::signals::stop_on_signal()?;
    let phase = study.robustness.as_ref().filter(|_| !args.no_robustness);
    let how = match phase {
        Some(phase) => {
            let scenes: Vec<&Scene> = study.experiments.iter().map(|e| &e.scene).collect();
            Some(Measure::of_phase(phase, &scenes, load_baselines(None)?)?)
        }
        None => None,
    };
    let measuring = Measuring {
        corrected_trials: (study.corrected_trials > 0 && !args.no_corrected)
            .then_some(study.corrected_trials),
        robustness: phase
            .zip(how.clone())
            .map(|(p, how)| (p.perturbations.as_deref(), how)),
        control: &control,
    };
    if args.measure_only {
        measure_only(&planned, &measuring, args.quiet)?;
    } else {
        let generations: u64 = planned
            .iter()
            .map(|r| r.experiment.settings.expected_generations() as u64)
            .sum();
        let mut progress = Progress {
            quiet: args.quiet,
            study: StudyBar::new(args.quiet, planned.len(), generations),
            bar: None,
            measuring,
        };
        let outcome = run_batch(&planned, &mut progress, Some(control.clone()))?;
        progress.study.finish();
        match outcome {
            BatchOutcome::Finished => {}
            BatchOutcome::Stopped { run, generation } => bail!(
                "stopped by a signal after generation {generation} of {}: its checkpoint is written; the same command again resumes it",
                run.display()
            ),
            BatchOutcome::StoppedAfter { run } => bail!(
                "stopped by a signal once {} was finished: what it measured is written; the same command again measures the rest and goes on",
                run.display()
            ),
        }
        if !args.quiet {
            eprintln!(
                "batch done: {} runs, {:.0} s",
                planned.len(),
                start.elapsed().as_secs_f64()
            );
        }
    }
    // A cluster's task (--run) measures its own runs; merging them is the report's job.
    if let (Some(phase), Some(how), None) = (phase, &how, args.run) {
        if !args.quiet {
            eprintln!(
                "robustness: {} test trials, a budget of {} evaluations, seed {}: every finished run's rows into {}",
                phase.trials,
                phase.budget,
                phase.seed,
                args.out.join(CSV).display()
            );
        }
        super::robustness::measure_dir(
            &args.out,
            &args.out,
            phase.perturbations.as_deref(),
            how,
            false,
            &|| super::signals::stopped(&control),
            args.quiet,
        )?;
    }
    Ok(())
}

/// `--measure-only`: the planned runs, each finished, measured one after another.
fn measure_only(planned: &[PlannedRun], measuring: &Measuring, quiet: bool) -> Result<()> {
    for p in planned {
        if checked_status(p)? != RunStatus::Finished {
            bail!(
                "--measure-only: {} is not finished: evolve it first (the same command without --measure-only)",
                p.dir.display()
            );
        }
    }
    for (k, p) in planned.iter().enumerate() {
        if super::signals::stopped(measuring.control) {
            bail!(
                "stopped by a signal before measuring {} ({} of {} runs measured): the same command again measures the rest",
                p.dir.display(),
                k,
                planned.len()
            );
        }
        measuring.measure(p, &|line| {
            if !quiet {
                eprintln!("{line}");
            }
        })?;
    }
    if super::signals::stopped(measuring.control) {
        bail!(
            "stopped by a signal while measuring {}: what it measured is written; the same command again measures the rest",
            planned
                .last()
                .map_or(String::new(), |p| p.dir.display().to_string())
        );
    }
    Ok(())
}
