//! Genome files: a RON list of a dog controller's weights (110 numbers in [−1, 1]), or of
//! one controller per dog, one after the other (110 × dogs numbers).

use super::ron_file::{FileError, read_ron};
use crate::sim::network::{GENES, Weights};
use std::path::Path;

/// The controllers in a genome file: one (homogeneous) or one per dog.
pub fn load_genome(path: &Path, dogs: usize) -> Result<Vec<Weights>, FileError> {
    let (genes, _): (Vec<f64>, String) = read_ron(path)?;
    if genes.len() != GENES && genes.len() != GENES * dogs {
        return Err(FileError::whole(
            path,
            format!(
                "a genome has {GENES} weights (one controller for every dog) or {} ({dogs} dogs × {GENES}); this file has {}",
                GENES * dogs,
                genes.len()
            ),
        ));
    }
    if let Some((k, g)) = genes
        .iter()
        .enumerate()
        .find(|(_, g)| !(-1.0..=1.0).contains(*g))
    {
        return Err(FileError::whole(
            path,
            format!("weight {k} is {g}; every weight must be a number in [-1, 1]"),
        ));
    }
    let (chunks, _) = genes.as_chunks::<GENES>();
    Ok(chunks.to_vec())
}
