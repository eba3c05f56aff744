//! The loop by hand: what it asks, what a tell does, re-sampling and common environments.

use super::*;
use crate::evo::evaluation::trial_seed;
use crate::evo::{Algorithm, Resampling, Settings};
use crate::sim::Descriptors;
use crate::sim::environment::{Dimension, EnvironmentGrid, Training, TrialScenes};
use crate::sim::test_support::easy_scene;

fn settings() -> Settings {
    Settings {
        population: 4,
        generations: 10,
        trials: 2,
        tournament_size: 2,
        crossover_probability: 0.5,
        mutation_probability: 0.5,
        weight_gene_probability: 0.1,
        weight_sigma: 0.2,
        allocation_gene_probability: 0.1,
        bins: 10,
        evaluations: None,
    }
}

/// A run of seed 7 of `algorithm`.
fn setup<'a>(
    algorithm: Algorithm,
    resampling: Resampling,
    scenes: &'a TrialScenes,
    settings: &'a Settings,
) -> Setup<'a> {
    Setup {
        algorithm,
        settings,
        seed: 7,
        resampling,
        objective: Default::default(),
        scenes,
        reference: &[],
    }
}

/// Every swarm told the same score: fitness `f`, descriptors in cell (2, 2, 2).
fn scores(ask: &Ask, f: f64) -> Vec<Score> {
    let d = Descriptors {
        dog_dog: 0.25,
        dog_sheep: 0.25,
        dog_pen: 0.25,
    };
    vec![
        Score {
            fitness: f,
            descriptors: d
        };
        ask.genomes().len()
    ]
}

#[test]
fn asking_changes_nothing_and_telling_moves_one_generation_on() {
    let (scenes, settings) = (TrialScenes::fixed(&easy_scene()), settings());
    let setup = setup(Algorithm::SHOM, Resampling::Never, &scenes, &settings);
    let mut evolution = Evolution::new(&setup);
    let before = evolution.clone();
    let first = evolution.ask(&setup);
    assert_eq!(evolution.ask(&setup), first, "the same state asks the same");
    assert_eq!(evolution, before);
    assert_eq!((first.generation(), first.genomes().len()), (1, 4));
    assert_eq!(
        first.seeds()[3],
        [trial_seed(7, 1, 3, 0), trial_seed(7, 1, 3, 1)]
    );
    assert_eq!(
        evolution.tell(&setup, first.clone(), &scores(&first, 0.5)),
        Ok(None)
    );
    assert_eq!((evolution.generation, evolution.evaluations), (1, 4));
    assert_eq!(evolution.population[3].seeds, first.seeds()[3]);
    let second = evolution.ask(&setup);
    assert_eq!(second.generation(), 2);
    assert_ne!(second.genomes(), first.genomes());
}

#[test]
fn a_tell_that_does_not_fit_its_ask_is_refused_and_changes_nothing() {
    let (scenes, settings) = (TrialScenes::fixed(&easy_scene()), settings());
    let setup = setup(Algorithm::MHOM, Resampling::Never, &scenes, &settings);
    let mut evolution = Evolution::new(&setup);
    let ask = evolution.ask(&setup);
    let before = evolution.clone();
    let fewer = &scores(&ask, 0.5)[1..];
    let refused = evolution.tell(&setup, ask.clone(), fewer).unwrap_err();
    assert!(
        refused.contains("3 evaluations told for 4 swarms"),
        "{refused}"
    );
    for bad in [f64::NAN, 1.5, -0.1] {
        let mut told = scores(&ask, 0.5);
        told[2].descriptors.dog_pen = bad;
        let refused = evolution.tell(&setup, ask.clone(), &told).unwrap_err();
        assert!(
            refused.starts_with("evaluation 2: descriptor dog_pen"),
            "{refused}"
        );
    }
    assert_eq!(evolution, before);
    evolution
        .tell(&setup, ask.clone(), &scores(&ask, 0.5))
        .unwrap();
    let stale = evolution
        .tell(&setup, ask.clone(), &scores(&ask, 0.5))
        .unwrap_err();
    assert!(
        stale.contains("for generation 1, and the run is at generation 1"),
        "{stale}"
    );
}

#[test]
fn adaptive_resampling_asks_again_for_the_challenged_elite_before_the_offspring_go_in() {
    let (scenes, settings) = (TrialScenes::fixed(&easy_scene()), settings());
    let setup = setup(Algorithm::MHOM, Resampling::Adaptive, &scenes, &settings);
    let mut evolution = Evolution::new(&setup);
    let first = evolution.ask(&setup);
    assert_eq!(
        evolution.tell(&setup, first.clone(), &scores(&first, 0.5)),
        Ok(None)
    );
    assert_eq!(evolution.archive.size(), 1, "every swarm fell in one cell");
    let incumbent = evolution.archive.elites()[0].clone();

    // Fitter offspring in the incumbent's cell: it is re-evaluated first.
    let offspring = evolution.ask(&setup);
    let again = evolution
        .tell(&setup, offspring.clone(), &scores(&offspring, 0.9))
        .unwrap()
        .expect("the challenged elite is re-evaluated");
    assert!(again.is_reevaluation());
    assert_eq!(again.genomes(), std::slice::from_ref(&incumbent.genome));
    let round_1 = |t| resample_seed(7, incumbent.seeds[0], 1, t);
    assert_eq!(again.seeds(), [vec![round_1(0), round_1(1)]]);
    assert_eq!(evolution.generation, 1, "the generation is not done yet");

    assert_eq!(
        evolution.tell(&setup, again.clone(), &scores(&again, 0.3)),
        Ok(None)
    );
    assert_eq!(
        (evolution.generation, evolution.evaluations),
        (2, 4 + 4 + 1)
    );
    let elite = &evolution.archive.elites()[0];
    assert_eq!(
        elite.fitness, 0.9,
        "(0.5 + 0.3) / 2 = 0.4 was displaced by 0.9"
    );
    assert_eq!(elite.genome, offspring.genomes()[0]);
}

/// Stopped dogs and sensor noise, two levels each: 4 environments.
fn small_grid() -> EnvironmentGrid {
    use crate::sim::perturbation::{Change, Perturbation, TimedChange};
    let level = |name: &str, change: Option<Change>| Perturbation {
        name: name.into(),
        about: String::new(),
        changes: change
            .into_iter()
            .map(|change| TimedChange {
                from_step: 0,
                change,
            })
            .collect(),
    };
    let dimension = |name: &str, levels| Dimension {
        name: name.into(),
        about: String::new(),
        levels,
    };
    EnvironmentGrid {
        dimensions: vec![
            dimension(
                "stopped",
                vec![
                    level("none", None),
                    level("stop-2", Some(Change::DogsStop { dogs: 2 })),
                ],
            ),
            dimension(
                "noise",
                vec![
                    level("none", None),
                    level("noise-0.1", Some(Change::SensorNoise { sigma: 0.1 })),
                ],
            ),
        ],
    }
}

#[test]
fn under_common_environments_every_swarm_meets_the_generations_environments() {
    let grid = small_grid();
    let scenes = TrialScenes::new(&easy_scene(), &Training::RandomisedCommon(grid.clone()));
    let settings = Settings {
        trials: 3,
        ..settings()
    };
    let setup = setup(Algorithm::MHOM, Resampling::Archive, &scenes, &settings);
    let mut evolution = Evolution::new(&setup);
    for generation in 1..=3u64 {
        let mut ask = Some(evolution.ask(&setup));
        while let Some(a) = ask {
            let wanted: Vec<Vec<u32>> = (0..3)
                .map(|t| grid.common_environment(7, generation, t))
                .collect();
            let mut distinct: Vec<&Vec<u32>> = wanted.iter().collect();
            distinct.dedup();
            assert_eq!(distinct.len(), 3, "three trials, three environments");
            for seeds in a.seeds() {
                let drawn: Vec<Vec<u32>> = seeds.iter().map(|&s| grid.draw(s)).collect();
                assert_eq!(drawn, wanted, "generation {generation}: {seeds:?}");
            }
            let mut all: Vec<u64> = a.seeds().concat();
            all.sort();
            all.dedup();
            assert_eq!(all.len(), 3 * a.seeds().len(), "every start its own");
            let told = scores(&a, 0.5);
            ask = evolution.tell(&setup, a, &told).unwrap();
        }
    }
    assert!(
        evolution.archive.elites().iter().all(|e| e.seeds.len() > 3),
        "the archive's elites were re-sampled in the common environments too"
    );
}

#[test]
fn per_trial_training_keeps_the_plain_trial_seeds() {
    let scenes = TrialScenes::new(&easy_scene(), &Training::RandomisedPerTrial(small_grid()));
    let settings = settings();
    let setup = setup(Algorithm::SHOM, Resampling::Never, &scenes, &settings);
    let first = Evolution::new(&setup).ask(&setup);
    assert_eq!(
        first.seeds()[2],
        [trial_seed(7, 1, 2, 0), trial_seed(7, 1, 2, 1)]
    );
}
