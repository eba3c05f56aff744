//! The dogs four at a time, as the evaluator steps them: their pen sensors, their inputs
//! and their networks in vector lanes (`F4`), one instruction doing the same step for four
//! dogs. Each is, to the last bit, what `Simulator::dog_action` computes for one dog (the
//! workbench's path, and this kernel's twin), by the same IEEE operations in the same
//! order; the tests below hold them together, and `tests/differential.rs` holds both to
//! the reference model.

use super::lanes::{F4, LANES, Real, lane_items};
use super::math::{atan2_finite, atan2_is_finite};
use crate::sim::dog::{DogAction, DogAlteration};
use crate::sim::geometry::bearing;
use crate::sim::network::{HIDDEN, INPUTS, Network, OUTPUTS, Outputs, forward};
use crate::sim::radar::Sighting;
use crate::sim::simulator::{Controllers, Simulator};
use crate::sim::world::World;
use std::f64::consts::PI;

/// Four networks side by side, lane l of every weight belonging to network l: four dogs'
/// controllers run at once, one vector instruction doing the same step of all four. The
/// forward pass is the one `Network::forward` runs, on lanes, so each lane's outputs are
/// its network's to the last bit.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkLanes {
    to_hidden: [[F4; HIDDEN]; INPUTS],
    to_output: [[F4; OUTPUTS]; HIDDEN],
}

/// The inputs of four dogs, input-major: `[i].0[l]` is input i of the dog in lane l.
pub type InputLanes = [F4; INPUTS];

impl NetworkLanes {
    pub fn new(networks: [&Network; LANES]) -> Self {
        NetworkLanes {
            to_hidden: std::array::from_fn(|i| {
                std::array::from_fn(|h| F4::from_fn(|l| networks[l].to_hidden[i][h]))
            }),
            to_output: std::array::from_fn(|h| {
                std::array::from_fn(|o| F4::from_fn(|l| networks[l].to_output[h][o]))
            }),
        }
    }

    /// The four networks' outputs: speeds, then turns, lane by lane.
    #[inline(always)]
    pub fn forward(&self, inputs: &InputLanes) -> [F4; OUTPUTS] {
        forward(&self.to_hidden, &self.to_output, inputs)
    }
}

impl Simulator {
    /// The pen sensor's inputs (distance, angle) of the four dogs from `first` (the last
    /// dog's again past the last): 1 − the distance to the pen's edge over the scene's
    /// scale, and the bearing of the pen's centre over π.
    #[inline(always)]
    pub(crate) fn pen_inputs(&self, world: &World, first: usize) -> [F4; 2] {
        let dogs = &world.dogs;
        let dog = lane_items(first, dogs.len());
        let c = self.pen_centre;
        // to_pen = pen_centre − p.
        let to_x = F4::splat(c.x) - F4::from_fn(|l| dogs.position[dog[l]].x);
        let to_y = F4::splat(c.y) - F4::from_fn(|l| dogs.position[dog[l]].y);
        let edge = self.pen_edge_distances(to_x, to_y);
        let pen_d = F4::splat(1.0) - edge / F4::splat(self.scene.dogs.pen_distance_scale);
        let (hx, hy) = (
            F4::from_fn(|l| dogs.direction[dog[l]].x),
            F4::from_fn(|l| dogs.direction[dog[l]].y),
        );
        // `bearing`: atan2 of heading × to_pen and heading · to_pen.
        let (cross, dot) = (hx * to_y - hy * to_x, hx * to_x + hy * to_y);
        // Where `atan2` leaves its fast path for one dog (a dog at the pen's centre), all
        // four take `bearing`.
        let finite = (0..LANES).all(|l| atan2_is_finite(cross.0[l], dot.0[l]));
        let angle = if finite {
            let a = atan2_finite(cross, dot);
            a.eq(F4::splat(-PI)).select(F4::splat(PI), a)
        } else {
            F4::from_fn(|l| bearing(dogs.direction[dog[l]], c - dogs.position[dog[l]]))
        };
        [pen_d, angle / F4::splat(PI)]
    }

    /// What every dog does this step, into `actions`: exactly `dog_action` of each, four
    /// dogs at a time (`NetworkLanes`). `input_lanes` holds the groups' inputs between the
    /// two passes (kept by the caller so that stepping does not allocate).
    /// `alteration` alters inputs and actions dog by dog in index order, as
    /// `altered_dog_action_from` does one dog at a time.
    #[inline(always)]
    pub fn dog_actions(
        &self,
        world: &World,
        controllers: &Controllers,
        actions: &mut Vec<DogAction>,
        input_lanes: &mut Vec<InputLanes>,
        alteration: &mut impl DogAlteration,
    ) {
        let networks = match controllers {
            Controllers::Networks(networks) => networks,
            Controllers::Baseline(b) => {
                return self.baseline_actions(world, b, alteration, actions);
            }
        };
        actions.clear();
        input_lanes.clear();
        let n = world.dogs.len();
        let (step, altered) = (world.step, alteration.active(world.step));
        for first in (0..n).step_by(LANES) {
            // Lanes past the last dog read the last dog again; their outputs are dropped.
            // Each input is gathered into lanes from numbers, not stored lane by lane into
            // memory and loaded back as a vector, which the processor cannot forward from
            // its store buffer. The four readings are written out because a closure in
            // `from_fn` kept `dog_reading` from being inlined into the AVX2 step.
            let dog = lane_items(first, n);
            let r0 = self.dog_reading(world, dog[0]);
            let r1 = self.dog_reading(world, dog[1]);
            let r2 = self.dog_reading(world, dog[2]);
            let r3 = self.dog_reading(world, dog[3]);
            let sightings = [
                sighting_lanes([r0.wall, r1.wall, r2.wall, r3.wall]),
                sighting_lanes([r0.dog, r1.dog, r2.dog, r3.dog]),
                sighting_lanes([r0.sheep, r1.sheep, r2.sheep, r3.sheep]),
            ];
            let mut inputs = self.inputs(sightings, self.pen_inputs(world, first));
            if altered {
                for l in 0..LANES.min(n - first) {
                    let mut one: [f64; INPUTS] = std::array::from_fn(|k| inputs[k].0[l]);
                    alteration.inputs(step, first + l, &mut one);
                    for (lane, x) in inputs.iter_mut().zip(one) {
                        lane.0[l] = x;
                    }
                }
            }
            input_lanes.push(inputs);
        }
        // Every group's networks after every group's sensing: one group's network need
        // not wait for the next group's readings, nor the readings for a network.
        for (g, inputs) in input_lanes.iter().enumerate() {
            let first = g * LANES;
            let count = LANES.min(n - first);
            let [speed, turn] = networks.lanes(g).forward(inputs);
            actions.extend((0..count).map(|l| {
                self.action_of(Outputs {
                    speed: speed.0[l],
                    turn: turn.0[l],
                })
            }));
        }
        if altered {
            for (i, action) in actions.iter_mut().enumerate() {
                alteration.action(step, i, self, action);
            }
        }
    }

    /// `pen_edge_distance` of four points, from their offsets (x, y) to or from the pen's
    /// centre: the same squares either way.
    #[inline(always)]
    pub(crate) fn pen_edge_distances(&self, x: F4, y: F4) -> F4 {
        let edge = (x * x + y * y).sqrt() - F4::splat(self.scene.pen.radius);
        // As `max(0)`: no offset is NaN, and no edge distance −0.
        F4::select(edge.lt(F4::splat(0.0)), F4::splat(0.0), edge)
    }
}

/// Four dogs' sightings of one kind as lanes: distances, then angles.
#[inline(always)]
fn sighting_lanes(s: [Sighting; LANES]) -> [F4; 2] {
    [
        F4([s[0].distance, s[1].distance, s[2].distance, s[3].distance]),
        F4([s[0].angle, s[1].angle, s[2].angle, s[3].angle]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::dog::Unaltered;
    use crate::sim::geometry::Vec2;
    use crate::sim::network::{Weights, random_weights};
    use crate::sim::simulator::Team;
    use crate::sim::test_support::{easy_scene, world_with};

    #[test]
    fn four_lanes_give_exactly_what_each_network_gives_alone() {
        let mut rng = crate::sim::rng::Rng::new(9);
        let networks: Vec<Network> = (0..LANES)
            .map(|_| Network::new(&random_weights(&mut rng)))
            .collect();
        // Inputs over the whole range, with large sums (tanh saturating) and exact zeros.
        let inputs: Vec<[f64; INPUTS]> = (0..LANES)
            .map(|l| {
                std::array::from_fn(|i| match (i, l) {
                    (0, _) => 1.0,
                    (_, 3) => 0.0,
                    _ => rng.uniform(-1.0, 1.0) * if l == 2 { 40.0 } else { 1.0 },
                })
            })
            .collect();
        let lanes = NetworkLanes::new(std::array::from_fn(|l| &networks[l]));
        let x: InputLanes = std::array::from_fn(|i| F4::from_fn(|l| inputs[l][i]));
        let [speed, turn] = lanes.forward(&x);
        for l in 0..LANES {
            let alone = networks[l].forward(&inputs[l]);
            assert_eq!(speed.0[l].to_bits(), alone.speed.to_bits(), "lane {l}");
            assert_eq!(turn.0[l].to_bits(), alone.turn.to_bits(), "lane {l}");
        }
    }

    #[test]
    fn pen_inputs_are_the_pen_distance_and_bearing_of_each_dog() {
        let sim = Simulator::new(&easy_scene());
        let mut rng = crate::sim::rng::Rng::new(13);
        // Seven dogs anywhere (two lanes of the second group past the last dog), one at
        // the pen's centre (atan2's slow path: bearing 0).
        let mut dogs: Vec<(Vec2, f64)> = (0..6)
            .map(|_| {
                let p = Vec2::new(rng.uniform(2.5, 597.5), rng.uniform(2.5, 597.5));
                (p, rng.uniform(-PI, PI))
            })
            .collect();
        dogs.push((sim.pen_centre, 0.3));
        let world = world_with(&sim, &dogs, &[]);
        for first in [0, 4] {
            let [pen_d, pen_a] = sim.pen_inputs(&world, first);
            for l in 0..LANES.min(dogs.len() - first) {
                let i = first + l;
                let p = world.dogs.position[i];
                let d = 1.0 - sim.pen_edge_distance(p) / sim.scene.dogs.pen_distance_scale;
                let a = bearing(world.dogs.direction[i], sim.pen_centre - p) / PI;
                assert_eq!(pen_d.0[l].to_bits(), d.to_bits(), "dog {i}");
                assert_eq!(pen_a.0[l].to_bits(), a.to_bits(), "dog {i}");
            }
        }
    }

    #[test]
    fn all_dogs_acting_at_once_is_each_dog_acting_alone() {
        let sim = Simulator::new(&easy_scene());
        let mut rng = crate::sim::rng::Rng::new(4);
        let team: Vec<Weights> = (0..6)
            .map(|_| crate::sim::network::random_weights(&mut rng))
            .collect();
        // Close enough to see each other; six, so that the second group of four has two
        // empty lanes; one dog exactly at the pen's centre, where the pen's bearing takes
        // atan2's slow path.
        let mut dogs: Vec<(Vec2, f64)> = (0..5)
            .map(|i| (Vec2::new(200.0 + 30.0 * i as f64, 150.0), 0.4 * i as f64))
            .collect();
        dogs.push((sim.pen_centre, 1.0));
        let world = world_with(&sim, &dogs, &[(Vec2::new(260.0, 180.0), 0.0)]);
        for controllers in [
            Controllers::new(Team::Heterogeneous(&team)),
            Controllers::new(Team::Homogeneous(&team[0])),
        ] {
            let mut actions = Vec::new();
            sim.dog_actions(
                &world,
                &controllers,
                &mut actions,
                &mut Vec::new(),
                &mut Unaltered,
            );
            let alone: Vec<DogAction> = (0..6)
                .map(|i| sim.dog_action(&world, i, controllers.network(i).unwrap()))
                .collect();
            // Debug prints every f64 exactly: the same text is the same bits.
            assert_eq!(format!("{actions:?}"), format!("{alone:?}"));
        }
    }
}
