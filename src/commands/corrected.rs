//! `sheepdog corrected`: every finished run's final elites re-evaluated on fresh trials
//! and re-inserted into an empty grid, the corrected metrics (docs/MODEL.md §18).

use crate::analysis::measure::corrected::{self, CorrectedMetrics, DEFAULT_TRIALS, Outcome};
use crate::analysis::runs::{find_runs, version_warning};
use crate::experiment::run::metrics::{METRICS, read_metrics};
use anyhow::{Result, bail};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// A study directory (as `sheepdog batch` writes it), an experiment's directory of
    /// `run-<k>/`, or one run directory (as `sheepdog evolve` writes it).
    dir: PathBuf,
    /// Fresh trials each final elite (or population member) is re-evaluated on.
    #[arg(long, default_value_t = DEFAULT_TRIALS)]
    trials: u32,
    /// Measure again a run measured with other trials, replacing its corrected.ron.
    #[arg(long)]
    force: bool,
    /// Print only the summary.
    #[arg(long)]
    quiet: bool,
}

pub fn run(args: Args) -> Result<()> {
    if args.trials == 0 {
        bail!("--trials 0: the corrected metrics need at least 1 trial per elite");
    }
    let found = find_runs(&args.dir)?;
    if found.finished.is_empty() {
        bail!(
            "no finished run under {}: corrected metrics are of a run's final archive or population",
            args.dir.display()
        );
    }
    for (dir, why) in &found.unfinished {
        eprintln!("{}: left out, {why}", dir.display());
    }
    let control = super::signals::stop_on_signal()?;
    measure_runs(
        &found.finished,
        args.trials,
        args.force,
        &|| super::signals::stopped(&control),
        args.quiet,
    )
}

/// Measures the corrected metrics of each of `runs` (finished run directories) that lacks
/// them, saying what each gave beside its raw final metrics; an error once `stop` has
/// stopped it before the next run, saying that the same command resumes it.
pub fn measure_runs(
    runs: &[PathBuf],
    trials: u32,
    force: bool,
    stop: &dyn Fn() -> bool,
    quiet: bool,
) -> Result<()> {
    let start = Instant::now();
    let mut measured = 0;
    for (k, dir) in runs.iter().enumerate() {
        if stop() {
            bail!(
                "corrected metrics stopped by a signal before run {} of {} ({}): {measured} measured now, each in its run's corrected.ron; the same command again measures the rest",
                k + 1,
                runs.len(),
                dir.display()
            );
        }
        let outcome = corrected::measure(dir, trials, force)?;
        let (m, what) = match &outcome {
            Outcome::Kept(m) => (m, "kept"),
            Outcome::Measured(m) => {
                measured += 1;
                if let Some(warning) = version_warning(dir)? {
                    eprintln!("warning: {warning}");
                }
                (m, "measured")
            }
        };
        if !quiet {
            eprintln!(
                "corrected metrics {}/{}, {}: {what}, {}",
                k + 1,
                runs.len(),
                dir.display(),
                beside_raw(dir, m)?
            );
        }
    }
    eprintln!(
        "corrected metrics: {measured} of {} runs measured on {trials} trials each, the rest kept ({:.0} s)",
        runs.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn beside_raw(dir: &Path, m: &CorrectedMetrics) -> Result<String> {
    let rows = read_metrics(&dir.join(METRICS))?;
    let Some(raw) = rows.last() else {
        bail!("{} has no metrics", dir.join(METRICS).display());
    };
    Ok(format!(
        "archive size {} (raw {}), max fitness {:.3} (raw {:.3}), QD score {:.2} (raw {:.2}) over {} candidates",
        m.archive_size,
        raw.archive_size,
        m.max_fitness,
        raw.max_fitness,
        m.qd_score,
        raw.qd_score,
        m.candidates
    ))
}
