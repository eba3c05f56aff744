//! A scene made ready to simulate, and one synchronous step of the world (docs/MODEL.md §1):
//! every agent senses the state at the start of the step and decides, then all move, then
//! sheep in the pen are captured.

use super::baseline::Baseline;
use super::dog::{DogAction, DogAlteration, Unaltered};
use super::geometry::Vec2;
use super::kernels::dispatch::avx2_dispatch;
use super::kernels::four_dogs::{InputLanes, NetworkLanes};
use super::kernels::lanes::LANES;
use super::kernels::neighbours::Reach;
use super::network::{GENES, Network, Weights};
use super::perturbation::PerturbationState;
use super::radar::Radar;
use super::scene::Scene;
use super::world::{Bounds, Pose, World};

/// The scene with what every step needs precomputed: radars, radians, bounds.
#[derive(Clone, Debug)]
pub struct Simulator {
    pub scene: Scene,
    pub dog_radar: Radar,
    pub sheep_radar: Radar,
    pub pen_centre: Vec2,
    pub bounds: Bounds,
    pub dog_max_turn: f64,
    pub sheep_max_turn: f64,
    pub reach: Reach,
}

/// The controllers of a swarm: one network for every dog, one per dog, or a
/// hand-designed rule that every dog runs (docs/MODEL.md §16).
#[derive(Clone, Copy, Debug)]
pub enum Team<'a> {
    Homogeneous(&'a Weights),
    Heterogeneous(&'a [Weights]),
    Baseline(&'a Baseline),
}

impl Team<'_> {
    /// The network weights dog `dog` runs; None for a baseline.
    pub fn weights(&self, dog: usize) -> Option<&Weights> {
        match self {
            Team::Homogeneous(w) => Some(w),
            Team::Heterogeneous(ws) => Some(&ws[dog]),
            Team::Baseline(_) => None,
        }
    }
}

/// A swarm's controllers, owned: networks (one for every dog, or one per dog) or a
/// baseline every dog runs.
#[derive(Clone, Debug, PartialEq)]
pub enum Swarm {
    Networks(Vec<Weights>),
    Baseline(Baseline),
}

impl Swarm {
    /// The team to run: one network is every dog's; several are one per dog.
    pub fn team(&self) -> Team<'_> {
        match self {
            Swarm::Networks(ws) if ws.len() == 1 => Team::Homogeneous(&ws[0]),
            Swarm::Networks(ws) => Team::Heterogeneous(ws),
            Swarm::Baseline(b) => Team::Baseline(b),
        }
    }
}

/// A team made ready to step, once per trial: its networks, or its rule.
#[derive(Clone, Debug)]
pub enum Controllers {
    Networks(NetworkTeam),
    Baseline(Baseline),
}

impl Controllers {
    pub fn new(team: Team) -> Self {
        match team {
            Team::Baseline(b) => Controllers::Baseline(b.clone()),
            networks => Controllers::Networks(NetworkTeam::new(networks)),
        }
    }

    /// Dog `dog`'s network; None for a baseline.
    pub fn network(&self, dog: usize) -> Option<&Network> {
        match self {
            Controllers::Networks(n) => Some(n.network(dog)),
            Controllers::Baseline(_) => None,
        }
    }
}

/// A team's networks: one per dog, and the same four dogs at a time for stepping
/// (`NetworkLanes`). A homogeneous team has one of each, which every dog uses.
#[derive(Clone, Debug)]
pub struct NetworkTeam {
    networks: Vec<Network>,
    /// Group g runs dogs 4g..4g+3; lanes past the last dog hold an idle network.
    lanes: Vec<NetworkLanes>,
}

impl NetworkTeam {
    /// `team` must be of networks, not a baseline.
    fn new(team: Team) -> Self {
        let networks: Vec<Network> = match team {
            Team::Homogeneous(w) => vec![Network::new(w)],
            Team::Heterogeneous(ws) => ws.iter().map(Network::new).collect(),
            Team::Baseline(_) => unreachable!("a baseline has no networks"),
        };
        let lanes = match team {
            Team::Heterogeneous(_) => {
                let idle = Network::new(&[0.0; GENES]);
                networks
                    .chunks(LANES)
                    .map(|group| {
                        NetworkLanes::new(std::array::from_fn(|l| group.get(l).unwrap_or(&idle)))
                    })
                    .collect()
            }
            _ => vec![NetworkLanes::new([&networks[0]; LANES])],
        };
        NetworkTeam { networks, lanes }
    }

    /// The networks of dogs 4g..4g+3.
    pub fn lanes(&self, group: usize) -> &NetworkLanes {
        if self.lanes.len() == 1 {
            &self.lanes[0]
        } else {
            &self.lanes[group]
        }
    }

    pub fn network(&self, dog: usize) -> &Network {
        if self.networks.len() == 1 {
            &self.networks[0]
        } else {
            &self.networks[dog]
        }
    }
}

/// Per-step decisions, kept between steps so that stepping does not allocate.
#[derive(Clone, Debug, Default)]
pub struct StepBuffers {
    dog_actions: Vec<DogAction>,
    dog_inputs: Vec<InputLanes>,
    sheep_turns: Vec<f64>,
}

impl Simulator {
    /// `scene` must be valid (`Scene::problems` empty): scene files are checked on loading.
    pub fn new(scene: &Scene) -> Self {
        let r = scene.body_radius;
        Simulator {
            scene: scene.clone(),
            dog_radar: Radar::new(&scene.dogs.radar),
            sheep_radar: Radar::new(&scene.sheep.radar),
            pen_centre: Vec2::new(scene.pen.x, scene.pen.y),
            bounds: Bounds {
                min: Vec2::new(r, r),
                max: Vec2::new(scene.arena.width - r, scene.arena.height - r),
            },
            dog_max_turn: scene.dogs.max_turn_deg.to_radians(),
            sheep_max_turn: scene.sheep.max_turn_deg.to_radians(),
            reach: Reach::of(scene),
        }
    }

    pub fn new_world(&self, seed: u64) -> World {
        let mut world = World::new(&self.scene, seed);
        self.update_neighbours(&mut world);
        world
    }

    /// Measures who is near whom; needed after anything moves agents or removes sheep.
    #[inline(always)]
    pub fn update_neighbours(&self, world: &mut World) {
        world
            .neighbours
            .update(&world.dogs.position, &world.sheep.position, &self.reach);
    }

    avx2_dispatch! {
        /// One step of the whole world. Its neighbours must be up to date (they are, for a
        /// world made by `new_world` and stepped only here). Compiled for AVX2 where the
        /// processor has it (`kernels::dispatch`).
        pub fn step / step_avx2 => step_body(
            &self,
            world: &mut World,
            controllers: &Controllers,
            buffers: &mut StepBuffers,
        )
    }

    avx2_dispatch! {
        /// One step of the whole world with the dogs' inputs and actions altered by a
        /// perturbation (docs/MODEL.md §14); otherwise `step`.
        pub fn altered_step / altered_step_avx2 => altered_step_body(
            &self,
            world: &mut World,
            controllers: &Controllers,
            buffers: &mut StepBuffers,
            alteration: &mut PerturbationState,
        )
    }

    #[inline(always)]
    pub(super) fn step_body(
        &self,
        world: &mut World,
        controllers: &Controllers,
        buffers: &mut StepBuffers,
    ) {
        self.step_with(world, controllers, buffers, &mut Unaltered)
    }

    #[inline(always)]
    fn altered_step_body(
        &self,
        world: &mut World,
        controllers: &Controllers,
        buffers: &mut StepBuffers,
        alteration: &mut PerturbationState,
    ) {
        self.step_with(world, controllers, buffers, alteration)
    }

    #[inline(always)]
    fn step_with(
        &self,
        world: &mut World,
        controllers: &Controllers,
        buffers: &mut StepBuffers,
        alteration: &mut impl DogAlteration,
    ) {
        assert_eq!(
            world.dogs.len(),
            self.scene.dogs.count as usize,
            "the world must have the scene's dogs"
        );
        self.dog_actions(
            world,
            controllers,
            &mut buffers.dog_actions,
            &mut buffers.dog_inputs,
            alteration,
        );
        buffers.sheep_turns.clear();
        for j in 0..world.sheep.len() {
            let turn = self.sheep_turn(world, j);
            buffers.sheep_turns.push(turn);
        }
        let actions = &buffers.dog_actions;
        world
            .dogs
            .turn_and_move_all(|i| (actions[i].turn, actions[i].speed), &self.bounds);
        let (turns, max_turn) = (&buffers.sheep_turns, self.sheep_max_turn);
        let speed = self.scene.sheep.speed;
        world
            .sheep
            .turn_and_move_all(|j| (turns[j] * max_turn, speed), &self.bounds);
        self.capture(world);
        self.update_neighbours(world);
        world.step += 1;
    }

    /// A dog turns first, then translates along its new heading.
    pub fn moved_dog(&self, pose: Pose, action: DogAction) -> Pose {
        pose.turned_and_moved(action.turn, action.speed, &self.bounds)
    }

    /// A sheep turns by `turn` (a fraction of its max turn), then walks at its speed.
    pub fn moved_sheep(&self, pose: Pose, turn: f64) -> Pose {
        pose.turned_and_moved(
            turn * self.sheep_max_turn,
            self.scene.sheep.speed,
            &self.bounds,
        )
    }

    /// Whether a sheep whose centre is at `p` is in the pen.
    pub fn is_captured(&self, p: Vec2) -> bool {
        (p - self.pen_centre).length_squared() <= self.scene.pen.radius.powi(2)
    }

    /// Removes the sheep whose centre is within the pen.
    pub fn capture(&self, world: &mut World) {
        world.remove_sheep(|p| self.is_captured(p));
    }

    /// Distance from `p` to the pen's edge; 0 inside the pen.
    pub fn pen_edge_distance(&self, p: Vec2) -> f64 {
        ((p - self.pen_centre).length() - self.scene.pen.radius).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_support::{easy_scene, world_with};

    #[test]
    fn a_sheep_walking_into_the_pen_is_captured_once_and_removed() {
        let sim = Simulator::new(&easy_scene());
        // Heading straight for the centre, 0.5 px outside the capture radius.
        let mut dogs = vec![(Vec2::new(590.0, 590.0), 0.0); sim.scene.dogs.count as usize];
        dogs[0].0 = Vec2::new(550.0, 550.0);
        let mut world = world_with(
            &sim,
            &dogs,
            &[
                (Vec2::new(199.5, 300.0), 0.0),
                (Vec2::new(100.0, 500.0), 0.0),
            ],
        );
        let idle = Controllers::new(Team::Homogeneous(&[0.0; GENES]));
        let mut buffers = StepBuffers::default();
        sim.step(&mut world, &idle, &mut buffers);
        assert_eq!(world.captured, 1);
        assert_eq!(world.sheep.len(), 1);
        assert_eq!(world.sheep_ids, vec![1]);
        sim.step(&mut world, &idle, &mut buffers);
        assert_eq!(world.captured, 1, "a captured sheep is not counted again");
    }

    #[test]
    fn the_step_gives_the_same_bits_with_and_without_avx2() {
        // `step` takes the AVX2 build where the processor has it; `step_body` here is the
        // baseline build. Two teams, 400 steps each, every state compared. Without AVX2
        // both are the baseline: nothing to compare (the golden pins still hold either
        // build to the same bits).
        #[cfg(target_arch = "x86_64")]
        if !std::arch::is_x86_feature_detected!("avx2") {
            // Straight to standard error, so that `cargo test` shows it uncaptured.
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED the AVX2 comparison: this processor has no AVX2, so there is no AVX2 build to compare"
            );
            return;
        }
        let sim = Simulator::new(&easy_scene());
        let mut rng = crate::sim::rng::Rng::new(31);
        let team: Vec<Weights> = (0..sim.scene.dogs.count)
            .map(|_| crate::sim::network::random_weights(&mut rng))
            .collect();
        for controllers in [
            Controllers::new(Team::Heterogeneous(&team)),
            Controllers::new(Team::Homogeneous(&team[3])),
        ] {
            let mut fast = sim.new_world(7);
            let mut plain = fast.clone();
            let (mut a, mut b) = (StepBuffers::default(), StepBuffers::default());
            for step in 0..400 {
                sim.step(&mut fast, &controllers, &mut a);
                sim.step_body(&mut plain, &controllers, &mut b);
                // Debug prints every f64 exactly: the same text is the same bits.
                assert_eq!(format!("{fast:?}"), format!("{plain:?}"), "step {step}");
            }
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
