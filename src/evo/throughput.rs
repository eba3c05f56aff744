//! How fast the simulation runs: trials per second on a given number of threads. Used by
//! `sheepdog bench`; a measurement, never a test.

use crate::sim::environment::TrialScenes;
use crate::sim::network::{Weights, random_weights};
use crate::sim::perturbation::PerturbedScene;
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::streams;
use crate::sim::{Scene, Simulator, Team, TrialOutcome};
use rayon::prelude::*;
use std::time::{Duration, Instant};

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Throughput {
    pub threads: usize,
    pub trials: u64,
    pub seconds: f64,
    pub trials_per_second: f64,
    /// (dogs + sheep at the start) × steps per trial, per second.
    pub agent_steps_per_second: f64,
}

/// The controller benchmarks drive every dog with: uniform weights from a fixed seed, so
/// that every measurement simulates the same behaviour.
pub fn benchmark_weights() -> Weights {
    let mut rng = Rng::new(derive_seed(1, &[streams::BENCH]));
    random_weights(&mut rng)
}

/// Runs homogeneous trials of `benchmark_weights` on `threads` threads for at least `budget`.
pub fn measure(sim: &Simulator, threads: usize, budget: Duration) -> Result<Throughput, String> {
    measure_trials(&sim.scene, threads, budget, |team, seed| {
        sim.run_trial(team, seed)
    })
}

/// `measure` of trials under a perturbation: the same controller, seeds and batches
/// (agent-steps count the scene's own dogs and sheep, not extra sheep).
pub fn measure_perturbed(
    perturbed: &PerturbedScene,
    threads: usize,
    budget: Duration,
) -> Result<Throughput, String> {
    let scene = &perturbed.simulator_at(0).scene;
    measure_trials(scene, threads, budget, |team, seed| {
        perturbed.run_trial(team, seed)
    })
}

/// `measure` of trials each in the scene its training gives it (an environment drawn from
/// the trial's seed, under randomised training).
pub fn measure_training(
    scenes: &TrialScenes,
    threads: usize,
    budget: Duration,
) -> Result<Throughput, String> {
    measure_trials(&scenes.simulator().scene, threads, budget, |team, seed| {
        let environment = scenes.training().evaluation_environment(&[seed]);
        scenes.run_trial(team, seed, &environment)
    })
}

/// The trials `trial(team, seed)` runs in `scene`, measured as `measure` measures them.
fn measure_trials(
    scene: &Scene,
    threads: usize,
    budget: Duration,
    trial: impl Fn(Team, u64) -> TrialOutcome + Sync,
) -> Result<Throughput, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} threads: {e}"))?;
    let weights = benchmark_weights();
    let team = Team::Homogeneous(&weights);
    let batch = 4 * threads as u64;
    let start = Instant::now();
    let mut trials = 0u64;
    pool.install(|| {
        while start.elapsed() < budget {
            let captured: u32 = (trials..trials + batch)
                .into_par_iter()
                .map(|k| trial(team, derive_seed(2, &[k])).captured)
                .sum();
            std::hint::black_box(captured);
            trials += batch;
        }
    });
    let seconds = start.elapsed().as_secs_f64();
    let s = scene;
    let agent_steps = ((s.dogs.count + s.sheep.count) as u64 * s.steps_per_trial as u64) as f64;
    Ok(Throughput {
        threads,
        trials,
        seconds,
        trials_per_second: trials as f64 / seconds,
        agent_steps_per_second: trials as f64 * agent_steps / seconds,
    })
}
