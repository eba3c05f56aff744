//! The robustness measurement's champion rules (docs/MODEL.md §15) worked by hand on a
//! forged population: the recorded fitness, and the grid rule's weighing of the fittest
//! records over every environment of a grid.

mod common;

use common::files::forge_final_population;
use common::setup::{experiment, run_experiment};
use sheepdog::analysis::measure::robustness::champion::{
    ChampionRule, ChampionSettings, selection_seed,
};
use sheepdog::analysis::runs::MeasuredRun;
use sheepdog::evo::{Algorithm, Genome, Individual, trial_seed};
use sheepdog::experiment::environment_file::load_environments;
use sheepdog::experiment::{RunDir, RunOptions};
use sheepdog::sim::network::GENES;
use sheepdog::sim::perturbation::PerturbedScene;
use sheepdog::sim::{Descriptors, Team};

/// The grid rule by hand: five idle swarms that claim perfect fitness and one evolved
/// champion that claims little. By recorded fitness the first idle swarm is the champion;
/// on the grid, of the k = 6 fittest, the evolved one, whose mean over every environment
/// (computed here) is the highest; with k = 5 only the idle ones are weighed.
#[test]
fn the_grid_rule_weighs_the_fittest_records_over_every_environment() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run-0");
    let e = experiment(Algorithm::SHOM, "easy", 6, 2, 4);
    run_experiment(&run, &e, None, RunOptions::default());
    let member = |k: u64, genome: Vec<f64>, fitness: f64| Individual {
        genome: Genome::Weights(genome),
        fitness,
        descriptors: Descriptors {
            dog_dog: 0.5,
            dog_sheep: 0.5,
            dog_pen: 0.5,
        },
        seeds: (0..3).map(|t| trial_seed(4, 2, k, t)).collect(),
        environment: vec![],
    };
    let evolved = common::setup::champion().to_vec();
    let mut population: Vec<Individual> =
        (0..5).map(|k| member(k, vec![0.0; GENES], 1.0)).collect();
    population.push(member(5, evolved.clone(), 0.1));
    forge_final_population(&run, population);
    let scene = RunDir::new(&run).experiment().unwrap().scene;
    let grid = load_environments(None, &[&scene]).unwrap();
    let measured = MeasuredRun::read(&run).unwrap();
    let settings = |rule, candidates| ChampionSettings {
        rule,
        candidates,
        trials: 1,
        grid: Some(grid.clone()),
    };
    let recorded = settings(ChampionRule::Recorded, 6)
        .choose(&measured, 3)
        .unwrap();
    assert_eq!((recorded.candidate, recorded.rule), (0, "recorded"));
    let chosen = settings(ChampionRule::Grid, 6)
        .choose(&measured, 3)
        .unwrap();
    assert_eq!((chosen.candidate, chosen.rule), (5, "grid"));
    // Its weighing, by hand: the mean over the 27 environments of one trial each.
    let weights: [f64; GENES] = evolved.try_into().unwrap();
    let by_hand = (0..grid.count() as usize)
        .map(|e| {
            let p = grid.perturbation(&grid.levels_at(e));
            PerturbedScene::new(&scene, &p)
                .run_trial(Team::Homogeneous(&weights), selection_seed(3, e, 0))
                .score
        })
        .sum::<f64>()
        / grid.count() as f64;
    assert_eq!(chosen.weighed.len(), 6);
    assert_eq!(chosen.weighed[5], (5, by_hand));
    assert!(
        chosen.weighed[..5].iter().all(|w| w.1 < by_hand),
        "{:?}",
        chosen.weighed
    );
    let fewer = settings(ChampionRule::Grid, 5)
        .choose(&measured, 3)
        .unwrap();
    assert!(fewer.candidate < 5 && fewer.weighed.len() == 5);
    // A one-scene run under the automatic rule keeps its recorded champion.
    let auto = settings(ChampionRule::Auto, 6)
        .choose(&measured, 3)
        .unwrap();
    assert_eq!((auto.candidate, auto.rule), (0, "recorded"));
}
