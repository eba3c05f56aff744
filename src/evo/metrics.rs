//! What a run reports after each generation (docs/MODEL.md §10).

use super::archive::{Archive, Individual};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationMetrics {
    pub generation: u32,
    /// Evaluations so far, this generation's included.
    pub evaluations: u64,
    /// Over the population (SSGA) or the archive (MAP-Elites).
    pub max_fitness: f64,
    pub mean_fitness: f64,
    /// Filled cells of the archive (MAP-Elites) or of the population's projection (SSGA).
    pub archive_size: usize,
    /// The sum of the elites' fitness over the filled cells of the same archive.
    pub qd_score: f64,
    /// Distinct controllers per allocation, averaged over the population; None for
    /// behaviour genomes.
    pub unique_behaviours: Option<f64>,
}

impl GenerationMetrics {
    /// `fitness` is the set the max and mean are taken over.
    pub fn measure(
        generation: u32,
        evaluations: u64,
        fitness: &[f64],
        archive: &Archive,
        population: &[Individual],
    ) -> Self {
        let n = fitness.len().max(1) as f64;
        let unique: Vec<usize> = population
            .iter()
            .filter_map(|i| i.genome.unique_behaviours())
            .collect();
        GenerationMetrics {
            generation,
            evaluations,
            max_fitness: fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            mean_fitness: fitness.iter().sum::<f64>() / n,
            archive_size: archive.size(),
            qd_score: archive.qd_score(),
            unique_behaviours: (!unique.is_empty())
                .then(|| unique.iter().sum::<usize>() as f64 / unique.len() as f64),
        }
    }
}
