//! Measuring runs under perturbations (docs/MODEL.md §15): for every finished run, its
//! champion's fitness on fresh unperturbed trials, on the same trials under each
//! perturbation, and the fitness of what a budgeted search of the run's candidates
//! recovers under it.

use super::recovery::{SearchSettings, search};
use super::table::Row;
use crate::evo::Genome;
use crate::evo::algorithm::{GenomeKind, Search};
use crate::evo::genome::{Decoder, team};
use crate::experiment::Experiment;
use crate::experiment::run::dir::{RunDir, RunStatus};
use crate::experiment::run::reference::reference_controllers;
use crate::sim::baseline::Baseline;
use crate::sim::network::Weights;
use crate::sim::perturbation::{Perturbation, PerturbedScene};
use crate::sim::rng::{derive_seed, mix};
use crate::sim::{Descriptors, Team};
use anyhow::{Context, Result};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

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

/// A finished run, read for measuring.
pub struct MeasuredRun {
    pub dir: PathBuf,
    pub experiment: Experiment,
    pub run: u32,
    /// What the recovery may choose from: the archive's elites (MAP-Elites) or the final
    /// population (SSGA), with how to name each in the results.
    pub candidates: Vec<Candidate>,
    /// Controllers of the reference archive (allocation runs).
    reference: Vec<Weights>,
}

#[derive(Clone, Debug)]
pub struct Candidate {
    pub genome: Genome,
    pub fitness: f64,
    pub descriptors: Descriptors,
    pub label: String,
}

impl MeasuredRun {
    /// Reads a finished run directory; its run number comes from its name (`run-<k>`).
    pub fn read(dir: &Path) -> Result<Self> {
        let rd = RunDir::new(dir);
        let experiment = rd.experiment()?;
        let run = dir
            .file_name()
            .and_then(|n| n.to_str())
            .and_then(|n| n.strip_prefix("run-"))
            .and_then(|k| k.parse().ok())
            .unwrap_or(0);
        let reference = match experiment.algorithm.genome_kind() {
            GenomeKind::Allocation => reference_controllers(&rd.reference()?)
                .with_context(|| format!("the reference archive of {}", dir.display()))?,
            _ => Vec::new(),
        };
        let candidates: Vec<Candidate> = match experiment.algorithm.search() {
            Search::MapElites => rd
                .archive()?
                .elites()
                .iter()
                .map(|e| Candidate {
                    genome: e.genome.clone(),
                    fitness: e.fitness,
                    descriptors: e.descriptors,
                    label: format!("cell {}-{}-{}", e.cell[0], e.cell[1], e.cell[2]),
                })
                .collect(),
            Search::Ssga => rd
                .population()?
                .iter()
                .enumerate()
                .map(|(k, i)| Candidate {
                    genome: i.genome.clone(),
                    fitness: i.fitness,
                    descriptors: i.descriptors,
                    label: format!("member {k}"),
                })
                .collect(),
        };
        anyhow::ensure!(
            !candidates.is_empty(),
            "{} holds no archive elites or population to measure",
            dir.display()
        );
        let measured = MeasuredRun {
            dir: dir.to_path_buf(),
            experiment,
            run,
            candidates,
            reference,
        };
        for c in &measured.candidates {
            let dogs = measured.experiment.scene.dogs.count as usize;
            let expected = measured.decoder().length();
            anyhow::ensure!(
                c.genome.len() == expected,
                "{}: {} has {} genes where a swarm of {dogs} dogs needs {expected}",
                dir.display(),
                c.label,
                c.genome.len()
            );
            if let Genome::Allocation(ix) = &c.genome {
                anyhow::ensure!(
                    ix.iter().all(|&k| (k as usize) < measured.reference.len()),
                    "{}: {} indexes past the reference archive's {} controllers",
                    dir.display(),
                    c.label,
                    measured.reference.len()
                );
            }
        }
        Ok(measured)
    }

    pub fn decoder(&self) -> Decoder<'_> {
        Decoder {
            kind: self.experiment.algorithm.genome_kind(),
            dogs: self.experiment.scene.dogs.count as usize,
            reference: &self.reference,
        }
    }

    /// The champion: the candidate of highest recorded fitness, the first of equals.
    pub fn champion(&self) -> usize {
        let mut best = 0;
        for (k, c) in self.candidates.iter().enumerate() {
            if c.fitness > self.candidates[best].fitness {
                best = k;
            }
        }
        best
    }

    /// Candidate `c`'s mean score over `seeds` under `perturbed`, its trials in parallel.
    pub fn fitness(&self, c: usize, perturbed: &PerturbedScene, seeds: &[u64]) -> f64 {
        let controllers = self.decoder().controllers(&self.candidates[c].genome);
        mean_score(team(&controllers), perturbed, seeds)
    }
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
}

impl Measure {
    /// Every row of one run: one per perturbation, in their order. The perturbations are
    /// measured in parallel, each search's evaluations in sequence, and every number is a
    /// pure function of the run, the perturbation and the seeds, whatever the threads.
    pub fn run(&self, m: &MeasuredRun, perturbations: &[Perturbation]) -> Vec<Row> {
        let scene = &m.experiment.scene;
        let tests: Vec<u64> = (0..self.trials).map(|t| test_seed(self.seed, t)).collect();
        let champion = m.champion();
        let nominal = m.fitness(champion, &PerturbedScene::nominal(scene), &tests);
        let per_evaluation = m.experiment.settings.trials;
        let descriptors: Vec<[f64; 3]> = m
            .candidates
            .iter()
            .map(|c| c.descriptors.as_array())
            .collect();
        let prior: Vec<f64> = m.candidates.iter().map(|c| c.fitness).collect();
        perturbations
            .par_iter()
            .map(|p| {
                let perturbed_scene = PerturbedScene::new(scene, p);
                let perturbed = m.fitness(champion, &perturbed_scene, &tests);
                let result = search(&descriptors, &prior, self.search, |c, k| {
                    let seeds: Vec<u64> = (0..per_evaluation)
                        .map(|t| search_seed(self.seed, &m.experiment.name, m.run, &p.name, k, t))
                        .collect();
                    m.fitness(c, &perturbed_scene, &seeds)
                });
                let (recovered, choice) = if result.chosen == champion {
                    (perturbed, "champion".to_string())
                } else {
                    (
                        m.fitness(result.chosen, &perturbed_scene, &tests),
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
                }
            })
            .collect()
    }
}

/// What a directory holds to measure: finished runs, and runs left out (with why).
pub struct Found {
    pub finished: Vec<PathBuf>,
    pub unfinished: Vec<(PathBuf, String)>,
}

/// The runs under `dir` (`results::run_dirs`): `dir` itself when it is a run directory,
/// else every `<experiment>/run-<k>/` under it (a study) or `run-<k>/` (an experiment).
pub fn find_runs(dir: &Path) -> Result<Found> {
    let candidates = crate::analysis::results::run_dirs(dir)?;
    let mut found = Found {
        finished: Vec::new(),
        unfinished: Vec::new(),
    };
    for c in candidates {
        match RunDir::new(&c).status() {
            Ok(RunStatus::Finished) => found.finished.push(c),
            Ok(RunStatus::InProgress {
                generation,
                generations,
            }) => found
                .unfinished
                .push((c, format!("at generation {generation} of {generations}"))),
            Ok(RunStatus::Empty) => found.unfinished.push((c, "not started".into())),
            Err(e) => found.unfinished.push((c, format!("unreadable: {e:#}"))),
        }
    }
    Ok(found)
}
