//! The thesis' MAP-Elites (docs/MODEL.md §9): each generation, offspring of parents picked
//! from the archive's elites by tournament are inserted into the grid archive, each kept
//! where it beats its cell's elite. MHOM and MHET are this search over one controller and
//! one controller per dog; with re-sampling (the loop's), its noise-aware variants.

use super::interface::{Asked, Held, Keeps, Kept, Parts, Search};
use crate::evo::archive::Individual;
use crate::evo::genome::{Genome, GenomeKind};
use crate::evo::operators::tournament_offspring;
use crate::sim::rng::Rng;

pub struct MapElites {
    name: &'static str,
    identifier: &'static str,
    label: &'static str,
    about: &'static str,
    genome: GenomeKind,
}

pub static MHOM: MapElites = MapElites {
    name: "mhom",
    identifier: "Mhom",
    label: "MHOM",
    about: "MAP-Elites, one controller for every dog",
    genome: GenomeKind::Homogeneous,
};

pub static MHET: MapElites = MapElites {
    name: "mhet",
    identifier: "Mhet",
    label: "MHET",
    about: "MAP-Elites, one controller per dog",
    genome: GenomeKind::Heterogeneous,
};

impl Search for MapElites {
    fn name(&self) -> &'static str {
        self.name
    }
    fn identifier(&self) -> &'static str {
        self.identifier
    }
    fn label(&self) -> &'static str {
        self.label
    }
    fn about(&self) -> &'static str {
        self.about
    }
    fn genome(&self) -> GenomeKind {
        self.genome
    }
    fn keeps(&self) -> Keeps {
        Keeps::Archive
    }

    fn ask(&self, held: Held<'_>, parts: &Parts<'_>, rng: &mut Rng) -> Asked {
        let pool: Vec<(&Genome, f64)> = held
            .archive
            .elites()
            .iter()
            .map(|e| (&e.genome, e.fitness))
            .collect();
        let s = parts.settings;
        Asked::genomes(tournament_offspring(
            rng,
            &pool,
            s.population as usize,
            s.tournament_size as usize,
            &parts.variation,
        ))
    }

    fn tell(&self, kept: Kept<'_>, _parts: &Parts<'_>, offspring: &[Individual]) {
        for ind in offspring {
            kept.archive.insert(ind);
        }
    }
}
