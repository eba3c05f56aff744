//! A trial kept step by step for drawing: every agent's pose, the struck dogs and the pen
//! after every step, recorded from the evaluator's own loop (`PerturbedScene::
//! run_trial_watched`), so that an animation shows the trial exactly as it was scored.

use super::colours;
use crate::sim::perturbation::{DogEffect, PerturbedScene};
use crate::sim::world::Pose;
use crate::sim::{Team, TrialOutcome};

/// The state of the trial after `step` steps (0: its start).
#[derive(Clone, Debug, PartialEq)]
pub struct Moment {
    pub step: u32,
    pub captured: u32,
    /// By dog index.
    pub dogs: Vec<Pose>,
    /// What strikes each dog now (docs/MODEL.md §14), by dog index; empty for a dog that
    /// works as evolved.
    pub effects: Vec<Vec<DogEffect>>,
    /// The remaining sheep: (index at the start of the trial, pose), in index order.
    pub sheep: Vec<(u32, Pose)>,
    /// The pen of the scene in effect (a perturbation may move or shrink it): x, y, radius.
    pub pen: [f64; 3],
}

impl Moment {
    /// Where sheep `id` is, while it is in the arena.
    pub fn sheep_with(&self, id: u32) -> Option<&Pose> {
        let j = self.sheep.binary_search_by_key(&id, |(k, _)| *k).ok()?;
        Some(&self.sheep[j].1)
    }
}

/// Steps between two points of a trail.
pub const TRAIL_STRIDE: u32 = 2;

/// One trial, recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// What it shows, in words (the swarm, the seed, the perturbation).
    pub title: String,
    pub seed: u64,
    /// The perturbation's name (None: the scene as it is).
    pub perturbation: Option<String>,
    pub arena: [f64; 2],
    pub body_radius: f64,
    pub steps_per_trial: u32,
    /// Every sheep of the trial, extras included.
    pub total_sheep: u32,
    /// For each dog, the controller it runs (its colour where they differ).
    pub controller_of_dog: Vec<usize>,
    /// One moment per step, from the start: `steps_per_trial + 1` of them.
    pub moments: Vec<Moment>,
    /// What the evaluator scored.
    pub outcome: TrialOutcome,
}

impl Recording {
    /// The trial of `team` from `seed` in `perturbed` (`PerturbedScene::nominal` for the
    /// scene as it is), recorded after every step.
    pub fn record(
        perturbed: &PerturbedScene,
        team: Team,
        seed: u64,
        controller_of_dog: Vec<usize>,
        title: String,
    ) -> Recording {
        let mut moments = Vec::new();
        let outcome = perturbed.run_trial_watched(team, seed, |world, state, sim| {
            let pen = &sim.scene.pen;
            moments.push(Moment {
                step: world.step,
                captured: world.captured,
                dogs: (0..world.dogs.len()).map(|i| world.dogs.pose(i)).collect(),
                effects: (0..world.dogs.len())
                    .map(|i| state.effects_on(world.step, i))
                    .collect(),
                sheep: (0..world.sheep.len())
                    .map(|j| (world.sheep_ids[j], world.sheep.pose(j)))
                    .collect(),
                pen: [pen.x, pen.y, pen.radius],
            });
        });
        let scene = &perturbed.simulator_at(0).scene;
        let name = &perturbed.perturbation.name;
        Recording {
            title,
            seed,
            perturbation: (!perturbed.perturbation.changes.is_empty()).then(|| name.clone()),
            arena: [scene.arena.width, scene.arena.height],
            body_radius: scene.body_radius,
            steps_per_trial: scene.steps_per_trial,
            total_sheep: perturbed.total_sheep(),
            controller_of_dog,
            moments,
            outcome,
        }
    }

    /// Whether the dogs run different controllers (and so are drawn in their colours).
    pub fn controllers_distinct(&self) -> bool {
        colours::controllers_differ(&self.controller_of_dog)
    }

    /// The moments a trail over the last `trail` steps up to `step` passes through: every
    /// `TRAIL_STRIDE`-th step, and `step` itself.
    pub fn trail(&self, step: u32, trail: u32) -> Vec<&Moment> {
        let first = step.saturating_sub(trail);
        (first..step)
            .step_by(TRAIL_STRIDE as usize)
            .chain(std::iter::once(step))
            .map(|s| self.at(s))
            .collect()
    }

    /// The moment after `step` steps (the last, past the end).
    pub fn at(&self, step: u32) -> &Moment {
        &self.moments[(step as usize).min(self.moments.len() - 1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Simulator;
    use crate::sim::network::random_weights;
    use crate::sim::rng::Rng;
    use crate::sim::test_support::easy_scene;

    #[test]
    fn a_recording_ends_where_the_evaluator_does() {
        let scene = easy_scene();
        let w = random_weights(&mut Rng::new(5));
        let sim = Simulator::new(&scene);
        let nominal = PerturbedScene::nominal(&scene);
        for seed in [1, 2, 3] {
            let r = Recording::record(
                &nominal,
                Team::Homogeneous(&w),
                seed,
                vec![0; scene.dogs.count as usize],
                "t".into(),
            );
            assert_eq!(r.outcome, sim.run_trial(Team::Homogeneous(&w), seed));
            assert_eq!(r.moments.len(), scene.steps_per_trial as usize + 1);
            let last = r.moments.last().unwrap();
            assert_eq!(last.captured, r.outcome.captured);
            assert_eq!(last.sheep.len() as u32 + last.captured, scene.sheep.count);
            // The start is the evaluator's placement.
            assert_eq!(r.moments[0].dogs[0], sim.new_world(seed).dogs.pose(0));
        }
    }
}
