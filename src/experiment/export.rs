//! Archives and populations as CSV, for pandas, R and every other tool: one row per elite
//! (or individual), its genome spread over columns.
//!
//! Columns: `cell_d, cell_s, cell_p` (an archive's cell; under QED its environment axes
//! come first as `cell_env0…`, the level of each dimension; a population has `individual`,
//! its place in the population, instead), `fitness`, the descriptors `dog_dog, dog_sheep,
//! dog_pen`, the trial seeds `seed_0…`, then the genome: `w0…w109` for one controller every
//! dog runs, `dog<i>_w<j>` for one controller per dog, `dog<i>` (the reference archive's
//! elite the dog runs) for an allocation.

use super::checks::located;
use super::csv_file::csv_bytes_with_header;
use super::ron_file::FileError;
use super::run::archive::{ARCHIVE, load_archive};
use super::run::dir::RunDir;
use super::run::experiment::EXPERIMENT;
use super::run::population::{
    POPULATION, is_population, loose_population_problems, read_population_text,
};
use crate::evo::{Archive, Genome, Individual};
use crate::sim::network::GENES;
use anyhow::{Result, bail};
use serde::Serialize;
use std::path::Path;

/// What an exported file held.
pub enum Exported {
    Archive(Archive),
    Population(Vec<Individual>),
}

impl Exported {
    /// Reads an archive (`archive.ron`, a reference archive) or a population
    /// (`population.ron`), told apart by their shape: a population is a list of
    /// individuals, or a struct of them.
    pub fn load(path: &Path) -> Result<Self, FileError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| FileError::whole(path, format!("cannot read the file: {e}")))?;
        // A run's own final files are held to their run; other files to what they are.
        let dir = path.parent().unwrap_or(Path::new("."));
        let run = RunDir::new(dir);
        let own =
            |name: &str| path.file_name() == Some(name.as_ref()) && run.file(EXPERIMENT).exists();
        if is_population(&text) {
            if own(POPULATION) {
                return Ok(Exported::Population(run.population()?));
            }
            let (population, _) = read_population_text(path, &text)?;
            let found = loose_population_problems(&population);
            Ok(Exported::Population(located(
                path, &text, found, population,
            )?))
        } else if own(ARCHIVE) {
            Ok(Exported::Archive(run.archive()?))
        } else {
            Ok(Exported::Archive(load_archive(path)?))
        }
    }

    /// The CSV of every elite, in cell order, or every individual, in population order.
    pub fn csv(&self) -> Result<Vec<u8>> {
        match self {
            Exported::Archive(a) => {
                let individuals: Vec<Individual> =
                    a.elites().iter().map(|e| e.individual()).collect();
                let cells: Vec<Vec<u32>> = a.elites().iter().map(|e| e.cell.to_vec()).collect();
                let names: Vec<String> = (0..3)
                    .map(|axis| match a.descriptor_of_axis(axis) {
                        Some(k) => ["cell_d", "cell_s", "cell_p"][k].to_string(),
                        None => format!("cell_env{axis}"),
                    })
                    .collect();
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                table(&names, &cells, &individuals)
            }
            Exported::Population(p) => {
                let places: Vec<Vec<u32>> = (0..p.len() as u32).map(|k| vec![k]).collect();
                table(&["individual"], &places, p)
            }
        }
    }
}

/// One row: where it sits, fitness, descriptors, seeds, genome.
#[derive(Serialize)]
struct Row<'a> {
    place: &'a [u32],
    fitness: f64,
    dog_dog: f64,
    dog_sheep: f64,
    dog_pen: f64,
    /// Padded with empty cells to the most seeds of any row (an elite re-evaluated by a
    /// re-sampling run holds every evaluation's).
    seeds: Vec<Option<u64>>,
    genome: Genes<'a>,
}

#[derive(Serialize)]
#[serde(untagged)]
enum Genes<'a> {
    Weights(&'a [f64]),
    Allocation(&'a [u32]),
}

fn table(place_columns: &[&str], places: &[Vec<u32>], rows: &[Individual]) -> Result<Vec<u8>> {
    let mut header: Vec<String> = place_columns.iter().map(|c| c.to_string()).collect();
    header.extend(["fitness", "dog_dog", "dog_sheep", "dog_pen"].map(String::from));
    let trials = rows.iter().map(|r| r.seeds.len()).max().unwrap_or(0);
    if let Some(first) = rows.first() {
        let genes = genome_columns(&first.genome)?;
        for (k, r) in rows.iter().enumerate() {
            if genes != genome_columns(&r.genome)? {
                bail!("row {k}'s genome is not of the same kind and length as the first's");
            }
        }
        header.extend((0..trials).map(|t| format!("seed_{t}")));
        header.extend(genes);
    }
    let records: Vec<Row> = rows
        .iter()
        .zip(places)
        .map(|(r, place)| Row {
            place,
            fitness: r.fitness,
            dog_dog: r.descriptors.dog_dog,
            dog_sheep: r.descriptors.dog_sheep,
            dog_pen: r.descriptors.dog_pen,
            seeds: (0..trials).map(|t| r.seeds.get(t).copied()).collect(),
            genome: match &r.genome {
                Genome::Weights(w) => Genes::Weights(w),
                Genome::Allocation(a) => Genes::Allocation(a),
            },
        })
        .collect();
    csv_bytes_with_header(&header, &records)
}

/// The genome's column names.
pub fn genome_columns(genome: &Genome) -> Result<Vec<String>> {
    Ok(match genome {
        Genome::Weights(w) if w.len() == GENES => (0..GENES).map(|j| format!("w{j}")).collect(),
        Genome::Weights(w) if !w.is_empty() && w.len() % GENES == 0 => (0..w.len() / GENES)
            .flat_map(|i| (0..GENES).map(move |j| format!("dog{i}_w{j}")))
            .collect(),
        Genome::Weights(w) => bail!(
            "a genome of {} weights is not one controller ({GENES}) nor one per dog",
            w.len()
        ),
        Genome::Allocation(a) => (0..a.len()).map(|i| format!("dog{i}")).collect(),
    })
}
