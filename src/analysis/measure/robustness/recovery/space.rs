//! What a recovery search knows of a run's candidates before it evaluates any
//! (docs/MODEL.md §15): each one's input to the kernel, its prior mean, and which to
//! evaluate first.

use crate::analysis::runs::MeasuredRun;
use crate::sim::environment::EnvironmentGrid;
use crate::sim::perturbation::Perturbation;

/// The candidates as a search sees them.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchSpace {
    /// Each candidate's input to the kernel, every axis in [0, 1].
    pub inputs: Vec<Vec<f64>>,
    /// Each candidate's prior mean fitness.
    pub prior: Vec<f64>,
    /// The candidate to evaluate first, when the search knows better than the prior.
    pub first: Option<usize>,
}

impl SearchSpace {
    /// The space of `descriptor-ite`: the behaviour descriptors, and the recorded fitness
    /// as the prior mean.
    pub fn descriptors(run: &MeasuredRun) -> Self {
        SearchSpace {
            inputs: run
                .candidates
                .iter()
                .map(|c| c.descriptors.as_array().to_vec())
                .collect(),
            prior: run.candidates.iter().map(|c| c.fitness).collect(),
            first: None,
        }
    }

    /// The archive's own space under `perturbation`: a QED archive's cells (its
    /// environments' levels, then the descriptors of the axes its grid leaves), every
    /// other run's descriptors; the recorded fitness shrunk toward the candidates' mean
    /// (`shrunk`, by the run's trials per evaluation); and first, when a QED grid holds the
    /// perturbation as an environment, the fittest elite of that environment.
    pub fn archive(run: &MeasuredRun, perturbation: &Perturbation) -> Self {
        let grid = run.experiment.training.qed_grid();
        let inputs = run
            .candidates
            .iter()
            .map(|c| archive_input(c.descriptors.as_array(), &c.environment, grid))
            .collect();
        let recorded: Vec<f64> = run.candidates.iter().map(|c| c.fitness).collect();
        let trials: Vec<u32> = run.candidates.iter().map(|c| c.trials).collect();
        let prior = shrunk(&recorded, &trials, run.experiment.settings.trials);
        let first = grid
            .and_then(|g| g.covering(perturbation))
            .and_then(|levels| {
                let of_it: Vec<usize> = (0..run.candidates.len())
                    .filter(|&k| run.candidates[k].environment == levels)
                    .collect();
                of_it
                    .iter()
                    .copied()
                    .reduce(|a, b| if recorded[b] > recorded[a] { b } else { a })
            });
        SearchSpace {
            inputs,
            prior,
            first,
        }
    }

    /// The candidates in the order a race takes them: `first`, then by prior mean from the
    /// highest (of equals the earlier).
    pub fn order(&self) -> Vec<usize> {
        let mut rest: Vec<usize> = (0..self.prior.len())
            .filter(|&k| Some(k) != self.first)
            .collect();
        rest.sort_by(|&a, &b| self.prior[b].total_cmp(&self.prior[a]).then(a.cmp(&b)));
        self.first.into_iter().chain(rest).collect()
    }
}

/// A candidate's input to the kernel: under a QED grid of D dimensions, level l of
/// dimension a as l / (n_a − 1) (0 when n_a = 1) for a < D, then the first 3 − D of the
/// descriptors D, S, P (the axes of its cell); else the three descriptors.
pub fn archive_input(
    descriptors: [f64; 3],
    environment: &[u32],
    grid: Option<&EnvironmentGrid>,
) -> Vec<f64> {
    match grid {
        None => descriptors.to_vec(),
        Some(grid) => {
            let levels = grid.dimensions.iter().zip(environment).map(|(d, &l)| {
                let top = d.levels.len().saturating_sub(1);
                if top == 0 { 0.0 } else { l as f64 / top as f64 }
            });
            let left = 3usize.saturating_sub(grid.dimensions.len());
            levels.chain(descriptors[..left].iter().copied()).collect()
        }
    }
}

/// Each recorded fitness f_c of n_c trials shrunk toward the candidates' mean f̄ as if
/// f̄ were `pseudo` trials more: (n_c · f_c + pseudo · f̄) / (n_c + pseudo). A
/// candidate of one evaluation is drawn halfway; a re-sampled one less.
pub fn shrunk(recorded: &[f64], trials: &[u32], pseudo: u32) -> Vec<f64> {
    let mean = recorded.iter().sum::<f64>() / recorded.len().max(1) as f64;
    recorded
        .iter()
        .zip(trials)
        .map(|(&f, &n)| {
            let (n, p) = (n as f64, pseudo as f64);
            if n + p == 0.0 {
                f
            } else {
                (n * f + p * mean) / (n + p)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::environment::Dimension;

    fn grid(levels: &[usize]) -> EnvironmentGrid {
        EnvironmentGrid {
            dimensions: levels
                .iter()
                .enumerate()
                .map(|(i, &n)| Dimension {
                    name: format!("d{i}"),
                    about: String::new(),
                    levels: vec![Perturbation::none(); n],
                })
                .collect(),
        }
    }

    #[test]
    fn a_qed_cell_is_its_levels_then_the_descriptors_its_grid_leaves() {
        let d = [0.6, 0.35, 0.29];
        assert_eq!(archive_input(d, &[], None), vec![0.6, 0.35, 0.29]);
        assert_eq!(
            archive_input(d, &[2, 0, 1], Some(&grid(&[3, 3, 3]))),
            vec![1.0, 0.0, 0.5]
        );
        assert_eq!(
            archive_input(d, &[1], Some(&grid(&[5]))),
            vec![0.25, 0.6, 0.35]
        );
        assert_eq!(
            archive_input(d, &[0, 3], Some(&grid(&[1, 4]))),
            vec![0.0, 1.0, 0.6]
        );
    }

    #[test]
    fn a_record_is_shrunk_by_the_trials_behind_it() {
        // Mean 0.5. Three trials against three: halfway. Nine against three: a quarter.
        let s = shrunk(&[0.9, 0.1, 0.5], &[3, 3, 9], 3);
        assert!((s[0] - 0.7).abs() < 1e-12 && (s[1] - 0.3).abs() < 1e-12);
        assert!((s[2] - 0.5).abs() < 1e-12);
        let s = shrunk(&[1.0, 0.0], &[9, 3], 3);
        assert!((s[0] - (9.0 + 1.5) / 12.0).abs() < 1e-12, "{s:?}");
        assert!((s[1] - 0.25).abs() < 1e-12, "{s:?}");
    }

    #[test]
    fn a_race_takes_the_first_then_the_prior_from_the_top() {
        let space = SearchSpace {
            inputs: vec![vec![0.0]; 4],
            prior: vec![0.2, 0.9, 0.2, 0.5],
            first: Some(2),
        };
        assert_eq!(space.order(), vec![2, 1, 3, 0]);
        let space = SearchSpace {
            first: None,
            ..space
        };
        assert_eq!(space.order(), vec![1, 3, 0, 2]);
    }
}
