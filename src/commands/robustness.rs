//! `sheepdog robustness`: every finished run's champion under the perturbations, and what
//! a search of its run recovers (docs/MODEL.md §14–15).

use crate::analysis::measure::robustness::champion::{
    ChampionRule, ChampionSettings, DEFAULT_CANDIDATES, DEFAULT_TRIALS, champion_settings,
};
use crate::analysis::measure::robustness::measure::{DEFAULT_ORACLE_TRIALS, Measure};
use crate::analysis::measure::robustness::recovery::{SearchKind, SearchSettings};
use crate::analysis::measure::robustness::table::{BaselineRow, Row};
use crate::analysis::measure::robustness::{Observer, measure};
use crate::analysis::runs::{MeasuredRun, find_runs, version_warning};
use crate::experiment::RunDir;
use crate::experiment::baseline_file::load_baselines;
use crate::sim::Scene;
use anyhow::{Result, bail};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// A study directory (as `sheepdog batch` writes it), an experiment's directory of
    /// `run-<k>/`, or one run directory (as `sheepdog evolve` writes it).
    dir: PathBuf,
    /// Perturbation file (RON) [default: the shipped scenes/perturbations.ron].
    #[arg(long)]
    perturbations: Option<PathBuf>,
    /// Baselines file (RON): the hand-designed baselines measured beside the runs, as
    /// yardsticks [default: the shipped scenes/baselines.ron].
    #[arg(long)]
    baselines: Option<PathBuf>,
    /// Fresh test trials behind each fitness: nominal, perturbed and recovered.
    #[arg(long, default_value_t = 100)]
    trials: u32,
    /// Evaluations the recovery search may spend under each perturbation (each of the
    /// run's trials per evaluation); 0 keeps the champion.
    #[arg(long, default_value_t = 20)]
    budget: u32,
    /// The search behind each row's `recovered`: racing (successive halving over the
    /// candidates of highest prior, on trials common to them), ite (Intelligent Trial and
    /// Error in the archive's own space) or descriptor-ite (ITE over the descriptors from
    /// the recorded fitness, the search of earlier measurements). Racing's and ite's
    /// choices are measured beside it in every row.
    #[arg(long, default_value_t = SearchKind::default())]
    search: SearchKind,
    /// Also measure the oracle: every candidate on --oracle-trials selection trials under
    /// each perturbation, the best scored on the test trials (what the archive holds).
    #[arg(long)]
    oracle: bool,
    /// The oracle's selection trials per candidate and perturbation.
    #[arg(long, default_value_t = DEFAULT_ORACLE_TRIALS, requires = "oracle")]
    oracle_trials: u32,
    /// Master seed of every test trial and search.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// How each run's champion is chosen: auto (the grid rule for runs trained in a grid
    /// of environments, their highest recorded fitness for runs evolved in one scene),
    /// recorded, or grid (for every run: of the --champion-candidates fittest, the best
    /// mean over every environment of the run's grid, or of --champion-grid for a run
    /// evolved in one scene, --champion-trials trials each; docs/MODEL.md §15).
    #[arg(long, default_value_t = ChampionRule::Auto)]
    champion: ChampionRule,
    /// The grid rule's candidates: the run's fittest by recorded fitness.
    #[arg(long, default_value_t = DEFAULT_CANDIDATES)]
    champion_candidates: u32,
    /// The grid rule's trials in each environment, per candidate.
    #[arg(long, default_value_t = DEFAULT_TRIALS)]
    champion_trials: u32,
    /// Environment file that the grid rule chooses the champions of runs evolved in one
    /// scene on (with --champion grid) [default: none].
    #[arg(long, value_name = "FILE")]
    champion_grid: Option<PathBuf>,
    /// Where robustness.csv and robustness.ron go [default: DIR, where `report` finds them].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Measure again, replacing a measurement made with other settings.
    #[arg(long)]
    force: bool,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
}

struct Progress {
    bar: ProgressBar,
    quiet: bool,
    start: Instant,
}

impl Observer for Progress {
    fn run_started(&mut self, index: usize, total: usize, run: &MeasuredRun, done: bool) {
        if index == 0 {
            self.bar.set_length(total as u64);
        }
        let what = format!("{} run {}", run.experiment.name, run.run);
        if done {
            self.bar.inc(1);
            if !self.quiet {
                self.bar
                    .println(format!("{what}: measured already, skipped"));
            }
        } else {
            if let Ok(Some(warning)) = version_warning(&run.dir) {
                self.bar.println(format!("warning: {warning}"));
            }
            self.bar.set_message(what);
        }
    }

    fn baselines_measured(&mut self, rows: &[BaselineRow]) {
        if self.quiet {
            return;
        }
        let mut seen: Vec<(&str, &str, f64)> = Vec::new();
        for r in rows {
            if !seen
                .iter()
                .any(|s| s.0 == r.baseline && s.1 == r.difficulty)
            {
                seen.push((&r.baseline, &r.difficulty, r.nominal));
            }
        }
        for (b, d, nominal) in seen {
            self.bar
                .println(format!("baseline {b} on {d}: nominal {nominal:.3}"));
        }
    }

    fn run_ended(&mut self, _: usize, _: usize, rows: &[Row]) {
        self.bar.inc(1);
        if let Some(r) = rows.first() {
            let impact: Vec<f64> = rows.iter().map(|r| r.fault_impact()).collect();
            let worst = impact.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            if !self.quiet {
                self.bar.println(format!(
                    "{} run {}: nominal {:.3} (archive {:.3}), largest fault impact {worst:.3}",
                    r.experiment, r.run, r.nominal, r.archive_fitness
                ));
            }
        }
    }
}

pub fn run(args: Args) -> Result<()> {
    let out = args.out.clone().unwrap_or_else(|| args.dir.clone());
    let scenes = match &args.champion_grid {
        Some(_) => run_scenes(&args.dir)?,
        None => Vec::new(),
    };
    let how = Measure {
        seed: args.seed,
        trials: args.trials,
        search: SearchSettings {
            kind: args.search,
            budget: args.budget,
        },
        oracle: args.oracle.then_some(args.oracle_trials),
        baselines: load_baselines(args.baselines.as_deref())?,
        champion: ChampionSettings {
            candidates: args.champion_candidates,
            trials: args.champion_trials,
            ..champion_settings(
                args.champion,
                args.champion_grid.as_deref(),
                &scenes.iter().collect::<Vec<_>>(),
            )?
        },
    };
    let control = super::signals::stop_on_signal()?;
    measure_dir(
        &args.dir,
        &out,
        args.perturbations.as_deref(),
        &how,
        args.force,
        &|| super::signals::stopped(&control),
        args.quiet,
    )
}

/// The distinct scenes of the finished runs under `dir`, for checking a grid file against.
fn run_scenes(dir: &Path) -> Result<Vec<Scene>> {
    let mut scenes: Vec<Scene> = Vec::new();
    for d in find_runs(dir)?.finished {
        let scene = RunDir::new(&d).experiment()?.scene;
        if !scenes.contains(&scene) {
            scenes.push(scene);
        }
    }
    Ok(scenes)
}

/// Measures `dir` into `out` with a progress bar (also the last phase of `batch`); an
/// error once `stop` has stopped it, saying that the same command resumes it.
pub fn measure_dir(
    dir: &Path,
    out: &Path,
    perturbations: Option<&Path>,
    how: &Measure,
    force: bool,
    stop: &dyn Fn() -> bool,
    quiet: bool,
) -> Result<()> {
    anyhow::ensure!(how.trials > 0, "--trials must be at least 1");
    anyhow::ensure!(how.oracle != Some(0), "--oracle-trials must be at least 1");
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(0)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "robustness [{bar:28}] run {pos}/{len} {elapsed_precise} (eta {eta})  {msg}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let mut progress = Progress {
        bar,
        quiet,
        start: Instant::now(),
    };
    let summary = measure(dir, out, perturbations, how, force, stop, &mut progress)?;
    progress.bar.finish_and_clear();
    for (d, why) in &summary.unfinished {
        eprintln!("left out {}: {why}", d.display());
    }
    if summary.stopped {
        bail!(
            "robustness measurement stopped by a signal with {} of {} runs measured ({} now){}: every measured run's rows are written, and {} holds them; the same command again measures the rest",
            summary.runs - summary.left,
            summary.runs,
            summary.measured,
            if summary.left == 0 {
                ", the baselines not yet"
            } else {
                ""
            },
            summary.csv.display()
        );
    }
    outln!(
        "{} ({} runs, {} measured now, {:.0} s)",
        summary.csv.display(),
        summary.runs,
        summary.measured,
        progress.start.elapsed().as_secs_f64()
    );
    Ok(())
}
