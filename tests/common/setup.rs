//! What tests start from: the shipped scenes, the fixed genomes of `tests/data/`, small
//! experiments run through the library, thread pools of a given size; and how a test that
//! cannot run here says so.

use super::files::in_crate;
use sheepdog::evo::{Algorithm, Archive, Resampling};
use sheepdog::experiment::experiment_file::default_settings;
use sheepdog::experiment::genome_file::load_genome;
use sheepdog::experiment::{Experiment, RunDir, RunOptions, RunOutcome, load_scene};
use sheepdog::sim::Scene;
use sheepdog::sim::network::{Weights, random_weights};
use sheepdog::sim::rng::Rng;
use std::path::{Path, PathBuf};

/// The shipped file `scenes/NAME.ron`: a scene, a study, the evolution settings.
pub fn shipped_path(name: &str) -> PathBuf {
    in_crate(&format!("scenes/{name}.ron"))
}

/// The shipped scene `name`.
pub fn shipped_scene(name: &str) -> Scene {
    load_scene(&shipped_path(name)).unwrap()
}

/// The one controller of the genome file `relative` (under the crate's root).
fn genome(relative: &str) -> Weights {
    load_genome(&in_crate(relative), 1).unwrap()[0]
}

/// The champion SSGA evolved on the easy scene (`tests/data/champion-shom-easy.ron`).
pub fn champion() -> Weights {
    genome("tests/data/champion-shom-easy.ron")
}

/// The hand-built herder network (`tests/data/herder.ron`).
pub fn herder() -> Weights {
    genome("tests/data/herder.ron")
}

/// A controller of random weights, drawn from `seed`.
pub fn weights_from(seed: u64) -> Weights {
    random_weights(&mut Rng::new(seed))
}

/// An experiment of `algorithm` on the shipped scene `scene_name`, named as the command line
/// names it, with the default settings but its population and generations.
pub fn experiment(
    algorithm: Algorithm,
    scene_name: &str,
    population: u32,
    generations: u32,
    seed: u64,
) -> Experiment {
    let mut settings = default_settings();
    settings.population = population;
    settings.generations = generations;
    Experiment::named(
        algorithm,
        Resampling::Never,
        seed,
        settings,
        shipped_scene(scene_name),
    )
}

/// Runs `e` in `dir` through the library (no binary), which must not fail.
pub fn run_experiment(
    dir: &Path,
    e: &Experiment,
    reference: Option<&Archive>,
    options: RunOptions,
) -> RunOutcome {
    RunDir::new(dir)
        .run(Some(e), reference, &options, |_, _| {})
        .unwrap()
}

/// Options that stop a run after `generations` generations.
pub fn stopping_after(generations: u32) -> RunOptions {
    RunOptions {
        stop_after: Some(generations),
        ..Default::default()
    }
}

/// Options that resume a stopped run.
pub fn resuming() -> RunOptions {
    RunOptions {
        resume: true,
        ..Default::default()
    }
}

/// `f` run on a rayon pool of `threads` threads.
pub fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// The variable under which no test may skip: `.ci/run` sets it, so that CI runs everything.
pub const NO_SKIP: &str = "SHEEPDOG_NO_SKIP";

/// Says, where `cargo test` shows it (straight to standard error, not through the captured
/// `eprintln!`), that a test could not run here and why, in one line of the same form for
/// every optional part: `SKIPPED <test>: needs <what> (<why>)`. The test then returns.
/// Under `SHEEPDOG_NO_SKIP=1` it fails instead.
pub fn skipped(test: &str, needs: &str, why: &str) {
    use std::io::Write;
    let line = format!("SKIPPED {test}: needs {needs} ({why})");
    if std::env::var_os(NO_SKIP).is_some_and(|v| !v.is_empty() && v != "0") {
        panic!("{line}, and {NO_SKIP} is set: nothing may skip");
    }
    let _ = writeln!(std::io::stderr(), "{line}");
}
