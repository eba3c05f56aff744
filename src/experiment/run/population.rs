//! `population.ron`: a finished run's final population (MAP-Elites: the last offspring),
//! held to the generation it is of; and a population file read on its own (an export),
//! each individual held to what holds without its run.

use super::individual::{SeedRule, scored_problems};
use super::shape::RunShape;
use crate::evo::{Individual, trial_seed};
use crate::experiment::checks::{Found, join, located};
use crate::experiment::ron_file::{FileError, read_ron};
use std::path::Path;

pub const POPULATION: &str = "population.ron";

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

/// Reads and checks a run's final population against the run.
pub fn load_run_population(path: &Path, shape: &RunShape) -> Result<Vec<Individual>, FileError> {
    let (population, text): (Vec<Individual>, String) = read_ron(path)?;
    let found = population_problems(&population, "", shape, final_generation(shape, &population));
    located(path, &text, found, population)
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
            .find(|&g| trial_seed(e.seed, g as u64, 0, 0) == seed)
            .unwrap_or(last),
        _ => last,
    }
}
