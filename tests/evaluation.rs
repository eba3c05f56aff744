//! Evaluation: reproducible from its seed, whatever the number of threads.

mod common;

use common::setup::{in_pool, shipped_scene, weights_from};
use sheepdog::evo::{evaluate, evaluate_all, trial_seed};
use sheepdog::sim::environment::TrialScenes;
use sheepdog::sim::{Simulator, Team, Weights};

fn simulator(name: &str) -> Simulator {
    Simulator::new(&shipped_scene(name))
}

#[test]
fn the_same_seed_gives_the_same_trial_and_another_seed_another_start() {
    let sim = simulator("easy");
    let w = weights_from(3);
    let a = sim.run_trial(Team::Homogeneous(&w), 42);
    let b = sim.run_trial(Team::Homogeneous(&w), 42);
    assert_eq!(a, b);
    let (w1, w2) = (sim.new_world(42), sim.new_world(43));
    assert_ne!(w1.dogs.position, w2.dogs.position);
    assert_ne!(w1.sheep.position, w2.sheep.position);
}

#[test]
fn start_positions_follow_the_placement_rules() {
    let sim = simulator("difficult");
    for seed in 0..50 {
        let w = sim.new_world(seed);
        assert_eq!(w.dogs.len(), 10);
        assert_eq!(w.sheep.len(), 20);
        for p in w.dogs.position.iter().chain(&w.sheep.position) {
            assert!(
                (20.0..=580.0).contains(&p.x) && (20.0..=580.0).contains(&p.y),
                "{p:?}"
            );
            assert!((*p - sim.pen_centre).length() > 100.0, "{p:?}");
        }
    }
}

#[test]
fn results_are_identical_on_one_and_two_threads() {
    let sim = simulator("medium");
    let genomes: Vec<Weights> = (0..6).map(weights_from).collect();
    let teams: Vec<Team> = genomes.iter().map(Team::Homogeneous).collect();
    let seeds = |i: usize| (0..3).map(|t| trial_seed(9, 1, i as u64, t)).collect();
    let scenes = TrialScenes::fixed(&sim.scene);
    let one = in_pool(1, || evaluate_all(&scenes, &teams, seeds));
    let two = in_pool(2, || evaluate_all(&scenes, &teams, seeds));
    assert_eq!(one, two);
    // And evaluating one swarm alone gives what it got among the others.
    let alone = in_pool(2, || evaluate(&sim, teams[4], &seeds(4)));
    assert_eq!(alone, one[4]);
}

#[test]
fn a_heterogeneous_team_of_one_genome_equals_the_homogeneous_team() {
    let sim = simulator("easy");
    let w = weights_from(5);
    let many = vec![w; 20];
    let hom = sim.run_trial(Team::Homogeneous(&w), 7);
    let het = sim.run_trial(Team::Heterogeneous(&many), 7);
    assert_eq!(hom, het);
}

#[test]
fn an_evaluation_is_the_mean_of_its_trials_with_descriptors_in_range() {
    let sim = simulator("easy");
    let w = weights_from(11);
    let seeds: Vec<u64> = (0..3).map(|t| trial_seed(1, 0, 0, t)).collect();
    let e = evaluate(&sim, Team::Homogeneous(&w), &seeds);
    let mean = e.trials.iter().map(|t| t.score).sum::<f64>() / 3.0;
    assert_eq!(e.fitness, mean);
    assert_eq!(e.seeds(), seeds);
    for t in &e.trials {
        assert_eq!(t.score, t.captured as f64 / 10.0);
    }
    for d in e.descriptors.as_array() {
        assert!((0.0..=1.0).contains(&d));
    }
}

#[test]
fn trial_seeds_differ_by_generation_individual_and_trial() {
    let base = trial_seed(1, 2, 3, 0);
    assert_ne!(base, trial_seed(1, 2, 3, 1));
    assert_ne!(base, trial_seed(1, 2, 4, 0));
    assert_ne!(base, trial_seed(1, 3, 3, 0));
    assert_ne!(base, trial_seed(2, 2, 3, 0));
}

#[test]
fn sheep_are_captured_over_a_whole_trial_and_never_come_back() {
    // Dogs that drive forward and turn: over 800 steps of the easy scene with 10 seeds
    // some sheep end in the pen, and the captured count only ever grows.
    let sim = simulator("easy");
    let w = weights_from(21);
    let controllers = sheepdog::sim::team::Controllers::new(Team::Homogeneous(&w));
    let mut total = 0;
    for seed in 0..10 {
        let mut world = sim.new_world(seed);
        let mut buffers = Default::default();
        let mut last = 0;
        for _ in 0..800 {
            sim.step(&mut world, &controllers, &mut buffers);
            assert!(world.captured >= last);
            assert_eq!(world.captured as usize + world.sheep.len(), 10);
            for p in &world.sheep.position {
                assert!(
                    (*p - sim.pen_centre).length() > 100.0,
                    "a remaining sheep is outside the pen"
                );
            }
            last = world.captured;
        }
        total += world.captured;
    }
    assert!(total > 0, "random dogs herd a few sheep in by chance");
}
