//! The hand-designed baselines as yardsticks (docs/MODEL.md §16): their fitness on the
//! test trials of each difficulty, for the report's table 5.6 and max-fitness figures,
//! and under each perturbation, for its robustness section.

use super::measure::{mean_score, test_seed};
use super::table::BaselineRow;
use crate::sim::Scene;
use crate::sim::baseline::Baseline;
use crate::sim::perturbation::{Perturbation, PerturbedScene};
use crate::sim::team::Team;

/// Test trials behind a baseline's fitness in the report, and their master seed: those of
/// `sheepdog robustness` at its defaults, so the numbers are the ones it measures too.
pub const TRIALS: u32 = 100;
pub const SEED: u64 = 1;

/// A baseline's mean fitness on one difficulty.
#[derive(Clone, Debug, PartialEq)]
pub struct Yardstick {
    pub baseline: String,
    pub difficulty: String,
    pub fitness: f64,
    pub trials: u32,
}

/// The baselines `yardsticks` name, each once, in their order.
pub fn names(yardsticks: &[Yardstick]) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for y in yardsticks {
        if !names.contains(&y.baseline.as_str()) {
            names.push(&y.baseline);
        }
    }
    names
}

/// Every baseline's unperturbed fitness on every scene, on `trials` test trials of `seed`.
pub fn yardsticks(
    baselines: &[Baseline],
    scenes: &[&Scene],
    seed: u64,
    trials: u32,
) -> Vec<Yardstick> {
    let seeds: Vec<u64> = (0..trials).map(|t| test_seed(seed, t)).collect();
    scenes
        .iter()
        .flat_map(|scene| {
            let nominal = PerturbedScene::nominal(scene);
            let seeds = &seeds;
            baselines.iter().map(move |b| Yardstick {
                baseline: b.name().to_string(),
                difficulty: scene.name.clone(),
                fitness: mean_score(Team::Baseline(b), &nominal, seeds),
                trials,
            })
        })
        .collect()
}

/// Every baseline on every scene, unperturbed and under each perturbation, on `trials`
/// test trials of `seed`: the same trials as the runs' champions, so paired with theirs.
pub fn under_perturbations(
    baselines: &[Baseline],
    scenes: &[&Scene],
    perturbations: &[Perturbation],
    seed: u64,
    trials: u32,
) -> Vec<BaselineRow> {
    let seeds: Vec<u64> = (0..trials).map(|t| test_seed(seed, t)).collect();
    let mut rows = Vec::new();
    for scene in scenes {
        for b in baselines {
            let nominal = mean_score(Team::Baseline(b), &PerturbedScene::nominal(scene), &seeds);
            rows.extend(perturbations.iter().map(|p| BaselineRow {
                baseline: b.name().to_string(),
                difficulty: scene.name.clone(),
                perturbation: p.name.clone(),
                nominal,
                perturbed: mean_score(Team::Baseline(b), &PerturbedScene::new(scene, p), &seeds),
                trials,
            }));
        }
    }
    rows
}
