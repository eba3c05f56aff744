//! `reference.ron`: an allocation run's reference archive, whose elites its genomes index:
//! an archive file (`archive`) whose every elite is one controller. Its digest is what a
//! run's checkpoints record of it, so that an edited copy is told.

use super::archive::{archive_problems, read_archive_file};
use crate::evo::{Archive, Genome};
use crate::experiment::checks::{Found, located};
use crate::experiment::ron_file::FileError;
use crate::sim::network::{GENES, Weights};
use crate::sim::rng::mix;
use anyhow::{Result, bail};
use std::path::Path;

pub const REFERENCE: &str = "reference.ron";

/// Problems with a reference archive: an archive whose elites are each one controller.
pub fn reference_problems(archive: &Archive) -> Vec<Found> {
    let mut found = archive_problems(archive, "", None);
    if archive.size() == 0 && found.is_empty() {
        found.push((
            "elites".into(),
            "no elites: a reference archive needs at least one controller".into(),
        ));
    }
    for (k, e) in archive.elites().iter().enumerate() {
        let field = format!("elites[{k}].genome");
        match &e.genome {
            Genome::Weights(w) if w.len() == GENES => {}
            Genome::Weights(w) => found.push((
                field,
                format!(
                    "has {} weights; a reference archive holds single controllers of {GENES} (from SHOM or MHOM runs)",
                    w.len()
                ),
            )),
            Genome::Allocation(_) => found.push((
                field,
                "is an allocation; a reference archive holds controllers (from SHOM or MHOM runs)"
                    .into(),
            )),
        }
    }
    found
}

/// Reads and checks a reference archive: an archive of single controllers.
pub fn load_reference(path: &Path) -> Result<Archive, FileError> {
    let (archive, _, text) = read_archive_file(path)?;
    let found = reference_problems(&archive);
    located(path, &text, found, archive)
}

/// The controllers of a reference archive, in cell order: every elite must be one
/// homogeneous controller.
pub fn reference_controllers(archive: &Archive) -> Result<Vec<Weights>> {
    if archive.size() == 0 {
        bail!("the reference archive is empty");
    }
    archive
        .elites()
        .iter()
        .map(|e| match &e.genome {
            Genome::Weights(w) if w.len() == GENES => Ok(w.as_chunks::<GENES>().0[0]),
            Genome::Weights(w) => bail!("elite in cell {:?} has {} weights; a reference archive holds single controllers of {GENES} (from SHOM or MHOM runs)", e.cell, w.len()),
            Genome::Allocation(_) => bail!("elite in cell {:?} is an allocation; a reference archive holds controllers (from SHOM or MHOM runs)", e.cell),
        })
        .collect()
}

/// A digest of everything an archive holds, from the numbers' bits (not from any file
/// format): two archives with the same digest hold the same elites, as sure as 64 bits
/// make it.
pub fn archive_digest(archive: &Archive) -> u64 {
    let mut h = mix(archive.bins as u64);
    let mut add = |word: u64| h = mix(h ^ word);
    // QED's levels and environments, none in any other archive (whose digest they leave
    // as it was before QED).
    archive.levels.iter().for_each(|&n| add(n as u64));
    for e in archive.elites() {
        e.cell.iter().for_each(|&c| add(c as u64));
        e.environment.iter().for_each(|&l| add(l as u64));
        match &e.genome {
            Genome::Weights(w) => {
                add(0);
                w.iter().for_each(|g| add(g.to_bits()));
            }
            Genome::Allocation(a) => {
                add(1);
                a.iter().for_each(|&i| add(i as u64));
            }
        }
        add(e.fitness.to_bits());
        e.descriptors
            .as_array()
            .iter()
            .for_each(|d| add(d.to_bits()));
        e.seeds.iter().for_each(|&s| add(s));
    }
    h
}
