//! `sheepdog replay`: an archived elite's trials again, exactly as they were evaluated.

use crate::commands::animation::AnimationArgs;
use crate::evo::genome::team;
use crate::experiment::perturbation_file::find_perturbation;
use crate::experiment::replay::{Pick, ReplaySource};
use crate::sim::perturbation::PerturbedScene;
use anyhow::{Result, bail};
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(group = clap::ArgGroup::new("which").required(true).args(["cell", "best"]))]
pub struct Args {
    /// An archive file (archive.ron of a run, or a reference archive) (required).
    #[arg(long)]
    archive: PathBuf,
    /// The elite of this cell: bin indices D,S,P, e.g. 3,4,1 (under QED the levels of its
    /// environment first). It or --best is required.
    #[arg(long)]
    cell: Option<Pick>,
    /// The fittest elite.
    #[arg(long)]
    best: bool,
    /// Replay one trial from this seed [default: the elite's recorded trial seeds].
    #[arg(long)]
    seed: Option<u64>,
    /// The scene, where the archive has no experiment.ron beside it [default: the
    /// experiment.ron beside the archive].
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Print the result instead of opening the workbench.
    #[arg(long, conflicts_with = "animation")]
    headless: bool,
    /// Print one JSON object.
    #[arg(long, conflicts_with = "animation")]
    json: bool,
    #[command(flatten)]
    animation: AnimationArgs,
    /// Animate the trial under this perturbation, by name (docs/MODEL.md §14) [default:
    /// none].
    #[arg(long, requires = "animation")]
    perturbation: Option<String>,
    /// Perturbation file (RON) to find `--perturbation` in [default: the shipped
    /// scenes/perturbations.ron].
    #[arg(long, requires = "perturbation")]
    perturbations: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let source = ReplaySource::open(&args.archive, args.scene.as_deref())?;
    let other_version = source.version_warning();
    if let Some(warning) = &other_version {
        eprintln!("warning: {warning}");
    }
    let elite = source.pick(args.cell.unwrap_or(Pick::Best))?;
    if args.animation.animation.is_some() {
        return animate(&args, &source, elite);
    }
    if !args.headless {
        return workbench(&source, elite, args.seed);
    }
    let seeds = match args.seed {
        Some(s) => vec![s],
        None => elite.seeds.clone(),
    };
    let (e, driver) = replay_trials(&source, elite, &seeds);
    let recorded = args.seed.is_none();
    let (fitness, descriptors) = source.as_recorded(&e);
    let matches = fitness == elite.fitness && descriptors == elite.descriptors;
    if args.json {
        let out = serde_json::json!({
            "cell": elite.cell,
            "fitness": e.fitness,
            "captured": e.trials.iter().map(|t| t.captured).collect::<Vec<_>>(),
            "descriptors": e.descriptors,
            "seeds": seeds,
            "environments": seeds.iter().map(|&s| source.environment_of(elite, s).map(|p| p.name)).collect::<Vec<_>>(),
            "recorded_fitness": elite.fitness,
            "recorded_descriptors": elite.descriptors,
            "matches_record": recorded.then_some(matches),
            "recorded_simulation_version": source.simulation_version,
            "simulation_version": crate::sim::SIMULATION_VERSION,
            "driver": driver,
        });
        outln!("{out}");
        return Ok(());
    }
    outln!(
        "elite in cell {},{},{} of {} (scene {})",
        elite.cell[0],
        elite.cell[1],
        elite.cell[2],
        args.archive.display(),
        source.scene.name
    );
    outln!("replayed by the {driver}");
    for t in &e.trials {
        match source.environment_of(elite, t.seed) {
            None => outln!(
                "  trial seed {}: captured {}/{}",
                t.seed,
                t.captured,
                source.scene.sheep.count
            ),
            Some(p) => outln!(
                "  trial seed {}: captured {}/{} in training environment {}",
                t.seed,
                t.captured,
                p.total_sheep(&source.scene),
                p.name
            ),
        }
    }
    let d = e.descriptors;
    outln!(
        "fitness {:.4}  descriptors D {:.4}  S {:.4}  P {:.4}",
        e.fitness,
        d.dog_dog,
        d.dog_sheep,
        d.dog_pen
    );
    if recorded {
        if matches {
            outln!(
                "matches the archive's record (fitness {:.4}, same descriptors)",
                elite.fitness
            );
        } else if other_version.is_some() {
            outln!(
                "differs from the archive's record (fitness {} recorded, {} replayed), as the warning above says it would: the record is of another simulation version",
                elite.fitness,
                fitness
            );
        } else {
            bail!(
                "does not match the archive's record: fitness {} recorded, {} replayed. The elite was evaluated on another scene, or by another simulation, than {} and this build give",
                elite.fitness,
                fitness,
                source.scene_path.display()
            );
        }
    }
    Ok(())
}

/// The elite's trial from `--seed` (or its first recorded seed) as an animation, checked
/// against the evaluator's score of the same trial.
fn animate(args: &Args, source: &ReplaySource, elite: &crate::evo::Elite) -> Result<()> {
    args.animation.check()?;
    let perturbation = match &args.perturbation {
        Some(name) => Some(find_perturbation(
            args.perturbations.as_deref(),
            name,
            &source.scene,
        )?),
        None => None,
    };
    let Some(seed) = args.seed.or(elite.seeds.first().copied()) else {
        bail!("the elite records no trial seeds: give --seed");
    };
    let recording = source.record(elite, seed, perturbation.as_ref());
    let scored = match &perturbation {
        None => source.replay(elite, &[seed]).trials[0].clone(),
        Some(p) => {
            PerturbedScene::new(&source.scene, p).run_trial(team(&source.controllers(elite)), seed)
        }
    };
    if scored != recording.outcome {
        bail!(
            "the animated trial (captured {}) is not the evaluator's (captured {}): a bug, please report it",
            recording.outcome.captured,
            scored.captured
        );
    }
    args.animation.write(recording, false)
}

#[cfg(feature = "gui")]
fn workbench(source: &ReplaySource, elite: &crate::evo::Elite, seed: Option<u64>) -> Result<()> {
    use crate::app::{Start, WorkbenchOptions};
    let mut elite = elite.clone();
    if let Some(s) = seed {
        elite.seeds = vec![s];
    }
    let start = Start::Replay {
        source: Box::new(source.clone()),
        elite: Box::new(elite),
    };
    crate::app::run(WorkbenchOptions {
        start,
        compare: None,
        case: None,
        screenshot: None,
        exit_after_frames: None,
    })
}

#[cfg(not(feature = "gui"))]
fn workbench(_: &ReplaySource, _: &crate::evo::Elite, _: Option<u64>) -> Result<()> {
    bail!("this sheepdog was built without the `gui` feature: use --headless")
}

/// With the workbench built in, trials run through its headless ECS app: what the arena
/// would show, checked against the record the evaluator wrote.
#[cfg(feature = "gui")]
fn replay_trials(
    source: &ReplaySource,
    elite: &crate::evo::Elite,
    seeds: &[u64],
) -> (crate::evo::Evaluation, &'static str) {
    (
        source.replay_with(elite, seeds, crate::app::headless::run_trial),
        "headless Bevy ECS app",
    )
}

#[cfg(not(feature = "gui"))]
fn replay_trials(
    source: &ReplaySource,
    elite: &crate::evo::Elite,
    seeds: &[u64],
) -> (crate::evo::Evaluation, &'static str) {
    (source.replay(elite, seeds), "evaluator")
}
