//! Randomised training (docs/MODEL.md §19): the environment each trial's seed draws, and
//! whole trials in drawn environments, against the reference's own draw and its perturbed
//! trial.

use crate::common::files::in_crate;
use crate::common::setup::{champion, shipped_scene};
use crate::trials::compare_paired;
use rayon::prelude::*;
use sheepdog::evo::evaluation::common_trial_seed;
use sheepdog::experiment::environment_file::load_environments;
use sheepdog::sim::Team;
use sheepdog::sim::environment::{EnvironmentGrid, Training, TrialScenes};
use sheepdog::sim::reference;

fn shipped_grid() -> EnvironmentGrid {
    let scene = shipped_scene("easy");
    load_environments(Some(&in_crate("scenes/environments.ron")), &[&scene]).unwrap()
}

#[test]
fn both_codes_draw_the_same_environment_from_every_seed() {
    let grid = shipped_grid();
    for seed in 0..5000u64 {
        let fast: Vec<usize> = grid.draw(seed).iter().map(|&l| l as usize).collect();
        assert_eq!(
            fast,
            reference::environment_levels(&grid, seed),
            "seed {seed}"
        );
    }
}

/// Whole trials in the environments the shipped grid draws: the captured fraction and
/// each descriptor of the fast code and the reference, paired by seed (so by
/// environment), agree within 4 standard errors, as the perturbed trials do.
#[test]
fn whole_randomised_trials_agree_with_the_reference_statistically() {
    const TRIALS: u64 = 60;
    let scene = shipped_scene("easy");
    let grid = shipped_grid();
    let scenes = TrialScenes::new(&scene, &Training::RandomisedPerTrial(grid.clone()));
    let w = champion();
    let team = Team::Homogeneous(&w);
    let pairs: Vec<_> = (0..TRIALS)
        .into_par_iter()
        .map(|seed| {
            (
                scenes.run_trial(team, seed, &[]),
                reference::run_environment_trial(&scene, &grid, team, seed),
            )
        })
        .collect();
    let environments: std::collections::BTreeSet<usize> =
        (0..TRIALS).map(|s| grid.index_of(&grid.draw(s))).collect();
    println!(
        "randomised: {TRIALS} trials in {} environments",
        environments.len()
    );
    assert!(
        environments.len() >= 20,
        "60 trials draw most of the 27 environments: {}",
        environments.len()
    );
    let mut failures = Vec::new();
    compare_paired("randomised", &pairs, 4.0, &mut failures);
    assert!(failures.is_empty(), "disagreements: {failures:#?}");
}

/// Common environments (docs/MODEL.md §19): the order of a generation's environments and
/// the seed that draws each one, against the reference's plain code, to the bit.
#[test]
fn both_codes_give_every_generation_the_same_common_environments_and_seeds() {
    let grid = shipped_grid();
    for master in [1u64, 77] {
        for generation in 1..60u64 {
            for trial in 0..30u64 {
                let fast = grid.index_of(&grid.common_environment(master, generation, trial));
                assert_eq!(
                    fast,
                    reference::common_environment_index(&grid, master, generation, trial),
                    "master {master}, generation {generation}, trial {trial}"
                );
            }
            for individual in 0..4u64 {
                for trial in 0..3u64 {
                    assert_eq!(
                        common_trial_seed(master, &grid, generation, individual, trial),
                        reference::common_trial_seed(&grid, master, generation, individual, trial),
                    );
                }
            }
        }
    }
}

/// Whole trials of common environments: each generation's trial t in its common
/// environment, the fast trial against the reference's trial of the same seed (which
/// draws its environment from that seed alone), paired, within 4 standard errors.
#[test]
fn whole_common_environment_trials_agree_with_the_reference_statistically() {
    const GENERATIONS: u64 = 20;
    let scene = shipped_scene("easy");
    let grid = shipped_grid();
    let scenes = TrialScenes::new(&scene, &Training::RandomisedCommon(grid.clone()));
    let w = champion();
    let team = Team::Homogeneous(&w);
    let seeds: Vec<u64> = (1..=GENERATIONS)
        .flat_map(|g| (0..3).map(move |t| (g, t)))
        .map(|(g, t)| reference::common_trial_seed(&grid, 5, g, 0, t))
        .collect();
    let pairs: Vec<_> = seeds
        .par_iter()
        .map(|&seed| {
            (
                scenes.run_trial(team, seed, &[]),
                reference::run_environment_trial(&scene, &grid, team, seed),
            )
        })
        .collect();
    let mut failures = Vec::new();
    compare_paired("common environments", &pairs, 4.0, &mut failures);
    assert!(failures.is_empty(), "disagreements: {failures:#?}");
}
