//! What a run needs besides its state (docs/MODEL.md §9): the algorithm, its settings and
//! seed, re-sampling, the scenes its trials run in, and for allocations the reference
//! archive's controllers; what follows from them (the genome decoder, the operators'
//! rates, the empty archive) and why they cannot run together, if they cannot.

use super::algorithm::Algorithm;
use super::archive::Archive;
use super::genome::{Decoder, GenomeKind};
use super::objective::Objective;
use super::operators::Variation;
use super::resampling::Resampling;
use super::search::Parts;
use super::settings::Settings;
use crate::sim::environment::TrialScenes;
use crate::sim::network::Weights;

/// Everything a run needs besides its state: what to evolve, how, and where.
pub struct Setup<'a> {
    pub algorithm: Algorithm,
    pub settings: &'a Settings,
    pub seed: u64,
    /// MAP-Elites only: whether and which elites are re-evaluated.
    pub resampling: Resampling,
    /// What an evaluation's fitness is made of its trials' scores (§19).
    pub objective: Objective,
    /// The scenes its trials run in: its scene, or the environments its training draws.
    pub scenes: &'a TrialScenes,
    /// For allocation algorithms, the reference archive's controllers in cell order.
    pub reference: &'a [Weights],
}

impl Setup<'_> {
    pub fn decoder(&self) -> Decoder<'_> {
        Decoder {
            kind: self.algorithm.genome_kind(),
            dogs: self.scenes.simulator().scene.dogs.count as usize,
            reference: self.reference,
        }
    }

    /// The archive before anything is evaluated: over the behaviour descriptors, or under
    /// QED indexed by the levels of the grid's dimensions first (docs/MODEL.md §19).
    pub fn empty_archive(&self) -> Archive {
        Archive::for_training(self.settings.bins, self.scenes.training())
    }

    /// Why this setup cannot run, if it cannot.
    pub fn problem(&self) -> Option<String> {
        let allocation = self.algorithm.genome_kind() == GenomeKind::Allocation;
        if allocation && self.reference.is_empty() {
            return Some(format!(
                "{} allocates archived controllers: it needs a reference archive with at least one elite",
                self.algorithm
            ));
        }
        if !allocation && !self.reference.is_empty() {
            return Some(format!(
                "{} evolves its own controllers: it takes no reference archive",
                self.algorithm
            ));
        }
        self.objective
            .problem()
            .or_else(|| self.algorithm.resampling_problem(self.resampling))
            .or_else(|| self.algorithm.settings_problem(self.settings))
            .or_else(|| self.algorithm.training_problem(self.scenes.training()))
    }

    /// What its search needs of it.
    pub fn parts(&self) -> Parts<'_> {
        Parts {
            settings: self.settings,
            decoder: self.decoder(),
            variation: self.variation(),
            training: self.scenes.training(),
        }
    }

    pub(super) fn variation(&self) -> Variation {
        let s = self.settings;
        Variation {
            crossover_probability: s.crossover_probability,
            mutation_probability: s.mutation_probability,
            weight_gene_probability: s.weight_gene_probability,
            weight_sigma: s.weight_sigma,
            allocation_gene_probability: s.allocation_gene_probability,
            reference_size: self.reference.len() as u32,
        }
    }
}
