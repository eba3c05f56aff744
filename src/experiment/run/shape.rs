//! What the files of a run are held to beyond what parsing them guarantees: the run they
//! belong to. `RunShape` is its experiment and, for allocation runs, its reference archive;
//! `SeedIndex` the trial seeds it derived, and whose each is.

use crate::evo::Archive;
use crate::evo::evaluation::generation_trial_seed;
use crate::evo::genome::GenomeKind;
use crate::experiment::experiment_file::Experiment;
use crate::sim::network::GENES;
use std::collections::HashMap;

/// What a run's genomes and results must fit: its experiment and, for allocation runs, its
/// reference archive.
#[derive(Clone, Copy, Debug)]
pub struct RunShape<'a> {
    pub experiment: &'a Experiment,
    pub reference: Option<&'a Archive>,
}

impl RunShape<'_> {
    /// The elites an allocation may index.
    pub fn reference_size(&self) -> usize {
        self.reference.map_or(0, Archive::size)
    }

    pub(super) fn kind(&self) -> GenomeKind {
        self.experiment.algorithm.genome_kind()
    }

    /// The length of the run's genomes.
    pub fn genes(&self) -> usize {
        match self.kind() {
            GenomeKind::Homogeneous => GENES,
            GenomeKind::Heterogeneous => GENES * self.dogs(),
            GenomeKind::Allocation => self.dogs(),
        }
    }

    pub(super) fn dogs(&self) -> usize {
        self.experiment.scene.dogs.count as usize
    }
}

/// The first trial seed of every individual a run has evaluated, and whose it is.
pub struct SeedIndex {
    first: HashMap<u64, (u32, u32)>,
    /// The last generation indexed.
    last: u32,
}

impl SeedIndex {
    /// The individuals of generations 1 to `generations` of a run of `experiment`.
    pub fn new(experiment: &Experiment, generations: u32) -> Self {
        let population = experiment.settings.population;
        let mut first = HashMap::with_capacity((generations * population) as usize);
        for g in 1..=generations {
            for i in 0..population {
                let seed = generation_trial_seed(
                    experiment.seed,
                    &experiment.training,
                    g as u64,
                    i as u64,
                    0,
                );
                first.insert(seed, (g, i));
            }
        }
        SeedIndex {
            first,
            last: generations,
        }
    }

    /// The generation and index of the individual whose first trial seed is `seed`.
    pub fn owner(&self, seed: u64) -> Option<(u32, u32)> {
        self.first.get(&seed).copied()
    }

    /// The last generation indexed.
    pub fn last(&self) -> u32 {
        self.last
    }
}
