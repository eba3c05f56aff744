//! A dog's step (docs/MODEL.md §5), the plain way: its radar and pen sensor become the
//! network's inputs, and its controller (its network, or the team's baseline) decides.

use super::baseline::baseline_action;
use super::geometry::{pen_centre, pen_edge_distance};
use super::network::network;
use super::radar::{Hit, RayHits, Reading, rays, reading};
use super::world::{Agent, World, bearing, positions, positions_but};
use crate::sim::network::{INPUTS, OUTPUTS};
use crate::sim::{Scene, Team};
use std::f64::consts::PI;

/// What a dog sensed and decided in one step.
#[derive(Clone, Debug, PartialEq)]
pub struct DogStep {
    pub rays: Vec<RayHits>,
    pub reading: Reading,
    pub inputs: [f64; INPUTS],
    /// Speed and turn, each in [−1, 1].
    pub outputs: [f64; OUTPUTS],
    /// px this step, forward when positive.
    pub speed: f64,
    /// Radians this step, clockwise when positive.
    pub turn: f64,
}

/// The nine network inputs of a dog, from its reading and its place relative to the pen.
pub fn dog_inputs(scene: &Scene, me: &Agent, reading: &Reading) -> [f64; INPUTS] {
    let range = scene.dogs.radar.range;
    let seen = |hit: Option<Hit>| match hit {
        Some(h) => [1.0 - h.distance / range, h.angle / PI],
        None => [0.0, 0.0],
    };
    let [wall_d, wall_a] = seen(reading.wall);
    let [dog_d, dog_a] = seen(reading.dog);
    let [sheep_d, sheep_a] = seen(reading.sheep);
    let pen_d = 1.0 - pen_edge_distance(scene, me.position) / scene.dogs.pen_distance_scale;
    let pen_a = bearing(me, pen_centre(scene)) / PI;
    [
        1.0, wall_d, wall_a, dog_d, dog_a, sheep_d, sheep_a, pen_d, pen_a,
    ]
}

/// Dog `i`'s step: its radar sees the walls, the other dogs and the remaining sheep, and
/// its controller (its network, or the team's baseline of §16) decides.
pub fn dog_step(scene: &Scene, world: &World, i: usize, team: Team) -> DogStep {
    let me = &world.dogs[i];
    let rays = rays(
        scene,
        &scene.dogs.radar,
        me,
        &positions_but(&world.dogs, i),
        &positions(&world.sheep),
    );
    let reading = reading(&rays);
    let inputs = dog_inputs(scene, me, &reading);
    let mut step = DogStep {
        rays,
        reading,
        inputs,
        outputs: [0.0; OUTPUTS],
        speed: 0.0,
        turn: 0.0,
    };
    decide(scene, world, i, team, &mut step);
    step
}

/// Sets the outputs (fractions of the max speed and turn) and the action of a dog whose
/// inputs are `step.inputs`.
pub(super) fn decide(scene: &Scene, world: &World, i: usize, team: Team, step: &mut DogStep) {
    let (max_speed, max_turn) = (scene.dogs.max_speed, scene.dogs.max_turn_deg.to_radians());
    match team {
        Team::Baseline(b) => {
            (step.speed, step.turn) = baseline_action(scene, world, i, b, &step.inputs);
            step.outputs = [step.speed / max_speed, step.turn / max_turn];
        }
        networks => {
            let weights = networks
                .weights(i)
                .expect("a team of networks has every dog's");
            step.outputs = network(weights, &step.inputs);
            step.speed = step.outputs[0] * max_speed;
            step.turn = step.outputs[1] * max_turn;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::network::GENES;
    use crate::sim::reference::test_support::{agent, world};
    use crate::sim::test_support::easy_scene;

    #[test]
    fn a_dog_aligned_with_a_sheep_sees_it_on_ray_0_at_the_disc_edge() {
        let scene = easy_scene();
        let w = world(&[agent(100.0, 300.0, 0.0)], &[agent(150.0, 300.0, 90.0)]);
        let step = dog_step(&scene, &w, 0, Team::Homogeneous(&[0.0; GENES]));
        assert_eq!(
            step.reading.sheep,
            Some(Hit {
                distance: 47.5,
                angle: 0.0
            })
        );
        assert_eq!(step.reading.dog, None);
        assert_eq!(step.inputs[5], 1.0 - 47.5 / 100.0);
    }
}
