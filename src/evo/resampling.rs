//! Noise-aware MAP-Elites (docs/MODEL.md §9, "Re-sampling"): a trial's outcome depends on
//! its random start, so an elite's fitness is a noisy estimate. Off by default (the thesis'
//! MAP-Elites evaluates every individual once); Archive-sampling re-evaluates every elite
//! each generation, Adaptive sampling only an incumbent that an offspring challenges. An
//! elite's value is then the mean of all its evaluations, and its seeds are all its trials'
//! seeds, so the archive itself is the evaluation history a resumed run needs. The
//! re-evaluation step of a generation is the loop's (`evolution`), built of these rules.

use super::archive::{Archive, Elite, Individual};
use super::evaluation::Evaluation;
use crate::sim::Descriptors;
use crate::sim::environment::EnvironmentGrid;
use crate::sim::rng::derive_seed;
use crate::sim::streams;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// How a MAP-Elites run treats noisy evaluations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Resampling {
    /// The thesis' MAP-Elites: every individual evaluated once, an elite never again.
    #[default]
    Never,
    /// Every elite re-evaluated once per generation (Flageat and Cully's Archive-sampling).
    Archive,
    /// An elite re-evaluated once in a generation where an offspring of higher fitness
    /// falls in its cell, before the offspring may replace it.
    Adaptive,
}

impl Resampling {
    pub const ALL: [Resampling; 3] = [Resampling::Never, Resampling::Archive, Resampling::Adaptive];

    pub fn is_never(&self) -> bool {
        *self == Resampling::Never
    }

    /// The short name an experiment's label carries ("MHOM-AS"); empty for the default.
    pub fn suffix(self) -> &'static str {
        match self {
            Resampling::Never => "",
            Resampling::Archive => "-AS",
            Resampling::Adaptive => "-AD",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Resampling::Never => "never",
            Resampling::Archive => "archive",
            Resampling::Adaptive => "adaptive",
        }
    }
}

impl fmt::Display for Resampling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Resampling {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Resampling::ALL
            .into_iter()
            .find(|r| r.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                format!("unknown re-sampling `{s}`: expected one of never, archive, adaptive")
            })
    }
}

/// The seed of trial `trial` of the `round`-th re-evaluation (from 1) of the individual
/// whose first trial had the seed `first`: a trial seed (§8) names the individual and its
/// generation, so no two individuals share a re-evaluation.
pub fn resample_seed(master: u64, first: u64, round: u64, trial: u64) -> u64 {
    derive_seed(master, &[streams::RESAMPLE, first, round, trial])
}

/// Under randomised training with common environments in `grid`: the seed of trial `trial`
/// of the `round`-th re-evaluation of the individual whose first trial had the seed
/// `first`, made in generation `generation`: the first of the plain re-evaluation seed
/// (j = 0) and derive_seed(master, ["commonrs", first, round, trial, j]) for j = 1, 2, …
/// that draws the generation's common environment of that trial, so an incumbent is
/// re-evaluated in the environments its challengers met.
pub fn common_resample_seed(
    master: u64,
    grid: &EnvironmentGrid,
    generation: u64,
    first: u64,
    round: u64,
    trial: u64,
) -> u64 {
    let environment = grid.common_environment(master, generation, trial);
    grid.seed_drawing(
        &environment,
        common_resample_candidate(master, first, round, trial),
    )
}

/// Whether `seed` can be trial `trial` of the `round`-th re-evaluation of the individual
/// whose first trial had the seed `first` under common environments in `grid`: the first
/// seed of that re-evaluation's candidates that draws the environment `seed` draws (the
/// generation it was made in, which chose that environment, is not recorded).
pub fn is_common_resample_seed(
    master: u64,
    grid: &EnvironmentGrid,
    first: u64,
    round: u64,
    trial: u64,
    seed: u64,
) -> bool {
    let environment = grid.draw(seed);
    seed == grid.seed_drawing(
        &environment,
        common_resample_candidate(master, first, round, trial),
    )
}

/// Candidate `j` of a common re-evaluation seed: the plain one, then a stream of its own.
fn common_resample_candidate(
    master: u64,
    first: u64,
    round: u64,
    trial: u64,
) -> impl Fn(u64) -> u64 {
    move |j| match j {
        0 => resample_seed(master, first, round, trial),
        _ => derive_seed(master, &[streams::COMMON_RESAMPLES, first, round, trial, j]),
    }
}

/// The elites of `archive` a generation re-evaluates under `resampling`, by index, given
/// that generation's evaluated offspring.
pub fn chosen(resampling: Resampling, archive: &Archive, offspring: &[Individual]) -> Vec<usize> {
    let elites = archive.elites();
    match resampling {
        Resampling::Never => Vec::new(),
        Resampling::Archive => (0..elites.len()).collect(),
        Resampling::Adaptive => (0..elites.len())
            .filter(|&k| {
                offspring.iter().any(|o| {
                    archive.cell_of(&o.descriptors, &o.environment) == elites[k].cell
                        && o.fitness > elites[k].fitness
                })
            })
            .collect(),
    }
}

/// How many evaluations an elite's seeds record, at `trials` seeds per evaluation.
pub fn evaluations_of(elite: &Elite, trials: usize) -> usize {
    elite.seeds.len() / trials.max(1)
}

/// Folds one more evaluation into an elite: fitness and each descriptor become the running
/// mean over its evaluations, v ← v + (x − v) / n with n counting the new one, and the
/// evaluation's seeds are appended.
pub fn fold_evaluation(
    elite: &mut Elite,
    trials: usize,
    fitness: f64,
    descriptors: [f64; 3],
    seeds: &[u64],
) {
    let n = evaluations_of(elite, trials) + 1;
    (elite.fitness, elite.descriptors) =
        folded(elite.fitness, elite.descriptors, fitness, descriptors, n);
    elite.seeds.extend_from_slice(seeds);
}

/// A running mean (fitness, descriptors) with its `n`-th evaluation folded in.
fn folded(v: f64, d: Descriptors, fitness: f64, x: [f64; 3], n: usize) -> (f64, Descriptors) {
    let n = n as f64;
    let mean = |v: f64, x: f64| (v + (x - v) / n).clamp(0.0, 1.0);
    let d = d.as_array();
    (
        mean(v, fitness),
        Descriptors {
            dog_dog: mean(d[0], x[0]),
            dog_sheep: mean(d[1], x[1]),
            dog_pen: mean(d[2], x[2]),
        },
    )
}

/// The fitness and descriptors a re-sampling run records for an elite evaluated as
/// `evaluations`, in order: the first evaluation's, then each later one folded in.
pub fn mean_of_evaluations(evaluations: &[Evaluation]) -> (f64, Descriptors) {
    let Some(first) = evaluations.first() else {
        return (0.0, Descriptors::default());
    };
    let mut value = (first.fitness, first.descriptors);
    for (k, e) in evaluations.iter().enumerate().skip(1) {
        value = folded(value.0, value.1, e.fitness, e.descriptors.as_array(), k + 1);
    }
    value
}

/// The archive rebuilt after its elites' values changed: each re-inserted, in its old cell
/// order, into an empty grid by the usual rule, so an elite whose mean descriptors left its
/// cell moves, and of two that meet the strictly fitter stays (of equals, the first).
pub fn rebuilt(empty: Archive, elites: Vec<Elite>) -> Archive {
    let mut archive = empty;
    for e in elites {
        archive.insert_elite(e);
    }
    archive
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evo::Genome;

    fn elite(fitness: f64, d: [f64; 3], seeds: Vec<u64>) -> Elite {
        Elite {
            cell: [0; 3],
            genome: Genome::Weights(vec![0.0]),
            fitness,
            descriptors: Descriptors {
                dog_dog: d[0],
                dog_sheep: d[1],
                dog_pen: d[2],
            },
            seeds,
            environment: vec![],
        }
    }

    #[test]
    fn an_elite_keeps_the_mean_of_all_its_evaluations() {
        let mut e = elite(0.9, [0.2, 0.4, 0.6], vec![1, 2]);
        fold_evaluation(&mut e, 2, 0.3, [0.4, 0.4, 0.0], &[3, 4]);
        assert!((e.fitness - 0.6).abs() < 1e-15);
        assert!((e.descriptors.dog_dog - 0.3).abs() < 1e-15);
        assert!((e.descriptors.dog_pen - 0.3).abs() < 1e-15);
        fold_evaluation(&mut e, 2, 0.0, [0.0, 0.1, 0.3], &[5, 6]);
        assert!((e.fitness - 0.4).abs() < 1e-15, "(0.9 + 0.3 + 0) / 3");
        assert!((e.descriptors.dog_sheep - 0.3).abs() < 1e-15);
        assert_eq!(e.seeds, vec![1, 2, 3, 4, 5, 6]);
        assert_eq!(evaluations_of(&e, 2), 3);
    }

    #[test]
    fn adaptive_sampling_chooses_only_incumbents_an_offspring_beats() {
        let mut archive = Archive::new(2);
        for (f, d) in [(0.5, [0.1, 0.1, 0.1]), (0.5, [0.9, 0.9, 0.9])] {
            archive.insert_elite(elite(f, d, vec![1]));
        }
        let child = |f: f64, d: [f64; 3]| elite(f, d, vec![2]).individual();
        let offspring = [
            child(0.5, [0.2, 0.2, 0.2]), // ties the first: no challenge
            child(0.7, [0.8, 0.8, 0.8]), // beats the second
            child(0.9, [0.1, 0.9, 0.1]), // an empty cell
        ];
        assert_eq!(chosen(Resampling::Adaptive, &archive, &offspring), vec![1]);
        assert_eq!(
            chosen(Resampling::Archive, &archive, &offspring),
            vec![0, 1]
        );
        assert!(chosen(Resampling::Never, &archive, &offspring).is_empty());
    }

    #[test]
    fn a_rebuilt_archive_moves_an_elite_whose_mean_left_its_cell() {
        let a = elite(0.6, [0.1, 0.1, 0.1], vec![1]);
        let mut b = elite(0.4, [0.9, 0.9, 0.9], vec![2]);
        b.cell = [1, 1, 1];
        let mut moved = b.clone();
        moved.descriptors.dog_dog = 0.2; // now in a's column, cell [0, 1, 1]
        let archive = rebuilt(Archive::new(2), vec![a.clone(), moved]);
        let cells: Vec<[u32; 3]> = archive.elites().iter().map(|e| e.cell).collect();
        assert_eq!(cells, vec![[0, 0, 0], [0, 1, 1]]);
        let mut onto_a = b;
        onto_a.descriptors = a.descriptors;
        let archive = rebuilt(Archive::new(2), vec![a, onto_a]);
        assert_eq!(archive.size(), 1);
        assert_eq!(
            archive.elites()[0].fitness,
            0.6,
            "the fitter keeps the cell"
        );
    }
}
