//! Which of a run's candidates the robustness measurement scores as its champion
//! (docs/MODEL.md §15): the one of highest recorded fitness, or, for a run that trained in
//! a grid of environments (and for any run when asked), the best of its few fittest by
//! their mean over every environment of a grid, on selection trials of their own. Under
//! randomised training a recorded fitness is mostly its environments' luck; the grid
//! rule asks how each does across them.

use crate::analysis::runs::MeasuredRun;
use crate::evo::genome::team;
pub use crate::experiment::champion_rule::ChampionRule;
use crate::experiment::environment_file::load_environments;
use crate::sim::Scene;
use crate::sim::environment::EnvironmentGrid;
use crate::sim::perturbation::PerturbedScene;
use crate::sim::rng::derive_seed;
use crate::sim::streams;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// How the champion is chosen: a measurement's settings hold it, since it bears on every
/// row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChampionSettings {
    pub rule: ChampionRule,
    /// The grid rule's candidates: the run's k fittest by recorded fitness.
    pub candidates: u32,
    /// The grid rule's selection trials per environment and candidate.
    pub trials: u32,
    /// The grid a run with none of its own is chosen on under `Grid`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<EnvironmentGrid>,
}

/// The grid rule's defaults: the 10 fittest, 3 trials in each environment.
pub const DEFAULT_CANDIDATES: u32 = 10;
pub const DEFAULT_TRIALS: u32 = 3;

impl Default for ChampionSettings {
    fn default() -> Self {
        ChampionSettings {
            rule: ChampionRule::Auto,
            candidates: DEFAULT_CANDIDATES,
            trials: DEFAULT_TRIALS,
            grid: None,
        }
    }
}

/// The settings of `rule` with the grid rule's defaults, the grid of `grid_file` (an
/// environment file, checked against every scene of `scenes`) when one is given.
pub fn champion_settings(
    rule: ChampionRule,
    grid_file: Option<&Path>,
    scenes: &[&Scene],
) -> anyhow::Result<ChampionSettings> {
    let grid = match grid_file {
        Some(path) => Some(load_environments(Some(path), scenes)?),
        None => None,
    };
    Ok(ChampionSettings {
        rule,
        grid,
        ..ChampionSettings::default()
    })
}

/// The champion a rule chose, and which rule it was.
#[derive(Clone, Debug, PartialEq)]
pub struct Champion {
    pub candidate: usize,
    /// `recorded` or `grid`.
    pub rule: &'static str,
    /// Under the grid rule, each candidate it weighed (by index) with its mean over the
    /// grid, in the order of their recorded fitness.
    pub weighed: Vec<(usize, f64)>,
}

impl ChampionSettings {
    /// How measurements made before there was a choice chose: by recorded fitness.
    pub fn recorded() -> Self {
        ChampionSettings {
            rule: ChampionRule::Recorded,
            ..ChampionSettings::default()
        }
    }

    /// Why these settings cannot choose, if they cannot.
    pub fn problem(&self) -> Option<String> {
        if self.rule == ChampionRule::Recorded {
            return None;
        }
        if self.candidates == 0 {
            return Some("the champion's candidates must be at least 1".into());
        }
        (self.trials == 0).then(|| "the champion's trials must be at least 1".into())
    }

    /// The grid `m`'s champion is chosen on, or None when it is chosen by recorded
    /// fitness; an error when the grid rule is asked of a run evolved in one scene and
    /// no grid was given.
    pub fn grid_of<'a>(
        &'a self,
        m: &'a MeasuredRun,
    ) -> Result<Option<&'a EnvironmentGrid>, String> {
        let own = m.experiment.training.grid();
        match self.rule {
            ChampionRule::Recorded => Ok(None),
            ChampionRule::Auto => Ok(own),
            ChampionRule::Grid => match own.or(self.grid.as_ref()) {
                Some(g) => Ok(Some(g)),
                None => Err(format!(
                    "{} run {} was evolved in one scene: the grid rule chooses its champion on the grid of --champion-grid FILE (or `champion_grid` in the study's robustness), and none was given",
                    m.experiment.name, m.run
                )),
            },
        }
    }

    /// The champion of `m`, its selection trials seeded from `master`.
    pub fn choose(&self, m: &MeasuredRun, master: u64) -> Result<Champion, String> {
        let recorded = m.champion();
        let Some(grid) = self.grid_of(m)? else {
            return Ok(Champion {
                candidate: recorded,
                rule: "recorded",
                weighed: Vec::new(),
            });
        };
        let fitness: Vec<f64> = m.candidates.iter().map(|c| c.fitness).collect();
        let best = fittest(&fitness, self.candidates as usize);
        let environments = grid.count() as usize;
        let scenes: Vec<PerturbedScene> = (0..environments)
            .map(|e| {
                PerturbedScene::new(&m.experiment.scene, &grid.perturbation(&grid.levels_at(e)))
            })
            .collect();
        let trials: Vec<(usize, u64)> = (0..environments)
            .flat_map(|e| (0..self.trials as u64).map(move |j| (e, selection_seed(master, e, j))))
            .collect();
        let weighed: Vec<(usize, f64)> = best
            .iter()
            .map(|&c| {
                let controllers = m.decoder().controllers(&m.candidates[c].genome);
                let team = team(&controllers);
                let scores: Vec<f64> = trials
                    .par_iter()
                    .map(|&(e, s)| scenes[e].run_trial(team, s).score)
                    .collect();
                (c, scores.iter().sum::<f64>() / scores.len().max(1) as f64)
            })
            .collect();
        Ok(Champion {
            candidate: best_of(&weighed),
            rule: "grid",
            weighed,
        })
    }
}

/// The seed of the grid rule's selection trial `j` in environment `e` (its index in the
/// grid): the same trials for every candidate, run and perturbation, and none a test or
/// search trial (docs/MODEL.md §15).
pub fn selection_seed(master: u64, environment: usize, j: u64) -> u64 {
    derive_seed(master, &[streams::CHAMPION, environment as u64, j])
}

/// The indices of the `k` highest of `fitness`, highest first; of equals the earlier
/// first.
fn fittest(fitness: &[f64], k: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..fitness.len()).collect();
    order.sort_by(|&a, &b| fitness[b].total_cmp(&fitness[a]).then(a.cmp(&b)));
    order.truncate(k.max(1));
    order
}

/// The candidate of highest mean among `weighed`, the first of equals.
fn best_of(weighed: &[(usize, f64)]) -> usize {
    let mut best = weighed[0];
    for &w in weighed {
        if w.1 > best.1 {
            best = w;
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fittest_come_highest_first_and_equals_in_order() {
        let fitness = [0.5, 0.9, 0.5, 1.0, 0.9, 0.1];
        assert_eq!(fittest(&fitness, 3), vec![3, 1, 4]);
        assert_eq!(fittest(&fitness, 5), vec![3, 1, 4, 0, 2]);
        assert_eq!(fittest(&fitness, 99).len(), 6);
        assert_eq!(
            fittest(&fitness, 0),
            vec![3],
            "at least the recorded champion"
        );
    }

    #[test]
    fn the_best_mean_wins_and_the_first_of_equals() {
        assert_eq!(best_of(&[(3, 0.4), (1, 0.7), (4, 0.7), (0, 0.2)]), 1);
        assert_eq!(best_of(&[(3, 0.4)]), 3);
    }

    #[test]
    fn selection_seeds_are_apart_per_environment_and_trial() {
        let mut seen: Vec<u64> = (0..27)
            .flat_map(|e| (0..3).map(move |j| selection_seed(1, e, j)))
            .collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), 81);
        assert_ne!(selection_seed(1, 0, 0), selection_seed(2, 0, 0));
    }
}
