//! Genome files: a RON list of a dog controller's weights (110 numbers in [−1, 1]), or of
//! one controller per dog, one after the other (110 × dogs numbers).

use super::checks::{Found, located, shown};
use super::ron_file::{FileError, read_ron};
use crate::sim::network::{GENES, Weights};
use std::path::Path;

/// The controllers in a genome file: one (homogeneous) or one per dog.
pub fn load_genome(path: &Path, dogs: usize) -> Result<Vec<Weights>, FileError> {
    let (genes, text): (Vec<f64>, String) = read_ron(path)?;
    let mut found: Vec<Found> = Vec::new();
    if genes.len() != GENES && genes.len() != GENES * dogs {
        found.push((
            String::new(),
            format!(
                "a genome has {GENES} weights (one controller for every dog) or {} ({dogs} dogs × {GENES}); this file has {}",
                GENES * dogs,
                genes.len()
            ),
        ));
    }
    for (k, g) in genes.iter().enumerate() {
        if !(-1.0..=1.0).contains(g) {
            found.push((
                format!("[{k}]"),
                format!(
                    "weight {k} is {}; every weight must be a number in [-1, 1]",
                    shown(*g)
                ),
            ));
        }
    }
    let genes = located(path, &text, found, genes)?;
    let (chunks, _) = genes.as_chunks::<GENES>();
    Ok(chunks.to_vec())
}
