//! Which of a study's finished runs are measured as its plan asks: corrected metrics on the
//! plan's trials (docs/MODEL.md §18) and robustness rows under the plan's robustness
//! settings (§15), each in the run's own files. `sheepdog status` counts them, and
//! `sheepdog slurm` submits measurement tasks for the rest.

use super::corrected;
use super::robustness::measure::Measure;
use super::robustness::table::MeasureSettings;
use super::robustness::{RunKey, kept_rows, settings};
use crate::analysis::runs::run_index;
use crate::experiment::RunDir;
use crate::experiment::perturbation_file::load_perturbations;
use crate::experiment::study_file::Study;
use crate::sim::SIMULATION_VERSION;
use anyhow::Result;
use std::path::Path;

/// One measurement of one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measured {
    Yes,
    No,
    /// The study does not ask for it.
    NotAsked,
}

/// What of a finished run is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunMeasurements {
    pub corrected: Measured,
    pub robustness: Measured,
}

impl RunMeasurements {
    /// Whether nothing the study asks for is left to measure.
    pub fn is_complete(&self) -> bool {
        self.corrected != Measured::No && self.robustness != Measured::No
    }
}

/// What a study asks to measure of each finished run.
pub struct Measurements {
    corrected_trials: Option<u32>,
    robustness: Option<MeasureSettings>,
}

impl Measurements {
    /// What `study` asks for (without its robustness phase when `no_robustness`).
    pub fn of(study: &Study, no_robustness: bool) -> Result<Self> {
        let robustness = match study.robustness.as_ref().filter(|_| !no_robustness) {
            None => None,
            Some(phase) => {
                let mut scenes: Vec<&crate::sim::Scene> = Vec::new();
                for e in &study.experiments {
                    if !scenes.contains(&&e.scene) {
                        scenes.push(&e.scene);
                    }
                }
                let perturbations = load_perturbations(phase.perturbations.as_deref(), &scenes)?;
                // The baselines do not bear on a run's rows.
                let how = Measure::of_phase(phase, &scenes, Vec::new())?;
                Some(settings(&how, &perturbations))
            }
        };
        Ok(Measurements {
            corrected_trials: (study.corrected_trials > 0).then_some(study.corrected_trials),
            robustness,
        })
    }

    /// Whether the study asks for corrected metrics.
    pub fn asks_corrected(&self) -> bool {
        self.corrected_trials.is_some()
    }

    /// Whether the study asks for robustness rows.
    pub fn asks_robustness(&self) -> bool {
        self.robustness.is_some()
    }

    /// What of the finished run in `run_dir` is measured.
    pub fn state(&self, run_dir: &Path) -> Result<RunMeasurements> {
        let corrected = match self.corrected_trials {
            None => Measured::NotAsked,
            Some(trials) => yes(corrected::read(run_dir)?
                .is_some_and(|m| m.trials == trials && m.simulation_version == SIMULATION_VERSION)),
        };
        let robustness = match &self.robustness {
            None => Measured::NotAsked,
            Some(settings) => {
                let experiment = RunDir::new(run_dir).experiment()?;
                let run = run_index(run_dir);
                let key = RunKey {
                    experiment: &experiment.name,
                    run,
                };
                yes(kept_rows(key, run_dir, settings)?.is_some())
            }
        };
        Ok(RunMeasurements {
            corrected,
            robustness,
        })
    }
}

fn yes(done: bool) -> Measured {
    if done { Measured::Yes } else { Measured::No }
}
