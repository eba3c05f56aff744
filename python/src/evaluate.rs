//! `sheepdog.evaluate`: swarms' fitness, descriptors and captured counts on a scene, every
//! trial of every swarm in parallel with the GIL released, the same bits as
//! `sheepdog evaluate --json` for the same swarm and trial seeds.

use crate::errors::{bad, refused};
use crate::scene::Scene;
use numpy::ndarray::Array2;
use numpy::{Element, IntoPyArray, PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sheepdog::evo::genome::team;
use sheepdog::evo::{Evaluation, evaluate_all_with, trial_seed};
use sheepdog::experiment::baseline_file::load_baseline;
use sheepdog::sim::Team;
use sheepdog::sim::network::{GENES, Weights};
use std::path::PathBuf;

/// Rows of 110 weights (one controller every dog runs) or 110 × dogs (one per dog), each
/// weight a number in [−1, 1], as the controllers of each swarm.
pub fn swarms(
    genomes: &PyReadonlyArray2<f64>,
    dogs: usize,
    argument: &str,
) -> PyResult<Vec<Vec<Weights>>> {
    let a = genomes.as_array();
    let (rows, columns) = a.dim();
    if rows == 0 {
        return Err(bad(
            argument,
            "holds no genome: give an array of shape (n, 110) with n ≥ 1",
        ));
    }
    if columns != GENES && columns != GENES * dogs {
        return Err(bad(
            argument,
            format!(
                "has {columns} columns; a genome is {GENES} weights (one controller every dog runs) or {} (one per dog for the scene's {dogs} dogs)",
                GENES * dogs
            ),
        ));
    }
    if let Some(((r, c), v)) = a.indexed_iter().find(|(_, v)| !(-1.0..=1.0).contains(*v)) {
        return Err(bad(
            argument,
            format!("row {r}, column {c} is {v}: weights are numbers in [-1, 1]"),
        ));
    }
    Ok(a.rows()
        .into_iter()
        .map(|row| {
            let genes: Vec<f64> = row.iter().copied().collect();
            genes.as_chunks::<GENES>().0.to_vec()
        })
        .collect())
}

/// The trial seeds: given, one row per swarm; or from the master seed, swarm i's trial t
/// on the seed (0, i, t) of `sheepdog evaluate --seed` (docs/MODEL.md §8).
fn trial_seeds(
    given: Option<PyReadonlyArray2<u64>>,
    swarms: usize,
    trials: Option<u32>,
    seed: u64,
) -> PyResult<Vec<Vec<u64>>> {
    match given {
        Some(s) => {
            let a = s.as_array();
            let (rows, columns) = a.dim();
            if rows != swarms {
                return Err(bad(
                    "seeds",
                    format!(
                        "has {rows} rows for {swarms} swarms: give one row of trial seeds per swarm"
                    ),
                ));
            }
            if columns == 0 {
                return Err(bad(
                    "seeds",
                    "has no columns: give at least one trial seed per swarm",
                ));
            }
            if let Some(t) = trials
                && t as usize != columns
            {
                return Err(bad(
                    "trials",
                    format!(
                        "is {t}, but seeds gives {columns} trials per swarm: give one or the other"
                    ),
                ));
            }
            Ok(a.rows().into_iter().map(|r| r.to_vec()).collect())
        }
        None => {
            let trials = trials.unwrap_or(3);
            if trials == 0 {
                return Err(bad("trials", "must be at least 1"));
            }
            Ok((0..swarms as u64)
                .map(|i| {
                    (0..trials as u64)
                        .map(|t| trial_seed(seed, 0, i, t))
                        .collect()
                })
                .collect())
        }
    }
}

/// Sets `d[key]` to a numpy array of `shape` holding `data` row by row.
pub fn set_matrix<T: Element>(
    d: &Bound<'_, PyDict>,
    key: &str,
    shape: (usize, usize),
    data: Vec<T>,
) -> PyResult<()> {
    let array = Array2::from_shape_vec(shape, data).map_err(|e| bad(key, e))?;
    d.set_item(key, array.into_pyarray(d.py()))
}

/// What `evaluate` gives Python: arrays by swarm.
pub fn as_dict<'py>(py: Python<'py>, evaluations: &[Evaluation]) -> PyResult<Bound<'py, PyDict>> {
    let n = evaluations.len();
    let trials = evaluations.first().map_or(0, |e| e.trials.len());
    let fitness: Vec<f64> = evaluations.iter().map(|e| e.fitness).collect();
    let descriptors: Vec<f64> = evaluations
        .iter()
        .flat_map(|e| e.descriptors.as_array())
        .collect();
    let captured: Vec<u32> = evaluations
        .iter()
        .flat_map(|e| e.trials.iter().map(|t| t.captured))
        .collect();
    let seeds: Vec<u64> = evaluations.iter().flat_map(|e| e.seeds()).collect();
    let d = PyDict::new(py);
    d.set_item("fitness", PyArray1::from_vec(py, fitness))?;
    set_matrix(&d, "descriptors", (n, 3), descriptors)?;
    set_matrix(&d, "captured", (n, trials), captured)?;
    set_matrix(&d, "seeds", (n, trials), seeds)?;
    Ok(d)
}

#[pyfunction]
#[pyo3(signature = (scene, genomes=None, trials=None, seed=1, seeds=None, controller=None, baselines=None))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate<'py>(
    py: Python<'py>,
    scene: &Scene,
    genomes: Option<PyReadonlyArray2<'py, f64>>,
    trials: Option<u32>,
    seed: u64,
    seeds: Option<PyReadonlyArray2<'py, u64>>,
    controller: Option<&str>,
    baselines: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let dogs = scene.scene.dogs.count as usize;
    let baseline = match (controller, &genomes) {
        (Some(_), Some(_)) => {
            return Err(bad(
                "controller",
                "a baseline drives the dogs instead of genomes: give genomes or controller, not both",
            ));
        }
        (None, None) => return Err(bad("genomes", "give genomes, or a baseline as controller")),
        (Some(name), None) => {
            Some(load_baseline(baselines.as_deref(), name).map_err(|e| refused("controller", e))?)
        }
        (None, Some(_)) => None,
    };
    let controllers = match &genomes {
        Some(g) => swarms(g, dogs, "genomes")?,
        None => Vec::new(),
    };
    let teams: Vec<Team> = match &baseline {
        Some(b) => vec![Team::Baseline(b)],
        None => controllers.iter().map(|c| team(c)).collect(),
    };
    let seeds = trial_seeds(seeds, teams.len(), trials, seed)?;
    let arena = scene.trials();
    let evaluations =
        py.detach(|| evaluate_all_with(|t, s| arena.run(t, s), &teams, |i| seeds[i].clone()));
    as_dict(py, &evaluations)
}
