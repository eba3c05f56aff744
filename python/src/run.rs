//! `sheepdog.Run`: a search run elsewhere (pyribs' emitters, DEAP, one's own) recorded as
//! a run of the tool. Each batch of genomes it is given is evaluated here, on the trial
//! seeds of that batch's generation, and kept as MAP-Elites keeps offspring, so the run
//! directory it saves is one that `replay`, `export`, the workbench and `report` take,
//! and `replay` reproduces every recorded fitness.

use crate::errors::bad;
use crate::evaluate::{as_dict, swarms};
use crate::run_state::RunState;
use crate::scene::Scene;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use sheepdog::evo::{Algorithm, Genome, Resampling, Score, SearchName, evaluate_asked};
use sheepdog::experiment::Experiment;
use sheepdog::experiment::experiment_file::{default_settings, name_problem};
use sheepdog::sim::network::GENES;
use std::path::PathBuf;

#[pyclass(module = "sheepdog", name = "Run")]
pub struct PyRun {
    scene: sheepdog::sim::Scene,
    seed: u64,
    trials: u32,
    bins: u32,
    name: String,
    search: SearchName,
    /// From the first batch on: the run, whose population is the first batch's size.
    state: Option<RunState>,
}

#[pymethods]
impl PyRun {
    #[new]
    #[pyo3(signature = (scene, *, search="outside", seed=1, trials=3, bins=9, name=None))]
    fn new(
        scene: PyRef<Scene>,
        search: &str,
        seed: u64,
        trials: u32,
        bins: u32,
        name: Option<String>,
    ) -> PyResult<Self> {
        let scene = scene.unperturbed("scene")?.clone();
        let search = SearchName::new(search).map_err(|e| bad("search", e))?;
        let name =
            name.unwrap_or_else(|| format!("{}-{}", search.as_str().to_lowercase(), scene.name));
        if let Some(problem) = name_problem(&name) {
            return Err(bad("name", problem));
        }
        if trials == 0 {
            return Err(bad("trials", "must be at least 1"));
        }
        if !(1..=1000).contains(&bins) {
            return Err(bad("bins", format!("{bins} bins per axis: from 1 to 1000")));
        }
        Ok(PyRun {
            scene,
            seed,
            trials,
            bins,
            name,
            search,
            state: None,
        })
    }

    /// Evaluates a batch, (n, 110) or (n, 110 × dogs) weights in [−1, 1], as the run's
    /// next generation; every batch has the first one's size. Returns what `evaluate`
    /// returns.
    fn evaluate<'py>(
        &mut self,
        py: Python<'py>,
        genomes: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let dogs = self.scene.dogs.count as usize;
        let controllers = swarms(&genomes, dogs, "genomes")?;
        let (n, width) = genomes.as_array().dim();
        if self.state.is_none() {
            let algorithm = if width == GENES {
                Algorithm::MHOM
            } else {
                Algorithm::MHET
            };
            let mut settings = default_settings();
            settings.population = n as u32;
            settings.trials = self.trials;
            settings.bins = self.bins;
            settings.generations = u32::MAX;
            let experiment = Experiment {
                name: self.name.clone(),
                algorithm,
                resampling: Resampling::Never,
                search: Some(self.search),
                training: Default::default(),
                objective: Default::default(),
                seed: self.seed,
                settings,
                scene: self.scene.clone(),
            };
            self.state = Some(RunState::new(experiment, None, Vec::new())?);
        }
        let state = self.state.as_mut().expect("started above");
        let s = &state.experiment.settings;
        let wanted = match state.experiment.algorithm == Algorithm::MHOM {
            true => GENES,
            false => GENES * dogs,
        };
        if n != s.population as usize || width != wanted {
            return Err(bad(
                "genomes",
                format!(
                    "has shape ({n}, {width}); this run's batches are ({}, {wanted}), as its first was",
                    s.population
                ),
            ));
        }
        let genomes: Vec<Genome> = controllers
            .iter()
            .map(|c| Genome::Weights(c.iter().flatten().copied().collect()))
            .collect();
        let setup = state.setup();
        let ask = state.evolution.ask_for(&setup, genomes);
        let evaluations = py.detach(|| evaluate_asked(&setup, &ask));
        let scores: Vec<Score> = evaluations.iter().map(Score::of).collect();
        state.tell(ask, &scores)?;
        as_dict(py, &evaluations)
    }

    /// Batches evaluated.
    #[getter]
    fn generation(&self) -> u32 {
        self.state.as_ref().map_or(0, |s| s.evolution.generation)
    }

    #[getter]
    fn evaluations(&self) -> u64 {
        self.state.as_ref().map_or(0, |s| s.evolution.evaluations)
    }

    fn metrics_csv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        Ok(PyBytes::new(py, &self.started("metrics")?.metrics_csv()?))
    }

    fn archive_csv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        Ok(PyBytes::new(py, &self.started("archive")?.archive_csv()?))
    }

    /// Writes the run as a finished run of as many generations as batches were evaluated.
    #[pyo3(signature = (dir, overwrite=false))]
    fn save(&self, dir: PathBuf, overwrite: bool) -> PyResult<()> {
        let state = self.started("save")?;
        let mut experiment = state.experiment.clone();
        experiment.settings.generations = state.evolution.generation;
        state.save(&dir, &experiment, overwrite)
    }
}

impl PyRun {
    fn started(&self, what: &str) -> PyResult<&RunState> {
        self.state
            .as_ref()
            .ok_or_else(|| bad(what, "nothing evaluated yet: give the run a batch first"))
    }
}
