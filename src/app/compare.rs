//! Compare mode: a second arena beside the first, in lockstep on the same trial (the same
//! scene, perturbation and seed) with another swarm: a baseline, a swarm pinned earlier
//! (an elite, say), or a robustness case's recovered choice. The second trial is recorded
//! by the evaluator's loop when the first starts, and drawn at the first's step.

use super::showing::Showing;
use super::simulation::Trial;
use crate::animation::Recording;
use crate::sim::Swarm;
use bevy::prelude::*;

/// A swarm to compare with, and what to call it.
#[derive(Clone, Debug, PartialEq)]
pub struct Pinned {
    pub swarm: Swarm,
    /// For each dog, the controller it runs (its colour).
    pub controller_of_dog: Vec<usize>,
    pub label: String,
}

/// What the second arena shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum CompareWith {
    /// No second arena.
    #[default]
    Nothing,
    /// A hand-designed baseline, by index in `Showing::baselines`.
    Baseline(usize),
    Swarm(Box<Pinned>),
}

#[derive(Resource, Default)]
pub struct Comparison {
    pub with: CompareWith,
    /// The second arena's trial, from its start.
    pub recording: Option<Recording>,
    /// Why there is no second arena although one was asked for.
    pub problem: Option<String>,
    /// The trial (by `Showing::replays`, which counts the trials started) and the choice
    /// the recording was made for.
    made_for: Option<(u64, CompareWith)>,
}

impl Comparison {
    /// Whether the arena shows two trials.
    pub fn active(&self) -> bool {
        self.recording.is_some()
    }

    /// The second trial for the trial shown now, recorded unless it already is.
    pub fn update(&mut self, trial: &Trial, showing: &Showing) {
        if self.with == CompareWith::Nothing {
            (self.recording, self.made_for, self.problem) = (None, None, None);
            return;
        }
        // Called every frame: compare in place, clone (a swarm's weights) only to record.
        let made = self
            .made_for
            .as_ref()
            .is_some_and(|(n, with)| *n == showing.replays && *with == self.with);
        if made {
            return;
        }
        let key = (showing.replays, self.with.clone());
        let dogs = trial.controller_of_dog.len();
        let (swarm, of_dog, label) = match &self.with {
            CompareWith::Nothing => unreachable!("handled above"),
            CompareWith::Baseline(k) => {
                let b = &showing.baselines[*k];
                (
                    Swarm::Baseline(b.clone()),
                    vec![0; dogs],
                    format!("baseline {}", b.name()),
                )
            }
            CompareWith::Swarm(p) => (
                p.swarm.clone(),
                p.controller_of_dog.clone(),
                p.label.clone(),
            ),
        };
        self.made_for = Some(key);
        let fits = match &swarm {
            Swarm::Networks(ws) => ws.len() == 1 || ws.len() == dogs,
            Swarm::Baseline(_) => true,
        } && of_dog.len() == dogs;
        if !fits {
            self.recording = None;
            self.problem = Some(format!(
                "{label} is a swarm of {} dogs; the scene shown has {dogs}",
                of_dog.len()
            ));
            return;
        }
        let title = format!("{label}: the same trial, seed {}", trial.seed);
        self.problem = None;
        self.recording = Some(Recording::record(
            &trial.perturbed,
            swarm.team(),
            trial.seed,
            of_dog,
            title,
        ));
    }
}

/// Keeps the second arena's trial that of the trial shown.
pub fn keep_comparing(
    mut comparison: ResMut<Comparison>,
    trial: Option<Res<Trial>>,
    showing: Res<Showing>,
) {
    if let Some(trial) = trial {
        comparison.update(&trial, &showing);
    }
}
