//! `sheepdog evolve`: one run, headless, checkpointed after every generation.

use super::progress::RunBar;
use crate::evo::genome::GenomeKind;
use crate::evo::{Algorithm, Objective, Resampling};
use crate::experiment::environment_file::load_environments;
use crate::experiment::experiment_file::default_settings;
use crate::experiment::overrides::Overrides;
use crate::experiment::run::dir::RunDir;
use crate::experiment::run::reference::load_reference;
use crate::experiment::scene_file::load_named_scene;
use crate::experiment::{Experiment, RunOptions, RunOutcome, load_experiment};
use crate::sim::environment::Training;
use anyhow::{Result, bail};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Experiment file (RON): algorithm, scene, settings and seed. It, or --scene with
    /// --algorithm, is required to start a run [default: the one --out holds, to resume].
    #[arg(long, conflicts_with_all = ["scene", "algorithm"])]
    experiment: Option<PathBuf>,
    /// Scene file (or easy, medium, difficult), with --algorithm, for the study's default
    /// settings (scenes/evolution.ron) [default: none].
    #[arg(long, requires = "algorithm")]
    scene: Option<PathBuf>,
    /// Algorithm, with --scene: a registered search [default: none].
    #[arg(long, requires = "scene", value_parser = super::algorithm_arg::parser())]
    algorithm: Option<Algorithm>,
    /// Individuals per generation [default: the experiment's, or 100].
    #[arg(long)]
    population: Option<u32>,
    /// Generations to evolve for [default: the experiment's, or 200].
    #[arg(long)]
    generations: Option<u32>,
    /// A budget of evaluations: the run also ends with the first generation that reaches
    /// it [default: the experiment's, or none].
    #[arg(long)]
    evaluations: Option<u64>,
    /// MAP-Elites re-sampling of elites: never (the thesis), archive (every elite each
    /// generation) or adaptive (an elite an offspring challenges) [default: the
    /// experiment's, or never].
    #[arg(long)]
    resampling: Option<Resampling>,
    /// Master seed [default: the experiment's, or 1].
    #[arg(long)]
    seed: Option<u64>,
    /// Randomised training: every trial in an environment drawn from this environment
    /// file's grid (scenes/environments.ron is the shipped one), trial t of every
    /// evaluation of a generation in the same one (docs/MODEL.md §19) [default: the
    /// experiment's, or every trial in the scene as it is].
    #[arg(long, value_name = "FILE")]
    training: Option<PathBuf>,
    /// With --training: every trial draws its environment from its own seed, not the
    /// generation's common ones (randomised training as it was first made).
    #[arg(long, requires = "training")]
    per_trial: bool,
    /// With --training or --qed: trials per evaluation, the generations (and any
    /// --evaluations) scaled to spend the same trials [default: the settings' trials].
    #[arg(long, value_name = "N")]
    training_trials: Option<u32>,
    /// An evaluation's fitness: mean (of its trials' scores), or worst-Q, the mean of the
    /// worst share Q of them (worst-0.34 with 3 trials: the worst one) [default: the
    /// experiment's, or mean].
    #[arg(long, value_name = "OBJECTIVE")]
    objective: Option<Objective>,
    /// QED, with mhom or mhet: every evaluation in one environment drawn from this
    /// environment file's grid, and the archive's cells the environments (at most three
    /// dimensions; docs/MODEL.md §19) [default: the experiment's, or none].
    #[arg(long, value_name = "FILE", conflicts_with = "training")]
    qed: Option<PathBuf>,
    /// Reference archive for ashet/amhet (made by `sheepdog reference`) [default: none;
    /// required by those two, and kept in the run for --resume].
    #[arg(long)]
    reference: Option<PathBuf>,
    /// The run's directory (required): experiment.ron, checkpoint.ron, metrics.csv, and
    /// when finished archive.ron and population.ron.
    #[arg(long)]
    out: PathBuf,
    /// Continue the run in --out from its last checkpoint.
    #[arg(long)]
    resume: bool,
    /// Replace a run that --out already holds.
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Stop after this many generations, leaving a run that --resume continues.
    #[arg(long, hide = true)]
    stop_after: Option<u32>,
}

pub fn run(args: Args) -> Result<()> {
    let experiment = experiment(&args)?;
    let dir = RunDir::new(&args.out);
    let reference = match &args.reference {
        Some(path) => Some(load_reference(path)?),
        None => None,
    };
    if let Some(e) = &experiment {
        let allocation = e.algorithm.genome_kind() == GenomeKind::Allocation;
        let resuming = args.resume
            && dir
                .file(crate::experiment::run::checkpoint::CHECKPOINT)
                .exists();
        if allocation && reference.is_none() && !resuming {
            bail!(
                "{} allocates archived controllers: give --reference ARCHIVE (see `sheepdog reference`)",
                e.algorithm
            );
        }
        if !allocation && reference.is_some() {
            bail!(
                "--reference is only for ashet and amhet; {} evolves its own controllers",
                e.algorithm
            );
        }
    }
    let generations = match &experiment {
        Some(e) => e.settings.expected_generations(),
        // A damaged experiment.ron is reported by the run, with how to recover.
        None => dir
            .experiment()
            .map_or(1, |e| e.settings.expected_generations()),
    };
    let label = args.out.display().to_string();
    let mut bar = RunBar::new(args.quiet, generations, &label, None);
    let control = super::signals::stop_on_signal()?;
    let options = RunOptions {
        resume: args.resume,
        force: args.force,
        stop_after: args.stop_after,
        control: Some(control.clone()),
    };
    let mut last = None;
    let outcome = dir.run(
        experiment.as_ref(),
        reference.as_ref(),
        &options,
        |row, _| {
            bar.update(row);
            last = Some(row.clone());
        },
    );
    bar.finish();
    let outcome = outcome?;
    if let RunOutcome::Stopped { generation } = outcome
        && super::signals::stopped(&control)
    {
        bail!(
            "stopped by a signal after generation {generation}: its checkpoint is written; resume with `sheepdog evolve --resume --out {label}`"
        );
    }
    let summary = match &last {
        Some(r) => format!(
            "generation {}: max fitness {:.3}, archive {} cells, QD score {:.2}, {:.1} s",
            r.metrics.generation,
            r.metrics.max_fitness,
            r.metrics.archive_size,
            r.metrics.qd_score,
            r.elapsed_s
        ),
        None => "nothing left to do".to_string(),
    };
    if !args.quiet {
        match outcome {
            RunOutcome::Finished => eprintln!("finished {label}: {summary}"),
            RunOutcome::Stopped { generation } => {
                eprintln!("stopped {label} after generation {generation}: {summary}")
            }
        }
    }
    Ok(())
}

/// The experiment the arguments describe, or None to take the one stored in --out.
fn experiment(args: &Args) -> Result<Option<Experiment>> {
    let mut overrides = Overrides {
        population: args.population,
        generations: args.generations,
        evaluations: args.evaluations,
        resampling: args.resampling,
        seed: args.seed,
        training: None,
        training_trials: args.training_trials,
        objective: args.objective,
    };
    let e = match (&args.experiment, &args.scene, args.algorithm) {
        (Some(path), _, _) => load_experiment(path)?,
        (None, Some(scene), Some(algorithm)) => {
            let scene = load_named_scene(&scene.to_string_lossy())?;
            let resampling = args.resampling.unwrap_or(Resampling::Never);
            Experiment::named(algorithm, resampling, 1, default_settings(), scene)
        }
        _ if args.resume => {
            if !overrides.is_empty() || args.training.is_some() || args.qed.is_some() {
                bail!(
                    "--population, --generations, --evaluations, --resampling, --seed, --training, --qed, --training-trials and --objective change an experiment: give it with --experiment or --scene and --algorithm"
                );
            }
            return Ok(None);
        }
        _ => bail!("give --experiment FILE, or --scene FILE and --algorithm NAME"),
    };
    if let Some(path) = &args.training {
        let grid = load_environments(Some(path), &[&e.scene])?;
        overrides.training = Some(match args.per_trial {
            true => Training::RandomisedPerTrial(grid),
            false => Training::RandomisedCommon(grid),
        });
    }
    if let Some(path) = &args.qed {
        let grid = load_environments(Some(path), &[&e.scene])?;
        overrides.training = Some(Training::Qed(grid));
    }
    // An experiment file keeps its name; one built from --scene was named with its
    // re-sampling, and its training.
    let trained = args.experiment.is_none() && overrides.training.is_some();
    let e = match overrides.apply(e) {
        Ok(e) if trained => Ok(e.named_by_training()),
        other => other,
    };
    match e {
        Ok(e) => Ok(Some(e)),
        Err((field, message)) => bail!("--{}: {message}", field.replace('_', "-")),
    }
}
