//! A trial: one scene run for its steps from one seed, the evaluator's unit of work (a
//! perturbed trial is `perturbation::PerturbedScene::run_trial`).

use super::descriptors::{DescriptorMeans, Descriptors};
use super::kernels::dispatch::avx2_dispatch;
use super::simulator::Simulator;
use super::step::StepBuffers;
use super::team::{Controllers, Team};
use super::world::World;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialOutcome {
    pub seed: u64,
    pub captured: u32,
    /// Captured / total sheep.
    pub score: f64,
    /// Normalised, not yet clipped.
    pub descriptors: Descriptors,
}

impl Simulator {
    pub fn run_trial(&self, team: Team, seed: u64) -> TrialOutcome {
        let controllers = Controllers::new(team);
        let mut world = self.new_world(seed);
        let mut buffers = StepBuffers::default();
        let mut means = DescriptorMeans::default();
        self.run_steps(&mut world, &controllers, &mut buffers, &mut means);
        TrialOutcome {
            seed,
            captured: world.captured,
            score: world.captured as f64 / self.scene.sheep.count as f64,
            descriptors: means.normalised(self),
        }
    }

    avx2_dispatch! {
        /// The trial's steps, each sampled for the descriptors, compiled for AVX2 where the
        /// processor has it (`kernels::dispatch`), so that the samples are too and the
        /// processor is asked once a trial.
        fn run_steps / run_steps_avx2 => run_steps_body(
            &self,
            world: &mut World,
            controllers: &Controllers,
            buffers: &mut StepBuffers,
            means: &mut DescriptorMeans,
        )
    }

    #[inline(always)]
    fn run_steps_body(
        &self,
        world: &mut World,
        controllers: &Controllers,
        buffers: &mut StepBuffers,
        means: &mut DescriptorMeans,
    ) {
        for _ in 0..self.scene.steps_per_trial {
            self.step_body(world, controllers, buffers);
            means.add(self.sample(world));
        }
    }
}
