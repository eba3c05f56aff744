//! What `sheepdog.Evolution` and `sheepdog.Run` hold: a run's experiment and state, driven
//! one generation at a time through the ask–tell loop, and written as a run directory
//! exactly as `sheepdog evolve` writes one.

use crate::errors::{bad, refused};
use pyo3::PyResult;
use sheepdog::evo::{Archive, Ask, Evolution, Score, Setup};
use sheepdog::experiment::Experiment;
use sheepdog::experiment::export::Exported;
use sheepdog::experiment::run::checkpoint::CHECKPOINT;
use sheepdog::experiment::run::dir::RunDir;
use sheepdog::experiment::run::metrics::{MetricsRow, metrics_csv};
use sheepdog::experiment::run::reference::reference_controllers;
use sheepdog::sim::environment::TrialScenes;
use sheepdog::sim::network::Weights;
use std::path::Path;
use std::time::Instant;

pub struct RunState {
    pub experiment: Experiment,
    pub reference: Option<Archive>,
    pub controllers: Vec<Weights>,
    pub scenes: TrialScenes,
    pub evolution: Evolution,
    pub history: Vec<MetricsRow>,
    clock: Instant,
    /// The wall time a resumed run had taken before.
    elapsed_before: f64,
}

impl RunState {
    pub fn new(
        experiment: Experiment,
        reference: Option<Archive>,
        controllers: Vec<Weights>,
    ) -> PyResult<Self> {
        let scenes = TrialScenes::new(&experiment.scene, &experiment.training);
        let setup = setup_of(&experiment, &scenes, &controllers);
        if let Some(problem) = setup.problem() {
            return Err(bad("experiment", problem));
        }
        let evolution = Evolution::new(&setup);
        Ok(RunState {
            experiment,
            reference,
            controllers,
            scenes,
            evolution,
            history: Vec::new(),
            clock: Instant::now(),
            elapsed_before: 0.0,
        })
    }

    /// A run read back from its directory, to go on with.
    pub fn resumed(dir: &Path) -> PyResult<Self> {
        let (experiment, reference, evolution, history) =
            RunDir::new(dir).resumed().map_err(|e| refused("dir", e))?;
        let controllers = match &reference {
            Some(r) => reference_controllers(r).map_err(|e| refused("dir", e))?,
            None => Vec::new(),
        };
        let mut state = RunState::new(experiment, reference, controllers)?;
        state.elapsed_before = history.last().map_or(0.0, |r| r.elapsed_s);
        state.evolution = evolution;
        state.history = history;
        Ok(state)
    }

    pub fn setup(&self) -> Setup<'_> {
        setup_of(&self.experiment, &self.scenes, &self.controllers)
    }

    /// Tells `ask` its scores; once the generation is done, records its metrics.
    /// Returns the generation's next ask, if it has one.
    pub fn tell(&mut self, ask: Ask, scores: &[Score]) -> PyResult<Option<Ask>> {
        let setup = setup_of(&self.experiment, &self.scenes, &self.controllers);
        let next = self
            .evolution
            .tell(&setup, ask, scores)
            .map_err(|e| bad("tell", e))?;
        if next.is_none() {
            let metrics = self.evolution.metrics(&setup);
            self.history.push(MetricsRow {
                metrics,
                elapsed_s: self.elapsed_before + self.clock.elapsed().as_secs_f64(),
            });
        }
        Ok(next)
    }

    /// The metrics so far as the bytes of `metrics.csv`.
    pub fn metrics_csv(&self) -> PyResult<Vec<u8>> {
        metrics_csv(&self.history).map_err(|e| refused("metrics", e))
    }

    /// The archive so far as the bytes of `sheepdog export --csv`.
    pub fn archive_csv(&self) -> PyResult<Vec<u8>> {
        Exported::Archive(self.evolution.archive.clone())
            .csv()
            .map_err(|e| refused("archive", e))
    }

    /// Writes the run to `dir`, refusing to replace another run unless `overwrite`.
    pub fn save(&self, dir: &Path, experiment: &Experiment, overwrite: bool) -> PyResult<()> {
        let run = RunDir::new(dir);
        if self.evolution.generation == 0 {
            return Err(bad(
                "dir",
                "nothing to save yet: no generation has been told",
            ));
        }
        if run.file(CHECKPOINT).exists() && !overwrite {
            return Err(bad(
                "dir",
                format!(
                    "{} already holds a run: pass overwrite=True to replace it",
                    dir.display()
                ),
            ));
        }
        run.write_run(
            experiment,
            self.reference.as_ref(),
            &self.evolution,
            &self.history,
        )
        .map_err(|e| refused("dir", e))
    }
}

fn setup_of<'a>(
    experiment: &'a Experiment,
    scenes: &'a TrialScenes,
    controllers: &'a [Weights],
) -> Setup<'a> {
    Setup {
        algorithm: experiment.algorithm,
        settings: &experiment.settings,
        seed: experiment.seed,
        resampling: experiment.resampling,
        objective: experiment.objective,
        scenes,
        reference: controllers,
    }
}
