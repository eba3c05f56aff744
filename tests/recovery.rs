//! Recovery under a perturbation a QED archive was trained for (docs/MODEL.md §15, §19):
//! both searches evaluate that environment's cell first and keep it, and the oracle
//! finds it, where the recorded fitness points elsewhere.

mod common;

use common::setup::{champion, experiment, shipped_path};
use sheepdog::analysis::measure::robustness::champion::ChampionSettings;
use sheepdog::analysis::measure::robustness::measure::Measure;
use sheepdog::analysis::measure::robustness::recovery::space::SearchSpace;
use sheepdog::analysis::measure::robustness::recovery::{SearchKind, SearchSettings};
use sheepdog::analysis::runs::{Candidate, MeasuredRun};
use sheepdog::evo::{Algorithm, Genome};
use sheepdog::experiment::environment_file::load_environments;
use sheepdog::experiment::perturbation_file::load_perturbations;
use sheepdog::sim::Descriptors;
use sheepdog::sim::environment::Training;
use sheepdog::sim::network::GENES;

/// A QED run of MHOM on the easy scene over the shipped 27 environments: one elite per
/// environment, every one the swarm that never moves (all weights 0) but the cell of
/// σ 0.3 sensor noise, which holds the shipped SSGA champion. The records lie: the
/// unperturbed cell's still swarm claims 1.0, the noisy cell 0.4.
fn qed_run() -> (MeasuredRun, Vec<u32>) {
    let mut e = experiment(Algorithm::MHOM, "easy", 6, 2, 1);
    let grid = load_environments(Some(&shipped_path("environments")), &[&e.scene]).unwrap();
    let noisy = vec![0, 2, 0];
    let candidates = (0..grid.count() as usize)
        .map(|i| {
            let levels = grid.levels_at(i);
            let (genome, fitness) = if levels == noisy {
                (champion().to_vec(), 0.4)
            } else if levels == [0, 0, 0] {
                (vec![0.0; GENES], 1.0)
            } else {
                (vec![0.0; GENES], 0.2)
            };
            Candidate {
                genome: Genome::Weights(genome),
                fitness,
                descriptors: Descriptors {
                    dog_dog: 0.6,
                    dog_sheep: 0.35,
                    dog_pen: 0.29,
                },
                label: format!("cell {}-{}-{}", levels[0], levels[1], levels[2]),
                environment: levels,
                trials: 3,
            }
        })
        .collect();
    e.training = Training::Qed(grid);
    let run = MeasuredRun::from_parts(std::path::Path::new("qed"), e, 0, candidates, Vec::new());
    (run.unwrap(), noisy)
}

#[test]
fn under_a_seen_perturbation_the_searches_keep_that_environments_cell() {
    let (run, noisy) = qed_run();
    let perturbations = load_perturbations(
        Some(&shipped_path("perturbations")),
        &[&run.experiment.scene],
    )
    .unwrap();
    let noise = perturbations
        .iter()
        .find(|p| p.name == "noise-0.3")
        .unwrap()
        .clone();
    let seen = run
        .candidates
        .iter()
        .position(|c| c.environment == noisy)
        .unwrap();
    assert_eq!(SearchSpace::archive(&run, &noise).first, Some(seen));
    assert_eq!(SearchSpace::descriptors(&run).first, None);
    let measure = |kind| Measure {
        seed: 5,
        trials: 20,
        search: SearchSettings { kind, budget: 6 },
        oracle: Some(6),
        baselines: Vec::new(),
        champion: ChampionSettings::recorded(),
    };
    let row = measure(SearchKind::Ite)
        .run(&run, std::slice::from_ref(&noise))
        .unwrap()
        .remove(0);
    assert!(row.seen);
    assert_eq!(row.champion, "cell 0-0-0", "the recorded rule's champion");
    assert_eq!(row.recovered_choice, "cell 0-2-0", "{row:?}");
    assert_eq!(row.oracle_choice, "cell 0-2-0", "{row:?}");
    assert_eq!(row.search, "ite");
    // The precondition that makes the choice matter: the champion herds under noise,
    // the still swarm does not.
    assert!(
        row.recovered > row.perturbed + 0.1,
        "recovered {} against the still champion's {}",
        row.recovered,
        row.perturbed
    );
    assert_eq!(row.oracle, Some(row.recovered));
    // Racing takes the same cell first in its order and keeps it; both are measured
    // whichever search fills `recovered`.
    assert_eq!(row.racing_choice, "cell 0-2-0", "{row:?}");
    assert_eq!(row.ite_choice, "cell 0-2-0", "{row:?}");
    let by_default = measure(SearchKind::default())
        .run(&run, std::slice::from_ref(&noise))
        .unwrap()
        .remove(0);
    assert_eq!(by_default.search, "racing");
    assert_eq!(by_default.recovered, row.racing.unwrap());
}
