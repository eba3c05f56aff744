//! Genomes (docs/MODEL.md §9): controller weights, or an allocation of archived controllers
//! to dogs, and the swarm each one stands for.

use crate::sim::Team;
use crate::sim::network::{GENES, Weights};
use crate::sim::rng::Rng;
use serde::{Deserialize, Serialize};

/// What a genome holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GenomeKind {
    /// One controller's weights, used by every dog.
    Homogeneous,
    /// One controller's weights per dog.
    Heterogeneous,
    /// One index into a reference archive per dog.
    Allocation,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Genome {
    /// 110 weights (every dog uses them) or 110 × dogs (dog i uses block i), in [−1, 1].
    Weights(Vec<f64>),
    /// One index per dog into the reference archive's elites, in [0, M − 1].
    Allocation(Vec<u32>),
}

/// What a genome needs to become a swarm: the number of dogs, and for allocations the
/// reference archive's controllers in cell order.
#[derive(Clone, Copy, Debug)]
pub struct Decoder<'a> {
    pub kind: GenomeKind,
    pub dogs: usize,
    pub reference: &'a [Weights],
}

impl Decoder<'_> {
    /// Genes in a genome of this kind.
    pub fn length(&self) -> usize {
        match self.kind {
            GenomeKind::Homogeneous => GENES,
            GenomeKind::Heterogeneous => GENES * self.dogs,
            GenomeKind::Allocation => self.dogs,
        }
    }

    /// A genome with every gene uniform in its range.
    pub fn random(&self, rng: &mut Rng) -> Genome {
        match self.kind {
            GenomeKind::Allocation => Genome::Allocation(
                (0..self.dogs)
                    .map(|_| rng.below(self.reference.len() as u64) as u32)
                    .collect(),
            ),
            _ => Genome::Weights((0..self.length()).map(|_| rng.uniform(-1.0, 1.0)).collect()),
        }
    }

    /// The controllers of the swarm: one, or one per dog.
    pub fn controllers(&self, genome: &Genome) -> Vec<Weights> {
        match genome {
            Genome::Weights(genes) => genes.as_chunks::<GENES>().0.to_vec(),
            Genome::Allocation(indices) => indices
                .iter()
                .map(|&k| self.reference[k as usize])
                .collect(),
        }
    }
}

/// The team driven by a genome's controllers.
pub fn team(controllers: &[Weights]) -> Team<'_> {
    match controllers {
        [one] => Team::Homogeneous(one),
        many => Team::Heterogeneous(many),
    }
}

impl Genome {
    /// For each of `dogs` dogs, the controller it runs: its block of the genome, or its
    /// index into the reference archive for an allocation (all 0 for a homogeneous swarm).
    pub fn controller_of_dog(&self, dogs: usize) -> Vec<usize> {
        match self {
            Genome::Allocation(a) => a.iter().map(|&k| k as usize).collect(),
            Genome::Weights(w) if w.len() == GENES => vec![0; dogs],
            Genome::Weights(_) => (0..dogs).collect(),
        }
    }

    /// Distinct controllers in an allocation; None for weights.
    pub fn unique_behaviours(&self) -> Option<usize> {
        match self {
            Genome::Weights(_) => None,
            Genome::Allocation(indices) => {
                let mut sorted = indices.clone();
                sorted.sort_unstable();
                sorted.dedup();
                Some(sorted.len())
            }
        }
    }

    pub fn len(&self) -> usize {
        match self {
            Genome::Weights(g) => g.len(),
            Genome::Allocation(g) => g.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
