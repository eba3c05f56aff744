//! `experiment.ron` of a run: the experiment with its scene read in, written first, so that
//! the run is a pure function of it (with the reference archive, for allocations). Checked
//! as the experiment files are, its scene included; and which parts of two experiments
//! differ, for telling a run of another experiment or an edited one.

use crate::experiment::checks::{Found, join, located};
use crate::experiment::experiment_file::{Experiment, name_problem};
use crate::experiment::ron_file::{FileError, read_ron};
use std::path::Path;

pub const EXPERIMENT: &str = "experiment.ron";

/// Problems with an experiment as a run directory stores it, its scene included.
pub fn experiment_problems(e: &Experiment) -> Vec<Found> {
    let mut found: Vec<Found> = Vec::new();
    if let Some(message) = name_problem(&e.name) {
        found.push(("name".into(), message));
    }
    if let Some(message) = e.algorithm.resampling_problem(e.resampling) {
        found.push(("resampling".into(), message));
    }
    if let Some(message) = e.algorithm.training_problem(&e.training) {
        found.push(("training".into(), message));
    }
    if let Some(message) = e.algorithm.settings_problem(&e.settings) {
        found.push(("settings.population".into(), message));
    }
    for (field, message) in e.settings.problems() {
        found.push((join("settings", &field), message));
    }
    for p in e.scene.problems() {
        found.push((join("scene", &p.field), p.message));
    }
    if let Some(grid) = e.training.grid()
        && found.is_empty()
    {
        for p in grid.problems(&e.scene) {
            found.push((join("training", &p.field), p.message));
        }
    }
    found
}

/// Reads and checks the experiment a run directory stores, its scene included.
pub fn load_run_experiment(path: &Path) -> Result<Experiment, FileError> {
    let (experiment, text): (Experiment, String) = read_ron(path)?;
    let found = experiment_problems(&experiment);
    located(path, &text, found, experiment)
}

/// Which parts of two experiments differ, if any.
pub fn difference(a: &Experiment, b: &Experiment) -> Option<String> {
    // Destructured, so that a field added to experiments cannot be left out here.
    let Experiment {
        name,
        algorithm,
        resampling,
        search,
        training,
        objective,
        seed,
        settings,
        scene,
    } = a;
    let parts: Vec<&str> = [
        (name != &b.name, "name"),
        (algorithm != &b.algorithm, "algorithm"),
        (resampling != &b.resampling, "resampling"),
        (search != &b.search, "search"),
        (training != &b.training, "training"),
        (objective != &b.objective, "objective"),
        (seed != &b.seed, "seed"),
        (settings != &b.settings, "settings"),
        (scene != &b.scene, "scene"),
    ]
    .into_iter()
    .filter_map(|(differs, part)| differs.then_some(part))
    .collect();
    (!parts.is_empty()).then(|| parts.join(", "))
}
