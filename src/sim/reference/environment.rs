//! §19, the plain way: the environment a trial's seed draws from a grid, as the changes of
//! its levels, and the trial run under them (its perturbed trial). Written from
//! docs/MODEL.md §19, not from `sim::environment`: they share only the grid's data type,
//! as the rest of the reference shares the scene.

use super::trial::{run_perturbed_trial, run_trial};
use crate::sim::environment::EnvironmentGrid;
use crate::sim::perturbation::Perturbation;
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::{Scene, Team, TrialOutcome};

/// The levels the trial of seed `seed` draws: one below(levels) per dimension, in order,
/// from derive_seed(seed, ["environ"]).
pub fn environment_levels(grid: &EnvironmentGrid, seed: u64) -> Vec<usize> {
    let environ = u64::from_be_bytes(*b"\0environ");
    let mut rng = Rng::new(derive_seed(seed, &[environ]));
    let mut levels = Vec::new();
    for dimension in &grid.dimensions {
        levels.push(rng.below(dimension.levels.len() as u64) as usize);
    }
    levels
}

/// Under common environments: the environment (as its index in the grid, the first
/// dimension varying slowest) of trial `trial` of every evaluation of generation
/// `generation`. The grid's n environments are shuffled for each block of n trials, from
/// derive_seed(master, ["commonen", generation, block]): for i = n − 1 down to 1, places i
/// and below(i + 1) swap. Trial t takes place t mod n of block ⌊t / n⌋.
pub fn common_environment_index(
    grid: &EnvironmentGrid,
    master: u64,
    generation: u64,
    trial: u64,
) -> usize {
    let commonen = u64::from_be_bytes(*b"commonen");
    let mut n = 1u64;
    for dimension in &grid.dimensions {
        n *= dimension.levels.len() as u64;
    }
    let mut rng = Rng::new(derive_seed(master, &[commonen, generation, trial / n]));
    let mut places: Vec<usize> = Vec::new();
    for k in 0..n as usize {
        places.push(k);
    }
    let mut i = n as usize - 1;
    while i >= 1 {
        let j = rng.below(i as u64 + 1) as usize;
        places.swap(i, j);
        i -= 1;
    }
    places[(trial % n) as usize]
}

/// The levels of the environment at `index` of the grid.
pub fn levels_at_index(grid: &EnvironmentGrid, index: usize) -> Vec<usize> {
    let mut levels = vec![0; grid.dimensions.len()];
    let mut rest = index;
    for k in (0..grid.dimensions.len()).rev() {
        let n = grid.dimensions[k].levels.len();
        levels[k] = rest % n;
        rest /= n;
    }
    levels
}

/// Under common environments: the seed of trial `trial` of individual `individual` in
/// generation `generation`, the first of the plain trial seed derive_seed(master,
/// ["trials", generation, individual, trial]) and derive_seed(master, ["commontr",
/// generation, individual, trial, j]), j = 1, 2, …, whose draw is the generation's common
/// environment of the trial.
pub fn common_trial_seed(
    grid: &EnvironmentGrid,
    master: u64,
    generation: u64,
    individual: u64,
    trial: u64,
) -> u64 {
    let commontr = u64::from_be_bytes(*b"commontr");
    let wanted = levels_at_index(
        grid,
        common_environment_index(grid, master, generation, trial),
    );
    let trials = u64::from_be_bytes(*b"\0\0trials");
    let mut j = 0;
    loop {
        let seed = if j == 0 {
            derive_seed(master, &[trials, generation, individual, trial])
        } else {
            derive_seed(master, &[commontr, generation, individual, trial, j])
        };
        if environment_levels(grid, seed) == wanted {
            return seed;
        }
        j += 1;
    }
}

/// The trial of seed `seed` under randomised training in `grid`: in the scene as it is
/// when every level drawn is 0, otherwise under the drawn levels' changes, in dimension
/// order.
pub fn run_environment_trial(
    scene: &Scene,
    grid: &EnvironmentGrid,
    team: Team,
    seed: u64,
) -> TrialOutcome {
    let levels = environment_levels(grid, seed);
    let mut changes = Vec::new();
    for (dimension, &level) in grid.dimensions.iter().zip(&levels) {
        changes.extend(dimension.levels[level].changes.iter().cloned());
    }
    if changes.is_empty() {
        return run_trial(scene, team, seed);
    }
    let p = Perturbation {
        name: "environment".into(),
        about: String::new(),
        changes,
    };
    run_perturbed_trial(scene, team, seed, &p)
}
