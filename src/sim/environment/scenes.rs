//! The scenes a run's trials are run in: its own, or the environment of the grid its
//! training gives each trial (docs/MODEL.md §19), each environment made ready
//! (a `PerturbedScene`) the first time a trial draws it and kept for the rest.

use super::grid::{EnvironmentGrid, Training};
use crate::sim::perturbation::PerturbedScene;
use crate::sim::scene::Scene;
use crate::sim::simulator::Simulator;
use crate::sim::team::Team;
use crate::sim::trial::TrialOutcome;
use std::sync::OnceLock;

pub struct TrialScenes {
    nominal: Simulator,
    training: Training,
    /// Environment `i` of the grid once a trial has been run in it.
    ready: Vec<OnceLock<PerturbedScene>>,
}

impl TrialScenes {
    /// `training`'s grid must apply to `scene` (`EnvironmentGrid::problems` is empty).
    pub fn new(scene: &Scene, training: &Training) -> Self {
        let count = training.grid().map_or(0, EnvironmentGrid::count) as usize;
        TrialScenes {
            nominal: Simulator::new(scene),
            training: training.clone(),
            ready: (0..count).map(|_| OnceLock::new()).collect(),
        }
    }

    /// Every trial in `scene` as it is.
    pub fn fixed(scene: &Scene) -> Self {
        Self::new(scene, &Training::Fixed)
    }

    /// The unperturbed scene's simulator.
    pub fn simulator(&self) -> &Simulator {
        &self.nominal
    }

    /// The trial of seed `seed`, in the scene its training gives it, `evaluation` being
    /// the environment of its evaluation (`Training::evaluation_environment`, or a QED
    /// elite's own; empty when training draws per trial). A trial in level 0 of every
    /// dimension is the unperturbed trial, to the bit.
    pub fn run_trial(&self, team: Team, seed: u64, evaluation: &[u32]) -> TrialOutcome {
        let Some(grid) = self.training.grid() else {
            return self.nominal.run_trial(team, seed);
        };
        let levels = self.training.trial_levels(seed, evaluation);
        assert_eq!(
            levels.len(),
            grid.dimensions.len(),
            "a QED trial runs in its evaluation's environment, and none was given"
        );
        if levels.iter().all(|&l| l == 0) {
            return self.nominal.run_trial(team, seed);
        }
        self.ready[grid.index_of(&levels)]
            .get_or_init(|| PerturbedScene::new(&self.nominal.scene, &grid.perturbation(&levels)))
            .run_trial(team, seed)
    }

    /// How the trials are set.
    pub fn training(&self) -> &Training {
        &self.training
    }
}
