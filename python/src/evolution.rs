//! `sheepdog.Evolution`: the tool's own algorithms (SHOM … AMHET, with re-sampling)
//! through the ask–tell loop, so a Python loop can run them, evaluate as it likes, and save
//! the run as `sheepdog evolve` would have written it.

use crate::errors::{bad, refused};
use crate::evaluate::{as_dict, set_matrix};
use crate::run_state::RunState;
use crate::scene::Scene;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use sheepdog::evo::{Algorithm, Ask, Objective, Resampling, Score, evaluate_asked};
use sheepdog::experiment::environment_file::load_environments;
use sheepdog::experiment::experiment_file::default_settings;
use sheepdog::experiment::overrides::Overrides;
use sheepdog::experiment::run::reference::{load_reference, reference_controllers};
use sheepdog::experiment::scene_file::load_named_scene;
use sheepdog::experiment::{Experiment, load_experiment};
use sheepdog::sim::Descriptors;
use sheepdog::sim::environment::Training;
use std::path::PathBuf;

#[pyclass(module = "sheepdog", name = "Evolution")]
pub struct PyEvolution {
    state: RunState,
    /// The ask of the generation under way, until it is told.
    pending: Option<Ask>,
}

#[pymethods]
impl PyEvolution {
    /// An experiment file, or a scene and an algorithm (with the study's settings), and
    /// the changes `sheepdog evolve`'s flags make: `training` (an environment file:
    /// randomised training, with common environments unless `per_trial`) or `qed` (an
    /// environment file: QED, for mhom and mhet), `training_trials` and `objective`.
    #[new]
    #[pyo3(signature = (experiment=None, *, scene=None, algorithm=None, reference=None, seed=None, population=None, generations=None, evaluations=None, resampling=None, training=None, qed=None, per_trial=false, training_trials=None, objective=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        experiment: Option<PathBuf>,
        scene: Option<Bound<'_, PyAny>>,
        algorithm: Option<&str>,
        reference: Option<PathBuf>,
        seed: Option<u64>,
        population: Option<u32>,
        generations: Option<u32>,
        evaluations: Option<u64>,
        resampling: Option<&str>,
        training: Option<PathBuf>,
        qed: Option<PathBuf>,
        per_trial: bool,
        training_trials: Option<u32>,
        objective: Option<&str>,
    ) -> PyResult<Self> {
        let objective = objective
            .map(|o| o.parse::<Objective>().map_err(|e| bad("objective", e)))
            .transpose()?;
        let resampling = resampling
            .map(|r| r.parse::<Resampling>().map_err(|e| bad("resampling", e)))
            .transpose()?;
        let named = experiment.is_none();
        let base = match (experiment, scene, algorithm) {
            (Some(path), None, None) => {
                load_experiment(&path).map_err(|e| refused("experiment", e))?
            }
            (None, Some(scene), Some(algorithm)) => {
                let scene = match scene.extract::<PyRef<Scene>>() {
                    Ok(s) => s.unperturbed("scene")?.clone(),
                    Err(_) => {
                        let name: PathBuf = scene.extract().map_err(|_| {
                            bad(
                                "scene",
                                "give a sheepdog.Scene, a shipped scene's name or a scene file",
                            )
                        })?;
                        load_named_scene(&name.to_string_lossy())
                            .map_err(|e| refused("scene", e))?
                    }
                };
                let algorithm: Algorithm = algorithm.parse().map_err(|e| bad("algorithm", e))?;
                let r = resampling.unwrap_or(Resampling::Never);
                Experiment::named(algorithm, r, 1, default_settings(), scene)
            }
            (Some(_), _, _) => {
                return Err(bad(
                    "experiment",
                    "give an experiment file, or scene and algorithm, not both",
                ));
            }
            _ => {
                return Err(bad(
                    "experiment",
                    "give an experiment file, or scene and algorithm",
                ));
            }
        };
        let grid = |argument: &str, path: &PathBuf| {
            load_environments(Some(path), &[&base.scene]).map_err(|e| refused(argument, e))
        };
        let training = match (training, qed) {
            (Some(_), Some(_)) => {
                return Err(bad("qed", "give training (randomised) or qed, not both"));
            }
            (Some(path), None) => {
                let grid = grid("training", &path)?;
                Some(match per_trial {
                    true => Training::RandomisedPerTrial(grid),
                    false => Training::RandomisedCommon(grid),
                })
            }
            (None, Some(path)) => Some(Training::Qed(grid("qed", &path)?)),
            (None, None) => None,
        };
        let trained = named && training.is_some();
        let overrides = Overrides {
            population,
            generations,
            evaluations,
            resampling,
            seed,
            training,
            training_trials,
            objective,
        };
        let mut experiment = overrides
            .apply(base)
            .map_err(|(field, message)| bad(&field, message))?;
        if trained {
            experiment = experiment.named_by_training();
        }
        let reference = reference
            .map(|p| load_reference(&p).map_err(|e| refused("reference", e)))
            .transpose()?;
        let controllers = match &reference {
            Some(r) => reference_controllers(r).map_err(|e| refused("reference", e))?,
            None => Vec::new(),
        };
        Ok(PyEvolution {
            state: RunState::new(experiment, reference, controllers)?,
            pending: None,
        })
    }

    /// The run a directory holds (as `sheepdog evolve` or `save` wrote it), to go on with;
    /// every file checked as `sheepdog evolve --resume` checks them.
    #[staticmethod]
    fn resume(dir: PathBuf) -> PyResult<Self> {
        Ok(PyEvolution {
            state: RunState::resumed(&dir)?,
            pending: None,
        })
    }

    /// What the generation under way asks to have evaluated: a dict of `generation`,
    /// `genomes` (n, 110 × controllers: each swarm's controllers, decoded),
    /// `seeds` (n, trials), `environments` (n, dimensions: under QED the levels every trial
    /// of swarm i runs in; (n, 0) otherwise) and `reevaluation` (re-sampled elites rather
    /// than offspring). Asking again before telling asks the same.
    fn ask<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        if self.finished() {
            return Err(bad("ask", "the run is finished"));
        }
        let ask = match &self.pending {
            Some(a) => a.clone(),
            None => self.state.evolution.ask(&self.state.setup()),
        };
        let setup = self.state.setup();
        let decoder = setup.decoder();
        let swarms: Vec<Vec<f64>> = ask
            .genomes()
            .iter()
            .map(|g| decoder.controllers(g).iter().flatten().copied().collect())
            .collect();
        let width = swarms.first().map_or(0, Vec::len);
        let n = swarms.len();
        let trials = ask.seeds().first().map_or(0, Vec::len);
        let d = PyDict::new(py);
        d.set_item("generation", ask.generation())?;
        d.set_item("reevaluation", ask.is_reevaluation())?;
        set_matrix(&d, "genomes", (n, width), swarms.concat())?;
        set_matrix(&d, "seeds", (n, trials), ask.seeds().concat())?;
        let dimensions = ask.environments().first().map_or(0, Vec::len);
        set_matrix(
            &d,
            "environments",
            (n, dimensions),
            ask.environments().concat(),
        )?;
        self.pending = Some(ask);
        Ok(d)
    }

    /// The evaluations of the last ask: `fitness` (n,) and `descriptors` (n, 3), each in
    /// [0, 1], row i that of swarm i on its seeds. Returns whether the generation is done
    /// (False: it asks again, to re-sample elites).
    fn tell(
        &mut self,
        fitness: PyReadonlyArray1<f64>,
        descriptors: PyReadonlyArray2<f64>,
    ) -> PyResult<bool> {
        let Some(ask) = self.pending.take() else {
            return Err(bad("tell", "nothing was asked: call ask() first"));
        };
        let f = fitness.as_array();
        let d = descriptors.as_array();
        let n = ask.genomes().len();
        let problem = if f.len() != n {
            Some((
                "fitness",
                format!("has {} values for the {n} swarms asked", f.len()),
            ))
        } else if d.dim() != (n, 3) {
            Some((
                "descriptors",
                format!(
                    "has shape {:?}; the {n} swarms asked need ({n}, 3)",
                    d.dim()
                ),
            ))
        } else {
            None
        };
        if let Some((argument, message)) = problem {
            self.pending = Some(ask);
            return Err(bad(argument, message));
        }
        let scores: Vec<Score> = (0..n)
            .map(|i| Score {
                fitness: f[i],
                descriptors: Descriptors {
                    dog_dog: d[(i, 0)],
                    dog_sheep: d[(i, 1)],
                    dog_pen: d[(i, 2)],
                },
            })
            .collect();
        match self.state.tell(ask.clone(), &scores) {
            Ok(next) => {
                let done = next.is_none();
                self.pending = next;
                Ok(done)
            }
            Err(e) => {
                self.pending = Some(ask);
                Err(e)
            }
        }
    }

    /// The last ask evaluated by the tool itself, as `advance` evaluates it: each swarm on
    /// its seeds and, under training or QED, every trial in its environment. Not told:
    /// `tell` it, or what is made of it. As `evaluate` gives evaluations.
    fn evaluate_asked<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let Some(ask) = self.pending.clone() else {
            return Err(bad("evaluate_asked", "nothing was asked: call ask() first"));
        };
        let setup = self.state.setup();
        let evaluations = py.detach(|| evaluate_asked(&setup, &ask));
        as_dict(py, &evaluations)
    }

    /// One whole generation evaluated by the tool itself, as `sheepdog evolve` runs it.
    /// Returns the last evaluations as `evaluate` gives them.
    fn advance<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        if self.finished() {
            return Err(bad("advance", "the run is finished"));
        }
        loop {
            let ask = match self.pending.take() {
                Some(a) => a,
                None => self.state.evolution.ask(&self.state.setup()),
            };
            let setup = self.state.setup();
            let evaluations = py.detach(|| evaluate_asked(&setup, &ask));
            let scores: Vec<Score> = evaluations.iter().map(Score::of).collect();
            self.pending = self.state.tell(ask, &scores)?;
            if self.pending.is_none() {
                return as_dict(py, &evaluations);
            }
        }
    }

    #[getter]
    fn finished(&self) -> bool {
        self.state.evolution.finished(&self.state.setup())
    }

    /// Generations done (0 before the first is told).
    #[getter]
    fn generation(&self) -> u32 {
        self.state.evolution.generation
    }

    #[getter]
    fn evaluations(&self) -> u64 {
        self.state.evolution.evaluations
    }

    /// The scene the run evolves on.
    #[getter]
    fn scene(&self) -> Scene {
        Scene {
            scene: self.state.experiment.scene.clone(),
            perturbation: None,
        }
    }

    #[getter]
    fn name(&self) -> String {
        self.state.experiment.name.clone()
    }

    fn metrics_csv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        Ok(PyBytes::new(py, &self.state.metrics_csv()?))
    }

    fn archive_csv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        Ok(PyBytes::new(py, &self.state.archive_csv()?))
    }

    /// Writes the run as `sheepdog evolve --out dir` does: experiment.ron, checkpoint.ron
    /// and metrics.csv, and once finished population.ron and archive.ron.
    #[pyo3(signature = (dir, overwrite=false))]
    fn save(&self, dir: PathBuf, overwrite: bool) -> PyResult<()> {
        // An unanswered first ask changes nothing; a re-evaluation waits on told offspring.
        if self.pending.as_ref().is_some_and(Ask::is_reevaluation) {
            return Err(bad(
                "save",
                "the generation under way asks to re-evaluate elites: tell it before saving",
            ));
        }
        self.state.save(&dir, &self.state.experiment, overwrite)
    }
}
