//! The run directories the analysis reads, below every measurement that reads them: which
//! are under a results directory (one run, an experiment's runs, or a study's), which of
//! them are finished, and a finished run read for measuring (its experiment, the
//! candidates a measurement may choose from, and its reference controllers).

use crate::animation::Recording;
use crate::evo::Keeps;
use crate::evo::genome::GenomeKind;
use crate::evo::genome::{Decoder, team};
use crate::evo::{Archive, Genome};
use crate::experiment::Experiment;
use crate::experiment::run::dir::{RunDir, RunStatus};
use crate::experiment::run::experiment::EXPERIMENT;
use crate::experiment::run::reference::reference_controllers;
use crate::sim::Descriptors;
use crate::sim::network::Weights;
use crate::sim::perturbation::{Perturbation, PerturbedScene};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// What a results directory holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// One run (`sheepdog evolve --out DIR`).
    Run,
    /// The runs of one experiment (`DIR/run-<k>/`), or runs side by side (`DIR/<run>/`).
    Experiment,
    /// A study's runs (`DIR/<experiment>/run-<k>/`, as `batch` writes them).
    Study,
}

/// A run directory: it holds an experiment, or is named `run-<k>` (a run not started yet).
fn is_run(dir: &Path) -> bool {
    dir.join(EXPERIMENT).exists() || run_number(dir).is_some()
}

fn run_number(dir: &Path) -> Option<u64> {
    dir.file_name()?
        .to_str()?
        .strip_prefix("run-")?
        .parse()
        .ok()
}

/// The directories in `dir`, in name order, `run-<k>` by k.
fn subdirectories(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read the results directory {}", dir.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    v.sort_by_key(|p| (run_number(p).is_none(), run_number(p), p.clone()));
    Ok(v)
}

/// The run directories under `dir`: `dir` itself when it is one, else its subdirectories
/// that are runs (an experiment's, or runs side by side), else theirs (a study).
pub fn run_dirs(dir: &Path) -> Result<Vec<PathBuf>> {
    Ok(layout(dir)?.1)
}

/// What `dir` is, and the run directories under it (`run_dirs`).
pub fn layout(dir: &Path) -> Result<(Scope, Vec<PathBuf>)> {
    if is_run(dir) {
        return Ok((Scope::Run, vec![dir.to_path_buf()]));
    }
    let mut runs = Vec::new();
    let mut nested = false;
    for sub in subdirectories(dir)? {
        if is_run(&sub) {
            runs.push(sub);
        } else {
            // An experiment's directory, or one of no runs (a report written here).
            let inner: Vec<PathBuf> = subdirectories(&sub)?
                .into_iter()
                .filter(|r| is_run(r))
                .collect();
            nested |= !inner.is_empty();
            runs.extend(inner);
        }
    }
    let scope = if nested {
        Scope::Study
    } else {
        Scope::Experiment
    };
    Ok((scope, runs))
}

/// What a directory holds to measure: finished runs, and runs left out (with why).
pub struct Found {
    pub finished: Vec<PathBuf>,
    pub unfinished: Vec<(PathBuf, String)>,
}

/// The runs under `dir` (`run_dirs`): `dir` itself when it is a run directory,
/// else every `<experiment>/run-<k>/` under it (a study) or `run-<k>/` (an experiment).
pub fn find_runs(dir: &Path) -> Result<Found> {
    let candidates = run_dirs(dir)?;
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

/// A run's number, from its directory's name (`run-<k>`); 0 for a directory named otherwise
/// (a run `sheepdog evolve` wrote).
pub fn run_index(run_dir: &Path) -> u32 {
    run_number(run_dir)
        .and_then(|k| u32::try_from(k).ok())
        .unwrap_or(0)
}

/// A warning, naming both versions, when the finished run in `dir` was evolved by another
/// simulation version than this build's: its records (fitness, descriptors) are of trials
/// that come out differently here.
pub fn version_warning(dir: &Path) -> Result<Option<String>> {
    let v = RunDir::new(dir).simulation_version()?;
    Ok(crate::experiment::run::version::version_warning(
        &format!("the run in {}", dir.display()),
        v,
    ))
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
    /// Under QED, its cell's environment (docs/MODEL.md §19); empty otherwise.
    pub environment: Vec<u32>,
    pub label: String,
    /// Trials behind its recorded fitness (more than one evaluation's when re-sampled).
    pub trials: u32,
}

impl MeasuredRun {
    /// Reads a finished run directory; its run number comes from its name (`run-<k>`).
    pub fn read(dir: &Path) -> Result<Self> {
        let rd = RunDir::new(dir);
        let experiment = rd.experiment()?;
        let run = run_index(dir);
        let reference = match experiment.algorithm.genome_kind() {
            GenomeKind::Allocation => reference_controllers(&rd.reference()?)
                .with_context(|| format!("the reference archive of {}", dir.display()))?,
            _ => Vec::new(),
        };
        let candidates: Vec<Candidate> = match experiment.algorithm.keeps() {
            Keeps::Archive => rd
                .archive()?
                .elites()
                .iter()
                .map(|e| Candidate {
                    genome: e.genome.clone(),
                    fitness: e.fitness,
                    descriptors: e.descriptors,
                    environment: e.environment.clone(),
                    label: format!("cell {}-{}-{}", e.cell[0], e.cell[1], e.cell[2]),
                    trials: e.seeds.len() as u32,
                })
                .collect(),
            Keeps::Population => rd
                .population()?
                .iter()
                .enumerate()
                .map(|(k, i)| Candidate {
                    genome: i.genome.clone(),
                    fitness: i.fitness,
                    descriptors: i.descriptors,
                    environment: Vec::new(),
                    label: format!("member {k}"),
                    trials: i.seeds.len() as u32,
                })
                .collect(),
        };
        Self::from_parts(dir, experiment, run, candidates, reference)
    }

    /// A run of `experiment` numbered `run` whose candidates are `candidates`, allocations
    /// indexing `reference` (empty for other genomes); refused when it has no candidate or
    /// a genome does not fit the experiment's swarm.
    pub fn from_parts(
        dir: &Path,
        experiment: Experiment,
        run: u32,
        candidates: Vec<Candidate>,
        reference: Vec<Weights>,
    ) -> Result<Self> {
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

    /// An empty archive of the run's grid (under QED, indexed by its environments).
    pub fn empty_archive(&self) -> Archive {
        Archive::for_training(self.experiment.settings.bins, &self.experiment.training)
    }

    pub fn decoder(&self) -> Decoder<'_> {
        Decoder {
            kind: self.experiment.algorithm.genome_kind(),
            dogs: self.experiment.scene.dogs.count as usize,
            reference: &self.reference,
        }
    }

    /// Candidate `c`'s trial from `seed`, under `perturbation` (None: the scene as it
    /// evolved in), recorded for an animation.
    pub fn record(
        &self,
        c: usize,
        perturbation: Option<&Perturbation>,
        seed: u64,
        title: String,
    ) -> Recording {
        let scene = &self.experiment.scene;
        let perturbed = PerturbedScene::of(scene, perturbation);
        let genome = &self.candidates[c].genome;
        let controllers = self.decoder().controllers(genome);
        let of_dog = genome.controller_of_dog(scene.dogs.count as usize);
        Recording::record(&perturbed, team(&controllers), seed, of_dog, title)
    }

    /// The candidate a robustness row names (`champion`, `cell D-S-P`, `member k`), the
    /// row's champion being the one it names `champion` (see `row_champion`).
    pub fn labelled(&self, label: &str, champion: &str) -> Option<usize> {
        if label == "champion" {
            return Some(self.row_champion(champion));
        }
        self.candidates.iter().position(|c| c.label == label)
    }

    /// The champion a robustness row names by its label (`cell D-S-P`, `member k`): the
    /// one its rule chose (docs/MODEL.md §15); rows measured before they named it, whose
    /// label is empty, had the candidate of highest recorded fitness.
    pub fn row_champion(&self, champion: &str) -> usize {
        self.candidates
            .iter()
            .position(|c| !champion.is_empty() && c.label == champion)
            .unwrap_or_else(|| self.champion())
    }

    /// The champion: the candidate of highest recorded fitness, the first of equals.
    /// Under QED, of those whose cell is the unperturbed environment (level 0 of every
    /// dimension), unless no elite holds it (docs/MODEL.md §19).
    pub fn champion(&self) -> usize {
        let unperturbed = |c: &Candidate| c.environment.iter().all(|&l| l == 0);
        let eligible: Vec<usize> = match self.experiment.training.qed_grid() {
            Some(_) if self.candidates.iter().any(unperturbed) => (0..self.candidates.len())
                .filter(|&k| unperturbed(&self.candidates[k]))
                .collect(),
            _ => (0..self.candidates.len()).collect(),
        };
        let mut best = eligible[0];
        for &k in &eligible {
            if self.candidates[k].fitness > self.candidates[best].fitness {
                best = k;
            }
        }
        best
    }
}

/// The difficulties in the study's order, then any others by name.
pub fn difficulty_rank(name: &str) -> (usize, String) {
    let known = ["easy", "medium", "difficult"];
    (
        known.iter().position(|k| *k == name).unwrap_or(known.len()),
        name.to_string(),
    )
}
