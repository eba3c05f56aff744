//! What the arena replays: the running evolution's current best swarm (a new trial seed
//! each time), an elite the user picked, on its recorded trial seeds, exactly as it was
//! evaluated, a hand-designed baseline, or a robustness case on its test trials.

use super::evolution::EvolutionView;
use super::simulation::{Dog, Sheep, Trial, spawn_trial};
use crate::evo::{Elite, Genome};
use crate::experiment::baseline_file::load_baselines;
use crate::experiment::perturbation_file::load_perturbations;
use crate::sim::baseline::Baseline;
use crate::sim::environment::Training;
use crate::sim::network::{GENES, Weights, random_weights};
use crate::sim::perturbation::Perturbation;
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::streams;
use crate::sim::{Scene, Simulator, Swarm};
use bevy::prelude::*;

#[derive(Clone, Debug)]
pub enum ShowMode {
    /// The fittest elite of the run, replayed on fresh seeds.
    FollowBest,
    /// This elite, on its recorded seeds in turn.
    Elite(Box<Elite>),
    /// A hand-designed baseline (by index in `Showing::baselines`), on fresh seeds.
    Baseline(usize),
    /// A robustness case: a run's candidate on the measurement's test trials in turn.
    Case(Box<Case>),
}

/// A swarm to replay on given seeds, and what to call it.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub swarm: Swarm,
    pub controller_of_dog: Vec<usize>,
    pub label: String,
    pub seeds: Vec<u64>,
}

#[derive(Resource)]
pub struct Showing {
    pub mode: ShowMode,
    /// Start the next trial now.
    pub restart: bool,
    /// Trials shown so far (numbers the fresh seeds).
    pub replays: u64,
    /// The scene shown before any run says otherwise.
    pub scene: Scene,
    /// How the trials of the archive shown were set, before any run says otherwise: an
    /// elite is replayed as evaluated, in the environment each of its seeds drew.
    pub training: Training,
    /// Frames a finished trial stays on screen before the next starts.
    pub hold: u32,
    /// The perturbations the arena can replay under (the shipped set).
    pub perturbations: Vec<Perturbation>,
    /// The one chosen, by index in `perturbations` (None: the scene as it is).
    pub perturbation: Option<usize>,
    /// Why the chosen perturbation cannot apply to the scene shown, if it cannot.
    pub perturbation_problem: Option<String>,
    /// The hand-designed baselines the arena can show instead (the shipped parameters).
    pub baselines: Vec<Baseline>,
    /// While following the best: the fitness of the elite shown (None: random dogs, shown
    /// before the first generation). A fitter elite takes its place at once.
    pub shown_best: Option<f64>,
}

impl Showing {
    pub fn new(scene: Scene, mode: ShowMode) -> Self {
        Showing {
            mode,
            restart: true,
            replays: 0,
            scene,
            training: Training::Fixed,
            hold: 0,
            perturbations: shipped_perturbations(),
            perturbation: None,
            perturbation_problem: None,
            baselines: load_baselines(None).expect("the shipped scenes/baselines.ron is valid"),
            shown_best: None,
        }
    }
}

/// The shipped perturbations (checked against a scene when one is chosen).
fn shipped_perturbations() -> Vec<Perturbation> {
    load_perturbations(None, &[]).expect("the shipped scenes/perturbations.ron is valid")
}

/// The swarm of a genome (one controller, one per dog, or allocated ones) and which
/// controller each dog runs.
pub fn swarm(
    genome: &Genome,
    dogs: usize,
    reference: &[Weights],
) -> Option<(Vec<Weights>, Vec<usize>)> {
    match genome {
        Genome::Weights(w) if w.len() == GENES => {
            Some((vec![w.as_chunks::<GENES>().0[0]], vec![0; dogs]))
        }
        Genome::Weights(w) if w.len() == GENES * dogs => {
            Some((w.as_chunks::<GENES>().0.to_vec(), (0..dogs).collect()))
        }
        Genome::Allocation(a)
            if a.len() == dogs && a.iter().all(|&k| (k as usize) < reference.len()) =>
        {
            Some((
                a.iter().map(|&k| reference[k as usize]).collect(),
                a.iter().map(|&k| k as usize).collect(),
            ))
        }
        _ => None,
    }
}

/// Controllers drawn at random, shown until the first generation arrives.
fn random_swarm(seed: u64) -> Weights {
    random_weights(&mut Rng::new(seed))
}

/// Dogs and sheep alike.
type AgentFilter = Or<(With<Dog>, With<Sheep>)>;

pub fn keep_showing(
    mut commands: Commands,
    mut showing: ResMut<Showing>,
    view: Res<EvolutionView>,
    trial: Option<Res<Trial>>,
    agents: Query<Entity, AgentFilter>,
) {
    let due = match &trial {
        None => true,
        Some(t) if t.finished() => {
            showing.hold += 1;
            showing.hold > 45
        }
        Some(_) => false,
    };
    // Following the best, a fitter swarm is shown as soon as it is known: the first
    // generation's best replaces the random dogs, and every improvement replaces the last.
    let better = matches!(showing.mode, ShowMode::FollowBest)
        && view
            .best()
            .is_some_and(|b| showing.shown_best.is_none_or(|shown| b.fitness > shown));
    if !(due || showing.restart || better) {
        return;
    }
    showing.restart = false;
    showing.hold = 0;
    let scene = view
        .experiment
        .as_ref()
        .map_or(&showing.scene, |e| &e.scene)
        .clone();
    let training = view
        .experiment
        .as_ref()
        .map_or(&showing.training, |e| &e.training)
        .clone();
    let dogs = scene.dogs.count as usize;
    let n = showing.replays;
    showing.replays += 1;
    let fresh = derive_seed(streams::SHOW, &[n]);
    let picked = match &showing.mode {
        ShowMode::Elite(e) => Some((e.as_ref().clone(), true)),
        ShowMode::FollowBest => view.best().map(|e| (e.clone(), false)),
        ShowMode::Baseline(_) | ShowMode::Case(_) => None,
    };
    showing.shown_best = match (&showing.mode, &picked) {
        (ShowMode::FollowBest, Some((e, _))) => Some(e.fitness),
        _ => None,
    };
    let generation = view.history.last().map(|r| r.metrics.generation);
    let case = match &showing.mode {
        ShowMode::Case(c) if !c.seeds.is_empty() => {
            let k = (n as usize) % c.seeds.len();
            let seed = c.seeds[k];
            let label = format!(
                "{}: test trial {} of {}, seed {seed}",
                c.label,
                k + 1,
                c.seeds.len()
            );
            Some(Trial::new(
                Simulator::new(&scene),
                &c.swarm,
                c.controller_of_dog.clone(),
                seed,
                label,
            ))
        }
        _ => None,
    };
    let baseline = match showing.mode {
        ShowMode::Baseline(k) => showing.baselines.get(k).map(|b| {
            let label = format!(
                "baseline {} (hand-designed, docs/MODEL.md §16): a new trial, seed {fresh}",
                b.name()
            );
            Trial::new(
                Simulator::new(&scene),
                &Swarm::Baseline(b.clone()),
                vec![0; dogs],
                fresh,
                label,
            )
        }),
        _ => None,
    };
    let next = match picked {
        Some((elite, recorded)) => {
            swarm(&elite.genome, dogs, &view.reference).map(|(controllers, of_dog)| {
                let (seed, what) = if recorded && !elite.seeds.is_empty() {
                    let k = (n as usize) % elite.seeds.len();
                    (
                        elite.seeds[k],
                        format!("trial {} of {} as evaluated", k + 1, elite.seeds.len()),
                    )
                } else {
                    (fresh, "a new trial".to_string())
                };
                let who = match generation {
                    _ if recorded => "elite of cell".to_string(),
                    Some(g) => format!("the best so far (generation {g}), cell"),
                    None => "the best elite, cell".to_string(),
                };
                let label = format!(
                    "{who} ({}, {}, {}), fitness {:.3}: {what}, seed {seed}",
                    elite.cell[0], elite.cell[1], elite.cell[2], elite.fitness
                );
                let swarm = Swarm::Networks(controllers);
                let trial = Trial::new(Simulator::new(&scene), &swarm, of_dog, seed, label);
                // As evaluated: under randomised training in the environment the seed drew,
                // under QED in the elite's own.
                match recorded
                    .then(|| training.environment_of(seed, &elite.environment))
                    .flatten()
                {
                    Some(p) => Trial {
                        label: format!("{} in training environment {}", trial.label, p.name),
                        ..trial.perturbed_by(&p)
                    },
                    None => trial,
                }
            })
        }
        None => None,
    };
    let trial = case.or(baseline).or(next).unwrap_or_else(|| {
        let w = random_swarm(fresh);
        Trial::new(
            Simulator::new(&scene),
            &Swarm::Networks(vec![w]),
            vec![0; dogs],
            fresh,
            "random controllers (no archive yet)".into(),
        )
    });
    // Under the chosen perturbation, where it applies to this scene.
    let chosen = showing
        .perturbation
        .and_then(|k| showing.perturbations.get(k))
        .cloned();
    showing.perturbation_problem = None;
    let trial = match chosen {
        Some(p) => {
            let problems = p.problems(&scene);
            if problems.is_empty() {
                let label = format!("{} — perturbed: {} ({})", trial.label, p.name, p.about);
                Trial {
                    label,
                    ..trial.perturbed_by(&p)
                }
            } else {
                let list: Vec<String> = problems
                    .iter()
                    .map(|q| format!("{}: {}", q.field, q.message))
                    .collect();
                showing.perturbation_problem = Some(format!(
                    "{} cannot apply to scene {}: {}",
                    p.name,
                    scene.name,
                    list.join("; ")
                ));
                trial
            }
        }
        None => trial,
    };
    spawn_trial(&mut commands, &trial, agents.iter());
    commands.insert_resource(trial);
}
