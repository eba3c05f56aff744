//! Evaluation of swarms (docs/MODEL.md §7–8): the mean of a swarm's trial scores, each
//! trial run from a seed derived from the master seed, all trials of all swarms in parallel.
//!
//! Each trial is a pure function of its seed and results are gathered in a fixed order, so
//! the numbers are bit-identical whatever the number of threads.

use crate::sim::environment::{EnvironmentGrid, Training, TrialScenes};
use crate::sim::rng::derive_seed;
use crate::sim::streams;
use crate::sim::{Descriptors, Simulator, Team, TrialOutcome};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The seed of trial `trial` of individual `individual` in generation `generation`.
pub fn trial_seed(master: u64, generation: u64, individual: u64, trial: u64) -> u64 {
    derive_seed(master, &[streams::TRIALS, generation, individual, trial])
}

/// Under randomised training with common environments in `grid` (docs/MODEL.md §19): the
/// seed of trial `trial` of individual `individual` in generation `generation`, the first
/// of the plain trial seed (j = 0) and derive_seed(master, ["commontr", generation,
/// individual, trial, j]) for j = 1, 2, … that draws the generation's common environment
/// of that trial. Its start is its own, its environment every individual's of the
/// generation; in a grid of one environment it is the plain trial seed.
pub fn common_trial_seed(
    master: u64,
    grid: &EnvironmentGrid,
    generation: u64,
    individual: u64,
    trial: u64,
) -> u64 {
    let environment = grid.common_environment(master, generation, trial);
    grid.seed_drawing(&environment, |j| match j {
        0 => trial_seed(master, generation, individual, trial),
        _ => derive_seed(
            master,
            &[streams::COMMON_TRIALS, generation, individual, trial, j],
        ),
    })
}

/// The seed of trial `trial` of individual `individual` in generation `generation` of a run
/// trained as `training`: `common_trial_seed` under common environments, else `trial_seed`.
pub fn generation_trial_seed(
    master: u64,
    training: &Training,
    generation: u64,
    individual: u64,
    trial: u64,
) -> u64 {
    match training.common_grid() {
        Some(grid) => common_trial_seed(master, grid, generation, individual, trial),
        None => trial_seed(master, generation, individual, trial),
    }
}

/// What one evaluation of a swarm gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Mean trial score, in [0, 1].
    pub fitness: f64,
    /// Mean over trials, clipped to [0, 1].
    pub descriptors: Descriptors,
    pub trials: Vec<TrialOutcome>,
}

impl Evaluation {
    /// Combines trials in their given order (so that sums round the same way every time).
    pub fn from_trials(trials: Vec<TrialOutcome>) -> Self {
        let n = trials.len().max(1) as f64;
        let fitness = trials.iter().map(|t| t.score).sum::<f64>() / n;
        let mean =
            |f: fn(&Descriptors) -> f64| trials.iter().map(|t| f(&t.descriptors)).sum::<f64>() / n;
        let descriptors = Descriptors {
            dog_dog: mean(|d| d.dog_dog),
            dog_sheep: mean(|d| d.dog_sheep),
            dog_pen: mean(|d| d.dog_pen),
        }
        .clipped();
        Evaluation {
            fitness,
            descriptors,
            trials,
        }
    }

    /// The trials' scores, in trial order.
    pub fn scores(&self) -> Vec<f64> {
        self.trials.iter().map(|t| t.score).collect()
    }

    pub fn seeds(&self) -> Vec<u64> {
        self.trials.iter().map(|t| t.seed).collect()
    }
}

/// Evaluates one swarm on the given trial seeds, the trials in parallel.
pub fn evaluate(sim: &Simulator, team: Team, seeds: &[u64]) -> Evaluation {
    evaluate_on(seeds, |s| sim.run_trial(team, s))
}

/// One swarm's evaluation on `seeds`, each trial run by `run_trial` (in the plain scene,
/// a perturbed one, or the environment a run's training drew), the trials in parallel and
/// combined in seed order by `Evaluation::from_trials`: how every command and measurement
/// averages a swarm's score over its seeds.
pub fn evaluate_on(seeds: &[u64], run_trial: impl Fn(u64) -> TrialOutcome + Sync) -> Evaluation {
    Evaluation::from_trials(seeds.par_iter().map(|&s| run_trial(s)).collect())
}

/// Evaluates many swarms, swarm `i` on the seeds `seeds(i)`, each trial in the scene its
/// training gives it (under QED, every trial of a swarm in the environment its first seed
/// draws), with every trial of every swarm one parallel task (a generation's
/// 300 trials keep all cores busy, where 3 would not).
pub fn evaluate_all(
    scenes: &TrialScenes,
    teams: &[Team],
    seeds: impl Fn(usize) -> Vec<u64> + Sync,
) -> Vec<Evaluation> {
    evaluate_all_in(scenes, teams, |i| {
        let s = seeds(i);
        let environment = scenes.training().evaluation_environment(&s);
        (s, environment)
    })
}

/// `evaluate_all` with swarm `i` on the seeds and in the evaluation environment (QED; empty
/// otherwise) `job(i)` gives.
pub fn evaluate_all_in(
    scenes: &TrialScenes,
    teams: &[Team],
    job: impl Fn(usize) -> (Vec<u64>, Vec<u32>) + Sync,
) -> Vec<Evaluation> {
    let jobs: Vec<(Vec<u64>, Vec<u32>)> = (0..teams.len()).map(job).collect();
    let trials: Vec<(usize, u64)> = jobs
        .iter()
        .enumerate()
        .flat_map(|(i, (seeds, _))| seeds.iter().map(move |&s| (i, s)))
        .collect();
    gathered(teams.len(), &trials, |i, s| {
        scenes.run_trial(teams[i], s, &jobs[i].1)
    })
}

/// `evaluate_all` with trials run by `run_trial` (a perturbed scene's, say).
pub fn evaluate_all_with(
    run_trial: impl Fn(Team, u64) -> TrialOutcome + Sync,
    teams: &[Team],
    seeds: impl Fn(usize) -> Vec<u64> + Sync,
) -> Vec<Evaluation> {
    let jobs: Vec<(usize, u64)> = (0..teams.len())
        .flat_map(|i| seeds(i).into_iter().map(move |s| (i, s)))
        .collect();
    gathered(teams.len(), &jobs, |i, s| run_trial(teams[i], s))
}

/// Runs every (swarm, seed) trial of `jobs` in parallel and gathers each swarm's in order.
fn gathered(
    swarms: usize,
    jobs: &[(usize, u64)],
    run: impl Fn(usize, u64) -> TrialOutcome + Sync,
) -> Vec<Evaluation> {
    let outcomes: Vec<(usize, TrialOutcome)> =
        jobs.par_iter().map(|&(i, s)| (i, run(i, s))).collect();
    let mut per_swarm: Vec<Vec<TrialOutcome>> = vec![Vec::new(); swarms];
    for (i, t) in outcomes {
        per_swarm[i].push(t);
    }
    per_swarm.into_iter().map(Evaluation::from_trials).collect()
}
