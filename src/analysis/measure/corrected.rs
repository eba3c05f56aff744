//! Corrected metrics (docs/MODEL.md §18): a run's archive metrics with the luck of its
//! noisy evaluations taken out. Every final elite (MAP-Elites) or final population member
//! (SSGA) is re-evaluated on fresh trials, which no evolution ever ran, and re-inserted by
//! its mean fitness and mean descriptors into an empty grid; the corrected archive size,
//! max fitness and QD score are that grid's. Uncertain Quality-Diversity (Flageat and
//! Cully) calls these the corrected metrics.
//!
//! Each run's go to its own `corrected.ron`, written once the run is finished, so a study
//! measured in pieces (a Slurm task per run) needs no merge. The report's section is
//! `analysis::report::corrected`.

use crate::analysis::runs::MeasuredRun;
use crate::evo::evaluation::{Evaluation, evaluate_all_in};
use crate::evo::genome::team;
use crate::evo::{Archive, Genome, Individual};
use crate::experiment::atomic::write_ron_atomic;
use crate::experiment::checks::shown;
use crate::experiment::ron_file::{FileError, Problem, read_ron};
use crate::sim::environment::TrialScenes;
use crate::sim::network::Weights;
use crate::sim::rng::derive_seed;
use crate::sim::streams;
use crate::sim::{SIMULATION_VERSION, Team};
use anyhow::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A run's corrected metrics, beside its other files.
pub const FILE: &str = "corrected.ron";

/// Re-evaluation trials per candidate unless a study or the command says otherwise.
pub const DEFAULT_TRIALS: u32 = crate::experiment::study_file::DEFAULT_CORRECTED_TRIALS;

/// The seed of re-evaluation trial `t` of a run of master seed `master`: the same trials
/// for every candidate of the run, so that their means are compared on the same starts.
pub fn corrected_seed(master: u64, t: u32) -> u64 {
    derive_seed(master, &[streams::CORRECTED, t as u64])
}

/// The seeds of a run's re-evaluation trials.
pub fn corrected_seeds(master: u64, trials: u32) -> Vec<u64> {
    (0..trials).map(|t| corrected_seed(master, t)).collect()
}

/// What `corrected.ron` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorrectedMetrics {
    pub simulation_version: u32,
    /// Re-evaluation trials per candidate.
    pub trials: u32,
    /// Candidates re-evaluated: final elites (MAP-Elites) or population members (SSGA).
    pub candidates: usize,
    /// Filled cells of the grid the candidates were re-inserted into.
    pub archive_size: usize,
    pub max_fitness: f64,
    /// The mean over that grid's elites.
    pub mean_fitness: f64,
    pub qd_score: f64,
}

impl CorrectedMetrics {
    /// The metrics of a grid of re-inserted candidates.
    pub fn of(archive: &Archive, trials: u32, candidates: usize) -> Self {
        let fitness: Vec<f64> = archive.elites().iter().map(|e| e.fitness).collect();
        CorrectedMetrics {
            simulation_version: SIMULATION_VERSION,
            trials,
            candidates,
            archive_size: archive.size(),
            max_fitness: fitness.iter().copied().fold(0.0, f64::max),
            mean_fitness: fitness.iter().sum::<f64>() / fitness.len().max(1) as f64,
            qd_score: archive.qd_score(),
        }
    }

    /// Every impossible value, as (field, message).
    fn problems(&self) -> Vec<(String, String)> {
        let mut p = Vec::new();
        if self.trials == 0 {
            p.push(("trials".into(), "0 trials: at least 1".into()));
        }
        if self.archive_size > self.candidates {
            p.push((
                "archive_size".into(),
                format!(
                    "{} cells filled by {} candidates",
                    self.archive_size, self.candidates
                ),
            ));
        }
        for (field, v) in [
            ("max_fitness", self.max_fitness),
            ("mean_fitness", self.mean_fitness),
        ] {
            if !(0.0..=1.0).contains(&v) {
                p.push((
                    field.into(),
                    format!("{} is not a fitness in [0, 1]", shown(v)),
                ));
            }
        }
        if !(self.qd_score.is_finite()
            && self.qd_score >= 0.0
            && self.qd_score <= self.archive_size as f64)
        {
            p.push((
                "qd_score".into(),
                format!(
                    "{} is not a QD score of {} cells",
                    shown(self.qd_score),
                    self.archive_size
                ),
            ));
        }
        p
    }
}

/// The candidates re-inserted, in their order, into the empty grid `empty` by their
/// re-evaluations: each candidate's fitness and descriptors are its evaluation's means,
/// its seeds the re-evaluation's, its environment (QED) the one it was re-evaluated in.
pub fn reinserted(
    empty: Archive,
    genomes: &[Genome],
    environments: &[Vec<u32>],
    evaluations: &[Evaluation],
) -> Archive {
    let mut archive = empty;
    for ((genome, environment), e) in genomes.iter().zip(environments).zip(evaluations) {
        archive.insert(&Individual {
            genome: genome.clone(),
            fitness: e.fitness,
            descriptors: e.descriptors,
            seeds: e.seeds(),
            environment: environment.clone(),
        });
    }
    archive
}

/// Re-evaluates a finished run's candidates on `trials` fresh trials each, every trial in
/// parallel and in the scene the run's training gives it (under QED, each elite's trials
/// in its cell's environment), and returns the grid they fill and its metrics.
pub fn correct(run: &MeasuredRun, trials: u32) -> (Archive, CorrectedMetrics) {
    let decoder = run.decoder();
    let genomes: Vec<Genome> = run.candidates.iter().map(|c| c.genome.clone()).collect();
    let controllers: Vec<Vec<Weights>> = genomes.iter().map(|g| decoder.controllers(g)).collect();
    let teams: Vec<Team> = controllers.iter().map(|c| team(c)).collect();
    let seeds = corrected_seeds(run.experiment.seed, trials);
    let scenes = TrialScenes::new(&run.experiment.scene, &run.experiment.training);
    let environments: Vec<Vec<u32>> = run
        .candidates
        .iter()
        .map(|c| c.environment.clone())
        .collect();
    let evaluations = evaluate_all_in(&scenes, &teams, |i| {
        (seeds.clone(), environments[i].clone())
    });
    let archive = reinserted(run.empty_archive(), &genomes, &environments, &evaluations);
    let metrics = CorrectedMetrics::of(&archive, trials, genomes.len());
    (archive, metrics)
}

/// Reads a run's `corrected.ron`, None when there is none.
pub fn read(run_dir: &Path) -> Result<Option<CorrectedMetrics>, FileError> {
    let path = run_dir.join(FILE);
    if !path.exists() {
        return Ok(None);
    }
    let (m, text): (CorrectedMetrics, String) = read_ron(&path)?;
    let problems: Vec<Problem> = m
        .problems()
        .into_iter()
        .map(|(field, message)| Problem::located(&text, field, message))
        .collect();
    FileError::unless(&path, problems, Some(m))
}

pub fn write(run_dir: &Path, metrics: &CorrectedMetrics) -> Result<()> {
    write_ron_atomic(&run_dir.join(FILE), metrics)
}

/// What `measure` did with one run.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Its corrected metrics were there already, with the same trials and simulation.
    Kept(CorrectedMetrics),
    Measured(CorrectedMetrics),
}

/// The corrected metrics of the finished run in `run_dir` on `trials` trials: those
/// already written when they were measured the same way, else measured and written. A
/// file measured otherwise is replaced only when `force`, else refused.
pub fn measure(run_dir: &Path, trials: u32, force: bool) -> Result<Outcome> {
    if let Some(m) = read(run_dir)? {
        if m.trials == trials && m.simulation_version == SIMULATION_VERSION {
            return Ok(Outcome::Kept(m));
        }
        if !force {
            anyhow::bail!(
                "{} holds corrected metrics on {} trials (simulation version {}); these would be on {trials} (version {SIMULATION_VERSION}): give --force to measure them again",
                run_dir.join(FILE).display(),
                m.trials,
                m.simulation_version
            );
        }
    }
    let run = MeasuredRun::read(run_dir)?;
    let (_, metrics) = correct(&run, trials);
    write(run_dir, &metrics)?;
    Ok(Outcome::Measured(metrics))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evo::metrics::GenerationMetrics;
    use crate::sim::{Descriptors, TrialOutcome};

    fn descriptors(d: [f64; 3]) -> Descriptors {
        Descriptors {
            dog_dog: d[0],
            dog_sheep: d[1],
            dog_pen: d[2],
        }
    }

    /// An evaluation whose every trial scores `fitness` with descriptors `d`.
    fn constant(fitness: f64, d: [f64; 3], seeds: &[u64]) -> Evaluation {
        Evaluation::from_trials(
            seeds
                .iter()
                .map(|&seed| TrialOutcome {
                    seed,
                    captured: 0,
                    score: fitness,
                    descriptors: descriptors(d),
                })
                .collect(),
        )
    }

    #[test]
    fn an_archive_of_elites_that_score_the_same_on_every_trial_keeps_its_raw_metrics() {
        let elites = [
            (0.7, [0.05, 0.5, 0.95]),
            (0.3, [0.5, 0.5, 0.5]),
            (0.123_456_789, [0.9, 0.1, 0.3]),
            (0.0, [0.3, 0.8, 0.6]),
            (1.0, [0.7, 0.7, 0.2]),
        ];
        let mut raw = Archive::new(9);
        for (k, &(f, d)) in elites.iter().enumerate() {
            let seeds = [k as u64 * 3, k as u64 * 3 + 1, k as u64 * 3 + 2];
            raw.insert(&Individual {
                genome: Genome::Weights(vec![f; 2]),
                fitness: f,
                descriptors: descriptors(d),
                seeds: seeds.to_vec(),
                environment: vec![],
            });
        }
        let seeds = corrected_seeds(7, DEFAULT_TRIALS);
        let genomes: Vec<Genome> = raw.elites().iter().map(|e| e.genome.clone()).collect();
        let evaluations: Vec<Evaluation> = raw
            .elites()
            .iter()
            .map(|e| constant(e.fitness, e.descriptors.as_array(), &seeds))
            .collect();
        let none = vec![vec![]; genomes.len()];
        let corrected = reinserted(Archive::new(9), &genomes, &none, &evaluations);
        let m = CorrectedMetrics::of(&corrected, DEFAULT_TRIALS, genomes.len());
        let r = GenerationMetrics::measure(1, 5, &[0.7, 0.3, 0.123_456_789, 0.0, 1.0], &raw, &[]);
        assert_eq!(m.archive_size, r.archive_size);
        assert_eq!(m.archive_size, 5);
        assert!((m.max_fitness - r.max_fitness).abs() < 1e-12);
        assert!((m.qd_score - r.qd_score).abs() < 1e-12);
        assert!((m.mean_fitness - r.mean_fitness).abs() < 1e-12);
        let cells = |a: &Archive| a.elites().iter().map(|e| e.cell).collect::<Vec<_>>();
        assert_eq!(
            cells(&corrected),
            cells(&raw),
            "every elite stays in its cell"
        );
    }

    #[test]
    fn a_lucky_elite_loses_its_cell_to_a_steadier_one_and_the_metrics_fall() {
        // Raw: two elites in different cells; re-evaluated, the lucky one scores less and
        // its mean descriptors move it into the steady one's cell, where it loses.
        let genomes = vec![Genome::Weights(vec![0.1]), Genome::Weights(vec![0.2])];
        let seeds = corrected_seeds(1, 4);
        let evaluations = vec![
            constant(0.6, [0.5, 0.5, 0.5], &seeds),
            constant(0.2, [0.51, 0.5, 0.5], &seeds),
        ];
        let a = reinserted(Archive::new(9), &genomes, &[vec![], vec![]], &evaluations);
        let m = CorrectedMetrics::of(&a, 4, 2);
        assert_eq!(m.archive_size, 1);
        assert_eq!(m.max_fitness, 0.6);
        assert_eq!(m.qd_score, 0.6);
        assert_eq!(
            a.elites()[0].seeds,
            seeds,
            "the elite keeps its re-evaluation's seeds"
        );
    }

    #[test]
    fn a_file_that_is_not_corrected_metrics_is_refused_by_field() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join(FILE),
            "(simulation_version: 2, trials: 30, candidates: 3, archive_size: 4, max_fitness: 1.5, mean_fitness: 0.2, qd_score: 0.5)",
        )
        .unwrap();
        let e = read(dir.path()).unwrap_err().to_string();
        assert!(
            e.contains("archive_size") && e.contains("4 cells filled by 3"),
            "{e}"
        );
        assert!(e.contains("max_fitness") && e.contains("1.5"), "{e}");
    }
}
