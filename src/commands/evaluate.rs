//! `sheepdog evaluate`: the fitness and descriptors of one swarm on a scene.

use crate::animation::Recording;
use crate::commands::animation::AnimationArgs;
use crate::evo::{evaluate, evaluate_on, trial_seed};
use crate::experiment::baseline_file::load_baseline;
use crate::experiment::genome_file::load_genome;
use crate::experiment::perturbation_file::find_perturbation;
use crate::experiment::scene_file::load_named_scene;
use crate::sim::baseline::Baseline;
use crate::sim::network::{Weights, random_weights};
use crate::sim::perturbation::PerturbedScene;
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::streams;
use crate::sim::{Simulator, Team};
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(group = clap::ArgGroup::new("swarm").required(true).args(["genome", "random", "controller"]))]
pub struct Args {
    /// Scene file (RON), or easy, medium, difficult (required).
    #[arg(long)]
    scene: PathBuf,
    /// Genome file: a RON list of 110 weights in [-1, 1] (or 110 × dogs, one controller
    /// per dog). One of --genome, --random and --controller is required.
    #[arg(long)]
    genome: Option<PathBuf>,
    /// Use random weights, uniform in [-1, 1], drawn from the seed.
    #[arg(long)]
    random: bool,
    /// Use a hand-designed baseline instead of a network (docs/MODEL.md §16): `herder`
    /// (a rule on the nine network inputs) or `strombom` (collect and drive, an oracle);
    /// the alternative to --genome and --random, one of which is required.
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(Baseline::NAMES))]
    controller: Option<String>,
    /// Baselines file (RON) with the baselines' parameters [default: the shipped
    /// scenes/baselines.ron].
    #[arg(long, requires = "controller")]
    baselines: Option<PathBuf>,
    /// Trials to average over [default: the scene's `trials`].
    #[arg(long)]
    trials: Option<u32>,
    /// Master seed: the trials' seeds (and random weights) derive from it.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Evaluate under this perturbation, by name (docs/MODEL.md §14) [default: none].
    #[arg(long)]
    perturbation: Option<String>,
    /// Perturbation file (RON) to find `--perturbation` in [default: the shipped
    /// scenes/perturbations.ron].
    #[arg(long, requires = "perturbation")]
    perturbations: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// With --animation: the trial to draw, by its number among the trials.
    #[arg(long, value_name = "K", default_value_t = 0, requires = "animation")]
    animate_trial: u32,
    #[command(flatten)]
    animation: AnimationArgs,
}

pub fn run(args: Args) -> Result<()> {
    let scene = load_named_scene(&args.scene.to_string_lossy())?;
    let dogs = scene.dogs.count as usize;
    let baseline = match &args.controller {
        Some(name) => Some(load_baseline(args.baselines.as_deref(), name)?),
        None => None,
    };
    let controllers: Vec<Weights> = match (&args.genome, &baseline) {
        (Some(path), _) => load_genome(path, dogs)?,
        (None, Some(_)) => Vec::new(),
        (None, None) => {
            let mut rng = Rng::new(derive_seed(args.seed, &[streams::GENOME]));
            vec![random_weights(&mut rng)]
        }
    };
    let team = match (&baseline, controllers.as_slice()) {
        (Some(b), _) => Team::Baseline(b),
        (None, [one]) => Team::Homogeneous(one),
        (None, many) => Team::Heterogeneous(many),
    };
    let trials = args.trials.unwrap_or(scene.trials);
    anyhow::ensure!(trials > 0, "--trials must be at least 1");
    args.animation.check()?;
    anyhow::ensure!(
        args.animate_trial < trials,
        "--animate-trial {} is not one of the {trials} trials (0 to {})",
        args.animate_trial,
        trials - 1
    );
    let seeds: Vec<u64> = (0..trials as u64)
        .map(|k| trial_seed(args.seed, 0, 0, k))
        .collect();
    let perturbation = match &args.perturbation {
        Some(name) => Some(find_perturbation(
            args.perturbations.as_deref(),
            name,
            &scene,
        )?),
        None => None,
    };
    let perturbed = PerturbedScene::of(&scene, perturbation.as_ref());
    let (e, sheep, label) = match &perturbation {
        None => (
            evaluate(&Simulator::new(&scene), team, &seeds),
            scene.sheep.count,
            String::new(),
        ),
        Some(p) => {
            let about = format!(", perturbed: {} ({})", p.name, p.about);
            (
                evaluate_on(&seeds, |s| perturbed.run_trial(team, s)),
                perturbed.total_sheep(),
                about,
            )
        }
    };
    let source = match (&args.genome, &baseline) {
        (Some(p), _) => format!("genome {}", p.display()),
        (None, Some(b)) => format!("baseline {}", b.name()),
        (None, None) => format!("random genome from seed {}", args.seed),
    };
    if args.animation.animation.is_some() {
        let k = args.animate_trial as usize;
        let of_dog = match team {
            Team::Heterogeneous(_) => (0..dogs).collect(),
            _ => vec![0; dogs],
        };
        let title = format!(
            "{source}, scene {}: trial {k}, seed {}",
            scene.name, seeds[k]
        );
        let recording = Recording::record(&perturbed, team, seeds[k], of_dog, title);
        anyhow::ensure!(
            recording.outcome == e.trials[k],
            "the animated trial (captured {}) is not the evaluator's (captured {}): a bug, please report it",
            recording.outcome.captured,
            e.trials[k].captured
        );
        args.animation.write(recording, args.json)?;
    }
    let captured: Vec<u32> = e.trials.iter().map(|t| t.captured).collect();
    if args.json {
        let out = serde_json::json!({
            "scene": scene.name,
            "seed": args.seed,
            "fitness": e.fitness,
            "captured": captured,
            "sheep": sheep,
            "perturbation": args.perturbation,
            "controller": args.controller,
            "trial_seeds": seeds,
            "descriptors": e.descriptors,
            "animation": args.animation.animation,
        });
        outln!("{out}");
    } else {
        outln!(
            "scene {} ({} dogs, {} sheep), {source}{label}",
            scene.name,
            dogs,
            sheep
        );
        outln!(
            "fitness {:.4}  (mean captured fraction over {trials} trials)",
            e.fitness
        );
        for (k, t) in e.trials.iter().enumerate() {
            outln!(
                "  trial {k}: captured {}/{}  seed {}",
                t.captured,
                sheep,
                t.seed
            );
        }
        let d = e.descriptors;
        outln!(
            "descriptors  D dog-dog {:.4}  S dog-sheep {:.4}  P dog-pen {:.4}",
            d.dog_dog,
            d.dog_sheep,
            d.dog_pen
        );
    }
    Ok(())
}
