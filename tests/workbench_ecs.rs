//! The workbench's simulation plugin against the evaluator: for a scene, a swarm and a
//! trial seed, the headless ECS app and `Simulator::step` agree at every step on every
//! position, the captures and the descriptors.
#![cfg(feature = "gui")]

use bevy::prelude::*;
use sheepdog::app::headless::trial_app;
use sheepdog::app::simulation::{Playback, SimulationPlugin, Trial, insert_trial, read_agents};
use sheepdog::experiment::load_scene;
use sheepdog::sim::descriptors::DescriptorMeans;
use sheepdog::sim::network::{Weights, random_weights};
use sheepdog::sim::rng::Rng;
use sheepdog::sim::simulator::{Controllers, StepBuffers};
use sheepdog::sim::{Simulator, Team};
use std::path::Path;

fn weights(seed: u64) -> Weights {
    random_weights(&mut Rng::new(seed))
}

fn compare(scene: &str, swarm: Vec<Weights>, seed: u64) {
    let sim = Simulator::new(
        &load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{scene}.ron")))
            .unwrap(),
    );
    let mut app = trial_app(&sim, &swarm, seed);

    let team = match swarm.as_slice() {
        [one] => Team::Homogeneous(one),
        many => Team::Heterogeneous(many),
    };
    let controllers = Controllers::new(team);
    let mut world = sim.new_world(seed);
    let mut buffers = StepBuffers::default();
    let mut means = DescriptorMeans::default();
    let mut captures = 0;
    for step in 1..=sim.scene.steps_per_trial {
        app.update();
        sim.step(&mut world, &controllers, &mut buffers);
        means.add(sim.sample(&world));
        let (ecs_dogs, ecs_sheep) = read_agents(app.world_mut());
        let expected_dogs: Vec<_> = (0..world.dogs.len()).map(|i| world.dogs.pose(i)).collect();
        assert_eq!(
            ecs_dogs, expected_dogs,
            "{scene}: dogs differ at step {step}"
        );
        let expected_sheep: Vec<_> = (0..world.sheep.len())
            .map(|j| (world.sheep_ids[j], world.sheep.pose(j)))
            .collect();
        assert_eq!(
            ecs_sheep, expected_sheep,
            "{scene}: sheep differ at step {step}"
        );
        let trial = app.world().resource::<Trial>();
        assert_eq!(
            trial.captured, world.captured,
            "{scene}: captures differ at step {step}"
        );
        assert_eq!(trial.step, step);
        captures = world.captured;
    }
    let trial = app.world().resource::<Trial>();
    assert_eq!(trial.descriptors(), means.normalised(&sim).clipped());
    assert!(trial.finished());
    // And both agree with the evaluator's own trial.
    let outcome = sim.run_trial(team, seed);
    assert_eq!(outcome.captured, captures);
    assert_eq!(outcome.descriptors, means.normalised(&sim));
    // A finished trial takes no more steps.
    app.update();
    assert_eq!(
        app.world().resource::<Trial>().step,
        sim.scene.steps_per_trial
    );
}

#[test]
fn homogeneous_swarm_matches_the_evaluator_step_for_step() {
    compare("easy", vec![weights(1)], 11);
}

#[test]
fn heterogeneous_swarm_matches_the_evaluator_step_for_step() {
    compare("difficult", (0..10).map(weights).collect(), 12);
}

#[test]
fn pausing_and_single_steps_advance_exactly_as_asked() {
    let sim = Simulator::new(
        &load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/medium.ron")).unwrap(),
    );
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .add_plugins(SimulationPlugin);
    app.insert_resource(Playback {
        playing: false,
        steps_per_frame: 8,
        pending: 0,
    });
    insert_trial(
        app.world_mut(),
        Trial::new(sim, &[weights(3)], vec![0; 15], 5, "t".into()),
    );
    app.update();
    assert_eq!(app.world().resource::<Trial>().step, 0, "paused");
    app.world_mut().resource_mut::<Playback>().pending = 1;
    app.update();
    assert_eq!(app.world().resource::<Trial>().step, 1, "one step");
    app.world_mut().resource_mut::<Playback>().playing = true;
    app.update();
    assert_eq!(
        app.world().resource::<Trial>().step,
        9,
        "eight steps per frame"
    );
}
