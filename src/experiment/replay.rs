//! Picking an archived elite to replay: the archive, the scene it was evaluated on (with
//! the environments its run's training drew), and for allocations the reference archive
//! its genome indexes — found beside the archive in its run directory, or given.

use super::run::archive::{ARCHIVE, load_archive_recorded};
use super::run::dir::RunDir;
use super::run::experiment::EXPERIMENT;
use super::run::reference::{REFERENCE, load_reference, reference_controllers};
use super::run::version::version_warning;
use super::scene_file::load_scene;
use crate::animation::Recording;
use crate::evo::genome::GenomeKind;
use crate::evo::genome::{Decoder, team};
use crate::evo::resampling::mean_of_evaluations;
use crate::evo::{Archive, Elite, Evaluation, Genome, Objective, evaluate_on};
use crate::sim::environment::{Training, TrialScenes};
use crate::sim::network::{GENES, Weights};
use crate::sim::perturbation::{Perturbation, PerturbedScene};
use crate::sim::{Descriptors, Scene, Simulator, TrialOutcome};
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};

/// Which elite of an archive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pick {
    Best,
    Cell([u32; 3]),
}

impl std::str::FromStr for Pick {
    type Err = String;
    /// "D,S,P" bin indices, e.g. "3,4,1" (under QED, the environment's levels first).
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        let bins: Result<Vec<u32>, _> = parts.iter().map(|p| p.parse::<u32>()).collect();
        match bins.as_deref() {
            Ok([d, s, p]) => Ok(Pick::Cell([*d, *s, *p])),
            _ => Err(format!(
                "`{s}` is not a cell: give three bin indices D,S,P such as 3,4,1 (under QED, the levels of its environment first)"
            )),
        }
    }
}

/// An archive with what it takes to run its elites.
#[derive(Clone)]
pub struct ReplaySource {
    pub archive_path: PathBuf,
    pub archive: Archive,
    pub scene: Scene,
    /// The file the scene was read from: a scene file, or the run's experiment.ron.
    pub scene_path: PathBuf,
    /// How the run's trials were set (fixed when the scene is given): under randomised
    /// training each recorded seed replays in the environment it drew, under QED in its
    /// elite's.
    pub training: Training,
    /// What the run made an evaluation's fitness of its trials' scores (the mean when the
    /// scene is given).
    pub objective: Objective,
    /// The reference controllers, for an archive of allocations.
    pub reference: Vec<Weights>,
    /// Trials per evaluation of the run the archive is from, when it is a run's own.
    pub trials_per_evaluation: Option<usize>,
    /// The simulation version that scored the elites, when the archive (or its run)
    /// records it.
    pub simulation_version: Option<u32>,
}

impl ReplaySource {
    /// A warning, naming both versions, when the archive's elites were scored by another
    /// simulation version than this build's.
    pub fn version_warning(&self) -> Option<String> {
        let v = self.simulation_version?;
        version_warning(&self.archive_path.display().to_string(), v)
    }

    /// `scene` overrides the scene of the run directory the archive is in.
    pub fn open(archive_path: &Path, scene: Option<&Path>) -> Result<Self> {
        let dir = archive_path.parent().unwrap_or(Path::new("."));
        let run = RunDir::new(dir);
        // A run's own archive is held to its run (grid, genomes, seeds); any other archive
        // to what an archive is.
        let own_archive =
            archive_path.file_name() == Some(ARCHIVE.as_ref()) && run.file(EXPERIMENT).exists();
        let (archive, trials_per_evaluation, simulation_version) = if own_archive {
            let trials = run.experiment()?.settings.trials as usize;
            let (archive, written_by) = run.archive_written_by()?;
            (archive, Some(trials), Some(written_by))
        } else {
            let (archive, version) = load_archive_recorded(archive_path)?;
            (archive, None, version)
        };
        let (scene, scene_path, training, objective) = match scene {
            Some(p) => (
                load_scene(p)?,
                p.to_path_buf(),
                Training::Fixed,
                Objective::Mean,
            ),
            None => {
                if !run.file(EXPERIMENT).exists() {
                    bail!(
                        "{} has no {EXPERIMENT} beside it to say which scene its elites were evaluated on: give --scene",
                        archive_path.display()
                    );
                }
                let e = run.experiment()?;
                (e.scene, run.file(EXPERIMENT), e.training, e.objective)
            }
        };
        let allocations = archive
            .elites()
            .iter()
            .any(|e| matches!(e.genome, Genome::Allocation(_)));
        let reference = if allocations {
            let path = dir.join(REFERENCE);
            let r = load_reference(&path).with_context(|| {
                format!(
                    "{} holds allocations: the reference archive they index must be beside it",
                    archive_path.display()
                )
            })?;
            reference_controllers(&r)?
        } else {
            Vec::new()
        };
        let source = ReplaySource {
            archive_path: archive_path.to_path_buf(),
            archive,
            scene,
            scene_path,
            training,
            objective,
            reference,
            trials_per_evaluation,
            simulation_version,
        };
        for e in source.archive.elites() {
            source.check(e)?;
        }
        Ok(source)
    }

    /// The genome must fit the scene: one controller, one per dog, or one index per dog.
    fn check(&self, e: &Elite) -> Result<()> {
        let dogs = self.scene.dogs.count as usize;
        let ok = match &e.genome {
            Genome::Weights(w) => w.len() == GENES || w.len() == GENES * dogs,
            Genome::Allocation(a) => {
                a.len() == dogs && a.iter().all(|&k| (k as usize) < self.reference.len())
            }
        };
        if !ok {
            bail!(
                "the elite in cell {:?} of {} does not fit the scene `{}` ({} dogs)",
                e.cell,
                self.archive_path.display(),
                self.scene.name,
                dogs
            );
        }
        Ok(())
    }

    pub fn pick(&self, pick: Pick) -> Result<&Elite> {
        match pick {
            Pick::Best => self
                .archive
                .best()
                .with_context(|| format!("{} is empty", self.archive_path.display())),
            Pick::Cell(cell) => self.archive.get(cell).with_context(|| {
                format!(
                    "cell {},{},{} of {} is empty ({} cells are filled)",
                    cell[0],
                    cell[1],
                    cell[2],
                    self.archive_path.display(),
                    self.archive.size()
                )
            }),
        }
    }

    /// The controllers of an elite's swarm: one, or one per dog.
    pub fn controllers(&self, elite: &Elite) -> Vec<Weights> {
        let kind = match &elite.genome {
            Genome::Allocation(_) => GenomeKind::Allocation,
            Genome::Weights(w) if w.len() == GENES => GenomeKind::Homogeneous,
            Genome::Weights(_) => GenomeKind::Heterogeneous,
        };
        Decoder {
            kind,
            dogs: self.scene.dogs.count as usize,
            reference: &self.reference,
        }
        .controllers(&elite.genome)
    }

    /// What a replay of an elite's recorded seeds gives for its record: an elite that a
    /// re-sampling run re-evaluated holds one block of seeds per evaluation, and its record
    /// is the running mean over those evaluations (docs/MODEL.md §9), which rounds apart
    /// from the mean over all its trials.
    /// Each evaluation's fitness is the run's objective of its trials' scores.
    pub fn as_recorded(&self, replayed: &Evaluation) -> (f64, Descriptors) {
        let scored = |trials: &[TrialOutcome]| {
            self.objective
                .scored(Evaluation::from_trials(trials.to_vec()))
        };
        match self.trials_per_evaluation {
            Some(t) if replayed.trials.len() > t && replayed.trials.len().is_multiple_of(t) => {
                let evaluations: Vec<Evaluation> = replayed.trials.chunks(t).map(scored).collect();
                mean_of_evaluations(&evaluations)
            }
            _ => {
                let e = scored(&replayed.trials);
                (e.fitness, e.descriptors)
            }
        }
    }

    /// What `elite`'s trial of `seed` was run under when the run evaluated it: the
    /// environment its seed draws under randomised training, the elite's own under QED;
    /// None for the scene as it is.
    pub fn environment_of(&self, elite: &Elite, seed: u64) -> Option<Perturbation> {
        self.training.environment_of(seed, &elite.environment)
    }

    /// One of the elite's trials recorded step by step for an animation: from `seed`,
    /// under `perturbation` (None: as the run evaluated it, in the environment its
    /// training drew for the seed).
    pub fn record(
        &self,
        elite: &Elite,
        seed: u64,
        perturbation: Option<&Perturbation>,
    ) -> Recording {
        let drawn = match perturbation {
            Some(_) => None,
            None => self.environment_of(elite, seed),
        };
        let perturbed = PerturbedScene::of(&self.scene, perturbation.or(drawn.as_ref()));
        let [d, s, p] = elite.cell;
        let mut title = format!(
            "elite of cell ({d}, {s}, {p}), fitness {:.3}: seed {seed}",
            elite.fitness
        );
        if let Some(environment) = &drawn {
            title.push_str(&format!(", in training environment {}", environment.name));
        }
        let controllers = self.controllers(elite);
        Recording::record(
            &perturbed,
            team(&controllers),
            seed,
            elite
                .genome
                .controller_of_dog(self.scene.dogs.count as usize),
            title,
        )
    }

    /// The elite's trials again, on the given seeds, by the evaluator, each in the scene
    /// the run's training gave it.
    pub fn replay(&self, elite: &Elite, seeds: &[u64]) -> Evaluation {
        let controllers = self.controllers(elite);
        let scenes = TrialScenes::new(&self.scene, &self.training);
        let team = team(&controllers);
        evaluate_on(seeds, |s| scenes.run_trial(team, s, &elite.environment))
    }

    /// The elite's trials again, each run by `trial` (another driver of the same model,
    /// such as the workbench's headless ECS app) under the environment the run's training
    /// drew for it (`Perturbation::none()` for the scene as it is).
    pub fn replay_with(
        &self,
        elite: &Elite,
        seeds: &[u64],
        trial: impl Fn(&Simulator, &[Weights], u64, &Perturbation) -> TrialOutcome,
    ) -> Evaluation {
        let controllers = self.controllers(elite);
        let sim = Simulator::new(&self.scene);
        Evaluation::from_trials(
            seeds
                .iter()
                .map(|&s| {
                    let environment = self
                        .environment_of(elite, s)
                        .unwrap_or_else(Perturbation::none);
                    trial(&sim, &controllers, s, &environment)
                })
                .collect(),
        )
    }
}
