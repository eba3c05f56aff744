//! Measuring runs under perturbations (docs/MODEL.md §15): for every finished run, its
//! champion's fitness on fresh unperturbed trials, on the same trials under each
//! perturbation, and the fitness of what a budgeted search of the run's candidates
//! recovers under it.

use super::champion::ChampionSettings;
use super::recovery::{SearchSettings, search};
use super::table::Row;
use crate::analysis::runs::MeasuredRun;
use crate::evo::genome::team;
use crate::sim::Team;
use crate::sim::baseline::Baseline;
use crate::sim::perturbation::{Perturbation, PerturbedScene};
use crate::sim::rng::{derive_seed, mix};
use rayon::prelude::*;

/// Tags the test trials' seeds.
const TEST_STREAM: u64 = 0x0074_6573_7474_7269; // "testtri"
/// Tags the recovery searches' seeds.
const SEARCH_STREAM: u64 = 0x0073_6561_7263_6868; // "searchh"

/// The seed of test trial `t`: the same trials for every run and perturbation, so that
/// their means are paired (common random numbers).
pub fn test_seed(master: u64, t: u32) -> u64 {
    derive_seed(master, &[TEST_STREAM, t as u64])
}

/// The seed of trial `t` of the `k`-th evaluation of the search for `experiment`'s run
/// `run` under `perturbation`: apart from every test trial, and from other searches.
pub fn search_seed(
    master: u64,
    experiment: &str,
    run: u32,
    perturbation: &str,
    k: u32,
    t: u32,
) -> u64 {
    derive_seed(
        master,
        &[
            SEARCH_STREAM,
            name_hash(experiment),
            run as u64,
            name_hash(perturbation),
            k as u64,
            t as u64,
        ],
    )
}

/// A name as a number for seed paths (FNV-1a, then mixed).
fn name_hash(name: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
    }
    mix(h)
}

/// Candidate `c` of run `m`: its mean score over `seeds` under `perturbed`, its trials in
/// parallel.
fn candidate_fitness(m: &MeasuredRun, c: usize, perturbed: &PerturbedScene, seeds: &[u64]) -> f64 {
    let controllers = m.decoder().controllers(&m.candidates[c].genome);
    mean_score(team(&controllers), perturbed, seeds)
}

/// `team`'s mean score over `seeds` in `scene` as perturbed, its trials in parallel and
/// summed in trial order.
pub fn mean_score(team: Team, scene: &PerturbedScene, seeds: &[u64]) -> f64 {
    let scores: Vec<f64> = seeds
        .par_iter()
        .map(|&s| scene.run_trial(team, s).score)
        .collect();
    scores.iter().sum::<f64>() / scores.len().max(1) as f64
}

/// How to measure.
#[derive(Clone, Debug)]
pub struct Measure {
    pub seed: u64,
    /// Test trials per mean.
    pub trials: u32,
    pub search: SearchSettings,
    /// The hand-designed baselines to measure beside the runs, as yardsticks.
    pub baselines: Vec<Baseline>,
    /// How each run's champion is chosen.
    pub champion: ChampionSettings,
}

impl Measure {
    /// Every row of one run: one per perturbation, in their order. The perturbations are
    /// measured in parallel, each search's evaluations in sequence, and every number is a
    /// pure function of the run, the perturbation and the seeds, whatever the threads.
    pub fn run(&self, m: &MeasuredRun, perturbations: &[Perturbation]) -> anyhow::Result<Vec<Row>> {
        let scene = &m.experiment.scene;
        let tests: Vec<u64> = (0..self.trials).map(|t| test_seed(self.seed, t)).collect();
        let chosen = self
            .champion
            .choose(m, self.seed)
            .map_err(anyhow::Error::msg)?;
        let champion = chosen.candidate;
        let nominal = candidate_fitness(m, champion, &PerturbedScene::nominal(scene), &tests);
        let per_evaluation = m.experiment.settings.trials;
        let descriptors: Vec<[f64; 3]> = m
            .candidates
            .iter()
            .map(|c| c.descriptors.as_array())
            .collect();
        let prior: Vec<f64> = m.candidates.iter().map(|c| c.fitness).collect();
        let rows = perturbations
            .par_iter()
            .map(|p| {
                let perturbed_scene = PerturbedScene::new(scene, p);
                let perturbed = candidate_fitness(m, champion, &perturbed_scene, &tests);
                let result = search(&descriptors, &prior, self.search, |c, k| {
                    let seeds: Vec<u64> = (0..per_evaluation)
                        .map(|t| search_seed(self.seed, &m.experiment.name, m.run, &p.name, k, t))
                        .collect();
                    candidate_fitness(m, c, &perturbed_scene, &seeds)
                });
                let (recovered, choice) = if result.chosen == champion {
                    (perturbed, "champion".to_string())
                } else {
                    (
                        candidate_fitness(m, result.chosen, &perturbed_scene, &tests),
                        m.candidates[result.chosen].label.clone(),
                    )
                };
                Row {
                    experiment: m.experiment.name.clone(),
                    run: m.run,
                    perturbation: p.name.clone(),
                    nominal,
                    perturbed,
                    recovered,
                    trials: self.trials,
                    budget: self.search.budget,
                    algorithm: m.experiment.algorithm,
                    difficulty: scene.name.clone(),
                    archive_fitness: m.candidates[champion].fitness,
                    recovered_choice: choice,
                    seen: m.experiment.training.covers(p),
                    champion_rule: chosen.rule.to_string(),
                    champion: m.candidates[champion].label.clone(),
                }
            })
            .collect();
        Ok(rows)
    }
}
