//! `sheepdog batch`: the whole study, run after run, resumable.

use super::progress::RunBar;
use anyhow::Result;
use sheepdog::analysis::robustness::measure::Measure;
use sheepdog::analysis::robustness::recovery::SearchSettings;
use sheepdog::evo::Evolution;
use sheepdog::experiment::baseline_file::load_baselines;
use sheepdog::experiment::batch::{BatchObserver, BatchOptions, PlannedRun, plan, run_batch};
use sheepdog::experiment::run_dir::MetricsRow;
use sheepdog::experiment::{RunStatus, load_study};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Study file (RON), e.g. scenes/study.ron.
    #[arg(long)]
    study: PathBuf,
    /// Where the runs go: OUT/<experiment>/run-<k>/.
    #[arg(long)]
    out: PathBuf,
    /// Runs per experiment [default: the study's].
    #[arg(long)]
    runs: Option<u32>,
    #[arg(long)]
    generations: Option<u32>,
    #[arg(long)]
    population: Option<u32>,
    /// Only these experiments, by name (comma-separated).
    #[arg(long, value_delimiter = ',')]
    only: Option<Vec<String>>,
    /// Skip the robustness phase the study file asks for.
    #[arg(long)]
    no_robustness: bool,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
}

struct Progress {
    quiet: bool,
    bar: Option<RunBar>,
    start: Instant,
}

impl BatchObserver for Progress {
    fn run_started(&mut self, index: usize, total: usize, run: &PlannedRun, status: &RunStatus) {
        let state = match status {
            RunStatus::Finished => "finished, skipped".to_string(),
            RunStatus::InProgress { generation, .. } => {
                format!("resuming after generation {generation}")
            }
            RunStatus::Empty => "starting".to_string(),
        };
        if !self.quiet {
            eprintln!(
                "[{}/{total}] {} run {}: {state}",
                index + 1,
                run.experiment.name,
                run.run
            );
        }
        let label = format!("{} run {}", run.experiment.name, run.run);
        self.bar = Some(RunBar::new(
            self.quiet,
            run.experiment.settings.generations,
            &label,
        ));
    }

    fn generation(&mut self, row: &MetricsRow, _: &Evolution, _: &PlannedRun) {
        if let Some(bar) = &mut self.bar {
            bar.update(row);
        }
    }

    fn run_ended(&mut self, index: usize, total: usize, _: &PlannedRun, _skipped: bool) {
        if let Some(bar) = self.bar.take() {
            bar.finish();
        }
        if !self.quiet && index + 1 == total {
            eprintln!(
                "batch done: {total} runs, {:.0} s",
                self.start.elapsed().as_secs_f64()
            );
        }
    }
}

pub fn run(args: Args) -> Result<()> {
    let study = load_study(&args.study)?;
    let options = BatchOptions {
        runs: args.runs,
        generations: args.generations,
        population: args.population,
        only: args.only,
    };
    let planned = plan(&study, &args.out, &options)?;
    let mut progress = Progress {
        quiet: args.quiet,
        bar: None,
        start: Instant::now(),
    };
    run_batch(&planned, &mut progress)?;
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
