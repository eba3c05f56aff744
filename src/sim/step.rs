//! One synchronous step of the world (docs/MODEL.md §1): every agent senses the state at
//! the start of the step and decides, then all move, then sheep in the pen are captured.

use super::action::{DogAction, DogAlteration, Unaltered};
use super::kernels::dispatch::avx2_dispatch;
use super::network::InputLanes;
use super::simulator::Simulator;
use super::team::Controllers;
use super::world::World;

/// Per-step decisions, kept between steps so that stepping does not allocate.
#[derive(Clone, Debug, Default)]
pub struct StepBuffers {
    dog_actions: Vec<DogAction>,
    dog_inputs: Vec<InputLanes>,
    sheep_turns: Vec<f64>,
}

impl Simulator {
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

    #[inline(always)]
    pub(super) fn step_body(
        &self,
        world: &mut World,
        controllers: &Controllers,
        buffers: &mut StepBuffers,
    ) {
        self.step_with(world, controllers, buffers, &mut Unaltered)
    }

    /// The step, with the dogs' inputs and actions as `alteration` lets them be sensed and
    /// carried out (`Unaltered`: as the model has them; a perturbation's draws otherwise).
    #[inline(always)]
    pub(super) fn step_with(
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::geometry::Vec2;
    use crate::sim::network::{GENES, Weights};
    use crate::sim::team::Team;
    use crate::sim::test_support::{easy_scene, has_avx2_build, world_with};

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
    fn a_swarm_of_hundreds_finds_its_neighbours_by_candidates_as_every_pair_would() {
        // The easy scene four times as large, 480 agents: its neighbours come from
        // candidates made through cells and kept for steps. Each step's are those every
        // pair gives, to the bit, against the walls and in flocks as a trial makes them,
        // and after sheep are taken away and a dog is moved across the arena between
        // steps, as captures and perturbations do.
        use crate::sim::kernels::{candidates::BY_CELLS_FROM, neighbours::Neighbours};
        let sim = Simulator::new(&easy_scene().scaled(4));
        let agents = (sim.scene.dogs.count + sim.scene.sheep.count) as usize;
        assert!(agents >= BY_CELLS_FROM);
        let mut rng = crate::sim::rng::Rng::new(3);
        let weights = crate::sim::network::random_weights(&mut rng);
        let controllers = Controllers::new(Team::Homogeneous(&weights));
        let mut world = sim.new_world(11);
        let mut buffers = StepBuffers::default();
        for step in 0..300 {
            sim.step(&mut world, &controllers, &mut buffers);
            if step == 100 {
                let before = world.sheep.len();
                world.remove_sheep(|p| p.x < 1200.0);
                assert!(world.sheep.len() < before);
                sim.update_neighbours(&mut world);
            }
            if step == 200 {
                world.dogs.position[7] = Vec2::new(2300.0, 100.0);
                sim.update_neighbours(&mut world);
            }
            let mut pairs = Neighbours::default();
            pairs.update_by_pairs(&world.dogs.position, &world.sheep.position, &sim.reach);
            let kept = &world.neighbours;
            assert_eq!(format!("{kept:?}"), format!("{pairs:?}"), "step {step}");
        }
    }

    #[test]
    fn the_step_gives_the_same_bits_with_and_without_avx2() {
        // `step` takes the AVX2 build where the processor has it; `step_body` here is the
        // baseline build. Two teams, 400 steps each, every state compared.
        if !has_avx2_build() {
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
}
