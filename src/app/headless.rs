//! The simulation plugin without a window: trials run through the same ECS systems the
//! workbench draws, for `sheepdog replay --headless` and for tests.

use super::simulation::{Playback, SimulationPlugin, Trial, insert_trial};
use crate::sim::network::Weights;
use crate::sim::perturbation::Perturbation;
use crate::sim::{Simulator, Swarm, TrialOutcome};
use bevy::prelude::*;

/// A windowless app at the start of a trial of `swarm` from `seed`, taking one step per
/// update.
pub fn trial_app(sim: &Simulator, swarm: &Swarm, seed: u64) -> App {
    perturbed_trial_app(sim, swarm, seed, &Perturbation::none())
}

/// `trial_app` under a perturbation (which must apply to the scene).
pub fn perturbed_trial_app(
    sim: &Simulator,
    swarm: &Swarm,
    seed: u64,
    perturbation: &Perturbation,
) -> App {
    let dogs = sim.scene.dogs.count as usize;
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(SimulationPlugin);
    app.insert_resource(Playback::per_frame(1));
    let trial = Trial::new(sim.clone(), swarm, vec![0; dogs], seed, String::new())
        .perturbed_by(perturbation);
    insert_trial(app.world_mut(), trial);
    app
}

/// Runs one whole trial of networks (one for every dog, or one per dog) in a headless
/// Bevy app, under `perturbation` (`Perturbation::none()` for the scene as it is).
pub fn run_trial(
    sim: &Simulator,
    swarm: &[Weights],
    seed: u64,
    perturbation: &Perturbation,
) -> TrialOutcome {
    let mut app = perturbed_trial_app(sim, &Swarm::Networks(swarm.to_vec()), seed, perturbation);
    while !app.world().resource::<Trial>().finished() {
        app.update();
    }
    let trial = app.world().resource::<Trial>();
    TrialOutcome {
        seed,
        captured: trial.captured,
        score: trial.score(),
        descriptors: trial.means.normalised(&trial.sim),
    }
}
