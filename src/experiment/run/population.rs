//! `population.ron`: a finished run's final population (MAP-Elites: the last offspring),
//! held to the generation it is of; and a population file read on its own (an export),
//! each individual held to what holds without its run. It records the simulation version
//! that scored its individuals, then the individuals; a file written before files recorded
//! the version is the bare list of individuals.

use super::individual::{SeedRule, environment_problems, scored_problems};
use super::shape::RunShape;
use crate::evo::Individual;
use crate::evo::evaluation::generation_trial_seed;
use crate::experiment::atomic::write_ron_atomic;
use crate::experiment::checks::{Found, join, located};
use crate::experiment::ron_file::{FileError, first_token, parse_ron};
use crate::sim::SIMULATION_VERSION;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const POPULATION: &str = "population.ron";

#[derive(Serialize)]
struct Written<'a> {
    simulation_version: u32,
    individuals: &'a [Individual],
}

#[derive(Deserialize)]
struct Read {
    #[serde(default, deserialize_with = "super::version::recorded")]
    simulation_version: Option<u32>,
    individuals: Vec<Individual>,
}

/// Whether a file's text is a population's rather than an archive's: a bare list, or a
/// struct with individuals.
pub fn is_population(text: &str) -> bool {
    /// Whether a struct has an `individuals` field, whatever it holds.
    #[derive(Deserialize)]
    struct Probe {
        #[serde(default, deserialize_with = "present")]
        individuals: bool,
    }
    fn present<'de, D: serde::Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
        serde::de::IgnoredAny::deserialize(d).map(|_| true)
    }
    match first_token(text) {
        Some('[') => true,
        Some('(') => ron::from_str::<Probe>(text).is_ok_and(|p| p.individuals),
        _ => false,
    }
}

/// Writes `population` to `path` atomically, as scored by this build's simulation.
pub fn write_population(path: &Path, population: &[Individual]) -> anyhow::Result<()> {
    write_ron_atomic(
        path,
        &Written {
            simulation_version: SIMULATION_VERSION,
            individuals: population,
        },
    )
}

/// A population file's individuals and the simulation version it records, from its text.
pub fn read_population_text(
    path: &Path,
    text: &str,
) -> Result<(Vec<Individual>, Option<u32>), FileError> {
    let parsed = if first_token(text) == Some('[') {
        parse_ron::<Vec<Individual>>(text).map(|p| (p, None))
    } else {
        parse_ron::<Read>(text).map(|r| (r.individuals, r.simulation_version))
    };
    parsed.map_err(|p| FileError::single(path, p))
}

fn read_population_file(path: &Path) -> Result<(Vec<Individual>, Option<u32>, String), FileError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| FileError::whole(path, format!("cannot read the file: {e}")))?;
    let (population, version) = read_population_text(path, &text)?;
    Ok((population, version, text))
}

/// Problems with the population of generation `generation` of a run, at `field`.
pub fn population_problems(
    population: &[Individual],
    field: &str,
    shape: &RunShape,
    generation: u32,
) -> Vec<Found> {
    let mut found = Vec::new();
    let wanted = shape.experiment.settings.population as usize;
    if population.len() != wanted {
        found.push((
            field.to_string(),
            format!(
                "{} individuals; the run's population is {wanted}",
                population.len()
            ),
        ));
    }
    for (i, ind) in population.iter().enumerate() {
        found.extend(scored_problems(
            &join(field, &format!("[{i}]")),
            &ind.genome,
            ind.fitness,
            &ind.descriptors,
            &ind.seeds,
            Some(shape),
            SeedRule::Exactly {
                generation,
                index: i as u32,
            },
        ));
        found.extend(environment_problems(
            &join(field, &format!("[{i}]")),
            &ind.environment,
            &ind.seeds,
            Some(shape),
        ));
    }
    found
}

/// Problems with a population that may belong to no run: each individual on its own.
pub fn loose_population_problems(population: &[Individual]) -> Vec<Found> {
    let mut found = Vec::new();
    for (i, ind) in population.iter().enumerate() {
        found.extend(scored_problems(
            &format!("[{i}]"),
            &ind.genome,
            ind.fitness,
            &ind.descriptors,
            &ind.seeds,
            None,
            SeedRule::Any,
        ));
    }
    found
}

/// Reads and checks a run's final population against the run, with the simulation version
/// it records.
pub fn load_run_population(
    path: &Path,
    shape: &RunShape,
) -> Result<(Vec<Individual>, Option<u32>), FileError> {
    let (population, version, text) = read_population_file(path)?;
    let found = population_problems(&population, "", shape, final_generation(shape, &population));
    located(path, &text, found, (population, version))
}

/// The generation a run's final population is of: the last, unless a budget of
/// evaluations ended the run before it; then the one whose trial seeds its first
/// individual has (the last when none has, for the check to name).
fn final_generation(shape: &RunShape, population: &[Individual]) -> u32 {
    let e = shape.experiment;
    let last = e.settings.generations;
    let first_seed = population.first().and_then(|i| i.seeds.first());
    match (e.settings.evaluations, first_seed) {
        (Some(_), Some(&seed)) => (1..=last)
            .find(|&g| generation_trial_seed(e.seed, &e.training, g as u64, 0, 0) == seed)
            .unwrap_or(last),
        _ => last,
    }
}
