//! A trial: one scene run for its steps from one seed, the evaluator's unit of work.

use super::descriptors::{DescriptorMeans, Descriptors};
use super::simulator::{Controllers, Simulator, StepBuffers, Team};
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
        for _ in 0..self.scene.steps_per_trial {
            self.step(&mut world, &controllers, &mut buffers);
            means.add(self.sample(&world));
        }
        TrialOutcome {
            seed,
            captured: world.captured,
            score: world.captured as f64 / self.scene.sheep.count as f64,
            descriptors: means.normalised(self),
        }
    }
}
