//! What a dog senses and does (docs/MODEL.md §5): its radar and pen sensor become the nine
//! network inputs, and the two outputs become a speed and a turn; a dog turns, then moves.
//! The evaluator senses four dogs at a time and runs their networks eight at a time, in
//! vector lanes (`dog_actions`), to the same bits as one dog at a time (`dog_action`, the
//! workbench's path, and its twin).

use super::action::{DogAction, DogAlteration};
use super::geometry::bearing;
use super::kernels::lanes::{F4, LANES, Real, lane_items};
use super::kernels::math::{atan2_finite, atan2_is_finite};
use super::kernels::single_lanes::SINGLE_LANES;
use super::network::{INPUTS, InputLanes, Network, Outputs};
use super::radar::{Reading, Sighting};
use super::simulator::Simulator;
use super::team::Controllers;
use super::world::{Pose, World};
use std::f64::consts::PI;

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

    /// What every dog does this step, into `actions`: exactly `dog_action` of each, sensed
    /// four dogs at a time and their networks run eight at a time (`NetworkLanes`).
    /// `input_lanes` holds the groups' inputs between the two passes (kept by the caller so
    /// that stepping does not allocate).
    /// `alteration` alters every dog's inputs (`DogAlteration::all_inputs`), then each
    /// dog's action in index order, as `altered_dog_action_from` does one dog at a time.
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
            input_lanes.push(self.inputs(sightings, self.pen_inputs(world, first)));
        }
        if altered {
            alteration.all_inputs(step, input_lanes, n);
        }
        // Every group's networks after every group's sensing: one group's network need
        // not wait for the next group's readings, nor the readings for a network. A network
        // group is two sensing groups (the last again past the last dog: its outputs are
        // dropped).
        let half = SINGLE_LANES / LANES;
        for (g, pair) in input_lanes.chunks(half).enumerate() {
            let first = g * SINGLE_LANES;
            let count = SINGLE_LANES.min(n - first);
            let [speed, turn] = networks
                .lanes(g)
                .forward(&pair[0], pair.last().expect("chunks are not empty"));
            actions.extend((0..count).map(|l| {
                self.action_of(Outputs {
                    speed: speed.0[l] as f64,
                    turn: turn.0[l] as f64,
                })
            }));
        }
        if altered {
            for (i, action) in actions.iter_mut().enumerate() {
                alteration.action(step, i, self, action);
            }
        }
    }

    /// A dog turns first, then translates along its new heading.
    pub fn moved_dog(&self, pose: Pose, action: DogAction) -> Pose {
        pose.turned_and_moved(action.turn, action.speed, &self.bounds)
    }

    /// The network's outputs as a speed and a turn.
    pub(crate) fn action_of(&self, out: Outputs) -> DogAction {
        DogAction {
            speed: out.speed * self.scene.dogs.max_speed,
            turn: out.turn * self.dog_max_turn,
        }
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
    use crate::sim::action::Unaltered;
    use crate::sim::geometry::Vec2;
    use crate::sim::network::{GENES, HIDDEN, Network, Weights};
    use crate::sim::team::Team;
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
        // The network's f32 outputs, each within 1e-6 of tanh(tanh 1).
        let out = 1f64.tanh().tanh();
        assert!((a.speed - 2.0 * out).abs() < 2e-6);
        assert!((a.turn + 30f64.to_radians() * out).abs() < 1e-6);
        assert_eq!(a.speed / 2.0, -a.turn / 30f64.to_radians());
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

    #[test]
    fn walls_clamp_the_disc_inside_the_arena() {
        let sim = Simulator::new(&easy_scene());
        let world = world_with(&sim, &[(Vec2::new(3.0, 300.0), std::f64::consts::PI)], &[]);
        let moved = sim.moved_dog(
            world.dogs.pose(0),
            DogAction {
                speed: 2.0,
                turn: 0.0,
            },
        );
        assert_eq!(moved.position, Vec2::new(2.5, 300.0));
    }

    #[test]
    fn a_dog_turns_before_it_moves() {
        let sim = Simulator::new(&easy_scene());
        let world = world_with(&sim, &[(Vec2::new(100.0, 100.0), 0.0)], &[]);
        let quarter = std::f64::consts::FRAC_PI_2;
        let moved = sim.moved_dog(
            world.dogs.pose(0),
            DogAction {
                speed: -2.0,
                turn: quarter,
            },
        );
        let p = moved.position;
        assert!(
            (p.x - 100.0).abs() < 1e-12 && (p.y - 98.0).abs() < 1e-12,
            "{p:?}"
        );
        assert!((moved.heading - quarter).abs() < 1e-12);
    }
}
