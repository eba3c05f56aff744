//! `sheepdog` with no subcommand: the workbench, evolving at once.

use crate::evo::Algorithm;
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Scene to evolve on: a scene file, or easy, medium, difficult.
    #[arg(long, default_value = "easy")]
    scene: String,
    /// Algorithm to evolve with: a registered search.
    #[arg(long, default_value = "mhom", value_parser = super::algorithm_arg::parser())]
    algorithm: Algorithm,
    /// Individuals per generation [default: 100, the study's].
    #[arg(long)]
    population: Option<u32>,
    /// Generations to evolve for [default: 200, the study's].
    #[arg(long)]
    generations: Option<u32>,
    /// Master seed of the run: every random draw derives from it.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Reference archive, for ashet and amhet (written by `sheepdog reference`)
    /// [default: none; required by those two].
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Show a run directory (finished or running) instead of starting a run [default:
    /// start one].
    #[arg(long)]
    open: Option<PathBuf>,
    /// Save a PNG of the whole window (and FILE.json: what it shows) after
    /// --exit-after-frames frames, then exit [default: no screenshot].
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Exit after this many frames [default: run until the window is closed; 120 with
    /// --screenshot].
    #[arg(long)]
    exit_after_frames: Option<u32>,
    /// Open in compare mode: beside the arena, a hand-designed baseline (`herder` or
    /// `strombom`) on the same trial [default: no second arena].
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(crate::sim::baseline::Baseline::NAMES))]
    compare: Option<String>,
    /// With --open, on a run `sheepdog robustness` has measured: open on its case under
    /// this perturbation, the champion beside the recovered choice on the test trials
    /// [default: follow the run's best].
    #[arg(
        long,
        requires = "open",
        conflicts_with = "compare",
        value_name = "PERTURBATION"
    )]
    case: Option<String>,
}

#[cfg(feature = "gui")]
pub fn run(args: Args) -> Result<()> {
    use crate::app::{Start, WorkbenchOptions};
    use crate::experiment::Experiment;
    use crate::experiment::experiment_file::default_settings;
    use crate::experiment::run::reference::load_reference;
    use crate::experiment::scene_file::load_named_scene;

    let start = match args.open {
        Some(dir) => Start::Open(dir),
        None => {
            let scene = load_named_scene(&args.scene)?;
            let mut settings = default_settings();
            if let Some(p) = args.population {
                settings.population = p;
            }
            if let Some(g) = args.generations {
                settings.generations = g;
            }
            if let Some((field, message)) = settings.problems().first() {
                anyhow::bail!("--{}: {message}", field.replace('_', "-"));
            }
            let reference = match (&args.reference, args.algorithm.reference_source()) {
                (Some(path), Some(_)) => match load_reference(path) {
                    Ok(r) => Some(r),
                    // Said in the window, where another archive can be given.
                    Err(e) => {
                        return open_idle(
                            args,
                            scene,
                            settings,
                            format!("{e}\nGive another reference archive and press Start."),
                        );
                    }
                },
                (None, Some(_)) => anyhow::bail!(
                    "{} allocates archived controllers: give --reference ARCHIVE",
                    args.algorithm
                ),
                (Some(_), None) => anyhow::bail!("--reference is only for ashet and amhet"),
                (None, None) => None,
            };
            let experiment = Experiment::named(
                args.algorithm,
                Default::default(),
                args.seed,
                settings,
                scene,
            );
            Start::Evolve {
                experiment: Box::new(experiment),
                reference,
            }
        }
    };
    crate::app::run(WorkbenchOptions {
        start,
        compare: args.compare,
        case: args.case,
        screenshot: args.screenshot,
        exit_after_frames: args.exit_after_frames,
    })
}

/// The workbench on these settings, not running, showing `message`.
#[cfg(feature = "gui")]
fn open_idle(
    args: Args,
    scene: crate::sim::Scene,
    settings: crate::evo::Settings,
    message: String,
) -> Result<()> {
    use crate::app::{Start, WorkbenchOptions};
    let experiment = crate::experiment::Experiment::named(
        args.algorithm,
        Default::default(),
        args.seed,
        settings,
        scene,
    );
    crate::app::run(WorkbenchOptions {
        start: Start::Idle {
            experiment: Box::new(experiment),
            message,
            reference: args.reference.clone(),
        },
        compare: args.compare.clone(),
        case: None,
        screenshot: args.screenshot,
        exit_after_frames: args.exit_after_frames,
    })
}

#[cfg(not(feature = "gui"))]
pub fn run(_: Args) -> Result<()> {
    anyhow::bail!(
        "this sheepdog was built without the `gui` feature: no workbench (the subcommands all work)"
    )
}
