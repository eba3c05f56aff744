//! A perturbed trial: the simulator of each phase of the scene, extra sheep arriving, and
//! the step with the dogs' inputs and actions altered by the trial's draws.

use super::change::Perturbation;
use super::draws::PerturbationState;
use crate::sim::descriptors::DescriptorMeans;
use crate::sim::kernels::dispatch::avx2_dispatch;
use crate::sim::scene::Scene;
use crate::sim::simulator::Simulator;
use crate::sim::step::StepBuffers;
use crate::sim::team::{Controllers, Team};
use crate::sim::trial::TrialOutcome;
use crate::sim::world::World;

/// A perturbation made ready for one scene: the simulator of every phase (the steps
/// between two scene changes), built once and used for every trial.
#[derive(Clone, Debug)]
pub struct PerturbedScene {
    pub perturbation: Perturbation,
    /// (first step, simulator), in step order; the first phase starts at step 0.
    phases: Vec<(u32, Simulator)>,
}

impl PerturbedScene {
    /// `perturbation.problems(scene)` must be empty (perturbation files are checked on
    /// loading).
    pub fn new(scene: &Scene, perturbation: &Perturbation) -> Self {
        let mut starts: Vec<u32> = perturbation
            .changes
            .iter()
            .filter(|c| c.change.is_scene_change())
            .map(|c| c.from_step)
            .filter(|&s| s > 0)
            .collect();
        starts.insert(0, 0);
        starts.sort_unstable();
        starts.dedup();
        let phases = starts
            .into_iter()
            .map(|s| (s, Simulator::new(&perturbation.scene_at(scene, s))))
            .collect();
        PerturbedScene {
            perturbation: perturbation.clone(),
            phases,
        }
    }

    /// The unperturbed scene's simulator is the first phase of `Perturbation::none()`.
    pub fn nominal(scene: &Scene) -> Self {
        Self::new(scene, &Perturbation::none())
    }

    /// `scene` under `perturbation`, or as it is when there is none.
    pub fn of(scene: &Scene, perturbation: Option<&Perturbation>) -> Self {
        Self::new(scene, perturbation.unwrap_or(&Perturbation::none()))
    }

    /// The simulator of the scene in effect when step `step` is taken.
    pub fn simulator_at(&self, step: u32) -> &Simulator {
        let k = self.phases.partition_point(|(s, _)| *s <= step);
        &self.phases[k - 1].1
    }

    /// Whether a scene change begins at `step` (> 0), so that the world's neighbours must
    /// be measured again with the new scene's reach.
    pub fn phase_begins(&self, step: u32) -> bool {
        step > 0 && self.phases.iter().any(|(s, _)| *s == step)
    }

    /// Every sheep of a trial, extras included: what the score divides by.
    pub fn total_sheep(&self) -> u32 {
        self.perturbation.total_sheep(&self.simulator_at(0).scene)
    }

    /// A trial's start: the world placed in the scene in effect at step 0 (docs/MODEL.md
    /// §3), and the perturbation's draws for this trial. Sheep that are extra from the
    /// start arrive in `before_step`, like any others.
    pub fn start(&self, seed: u64) -> (World, PerturbationState) {
        let sim = self.simulator_at(0);
        let world = sim.new_world(seed);
        let state = PerturbationState::new(&self.perturbation, seed, &sim.scene);
        (world, state)
    }

    /// What happens before the step `world.step` is taken: extra sheep arrive, and a new
    /// scene takes effect (the neighbours are measured again with its reach). Returns the
    /// simulator for the step.
    pub fn before_step(&self, world: &mut World, state: &mut PerturbationState) -> &Simulator {
        let sim = self.simulator_at(world.step);
        let arrived = state.add_arriving_sheep(world, &sim.scene);
        if arrived || self.phase_begins(world.step) {
            sim.update_neighbours(world);
        }
        sim
    }
}

impl PerturbedScene {
    /// A trial under the perturbation (docs/MODEL.md §14): before each step, sheep that
    /// arrive then are placed and the scene in effect is chosen; the dogs' inputs and
    /// actions are altered from each change's step. The score counts every sheep, extras
    /// included; the descriptors are normalised as in the unperturbed scene.
    pub fn run_trial(&self, team: Team, seed: u64) -> TrialOutcome {
        self.run_trial_watched(team, seed, |_, _, _| {})
    }

    /// `run_trial`, with `watch` shown the world at the start and after every step, with
    /// the trial's draws and the simulator of the step just taken (of step 0 at the
    /// start): what an animation of the trial records, from the evaluator's own loop.
    pub fn run_trial_watched(
        &self,
        team: Team,
        seed: u64,
        mut watch: impl FnMut(&World, &PerturbationState, &Simulator),
    ) -> TrialOutcome {
        let controllers = Controllers::new(team);
        let (mut world, mut state) = self.start(seed);
        let mut buffers = StepBuffers::default();
        let mut means = DescriptorMeans::default();
        let first = self.simulator_at(0);
        watch(&world, &state, first);
        for _ in 0..first.scene.steps_per_trial {
            let sim = self.before_step(&mut world, &mut state);
            sim.altered_step(&mut world, &controllers, &mut buffers, &mut state);
            means.add(sim.sample(&world));
            watch(&world, &state, sim);
        }
        TrialOutcome {
            seed,
            captured: world.captured,
            score: world.captured as f64 / self.total_sheep() as f64,
            descriptors: means.normalised(first),
        }
    }
}

impl Simulator {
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
    pub(super) fn altered_step_body(
        &self,
        world: &mut World,
        controllers: &Controllers,
        buffers: &mut StepBuffers,
        alteration: &mut PerturbationState,
    ) {
        self.step_with(world, controllers, buffers, alteration)
    }
}
