//! What a dog senses and does (docs/MODEL.md §5): its radar and pen sensor become the nine
//! network inputs, and the two outputs become a speed and a turn. The evaluator does the
//! same for four dogs at a time (`kernels::four_dogs`), to the same bits.

use super::geometry::bearing;
use super::kernels::lanes::Real;
use super::network::{INPUTS, Network, Outputs};
use super::radar::{Reading, Sighting};
use super::simulator::{Controllers, Simulator};
use super::world::World;
use std::f64::consts::PI;

/// What a dog does in one step: a signed speed (px/step) and a turn (radians, clockwise).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DogAction {
    pub speed: f64,
    pub turn: f64,
}

/// What may alter the dogs' inputs and actions from outside the model's rules: a
/// perturbation (docs/MODEL.md §14). `Unaltered` alters nothing, at no cost.
pub trait DogAlteration {
    /// Whether anything is altered in step `step` (asked once a step).
    fn active(&self, step: u32) -> bool;
    /// Dog `dog`'s inputs, as its sensors give them this step.
    fn inputs(&mut self, step: u32, dog: usize, inputs: &mut [f64; INPUTS]);
    /// Dog `dog`'s action, as its actuators carry it out this step.
    fn action(&mut self, step: u32, dog: usize, sim: &Simulator, action: &mut DogAction);
}

/// The dogs as the model has them.
pub struct Unaltered;

impl DogAlteration for Unaltered {
    #[inline(always)]
    fn active(&self, _: u32) -> bool {
        false
    }
    #[inline(always)]
    fn inputs(&mut self, _: u32, _: usize, _: &mut [f64; INPUTS]) {}
    #[inline(always)]
    fn action(&mut self, _: u32, _: usize, _: &Simulator, _: &mut DogAction) {}
}

impl Simulator {
    /// The nearest wall, other dog and sheep on dog `i`'s radar.
    #[inline(always)]
    pub fn dog_reading(&self, world: &World, i: usize) -> Reading {
        let dogs = &world.dogs;
        let view = dogs.viewpoint(i);
        let radar = &self.dog_radar;
        let (range, r) = (radar.range(), self.scene.body_radius);
        let arena = &self.scene.arena;
        let near = &world.neighbours;
        Reading {
            wall: radar.nearest_wall(view, arena.width, arena.height, range),
            dog: radar.nearest_disc(view, &near.dogs_near_dog[i], r, range),
            sheep: radar.nearest_disc(view, &near.sheep_near_dog[i], r, range),
        }
    }

    /// The network's inputs for dog `i`, in the order of docs/MODEL.md §5.
    pub fn dog_inputs(&self, world: &World, i: usize) -> [f64; INPUTS] {
        self.dog_inputs_from(world, i, &self.dog_reading(world, i))
    }

    /// The network's inputs for dog `i` whose radar gave `reading`.
    pub fn dog_inputs_from(&self, world: &World, i: usize, reading: &Reading) -> [f64; INPUTS] {
        let p = world.dogs.position[i];
        let pen_distance = 1.0 - self.pen_edge_distance(p) / self.scene.dogs.pen_distance_scale;
        let pen_angle = bearing(world.dogs.direction[i], self.pen_centre - p) / PI;
        let sighting = |s: Sighting| [s.distance, s.angle];
        let sightings = [reading.wall, reading.dog, reading.sheep].map(sighting);
        self.inputs(sightings, [pen_distance, pen_angle])
    }

    /// The inputs of one dog (`f64`) or of four side by side (`F4`), in the order of
    /// docs/MODEL.md §5, from the distances and angles the radar reports of the wall, the
    /// nearest dog and the nearest sheep (∞ and 0 for none), and the pen sensor's inputs.
    #[inline(always)]
    pub(crate) fn inputs<T: Real>(&self, sightings: [[T; 2]; 3], pen: [T; 2]) -> [T; INPUTS] {
        let (k, range) = (T::splat, T::splat(self.dog_radar.range()));
        // Seen: 1 − d/range and angle/π; nothing seen: (0, 0). Chosen by a mask, as whether
        // a radar sees something is data no branch predictor learns.
        let encode = |[d, a]: [T; 2]| {
            let found = d.lt(k(f64::INFINITY));
            [T::select(found, k(1.0) - d / range, k(0.0)), a / k(PI)]
        };
        let [wall_d, wall_a] = encode(sightings[0]);
        let [dog_d, dog_a] = encode(sightings[1]);
        let [sheep_d, sheep_a] = encode(sightings[2]);
        let [pen_d, pen_a] = pen;
        [
            k(1.0),
            wall_d,
            wall_a,
            dog_d,
            dog_a,
            sheep_d,
            sheep_a,
            pen_d,
            pen_a,
        ]
    }

    /// What dog `i`, driven by `network`, does this step.
    pub fn dog_action(&self, world: &World, i: usize, network: &Network) -> DogAction {
        self.dog_action_from(world, i, &self.dog_reading(world, i), network)
    }

    /// What dog `i`, driven by `network`, does this step when its radar gave `reading`.
    pub fn dog_action_from(
        &self,
        world: &World,
        i: usize,
        reading: &Reading,
        network: &Network,
    ) -> DogAction {
        self.action_of(network.forward(&self.dog_inputs_from(world, i, reading)))
    }

    /// What dog `i`, driven by `network`, does this step when its radar gave `reading`
    /// and `alteration` alters its inputs and action: the one-dog twin of the evaluator's
    /// altered step, drawing in the same order when called for the dogs in index order.
    pub fn altered_dog_action_from(
        &self,
        world: &World,
        i: usize,
        reading: &Reading,
        network: &Network,
        alteration: &mut impl DogAlteration,
    ) -> DogAction {
        let mut inputs = self.dog_inputs_from(world, i, reading);
        let active = alteration.active(world.step);
        if active {
            alteration.inputs(world.step, i, &mut inputs);
        }
        let mut action = self.action_of(network.forward(&inputs));
        if active {
            alteration.action(world.step, i, self, &mut action);
        }
        action
    }

    /// What every dog does this step, one dog at a time in index order, dog i from the
    /// reading `readings[i]` its radar gave: the workbench's path, the twin of the
    /// evaluator's `dog_actions`, drawing for `alteration` in the same order.
    pub fn decide_dogs(
        &self,
        world: &World,
        readings: &[Reading],
        controllers: &Controllers,
        alteration: &mut impl DogAlteration,
    ) -> Vec<DogAction> {
        match controllers {
            Controllers::Networks(team) => (0..world.dogs.len())
                .map(|i| {
                    self.altered_dog_action_from(
                        world,
                        i,
                        &readings[i],
                        team.network(i),
                        alteration,
                    )
                })
                .collect(),
            Controllers::Baseline(baseline) => {
                let mut actions = Vec::new();
                self.baseline_actions(world, baseline, alteration, &mut actions);
                actions
            }
        }
    }

    /// The network's outputs as a speed and a turn.
    pub(crate) fn action_of(&self, out: Outputs) -> DogAction {
        DogAction {
            speed: out.speed * self.scene.dogs.max_speed,
            turn: out.turn * self.dog_max_turn,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::geometry::Vec2;
    use crate::sim::network::{GENES, HIDDEN, Network};
    use crate::sim::test_support::{easy_scene, world_with};

    #[test]
    fn inputs_of_a_dog_facing_a_sheep_with_the_pen_behind() {
        let sim = Simulator::new(&easy_scene());
        // Dog at (100, 300) heading east, a sheep 50 px ahead; the pen centre is straight
        // ahead too, 200 px away (100 px to its edge).
        let world = world_with(
            &sim,
            &[(Vec2::new(100.0, 300.0), 0.0)],
            &[(Vec2::new(150.0, 300.0), 0.0)],
        );
        let x = sim.dog_inputs(&world, 0);
        assert_eq!(x[0], 1.0);
        assert_eq!(
            (x[1], x[2]),
            (0.0, 0.0),
            "the only near wall is behind the dog"
        );
        assert_eq!((x[3], x[4]), (0.0, 0.0), "no other dog");
        assert!((x[5] - (1.0 - 47.5 / 100.0)).abs() < 1e-12);
        assert_eq!(x[6], 0.0);
        assert!((x[7] - (1.0 - 100.0 / 324.26)).abs() < 1e-12);
        assert_eq!(x[8], 0.0);
    }

    #[test]
    fn pen_input_is_one_inside_and_its_angle_is_the_bearing_of_the_centre() {
        let sim = Simulator::new(&easy_scene());
        // Inside the pen, heading north, centre to the right.
        let world = world_with(&sim, &[(Vec2::new(250.0, 300.0), -PI / 2.0)], &[]);
        let x = sim.dog_inputs(&world, 0);
        assert_eq!(x[7], 1.0);
        assert!((x[8] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn the_action_scales_outputs_by_max_speed_and_max_turn() {
        let sim = Simulator::new(&easy_scene());
        let world = world_with(&sim, &[(Vec2::new(300.0, 300.0), 0.0)], &[]);
        // Bias → hidden 0 with weight 1; hidden 0 → speed 1, → turn −1.
        let mut w = [0.0; GENES];
        w[0] = 1.0;
        w[90] = 1.0;
        w[90 + HIDDEN] = -1.0;
        let a = sim.dog_action(&world, 0, &Network::new(&w));
        let out = 1f64.tanh().tanh();
        assert!((a.speed - 2.0 * out).abs() < 1e-12);
        assert!((a.turn + 30f64.to_radians() * out).abs() < 1e-12);
    }
}
