//! Changes to an experiment given beside it, as `sheepdog evolve`'s flags and the Python
//! package's arguments give them: each applied to the experiment, then the changed
//! experiment checked as a file's would be.

use super::experiment_file::{Experiment, training_trials_problem};
use crate::evo::{Objective, Resampling};
use crate::sim::environment::Training;

/// Changes to an experiment's numbers, as `sheepdog evolve`'s flags and the Python
/// package give them.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    pub population: Option<u32>,
    pub generations: Option<u32>,
    pub evaluations: Option<u64>,
    pub resampling: Option<Resampling>,
    pub seed: Option<u64>,
    /// Randomised training or QED in this grid (`evolve --training FILE`, `--qed FILE`).
    pub training: Option<Training>,
    /// Trials per evaluation under training, as `ExperimentFile::training_trials`.
    pub training_trials: Option<u32>,
    pub objective: Option<Objective>,
}

impl Overrides {
    pub fn is_empty(&self) -> bool {
        self.population.is_none()
            && self.generations.is_none()
            && self.evaluations.is_none()
            && self.resampling.is_none()
            && self.seed.is_none()
            && self.training.is_none()
            && self.training_trials.is_none()
            && self.objective.is_none()
    }

    /// `experiment` so changed (it keeps its name), or the first (field, problem) the
    /// change makes, the field named as the override is (training in a QED grid: `qed`).
    pub fn apply(&self, mut e: Experiment) -> Result<Experiment, (String, String)> {
        if let Some(p) = self.population {
            e.settings.population = p;
        }
        if let Some(g) = self.generations {
            e.settings.generations = g;
        }
        if let Some(b) = self.evaluations {
            e.settings.evaluations = Some(b);
        }
        if let Some(r) = self.resampling {
            e.resampling = r;
        }
        if let Some(s) = self.seed {
            e.seed = s;
        }
        if let Some(t) = &self.training {
            e.training = t.clone();
        }
        if let Some(o) = self.objective {
            e.objective = o;
        }
        if let Some(message) = e.objective.problem() {
            return Err(("objective".into(), message));
        }
        let one_scene = "give --training or --qed too (in one scene, the experiment's settings.trials set them)";
        if let Some(message) =
            training_trials_problem(e.training.is_fixed(), self.training_trials, one_scene)
        {
            return Err(("training_trials".into(), message));
        }
        e.settings = e.settings.with_training_trials(self.training_trials);
        if let Some(message) = e.algorithm.resampling_problem(e.resampling) {
            return Err(("resampling".into(), message));
        }
        if let Some(message) = e.algorithm.settings_problem(&e.settings) {
            return Err(("population".into(), message));
        }
        if let Some(message) = e.algorithm.training_problem(&e.training) {
            let field = match e.training.qed_grid() {
                Some(_) => "qed",
                None => "training",
            };
            return Err((field.into(), message));
        }
        match e.settings.problems().into_iter().next() {
            Some(problem) => Err(problem),
            None => Ok(e),
        }
    }
}
