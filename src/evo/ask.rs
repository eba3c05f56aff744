//! What the evolution loop asks and is told (docs/MODEL.md §9, "Ask and tell"): the swarms
//! a generation wants evaluated with their trial seeds, and the score of each evaluation.

use super::archive::Individual;
use super::evaluation::Evaluation;
use super::genome::Genome;
use super::search::Memory;
use crate::sim::Descriptors;
use crate::sim::rng::Rng;

/// What a generation asks to have evaluated: swarm i is `genomes()[i]`, evaluated on the
/// trial seeds `seeds()[i]` (docs/MODEL.md §8). It carries what the generation needs when
/// told, so the state it was asked of stays as it was until the generation is done.
#[derive(Clone, Debug, PartialEq)]
pub struct Ask {
    pub(super) generation: u32,
    pub(super) genomes: Vec<Genome>,
    pub(super) seeds: Vec<Vec<u64>>,
    /// Under QED, the levels of the environment swarm i's trials all run in; empty
    /// otherwise (docs/MODEL.md §19).
    pub(super) environments: Vec<Vec<u32>>,
    pub(super) stage: Stage,
}

#[derive(Clone, Debug, PartialEq)]
pub(super) enum Stage {
    /// The generation's new genomes (generation 1: the first population), the operators'
    /// stream after making them, and what the search noted for its tell.
    Offspring { rng: Rng, note: Memory },
    /// Re-sampling: the archive's elites `chosen`, once the generation's offspring were
    /// evaluated as `offspring`.
    Reevaluation {
        offspring: Vec<Individual>,
        chosen: Vec<usize>,
        note: Memory,
    },
}

impl Ask {
    /// The generation this ask belongs to.
    pub fn generation(&self) -> u32 {
        self.generation
    }

    pub fn genomes(&self) -> &[Genome] {
        &self.genomes
    }

    pub fn seeds(&self) -> &[Vec<u64>] {
        &self.seeds
    }

    /// Swarm i's environment, under QED: the levels every one of its trials runs in.
    pub fn environments(&self) -> &[Vec<u32>] {
        &self.environments
    }

    /// Whether it re-evaluates archived elites rather than new genomes.
    pub fn is_reevaluation(&self) -> bool {
        matches!(self.stage, Stage::Reevaluation { .. })
    }
}

/// What one evaluation of a swarm gave, as the loop keeps it: the mean trial score and
/// the descriptors, each in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    pub fitness: f64,
    pub descriptors: Descriptors,
}

impl Score {
    pub fn of(e: &Evaluation) -> Score {
        Score {
            fitness: e.fitness,
            descriptors: e.descriptors,
        }
    }

    /// Why the loop cannot keep it, if it cannot: a value not a number in [0, 1].
    pub(super) fn problem(&self) -> Option<String> {
        let d = self.descriptors;
        [
            ("fitness", self.fitness),
            ("descriptor dog_dog", d.dog_dog),
            ("descriptor dog_sheep", d.dog_sheep),
            ("descriptor dog_pen", d.dog_pen),
        ]
        .into_iter()
        .find(|(_, v)| !(0.0..=1.0).contains(v))
        .map(|(name, v)| format!("{name} is {v}: it must be a number in [0, 1]"))
    }
}
