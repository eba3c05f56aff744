//! The environment grid (docs/MODEL.md §19): its dimensions and levels, the environment a
//! trial's seed draws, its perturbation and place in the grid, whether the grid covers a
//! perturbation, every check of it; and `Training`, how a run's trials are set and (QED)
//! how its archive is indexed.

use crate::sim::perturbation::{Perturbation, TimedChange, naming_problems};
use crate::sim::rng::{Rng, derive_seed};
use crate::sim::scene::{FieldProblem, Scene};
use crate::sim::streams;
use serde::{Deserialize, Serialize};

/// The most environments a grid may hold (the product of its dimensions' levels): 4⁶, the
/// grid of the QED study's swarm tasks.
pub const MAX_ENVIRONMENTS: u64 = 4096;

/// Named dimensions of change, each with its levels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "EnvironmentGrid")]
pub struct EnvironmentGrid {
    pub dimensions: Vec<Dimension>,
}

/// One kind of change at its levels: level 0 changes nothing, the others are
/// perturbations (their names label the level: "noise-0.1").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dimension {
    pub name: String,
    /// What it varies, in words.
    #[serde(default)]
    pub about: String,
    pub levels: Vec<Perturbation>,
}

/// How a run's trials are set (docs/MODEL.md §19).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Training {
    /// Every trial in the run's scene, as the thesis.
    #[default]
    Fixed,
    /// Randomised training with common environments: trial t of every evaluation of a
    /// generation in the same environment of the grid, the generation's t-th in an order
    /// drawn for it, each trial's seed chosen among those that draw it.
    RandomisedCommon(EnvironmentGrid),
    /// Randomised training drawn per trial: every trial in an environment of the grid,
    /// drawn from the trial's seed alone. Runs made before common environments were the
    /// default recorded it as `Randomised`.
    #[serde(alias = "Randomised")]
    RandomisedPerTrial(EnvironmentGrid),
    /// Quality-environment-diversity: every trial of an evaluation in one environment of
    /// the grid, drawn from the evaluation's first trial seed, and the MAP-Elites archive
    /// indexed by that environment's levels (at most three dimensions).
    Qed(EnvironmentGrid),
}

/// Which of the three a run's training is, without its grid: what a report's label says.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TrainingKind {
    #[default]
    OneScene,
    /// Randomised training with common environments.
    Randomised,
    /// Randomised training drawn per trial.
    RandomisedPerTrial,
    Qed,
}

impl TrainingKind {
    pub const ALL: [TrainingKind; 4] = [
        TrainingKind::OneScene,
        TrainingKind::Randomised,
        TrainingKind::RandomisedPerTrial,
        TrainingKind::Qed,
    ];

    /// What a variant's name gains: "", "-RT", "-RTP", "-QED".
    pub fn suffix(self) -> &'static str {
        match self {
            TrainingKind::OneScene => "",
            TrainingKind::Randomised => "-RT",
            TrainingKind::RandomisedPerTrial => "-RTP",
            TrainingKind::Qed => "-QED",
        }
    }

    /// Whether every trial draws an environment of its own (either randomised training).
    pub fn is_randomised(self) -> bool {
        matches!(
            self,
            TrainingKind::Randomised | TrainingKind::RandomisedPerTrial
        )
    }
}

/// The most environment dimensions a QED archive indexes: one per axis of its grid.
pub const QED_MAX_DIMENSIONS: usize = 3;

impl Training {
    pub fn is_fixed(&self) -> bool {
        *self == Training::Fixed
    }

    pub fn kind(&self) -> TrainingKind {
        match self {
            Training::Fixed => TrainingKind::OneScene,
            Training::RandomisedCommon(_) => TrainingKind::Randomised,
            Training::RandomisedPerTrial(_) => TrainingKind::RandomisedPerTrial,
            Training::Qed(_) => TrainingKind::Qed,
        }
    }

    /// The grid trials are drawn from, if they are.
    pub fn grid(&self) -> Option<&EnvironmentGrid> {
        match self {
            Training::Fixed => None,
            Training::RandomisedCommon(grid)
            | Training::RandomisedPerTrial(grid)
            | Training::Qed(grid) => Some(grid),
        }
    }

    /// The grid of randomised training with common environments, whose trial seeds are
    /// chosen to draw a generation's common environments.
    pub fn common_grid(&self) -> Option<&EnvironmentGrid> {
        match self {
            Training::RandomisedCommon(grid) => Some(grid),
            _ => None,
        }
    }

    /// QED's grid: the one its archive is indexed by.
    pub fn qed_grid(&self) -> Option<&EnvironmentGrid> {
        match self {
            Training::Qed(grid) => Some(grid),
            _ => None,
        }
    }

    /// The levels the evaluation of trial seeds `seeds` is run in as a whole: under QED
    /// the environment its first seed draws; empty otherwise (each trial is in the
    /// environment its own seed draws, or in the scene as it is).
    pub fn evaluation_environment(&self, seeds: &[u64]) -> Vec<u32> {
        match (self, seeds.first()) {
            (Training::Qed(grid), Some(&first)) => grid.draw(first),
            _ => Vec::new(),
        }
    }

    /// The levels trial `seed` is run in, `evaluation` being its evaluation's environment
    /// (`evaluation_environment`, or a QED elite's own): under randomised training the
    /// trial's own draw, under QED the evaluation's; empty for the scene as it is.
    pub fn trial_levels(&self, seed: u64, evaluation: &[u32]) -> Vec<u32> {
        match self {
            Training::Fixed => Vec::new(),
            Training::RandomisedCommon(grid) | Training::RandomisedPerTrial(grid) => {
                grid.draw(seed)
            }
            Training::Qed(_) => evaluation.to_vec(),
        }
    }

    /// What trial `seed` of an evaluation in environment `evaluation` is run under (see
    /// `trial_levels`); None when that is the scene as it is.
    pub fn environment_of(&self, seed: u64, evaluation: &[u32]) -> Option<Perturbation> {
        let grid = self.grid()?;
        let levels = self.trial_levels(seed, evaluation);
        if levels.is_empty() {
            return None;
        }
        let p = grid.perturbation(&levels);
        (!p.changes.is_empty()).then_some(p)
    }

    /// Whether the run's training covers `p`: the unperturbed scene always; under
    /// randomised training and QED, every perturbation the grid holds as an environment.
    pub fn covers(&self, p: &Perturbation) -> bool {
        match self.grid() {
            None => p.changes.is_empty(),
            Some(grid) => grid.covers(p),
        }
    }
}

impl EnvironmentGrid {
    /// How many environments the grid holds.
    pub fn count(&self) -> u64 {
        self.dimensions
            .iter()
            .map(|d| d.levels.len() as u64)
            .product()
    }

    /// The environment of the trial with seed `seed`: one level per dimension, in
    /// dimension order, each uniform, from the stream derive_seed(seed, ["environ"]).
    pub fn draw(&self, seed: u64) -> Vec<u32> {
        let mut rng = Rng::new(derive_seed(seed, &[streams::ENVIRON]));
        self.dimensions
            .iter()
            .map(|d| rng.below(d.levels.len() as u64) as u32)
            .collect()
    }

    /// The environment of trial `trial` of every evaluation of generation `generation`
    /// under common environments (docs/MODEL.md §19): the grid's environments in an order
    /// drawn per block of as many trials as the grid holds, from derive_seed(master,
    /// ["commonen", generation, block]) by Fisher–Yates (for i = n − 1 down to 1, swap
    /// places i and below(i + 1)); trial t takes place t mod n of block ⌊t / n⌋. So an
    /// evaluation of n trials or fewer never meets an environment twice.
    pub fn common_environment(&self, master: u64, generation: u64, trial: u64) -> Vec<u32> {
        let n = self.count();
        let mut rng = Rng::new(derive_seed(
            master,
            &[streams::COMMON_ENVIRONMENTS, generation, trial / n],
        ));
        let mut order: Vec<u64> = (0..n).collect();
        for i in (1..n as usize).rev() {
            let j = rng.below(i as u64 + 1) as usize;
            order.swap(i, j);
        }
        self.levels_at(order[(trial % n) as usize] as usize)
    }

    /// The first of the seeds `candidate(0)`, `candidate(1)`, … whose trial draws the
    /// environment `levels` (`draw`): a seed of the stream `candidate` conditioned on its
    /// environment. Every environment has a chance of 1 / `count()` per candidate.
    pub fn seed_drawing(&self, levels: &[u32], candidate: impl Fn(u64) -> u64) -> u64 {
        (0..)
            .map(candidate)
            .find(|&s| self.draw(s) == levels)
            .expect("some seed draws every environment")
    }

    /// The environment's place in the grid, the first dimension varying slowest.
    pub fn index_of(&self, levels: &[u32]) -> usize {
        self.dimensions
            .iter()
            .zip(levels)
            .fold(0, |i, (d, &l)| i * d.levels.len() + l as usize)
    }

    /// The environment at `index` of the grid (`index_of`'s inverse).
    pub fn levels_at(&self, mut index: usize) -> Vec<u32> {
        let mut levels = vec![0; self.dimensions.len()];
        for (k, d) in self.dimensions.iter().enumerate().rev() {
            levels[k] = (index % d.levels.len()) as u32;
            index /= d.levels.len();
        }
        levels
    }

    /// The environment of `levels` as a perturbation: its levels' changes in dimension
    /// order, named by the levels that change something ("stop-2+noise-0.1"; "nominal"
    /// when none does).
    pub fn perturbation(&self, levels: &[u32]) -> Perturbation {
        let chosen: Vec<&Perturbation> = self
            .dimensions
            .iter()
            .zip(levels)
            .map(|(d, &l)| &d.levels[l as usize])
            .filter(|level| !level.changes.is_empty())
            .collect();
        if chosen.is_empty() {
            return Perturbation::none();
        }
        let names: Vec<&str> = chosen.iter().map(|l| l.name.as_str()).collect();
        let abouts: Vec<&str> = chosen.iter().map(|l| l.about.as_str()).collect();
        Perturbation {
            name: names.join("+"),
            about: abouts.join("; "),
            changes: chosen.iter().flat_map(|l| l.changes.clone()).collect(),
        }
    }

    /// Whether some environment of the grid makes exactly `p`'s changes (in any order).
    pub fn covers(&self, p: &Perturbation) -> bool {
        self.covering(p).is_some()
    }

    /// The first environment of the grid (by index) that makes exactly `p`'s changes, in
    /// any order.
    pub fn covering(&self, p: &Perturbation) -> Option<Vec<u32>> {
        let wanted = sorted_changes(&p.changes);
        (0..self.count() as usize)
            .map(|i| self.levels_at(i))
            .find(|levels| sorted_changes(&self.perturbation(levels).changes) == wanted)
    }

    /// Every way in which the grid cannot set `scene`'s trials, with the dotted path of the
    /// field (`dimensions[1].levels[2].changes[0].change.sigma`); empty when it can. Every
    /// environment of the grid is checked, since levels that each apply may not together.
    pub fn problems(&self, scene: &Scene) -> Vec<FieldProblem> {
        let mut list = Vec::new();
        let mut add = |field: String, message: String| {
            let p = FieldProblem { field, message };
            if !list.contains(&p) {
                list.push(p);
            }
        };
        if self.dimensions.is_empty() {
            add("dimensions".into(), "lists no dimension".into());
        }
        let dimension_names: Vec<&str> = self.dimensions.iter().map(|d| d.name.as_str()).collect();
        for (i, d) in self.dimensions.iter().enumerate() {
            let at = format!("dimensions[{i}]");
            for message in naming_problems(
                &dimension_names,
                i,
                "names a column and a figure's axis",
                "dimensions",
            ) {
                add(format!("{at}.name"), message);
            }
            if d.levels.is_empty() {
                add(
                    format!("{at}.levels"),
                    "lists no level: level 0, the unperturbed scene, comes first".into(),
                );
            }
            if let Some(first) = d.levels.first()
                && !first.changes.is_empty()
            {
                add(
                    format!("{at}.levels[0].changes"),
                    "level 0 must be the unperturbed scene: no changes".into(),
                );
            }
            let level_names: Vec<&str> = d.levels.iter().map(|l| l.name.as_str()).collect();
            for (l, level) in d.levels.iter().enumerate() {
                for message in naming_problems(&level_names, l, "labels a cell", "levels") {
                    add(format!("{at}.levels[{l}].name"), message);
                }
                if l > 0 && level.changes.is_empty() {
                    add(
                        format!("{at}.levels[{l}].changes"),
                        "only level 0 is the unperturbed scene: this level must change something"
                            .into(),
                    );
                }
                for p in level.problems(scene) {
                    add(format!("{at}.levels[{l}].{}", p.field), p.message);
                }
            }
        }
        let count = self.count();
        if count > MAX_ENVIRONMENTS {
            add(
                "dimensions".into(),
                format!(
                    "{count} environments: at most {MAX_ENVIRONMENTS} (the product of the levels)"
                ),
            );
        }
        if list.is_empty() {
            list.extend(self.impossible_environment(scene));
        }
        list
    }
}

impl EnvironmentGrid {
    /// The first environment whose levels, each possible alone, are impossible together.
    fn impossible_environment(&self, scene: &Scene) -> Option<FieldProblem> {
        let (levels, problem) = (0..self.count() as usize)
            .map(|i| self.levels_at(i))
            .find_map(|l| self.perturbation(&l).problems(scene).pop().map(|p| (l, p)))?;
        let named: Vec<String> = self
            .dimensions
            .iter()
            .zip(&levels)
            .map(|(d, &l)| format!("{} = {}", d.name, d.levels[l as usize].name))
            .collect();
        Some(FieldProblem {
            field: "dimensions".into(),
            message: format!(
                "the environment {} cannot apply: {}",
                named.join(", "),
                problem.message
            ),
        })
    }
}

/// Changes in an order that does not depend on how they were listed.
fn sorted_changes(changes: &[TimedChange]) -> Vec<String> {
    let mut keys: Vec<String> = changes.iter().map(|c| format!("{c:?}")).collect();
    keys.sort();
    keys
}
