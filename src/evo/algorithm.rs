//! The six algorithms of the study (docs/MODEL.md §9): a genome kind and a search.

use crate::sim::environment::{QED_MAX_DIMENSIONS, Training};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Algorithm {
    /// SSGA, one controller for every dog.
    Shom,
    /// SSGA, one controller per dog.
    Shet,
    /// MAP-Elites, one controller for every dog.
    Mhom,
    /// MAP-Elites, one controller per dog.
    Mhet,
    /// SSGA over allocations of SHOM's archived controllers to dogs.
    Ashet,
    /// SSGA over allocations of MHOM's archived controllers to dogs.
    Amhet,
}

/// How the next generation is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Search {
    /// Offspring replace the population; no elitism.
    Ssga,
    /// Parents come from a grid archive of elites, offspring are inserted into it.
    MapElites,
}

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

impl Algorithm {
    pub const ALL: [Algorithm; 6] = [
        Algorithm::Shom,
        Algorithm::Shet,
        Algorithm::Mhom,
        Algorithm::Mhet,
        Algorithm::Ashet,
        Algorithm::Amhet,
    ];

    pub fn search(self) -> Search {
        match self {
            Algorithm::Mhom | Algorithm::Mhet => Search::MapElites,
            _ => Search::Ssga,
        }
    }

    pub fn genome_kind(self) -> GenomeKind {
        match self {
            Algorithm::Shom | Algorithm::Mhom => GenomeKind::Homogeneous,
            Algorithm::Shet | Algorithm::Mhet => GenomeKind::Heterogeneous,
            Algorithm::Ashet | Algorithm::Amhet => GenomeKind::Allocation,
        }
    }

    /// For an allocation algorithm, the algorithm whose runs make its reference archive.
    pub fn reference_source(self) -> Option<Algorithm> {
        match self {
            Algorithm::Ashet => Some(Algorithm::Shom),
            Algorithm::Amhet => Some(Algorithm::Mhom),
            _ => None,
        }
    }

    /// Why it cannot be trained as `training` says, if it cannot: QED indexes a MAP-Elites
    /// archive, by at most three environment dimensions (one per axis).
    pub fn training_problem(self, training: &Training) -> Option<String> {
        let grid = training.qed_grid()?;
        if self.search() != Search::MapElites {
            return Some(format!(
                "QED indexes a MAP-Elites archive by environment: {self} keeps no archive (use MHOM or MHET)"
            ));
        }
        let n = grid.dimensions.len();
        (n > QED_MAX_DIMENSIONS).then(|| {
            format!(
                "QED's archive has {QED_MAX_DIMENSIONS} axes, one per environment dimension at most: this grid has {n} dimensions"
            )
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Shom => "shom",
            Algorithm::Shet => "shet",
            Algorithm::Mhom => "mhom",
            Algorithm::Mhet => "mhet",
            Algorithm::Ashet => "ashet",
            Algorithm::Amhet => "amhet",
        }
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name().to_uppercase())
    }
}

impl FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Algorithm::ALL
            .into_iter()
            .find(|a| a.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                format!(
                    "unknown algorithm `{s}`: expected one of shom, shet, mhom, mhet, ashet, amhet"
                )
            })
    }
}
