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
