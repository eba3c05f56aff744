//! The thesis' steady-state GA (docs/MODEL.md §9): each generation, offspring of parents
//! picked from the population by tournament replace the whole population; no elitism. Its
//! archive is the population's projection. SHOM, SHET, ASHET and AMHET are this search over
//! one controller, one controller per dog, and allocations of SHOM's or MHOM's archived
//! controllers.

use super::interface::{Asked, Held, Keeps, Kept, Parts, Search};
use crate::evo::archive::{Archive, Individual};
use crate::evo::genome::{Genome, GenomeKind};
use crate::evo::operators::tournament_offspring;
use crate::evo::settings::Settings;
use crate::sim::rng::Rng;

pub struct Ssga {
    name: &'static str,
    identifier: &'static str,
    label: &'static str,
    about: &'static str,
    genome: GenomeKind,
    reference: Option<&'static str>,
}

pub static SHOM: Ssga = Ssga {
    name: "shom",
    identifier: "Shom",
    label: "SHOM",
    about: "SSGA, one controller for every dog",
    genome: GenomeKind::Homogeneous,
    reference: None,
};

pub static SHET: Ssga = Ssga {
    name: "shet",
    identifier: "Shet",
    label: "SHET",
    about: "SSGA, one controller per dog",
    genome: GenomeKind::Heterogeneous,
    reference: None,
};

pub static ASHET: Ssga = Ssga {
    name: "ashet",
    identifier: "Ashet",
    label: "ASHET",
    about: "SSGA over allocations of SHOM's archived controllers to dogs",
    genome: GenomeKind::Allocation,
    reference: Some("shom"),
};

pub static AMHET: Ssga = Ssga {
    name: "amhet",
    identifier: "Amhet",
    label: "AMHET",
    about: "SSGA over allocations of MHOM's archived controllers to dogs",
    genome: GenomeKind::Allocation,
    reference: Some("mhom"),
};

impl Search for Ssga {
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
        Keeps::Population
    }
    fn reference_source(&self) -> Option<&'static str> {
        self.reference
    }

    fn ask(&self, held: Held<'_>, parts: &Parts<'_>, rng: &mut Rng) -> Asked {
        let pool: Vec<(&Genome, f64)> = held
            .population
            .iter()
            .map(|i| (&i.genome, i.fitness))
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

    fn tell(&self, kept: Kept<'_>, parts: &Parts<'_>, offspring: &[Individual]) {
        *kept.archive = parts.empty_archive().filled(offspring);
    }

    fn state_problems(
        &self,
        held: Held<'_>,
        settings: &Settings,
        _genes: usize,
    ) -> Vec<(String, String)> {
        let mut found = Vec::new();
        if !held.memory.is_empty() {
            found.push((
                "memory".into(),
                "SSGA keeps no memory between generations".into(),
            ));
        }
        if *held.archive != Archive::projection(settings.bins, held.population) {
            found.push((
                "archive".into(),
                "an SSGA run's archive is its population's projection, and this is not".into(),
            ));
        }
        found
    }
}
