//! The simulation plugin without a window: trials run through the same ECS systems the
//! workbench draws, for `sheepdog replay --headless` and for tests.

use super::simulation::{Playback, SimulationPlugin, Trial, insert_trial};
use crate::sim::network::Weights;
use crate::sim::{Simulator, TrialOutcome};
use bevy::prelude::*;

/// Runs one whole trial of `swarm` (one controller, or one per dog) from `seed` in a
/// headless Bevy app, a step per update.
pub fn run_trial(sim: &Simulator, swarm: &[Weights], seed: u64) -> TrialOutcome {
    let dogs = sim.scene.dogs.count as usize;
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(SimulationPlugin);
    app.insert_resource(Playback {
        playing: true,
        steps_per_frame: 1,
        pending: 0,
    });
    insert_trial(
        app.world_mut(),
        Trial::new(sim.clone(), swarm, vec![0; dogs], seed, String::new()),
    );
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
