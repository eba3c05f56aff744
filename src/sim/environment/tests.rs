use super::*;
use crate::sim::Team;
use crate::sim::network::random_weights;
use crate::sim::perturbation::{Change, PerturbedScene};
use crate::sim::perturbation::{Perturbation, TimedChange};
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::scene::Scene;
use crate::sim::streams::ENVIRON;
use crate::sim::test_support::easy_scene;

fn level(name: &str, changes: Vec<TimedChange>) -> Perturbation {
    Perturbation {
        name: name.into(),
        about: String::new(),
        changes,
    }
}

fn at(from_step: u32, change: Change) -> TimedChange {
    TimedChange { from_step, change }
}

fn dimension(name: &str, levels: Vec<Perturbation>) -> Dimension {
    Dimension {
        name: name.into(),
        about: String::new(),
        levels,
    }
}

/// Stopped dogs at three levels and noise at two: 6 environments.
fn grid() -> EnvironmentGrid {
    EnvironmentGrid {
        dimensions: vec![
            dimension(
                "stopped",
                vec![
                    level("none", vec![]),
                    level("stop-2", vec![at(200, Change::DogsStop { dogs: 2 })]),
                    level("stop-5", vec![at(200, Change::DogsStop { dogs: 5 })]),
                ],
            ),
            dimension(
                "noise",
                vec![
                    level("none", vec![]),
                    level("noise-0.1", vec![at(0, Change::SensorNoise { sigma: 0.1 })]),
                ],
            ),
        ],
    }
}

#[test]
fn grid_places_run_first_dimension_slowest_and_invert() {
    let g = grid();
    assert_eq!(g.count(), 6);
    assert_eq!(g.index_of(&[0, 0]), 0);
    assert_eq!(g.index_of(&[0, 1]), 1);
    assert_eq!(g.index_of(&[1, 0]), 2);
    assert_eq!(g.index_of(&[2, 1]), 5);
    for i in 0..6 {
        assert_eq!(g.index_of(&g.levels_at(i)), i);
    }
}

#[test]
fn an_environment_is_its_levels_changes_in_dimension_order() {
    let g = grid();
    assert_eq!(g.perturbation(&[0, 0]), Perturbation::none());
    let p = g.perturbation(&[2, 1]);
    assert_eq!(p.name, "stop-5+noise-0.1");
    assert_eq!(
        p.changes,
        vec![
            at(200, Change::DogsStop { dogs: 5 }),
            at(0, Change::SensorNoise { sigma: 0.1 })
        ]
    );
    assert_eq!(g.perturbation(&[0, 1]).name, "noise-0.1");
}

#[test]
fn the_draw_is_the_seeds_own_and_every_level_is_equally_likely() {
    let g = grid();
    // The stream is derive_seed(seed, ["environ"]), one below() per dimension in order.
    let mut rng = Rng::new(derive_seed(41, &[ENVIRON]));
    let by_hand = vec![rng.below(3) as u32, rng.below(2) as u32];
    assert_eq!(g.draw(41), by_hand);
    assert_eq!(g.draw(41), g.draw(41));
    // 6,000 draws: each of the 6 environments expects 1,000 (σ ≈ 29); a wrong stream or
    // a biased level would be far outside ±150.
    let mut counts = [0u32; 6];
    for seed in 0..6000 {
        counts[g.index_of(&g.draw(seed))] += 1;
    }
    for c in counts {
        assert!((850..=1150).contains(&c), "{counts:?}");
    }
}

#[test]
fn a_perturbation_is_covered_when_an_environment_makes_exactly_its_changes() {
    let g = grid();
    let training = Training::RandomisedPerTrial(g.clone());
    assert!(training.covers(&Perturbation::none()));
    assert!(Training::Fixed.covers(&Perturbation::none()));
    let stop2 = level("x", vec![at(200, Change::DogsStop { dogs: 2 })]);
    assert!(training.covers(&stop2));
    assert!(!Training::Fixed.covers(&stop2));
    let both = level(
        "y",
        vec![
            at(0, Change::SensorNoise { sigma: 0.1 }),
            at(200, Change::DogsStop { dogs: 5 }),
        ],
    );
    assert!(training.covers(&both), "in any order");
    for unseen in [
        vec![at(200, Change::DogsStop { dogs: 3 })],
        vec![at(100, Change::DogsStop { dogs: 2 })],
        vec![at(0, Change::SensorNoise { sigma: 0.3 })],
        vec![at(0, Change::DogsBlind { dogs: 2 })],
    ] {
        assert!(!training.covers(&level("z", unseen.clone())), "{unseen:?}");
    }
}

#[test]
fn every_problem_of_a_grid_is_named_at_its_field() {
    let scene = easy_scene();
    assert_eq!(grid().problems(&scene), vec![]);
    let mut g = grid();
    g.dimensions[1].name = "stopped".into();
    g.dimensions[0].levels[0].changes = vec![at(0, Change::DogsBlind { dogs: 1 })];
    g.dimensions[0].levels[1].changes = vec![];
    g.dimensions[0].levels[2].changes = vec![at(0, Change::DogsStop { dogs: 40 })];
    g.dimensions[1].levels[1].name = "a b".into();
    let fields: Vec<String> = g.problems(&scene).into_iter().map(|p| p.field).collect();
    assert_eq!(
        fields,
        [
            "dimensions[0].levels[0].changes",
            "dimensions[0].levels[1].changes",
            "dimensions[0].levels[2].changes[0].change.dogs",
            "dimensions[1].name",
            "dimensions[1].levels[1].name",
        ]
    );
    let empty = EnvironmentGrid { dimensions: vec![] };
    assert_eq!(empty.problems(&scene)[0].field, "dimensions");
    let mut none = grid();
    none.dimensions[1].levels.clear();
    assert_eq!(none.problems(&scene)[0].field, "dimensions[1].levels");
}

#[test]
fn levels_that_apply_alone_but_not_together_are_refused() {
    let scene = easy_scene();
    let pen = |name: &str, scale| level(name, vec![at(0, Change::PenRadius { scale })]);
    let g = EnvironmentGrid {
        dimensions: vec![
            dimension("a", vec![level("none", vec![]), pen("big", 3.0)]),
            dimension("b", vec![level("none", vec![]), pen("bigger", 3.0)]),
        ],
    };
    let problems = g.problems(&scene);
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert_eq!(problems[0].field, "dimensions");
    assert!(
        problems[0]
            .message
            .contains("the environment a = big, b = bigger cannot apply"),
        "{}",
        problems[0].message
    );
}

#[test]
fn a_grid_of_more_than_4096_environments_is_refused() {
    let levels: Vec<Perturbation> = (0..9)
        .map(|k| match k {
            0 => level("none", vec![]),
            _ => level(
                &format!("s{k}"),
                vec![at(
                    0,
                    Change::SheepSpeed {
                        scale: 1.0 + k as f64 / 10.0,
                    },
                )],
            ),
        })
        .collect();
    let g = EnvironmentGrid {
        dimensions: (0..4)
            .map(|d| dimension(&format!("d{d}"), levels.clone()))
            .collect(),
    };
    let problems = g.problems(&easy_scene());
    assert!(
        problems[0]
            .message
            .starts_with("6561 environments: at most 4096"),
        "{problems:?}"
    );
}

#[test]
fn each_trial_runs_in_the_environment_its_seed_draws() {
    let scene = easy_scene();
    let g = grid();
    let training = Training::RandomisedPerTrial(g.clone());
    let scenes = TrialScenes::new(&scene, &training);
    let weights = random_weights(&mut Rng::new(3));
    let team = Team::Homogeneous(&weights);
    let mut drawn = [false; 6];
    for seed in 0..40u64 {
        let levels = g.draw(seed);
        drawn[g.index_of(&levels)] = true;
        let expected = PerturbedScene::new(&scene, &g.perturbation(&levels)).run_trial(team, seed);
        assert_eq!(scenes.run_trial(team, seed, &[]), expected, "seed {seed}");
        let nominal = levels == [0, 0];
        assert_eq!(training.environment_of(seed, &[]).is_none(), nominal);
        if nominal {
            assert_eq!(
                scenes.run_trial(team, seed, &[]),
                scenes.simulator().run_trial(team, seed)
            );
        }
    }
    assert_eq!(drawn, [true; 6], "40 seeds drew every environment");
}

#[test]
fn training_with_only_level_0_runs_the_unperturbed_trials_to_the_bit() {
    let scene = easy_scene();
    let only_zero = EnvironmentGrid {
        dimensions: vec![dimension("noise", vec![level("none", vec![])])],
    };
    assert_eq!(only_zero.problems(&scene), vec![]);
    let randomised = TrialScenes::new(&scene, &Training::RandomisedPerTrial(only_zero));
    let fixed = TrialScenes::fixed(&scene);
    let weights = random_weights(&mut Rng::new(5));
    let team = Team::Homogeneous(&weights);
    for seed in 0..4 {
        assert_eq!(
            randomised.run_trial(team, seed, &[]),
            fixed.run_trial(team, seed, &[])
        );
    }
}

#[test]
fn every_trial_of_a_qed_evaluation_runs_in_the_environment_its_first_seed_draws() {
    let scene = easy_scene();
    let g = grid();
    let training = Training::Qed(g.clone());
    let scenes = TrialScenes::new(&scene, &training);
    let weights = random_weights(&mut Rng::new(4));
    let team = Team::Homogeneous(&weights);
    let seeds = [11u64, 12, 13];
    let environment = training.evaluation_environment(&seeds);
    assert_eq!(environment, g.draw(11), "the first seed draws");
    assert_eq!(
        Training::RandomisedPerTrial(g.clone()).evaluation_environment(&seeds),
        Vec::<u32>::new()
    );
    let perturbed = PerturbedScene::new(&scene, &g.perturbation(&environment));
    for &seed in &seeds {
        assert_eq!(
            scenes.run_trial(team, seed, &environment),
            perturbed.run_trial(team, seed),
            "seed {seed}"
        );
    }
    // A re-evaluation keeps its elite's environment, whatever its seeds draw.
    let other = (0..40u64).find(|&s| g.draw(s) != environment).unwrap();
    assert_eq!(
        scenes.run_trial(team, other, &environment),
        perturbed.run_trial(team, other)
    );
    assert_eq!(training.kind().suffix(), "-QED");
}

#[test]
fn the_shipped_grid_applies_to_every_shipped_scene() {
    let grid: EnvironmentGrid =
        ron::from_str(include_str!("../../../scenes/environments.ron")).unwrap();
    for name in ["easy", "medium", "difficult"] {
        let text =
            std::fs::read_to_string(format!("{}/scenes/{name}.ron", env!("CARGO_MANIFEST_DIR")))
                .unwrap();
        let scene: Scene = ron::from_str(&text).unwrap();
        assert_eq!(grid.problems(&scene), vec![], "{name}");
    }
    assert_eq!(grid.count(), 27);
}

#[test]
fn common_environments_are_an_order_of_the_grid_drawn_per_generation() {
    let g = grid();
    // A block of 6 trials meets each of the 6 environments once, in an order of its own.
    let block = |generation: u64, first: u64| -> Vec<usize> {
        (first..first + 6)
            .map(|t| g.index_of(&g.common_environment(9, generation, t)))
            .collect()
    };
    for generation in 1..20 {
        for first in [0, 6, 12] {
            let mut order = block(generation, first);
            order.sort();
            assert_eq!(order, vec![0, 1, 2, 3, 4, 5], "generation {generation}");
        }
    }
    let orders: Vec<Vec<usize>> = (1..20).map(|generation| block(generation, 0)).collect();
    assert!(
        orders.windows(2).any(|w| w[0] != w[1]),
        "orders differ by generation"
    );
    assert_ne!(block(3, 0), block(3, 6), "each block draws its own order");
    assert_eq!(g.common_environment(9, 4, 2), g.common_environment(9, 4, 2));
}

#[test]
fn fisher_yates_by_hand_on_two_environments() {
    // Two environments: the order swaps places 1 and below(2), so environment 0 comes first
    // exactly when the stream's first below(2) is 1.
    let g = EnvironmentGrid {
        dimensions: vec![dimension(
            "noise",
            vec![
                level("none", vec![]),
                level("noise-0.1", vec![at(0, Change::SensorNoise { sigma: 0.1 })]),
            ],
        )],
    };
    for generation in 1..40u64 {
        let mut rng = Rng::new(derive_seed(5, &[0x636f_6d6d_6f6e_656e, generation, 0]));
        let j = rng.below(2);
        let first = if j == 1 { 0 } else { 1 };
        assert_eq!(g.common_environment(5, generation, 0), vec![first]);
        assert_eq!(g.common_environment(5, generation, 1), vec![1 - first]);
    }
}

#[test]
fn a_seed_drawing_an_environment_is_the_first_of_its_stream_that_does() {
    let g = grid();
    for index in 0..6 {
        let levels = g.levels_at(index);
        let candidate = |j: u64| derive_seed(11, &[index as u64, j]);
        let s = g.seed_drawing(&levels, candidate);
        assert_eq!(g.draw(s), levels);
        let j = (0..).find(|&j| candidate(j) == s).unwrap();
        assert!(
            (0..j).all(|k| g.draw(candidate(k)) != levels),
            "the first one"
        );
    }
}
