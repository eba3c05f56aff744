//! Measuring runs under perturbations (docs/MODEL.md §15): for every finished run, its
//! champion's fitness on fresh unperturbed trials, on the same trials under each
//! perturbation, the fitness of what a budgeted search of the run's candidates recovers
//! under it (the chosen search's, and racing's), and, when asked, of the best candidate
//! the archive holds (the oracle).

use super::champion::{ChampionSettings, champion_settings};
use super::recovery::ite::{IteSettings, argmax, ite};
use super::recovery::racing::race;
use super::recovery::space::SearchSpace;
use super::recovery::{SearchKind, SearchSettings};
use super::table::Row;
use crate::analysis::runs::MeasuredRun;
use crate::evo::genome::team;
use crate::evo::{evaluate_all_with, evaluate_on};
use crate::experiment::study_file::RobustnessPhase;
use crate::sim::Scene;
use crate::sim::Team;
use crate::sim::baseline::Baseline;
use crate::sim::perturbation::{Perturbation, PerturbedScene};
use crate::sim::rng::{derive_seed, mix};
use crate::sim::streams;
use rayon::prelude::*;

/// The oracle's selection trials per candidate unless asked otherwise.
pub const DEFAULT_ORACLE_TRIALS: u32 = 30;

/// The seed of test trial `t`: the same trials for every run and perturbation, so that
/// their means are paired (common random numbers).
pub fn test_seed(master: u64, t: u32) -> u64 {
    derive_seed(master, &[streams::TEST_TRIALS, t as u64])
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
            streams::SEARCH,
            name_hash(experiment),
            run as u64,
            name_hash(perturbation),
            k as u64,
            t as u64,
        ],
    )
}

/// The seed of trial `j` of round `round` of the race for `experiment`'s run `run` under
/// `perturbation`: the same for every candidate of the round, apart from every other trial.
pub fn racing_seed(
    master: u64,
    experiment: &str,
    run: u32,
    perturbation: &str,
    round: u32,
    j: u32,
) -> u64 {
    derive_seed(
        master,
        &[
            streams::RACING,
            name_hash(experiment),
            run as u64,
            name_hash(perturbation),
            round as u64,
            j as u64,
        ],
    )
}

/// The seed of the oracle's selection trial `t`: the same for every candidate, run and
/// perturbation, and neither a test nor a search trial.
pub fn oracle_seed(master: u64, t: u32) -> u64 {
    derive_seed(master, &[streams::ORACLE, t as u64])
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

/// Candidate `c` of run `m`: its score on each of `seeds` under `perturbed`, in parallel.
fn candidate_scores(
    m: &MeasuredRun,
    c: usize,
    perturbed: &PerturbedScene,
    seeds: &[u64],
) -> Vec<f64> {
    let controllers = m.decoder().controllers(&m.candidates[c].genome);
    scores(team(&controllers), perturbed, seeds)
}

/// The candidate of highest mean score on `trials` selection trials under `perturbed`
/// (the first of equals): every candidate's trials in parallel, each mean summed in
/// trial order.
fn oracle_choice(m: &MeasuredRun, perturbed: &PerturbedScene, master: u64, trials: u32) -> usize {
    let seeds: Vec<u64> = (0..trials).map(|t| oracle_seed(master, t)).collect();
    let controllers: Vec<Vec<_>> = m
        .candidates
        .iter()
        .map(|c| m.decoder().controllers(&c.genome))
        .collect();
    let teams: Vec<Team> = controllers.iter().map(|c| team(c)).collect();
    let evaluations =
        evaluate_all_with(|t, s| perturbed.run_trial(t, s), &teams, |_| seeds.clone());
    argmax(evaluations.iter().map(|e| e.fitness))
}

/// `team`'s mean score over `seeds` in `scene` as perturbed (its evaluation's fitness).
pub fn mean_score(team: Team, scene: &PerturbedScene, seeds: &[u64]) -> f64 {
    evaluate_on(seeds, |s| scene.run_trial(team, s)).fitness
}

/// `team`'s score on each of `seeds` in `scene` as perturbed, its trials in parallel.
fn scores(team: Team, scene: &PerturbedScene, seeds: &[u64]) -> Vec<f64> {
    evaluate_on(seeds, |s| scene.run_trial(team, s)).scores()
}

/// How to measure.
#[derive(Clone, Debug)]
pub struct Measure {
    pub seed: u64,
    /// Test trials per mean.
    pub trials: u32,
    pub search: SearchSettings,
    /// The oracle's selection trials per candidate, when it is measured.
    pub oracle: Option<u32>,
    /// The hand-designed baselines to measure beside the runs, as yardsticks.
    pub baselines: Vec<Baseline>,
    /// How each run's champion is chosen.
    pub champion: ChampionSettings,
}

impl Measure {
    /// The measurement a study's robustness phase asks for, the champion's grid file
    /// checked against `scenes`.
    pub fn of_phase(
        phase: &RobustnessPhase,
        scenes: &[&Scene],
        baselines: Vec<Baseline>,
    ) -> anyhow::Result<Self> {
        Ok(Measure {
            seed: phase.seed,
            trials: phase.trials,
            search: SearchSettings {
                kind: phase.search,
                budget: phase.budget,
            },
            oracle: phase
                .oracle
                .then_some(phase.oracle_trials.unwrap_or(DEFAULT_ORACLE_TRIALS)),
            baselines,
            champion: champion_settings(phase.champion, phase.champion_grid.as_deref(), scenes)?,
        })
    }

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
        let descriptor_space = SearchSpace::descriptors(m);
        let name = &m.experiment.name;
        let rows = perturbations
            .par_iter()
            .map(|p| {
                let perturbed_scene = PerturbedScene::new(scene, p);
                let perturbed = candidate_fitness(m, champion, &perturbed_scene, &tests);
                // A choice scored on the test trials, and how a row names it.
                let scored = |c: usize| {
                    if c == champion {
                        (perturbed, "champion".to_string())
                    } else {
                        (
                            candidate_fitness(m, c, &perturbed_scene, &tests),
                            m.candidates[c].label.clone(),
                        )
                    }
                };
                let space = SearchSpace::archive(m, p);
                let evaluation = |c: usize, k: u32| {
                    let seeds: Vec<u64> = (0..per_evaluation)
                        .map(|t| search_seed(self.seed, name, m.run, &p.name, k, t))
                        .collect();
                    candidate_scores(m, c, &perturbed_scene, &seeds)
                };
                let raced = race(
                    &space.order(),
                    self.search.budget * per_evaluation,
                    |c, round, n| {
                        let seeds: Vec<u64> = (0..n)
                            .map(|j| racing_seed(self.seed, name, m.run, &p.name, round, j))
                            .collect();
                        candidate_scores(m, c, &perturbed_scene, &seeds)
                    },
                )
                .chosen;
                // Common random numbers: a candidate's j-th evaluation runs the trials of
                // every candidate's j-th, so that candidates are compared on the same starts.
                let mut times = vec![0u32; m.candidates.len()];
                let paired = |c: usize, _k: u32| {
                    times[c] += 1;
                    evaluation(c, times[c] - 1)
                };
                let ite_chosen =
                    ite(&space, IteSettings::archive(self.search.budget), paired).chosen;
                let searched = match self.search.kind {
                    SearchKind::Ite => ite_chosen,
                    SearchKind::DescriptorIte => {
                        let settings = IteSettings::descriptors(self.search.budget);
                        ite(&descriptor_space, settings, evaluation).chosen
                    }
                    SearchKind::Racing => raced,
                };
                // Each choice scored once on the test trials.
                let mut scores: Vec<(usize, (f64, String))> = Vec::new();
                let mut score = |c: usize| -> (f64, String) {
                    if let Some((_, s)) = scores.iter().find(|(k, _)| *k == c) {
                        return s.clone();
                    }
                    let s = scored(c);
                    scores.push((c, s.clone()));
                    s
                };
                let (recovered, choice) = score(searched);
                let (racing, racing_choice) = score(raced);
                let (ite_fitness, ite_choice) = score(ite_chosen);
                let oracle = self
                    .oracle
                    .map(|trials| score(oracle_choice(m, &perturbed_scene, self.seed, trials)));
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
                    search: self.search.kind.name().to_string(),
                    racing: Some(racing),
                    racing_choice,
                    ite: Some(ite_fitness),
                    ite_choice,
                    oracle_choice: oracle.as_ref().map(|o| o.1.clone()).unwrap_or_default(),
                    oracle: oracle.map(|o| o.0),
                }
            })
            .collect();
        Ok(rows)
    }
}
