//! `sheepdog batch`: the whole study, run after run, resumable.

use super::progress::{RunBar, StudyBar};
use anyhow::{Result, bail};
use sheepdog::analysis::robustness::measure::Measure;
use sheepdog::analysis::robustness::recovery::SearchSettings;
use sheepdog::evo::Evolution;
use sheepdog::experiment::baseline_file::load_baselines;
use sheepdog::experiment::run::metrics::MetricsRow;
use sheepdog::experiment::study::batch::{
    BatchObserver, BatchOutcome, PlannedRun, effective_study, plan, run_batch,
};
use sheepdog::experiment::study::plan::write_plan;
use sheepdog::experiment::{RunDir, RunStatus, load_study};
use std::path::PathBuf;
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
    /// Skip the robustness phase the study file asks for.
    #[arg(long)]
    no_robustness: bool,
    /// Skip the corrected metrics of each finished run (its final elites re-evaluated on
    /// the study's `corrected_trials` fresh trials).
    #[arg(long)]
    no_corrected: bool,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
}

struct Progress {
    quiet: bool,
    study: StudyBar,
    bar: Option<RunBar>,
    start: Instant,
}

impl BatchObserver for Progress {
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

    fn run_ended(&mut self, index: usize, total: usize, _: &PlannedRun, _skipped: bool) {
        if let Some(bar) = self.bar.take() {
            bar.finish();
        }
        self.study.run_ended();
        if index + 1 == total {
            self.study.finish();
            if !self.quiet {
                eprintln!(
                    "batch done: {total} runs, {:.0} s",
                    self.start.elapsed().as_secs_f64()
                );
            }
        }
    }
}

pub fn run(args: Args) -> Result<()> {
    let study = load_study(&args.study)?;
    let options = args.overrides.options(args.run);
    let planned = plan(&study, &args.out, &options)?;
    write_plan(&effective_study(&study, &options)?, &args.out)?;
    let generations: u64 = planned
        .iter()
        .map(|r| r.experiment.settings.expected_generations() as u64)
        .sum();
    let mut progress = Progress {
        quiet: args.quiet,
        study: StudyBar::new(args.quiet, planned.len(), generations),
        bar: None,
        start: Instant::now(),
    };
    let control = super::signals::stop_on_signal()?;
    if let BatchOutcome::Stopped { run, generation } =
        run_batch(&planned, &mut progress, Some(control))?
    {
        bail!(
            "stopped by a signal after generation {generation} of {}: its checkpoint is written; the same command again resumes it",
            run.display()
        );
    }
    if study.corrected_trials > 0 && !args.no_corrected {
        let finished: Vec<PathBuf> = planned
            .iter()
            .filter(|r| matches!(RunDir::new(&r.dir).status(), Ok(RunStatus::Finished)))
            .map(|r| r.dir.clone())
            .collect();
        if !args.quiet {
            eprintln!(
                "corrected metrics: each finished run's final elites on {} fresh trials",
                study.corrected_trials
            );
        }
        super::corrected::measure_runs(&finished, study.corrected_trials, false, args.quiet)?;
    }
    if let Some(phase) = study.robustness.as_ref().filter(|_| !args.no_robustness) {
        if !args.quiet {
            eprintln!(
                "robustness: {} test trials, a budget of {} evaluations, seed {}",
                phase.trials, phase.budget, phase.seed
            );
        }
        let how = Measure {
            seed: phase.seed,
            trials: phase.trials,
            search: SearchSettings::with_budget(phase.budget),
            baselines: load_baselines(None)?,
        };
        super::robustness::measure_dir(
            &args.out,
            &args.out,
            phase.perturbations.as_deref(),
            &how,
            false,
            args.quiet,
        )?;
    }
    Ok(())
}
