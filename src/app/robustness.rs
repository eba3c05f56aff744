//! The robustness of the opened run, when `sheepdog robustness` (or `batch`) has measured
//! it: its rows, the perturbations and test trials they were measured with, and its
//! candidates, so that a bar of the robustness panel can replay its case: the champion
//! unperturbed or under a perturbation, or beside the recovered choice under it, on the
//! test trials the numbers were measured on.

use super::compare::{CompareWith, Comparison, Pinned};
use super::showing::{Case, ShowMode, Showing};
use crate::analysis::measure::robustness::measure::test_seed;
use crate::analysis::measure::robustness::table::{CSV, Row, read_rows, read_settings};
use crate::analysis::runs::MeasuredRun;
use crate::evo::genome::Genome;
use crate::sim::Swarm;
use crate::sim::perturbation::Perturbation;
use anyhow::{Context, Result};
use bevy::prelude::*;
use std::path::Path;

/// A measured run.
pub struct RobustnessView {
    pub rows: Vec<Row>,
    pub perturbations: Vec<Perturbation>,
    /// The test trials' seeds.
    pub seeds: Vec<u64>,
    run: MeasuredRun,
}

/// The panel's state: the view, or why the run's measurement cannot be shown.
#[derive(Resource, Default)]
pub struct Robustness {
    pub view: Option<RobustnessView>,
    /// Why the measurement could not be read.
    pub error: Option<String>,
    /// Why the case last clicked could not be replayed.
    pub problem: Option<String>,
}

/// Which bar: what it replays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bar {
    /// The champion unperturbed.
    Nominal,
    /// The champion under the row's perturbation.
    Perturbed(usize),
    /// The champion beside the recovered choice, both under the row's perturbation.
    Recovered(usize),
}

impl Robustness {
    /// The measurement of the run in `dir`, if it has one (`robustness.csv` beside its
    /// `robustness.ron`).
    pub fn open(dir: &Path) -> Self {
        if !dir.join(CSV).exists() {
            return Robustness::default();
        }
        match RobustnessView::read(dir) {
            Ok(view) => Robustness {
                view: Some(view),
                ..Robustness::default()
            },
            Err(e) => Robustness {
                error: Some(format!("{e:#}")),
                ..Robustness::default()
            },
        }
    }
}

impl RobustnessView {
    fn read(dir: &Path) -> Result<Self> {
        let rows = read_rows(&dir.join(CSV))?;
        let settings = read_settings(dir)?.with_context(|| {
            format!(
                "{} has {CSV} but not the robustness.ron it was measured with",
                dir.display()
            )
        })?;
        let run = MeasuredRun::read(dir)?;
        Ok(RobustnessView {
            rows,
            seeds: (0..settings.trials)
                .map(|t| test_seed(settings.seed, t))
                .collect(),
            perturbations: settings.perturbations,
            run,
        })
    }

    /// The rows of perturbations that change something, in the measurement's order.
    pub fn perturbed_rows(&self) -> Vec<&Row> {
        self.rows
            .iter()
            .filter(|r| {
                self.perturbations
                    .iter()
                    .any(|p| p.name == r.perturbation && !p.changes.is_empty())
            })
            .collect()
    }

    /// The champion's fitness on the test trials, unperturbed.
    pub fn nominal(&self) -> Option<f64> {
        self.rows.first().map(|r| r.nominal)
    }

    fn case(&self, candidate: usize, label: String) -> Case {
        let genome: &Genome = &self.run.candidates[candidate].genome;
        let dogs = self.run.experiment.scene.dogs.count as usize;
        Case {
            swarm: Swarm::Networks(self.run.decoder().controllers(genome)),
            controller_of_dog: genome.controller_of_dog(dogs),
            label,
            seeds: self.seeds.clone(),
        }
    }

    /// Replays `bar`'s case: what the arena shows, under which perturbation, beside what.
    pub fn choose(
        &self,
        bar: Bar,
        showing: &mut Showing,
        comparison: &mut Comparison,
    ) -> Result<()> {
        let champion = self.rows.first().map_or_else(
            || self.run.champion(),
            |r| self.run.row_champion(&r.champion),
        );
        let row = match bar {
            Bar::Nominal => None,
            Bar::Perturbed(k) | Bar::Recovered(k) => Some(self.perturbed_rows()[k]),
        };
        let perturbation = match row {
            None => None,
            Some(r) => {
                let p = self
                    .perturbations
                    .iter()
                    .find(|p| p.name == r.perturbation)
                    .with_context(|| format!("{} is not in robustness.ron", r.perturbation))?;
                // The perturbation as it was measured, in the arena's list.
                let k = match showing.perturbations.iter().position(|q| q.name == p.name) {
                    Some(k) => {
                        showing.perturbations[k] = p.clone();
                        k
                    }
                    None => {
                        showing.perturbations.push(p.clone());
                        showing.perturbations.len() - 1
                    }
                };
                Some(k)
            }
        };
        comparison.with = CompareWith::Nothing;
        if let (Bar::Recovered(_), Some(r)) = (bar, row) {
            let chosen = self
                .run
                .labelled(&r.recovered_choice, &r.champion)
                .with_context(|| {
                    format!(
                        "the recovered choice `{}` is not one of the run's candidates",
                        r.recovered_choice
                    )
                })?;
            let case = self.case(chosen, format!("recovered: {}", r.recovered_choice));
            comparison.with = CompareWith::Swarm(Box::new(Pinned {
                swarm: case.swarm,
                controller_of_dog: case.controller_of_dog,
                label: case.label,
            }));
        }
        showing.mode = ShowMode::Case(Box::new(self.case(champion, "the champion".into())));
        showing.perturbation = perturbation;
        showing.restart = true;
        Ok(())
    }
}
