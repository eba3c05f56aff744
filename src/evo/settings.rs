//! The numbers of an evolution run (docs/MODEL.md §9), as written in experiment files.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    pub population: u32,
    pub generations: u32,
    /// Trials per evaluation.
    pub trials: u32,
    pub tournament_size: u32,
    /// Chance that a consecutive pair of offspring is crossed (two-point).
    pub crossover_probability: f64,
    /// Chance that an offspring is mutated.
    pub mutation_probability: f64,
    /// Gaussian mutation of weights: each gene's chance, and the standard deviation.
    pub weight_gene_probability: f64,
    pub weight_sigma: f64,
    /// Uniform mutation of allocation indices: each gene's chance.
    pub allocation_gene_probability: f64,
    /// Bins per descriptor of the grid archive.
    pub bins: u32,
    /// A budget of evaluations: when given, a run also ends with the first generation that
    /// brings its evaluations to at least this many (runs that re-sample spend more per
    /// generation, so equal budgets compare them fairly).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evaluations: Option<u64>,
}

impl Settings {
    /// These settings with `trials` trials per evaluation (none: as they are), the
    /// generations and any budget of evaluations scaled to spend the same trials: G · T / T′
    /// generations and B · T / T′ evaluations, each rounded up (docs/MODEL.md §19).
    pub fn with_training_trials(&self, trials: Option<u32>) -> Settings {
        let Some(t) = trials.filter(|&t| t > 0 && t != self.trials) else {
            return self.clone();
        };
        let scaled = |v: u64| (v * self.trials as u64).div_ceil(t as u64);
        Settings {
            trials: t,
            generations: scaled(self.generations as u64) as u32,
            evaluations: self.evaluations.map(scaled),
            ..self.clone()
        }
    }

    /// The generations a run is expected to take, for progress bars: `generations`, or
    /// fewer when the budget of evaluations ends it first without re-sampling (a run that
    /// re-samples spends more per generation and ends sooner still).
    pub fn expected_generations(&self) -> u32 {
        match self.evaluations {
            Some(b) => b
                .div_ceil(self.population.max(1) as u64)
                .min(self.generations as u64) as u32,
            None => self.generations,
        }
    }

    /// Whether a run ends after `generation` generations and `evaluations` evaluations.
    pub fn finished_after(&self, generation: u32, evaluations: u64) -> bool {
        generation >= self.generations || self.evaluations.is_some_and(|b| evaluations >= b)
    }

    /// Every impossible value, as (field, message).
    pub fn problems(&self) -> Vec<(String, String)> {
        let mut p = Vec::new();
        let mut at_least = |field: &str, v: u32, min: u32| {
            if v < min {
                p.push((field.to_string(), format!("{v} must be at least {min}")));
            }
        };
        at_least("population", self.population, 2);
        at_least("generations", self.generations, 1);
        at_least("trials", self.trials, 1);
        at_least("tournament_size", self.tournament_size, 1);
        at_least("bins", self.bins, 1);
        for (field, v) in [
            ("crossover_probability", self.crossover_probability),
            ("mutation_probability", self.mutation_probability),
            ("weight_gene_probability", self.weight_gene_probability),
            (
                "allocation_gene_probability",
                self.allocation_gene_probability,
            ),
        ] {
            if !(0.0..=1.0).contains(&v) {
                p.push((
                    field.to_string(),
                    format!("{v} is a probability and must be in [0, 1]"),
                ));
            }
        }
        if !(self.weight_sigma.is_finite() && self.weight_sigma >= 0.0) {
            p.push((
                "weight_sigma".into(),
                format!("{} must be a non-negative number", self.weight_sigma),
            ));
        }
        if self.evaluations == Some(0) {
            p.push((
                "evaluations".into(),
                "a budget of 0 evaluations: at least 1, or leave it out".into(),
            ));
        }
        if self.bins > 1000 {
            p.push((
                "bins".into(),
                format!(
                    "{} bins per axis is {} cells: at most 1000 per axis",
                    self.bins,
                    (self.bins as u64).pow(3)
                ),
            ));
        }
        p
    }
}
