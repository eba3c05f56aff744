//! Evolution's rule for counting evaluations, as a run's checkpoint is held to it: each
//! generation evaluates the population and, with re-sampling, re-evaluates at most one elite
//! per cell from generation 2; a budget of evaluations reached ends the run.

use crate::evo::Archive;
use crate::experiment::experiment_file::Experiment;

/// What a run's evaluations after each generation may be (docs/MODEL.md §9–10).
pub struct EvaluationBudget {
    population: u64,
    /// At most this many re-evaluations a generation: none, or one per cell.
    resamples: u64,
    budget: Option<u64>,
}

impl EvaluationBudget {
    pub fn of(e: &Experiment) -> Self {
        let s = &e.settings;
        EvaluationBudget {
            population: s.population as u64,
            resamples: if e.resampling.is_never() {
                0
            } else {
                Archive::for_training(s.bins, &e.training).cells()
            },
            budget: s.evaluations,
        }
    }

    /// Why `evaluations` cannot be the count after generation `g`, if it cannot: each
    /// generation evaluates `population` and re-evaluates at most one elite per cell from
    /// generation 2.
    pub fn problem(&self, g: u32, evaluations: u64) -> Option<String> {
        let least = g as u64 * self.population;
        let most = least + (g as u64 - 1) * self.resamples;
        if self.resamples == 0 && evaluations != least {
            Some(format!(
                "{evaluations} evaluations after {g} generations of {}: there are {least}",
                self.population
            ))
        } else if !(least..=most).contains(&evaluations) {
            Some(format!(
                "{evaluations} evaluations after {g} generations of {} with re-sampling: from {least} to {most}",
                self.population
            ))
        } else {
            None
        }
    }

    /// Why a generation cannot take a run from `before` to `after` evaluations, if it
    /// cannot.
    pub fn step_problem(&self, before: u64, after: u64) -> Option<String> {
        let (least, most) = (
            before + self.population,
            before + self.population + self.resamples,
        );
        (!(least..=most).contains(&after)).then(|| {
            format!(
                "{after} evaluations after {before}: a generation spends from {} to {}",
                self.population,
                self.population + self.resamples
            )
        })
    }

    /// Why a run at `evaluations` could not have gone on past this generation, if it could
    /// not: a budget reached ends the run.
    pub fn exhausted(&self, evaluations: u64) -> Option<String> {
        let b = self.budget?;
        (evaluations >= b)
            .then(|| format!("{evaluations} evaluations reach the budget of {b}, which ends the run, yet it went on"))
    }
}
