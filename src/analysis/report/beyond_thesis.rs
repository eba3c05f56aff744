//! The comparison tables beyond the thesis' five, each with the pairings a study's results
//! have runs for: noise-aware MAP-Elites (5.7), searches run elsewhere (5.8) and searches
//! beyond the thesis (5.9).

use super::results::{BatchResults, Metric};
use super::tables::{Pairing, TableSpec};
use crate::evo::genome::GenomeKind;
use crate::evo::{Algorithm, Resampling, Variant};

/// The table beyond the thesis that compares MAP-Elites with its noise-aware variants
/// (docs/MODEL.md §9), with the pairings that `results` has runs for; None without any.
pub fn resampling_table(results: &BatchResults) -> Option<TableSpec> {
    let variants = results.variants();
    let mut pairings = Vec::new();
    for (algorithm, label) in [
        (Algorithm::MHOM, "Homogeneous"),
        (Algorithm::MHET, "Heterogeneous"),
    ] {
        for resampling in [Resampling::Archive, Resampling::Adaptive] {
            let b = Variant::new(algorithm, resampling);
            if variants.contains(&b) {
                pairings.push(Pairing {
                    label,
                    a: algorithm.into(),
                    b,
                });
            }
        }
    }
    (!pairings.is_empty()).then(|| TableSpec {
        number: "5.7",
        title: "MAP-Elites vs noise-aware MAP-Elites (beyond the thesis)",
        pairings,
        metrics: vec![Metric::ArchiveSize, Metric::MaxFitness, Metric::QdScore],
    })
}

/// The table beyond the thesis that compares each search run elsewhere (docs/MODEL.md
/// §17) with the tool's algorithm whose archive it was recorded as ("MHOM vs CMA-ME");
/// None without any.
pub fn outside_table(results: &BatchResults) -> Option<TableSpec> {
    let pairings: Vec<Pairing> = results
        .variants()
        .into_iter()
        .filter(|v| v.search.is_some())
        .map(|b| Pairing {
            label: match b.algorithm.genome_kind() {
                GenomeKind::Homogeneous => "Homogeneous",
                _ => "Heterogeneous",
            },
            a: b.algorithm.into(),
            b,
        })
        .collect();
    (!pairings.is_empty()).then(|| TableSpec {
        number: "5.8",
        title: "The tool's MAP-Elites vs searches run elsewhere (beyond the thesis)",
        pairings,
        metrics: vec![Metric::ArchiveSize, Metric::MaxFitness, Metric::QdScore],
    })
}

/// The table beyond the thesis that compares each registered search beyond the thesis'
/// six (CMA-ME, and any a program registers) with the thesis' MAP-Elites of its genome
/// (MHOM for one controller, MHET for one per dog), with the pairings `results` has runs
/// for; None without any.
pub fn search_table(results: &BatchResults) -> Option<TableSpec> {
    let pairings: Vec<Pairing> = results
        .variants()
        .into_iter()
        .filter(|v| v.search.is_none() && !Algorithm::THESIS.contains(&v.algorithm))
        .filter_map(|b| {
            let (label, a) = match b.algorithm.genome_kind() {
                GenomeKind::Homogeneous => ("Homogeneous", Algorithm::MHOM),
                GenomeKind::Heterogeneous => ("Heterogeneous", Algorithm::MHET),
                GenomeKind::Allocation => return None,
            };
            Some(Pairing {
                label,
                a: Variant::new(a, b.resampling),
                b,
            })
        })
        .collect();
    (!pairings.is_empty()).then(|| TableSpec {
        number: "5.9",
        title: "The thesis' MAP-Elites vs searches beyond the thesis",
        pairings,
        metrics: vec![Metric::ArchiveSize, Metric::MaxFitness, Metric::QdScore],
    })
}

/// The tables beyond the thesis' that `results` has runs for: noise-aware MAP-Elites
/// (5.7), searches run elsewhere (5.8) and searches beyond the thesis (5.9).
pub fn beyond_thesis_tables(results: &BatchResults) -> Vec<TableSpec> {
    resampling_table(results)
        .into_iter()
        .chain(outside_table(results))
        .chain(search_table(results))
        .collect()
}
