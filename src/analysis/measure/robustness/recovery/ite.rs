//! Recovery by the map-based Bayesian optimisation of Intelligent Trial and Error (Cully
//! et al., Nature 2015; docs/MODEL.md §15): each evaluation goes to the candidate of
//! highest upper confidence bound under a Gaussian process whose prior mean is what the
//! run knew of each candidate, and the choice is the evaluated candidate of highest
//! posterior mean.

use super::gp::{Kernel, Posterior};
use super::space::SearchSpace;

/// How the noise of one evaluation (a mean of T trials) is taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Noise {
    /// A constant variance.
    Fixed(f64),
    /// The pooled variance of the trials within the search's own evaluations so far,
    /// divided by T, not below `floor`; `initial` until some evaluation has two trials.
    Estimated { initial: f64, floor: f64 },
}

/// An ITE search's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IteSettings {
    /// Evaluations the search may make; every one counts.
    pub budget: u32,
    pub kernel: Kernel,
    pub noise: Noise,
    /// The weight of uncertainty in the choice of what to evaluate next (UCB).
    pub exploration: f64,
}

impl IteSettings {
    /// The search in the archive's own space (the default): a kernel with a shared offset,
    /// and noise estimated from the search's evaluations.
    pub fn archive(budget: u32) -> Self {
        IteSettings {
            budget,
            kernel: Kernel {
                length_scale: 0.4,
                signal_variance: 0.1,
                offset_variance: 0.1,
            },
            noise: Noise::Estimated {
                initial: 0.01,
                floor: 1e-4,
            },
            exploration: 0.05,
        }
    }

    /// The search as it was before it worked in the archive's space (`descriptor-ite`):
    /// prior variance 1, no offset, noise variance 0.01.
    pub fn descriptors(budget: u32) -> Self {
        IteSettings {
            budget,
            kernel: Kernel {
                length_scale: 0.4,
                signal_variance: 1.0,
                offset_variance: 0.0,
            },
            noise: Noise::Fixed(0.01),
            exploration: 0.05,
        }
    }
}

/// What a search did: every evaluation in order (candidate, mean of its trials), and the
/// candidate it chose.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchResult {
    pub evaluated: Vec<(usize, f64)>,
    pub chosen: usize,
}

/// The index of the largest value, the first of equals.
pub fn argmax(values: impl Iterator<Item = f64>) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (k, v) in values.enumerate() {
        if v > best.1 {
            best = (k, v);
        }
    }
    best.0
}

/// The noise variance of one evaluation given the trial scores of those made so far.
fn noise_variance(noise: Noise, trials: &[Vec<f64>]) -> f64 {
    match noise {
        Noise::Fixed(v) => v,
        Noise::Estimated { initial, floor } => {
            let (mut squares, mut freedom, mut per_mean) = (0.0, 0usize, 0usize);
            for scores in trials.iter().filter(|s| s.len() >= 2) {
                let mean = scores.iter().sum::<f64>() / scores.len() as f64;
                squares += scores.iter().map(|s| (s - mean) * (s - mean)).sum::<f64>();
                freedom += scores.len() - 1;
                per_mean = scores.len();
            }
            if freedom == 0 {
                initial
            } else {
                (squares / freedom as f64 / per_mean as f64).max(floor)
            }
        }
    }
}

/// Searches `space` with `evaluate(candidate, k)`, the trial scores of the k-th
/// evaluation. Evaluation 0 goes to the space's `first` when it names one, else (as
/// every later one) to the candidate of highest μ + κσ given everything observed so far;
/// with nothing observed that is the candidate of highest prior mean. The whole budget is
/// spent; the choice is the evaluated candidate of highest posterior mean, so one lucky
/// evaluation weighs no more than the noise allows.
pub fn ite(
    space: &SearchSpace,
    settings: IteSettings,
    mut evaluate: impl FnMut(usize, u32) -> Vec<f64>,
) -> SearchResult {
    let n = space.prior.len();
    assert_eq!(space.inputs.len(), n);
    assert!(n > 0, "a search needs candidates");
    let mut evaluated: Vec<(usize, f64)> = Vec::new();
    let mut trials: Vec<Vec<f64>> = Vec::new();
    let posterior = |evaluated: &[(usize, f64)], trials: &[Vec<f64>]| {
        let noise = noise_variance(settings.noise, trials);
        Posterior::new(
            &space.inputs,
            &space.prior,
            settings.kernel,
            noise,
            evaluated,
        )
    };
    for k in 0..settings.budget {
        let next = match space.first {
            Some(first) if k == 0 => first,
            _ => {
                let p = posterior(&evaluated, &trials);
                argmax((0..n).map(|c| {
                    let (mean, sd) = p.predict(c);
                    mean + settings.exploration * sd
                }))
            }
        };
        let scores = evaluate(next, k);
        let mean = scores.iter().sum::<f64>() / scores.len().max(1) as f64;
        evaluated.push((next, mean));
        trials.push(scores);
    }
    let chosen = if evaluated.is_empty() {
        space
            .first
            .unwrap_or_else(|| argmax(space.prior.iter().copied()))
    } else {
        let p = posterior(&evaluated, &trials);
        let tested: Vec<usize> = evaluated.iter().map(|e| e.0).collect();
        tested[argmax(tested.iter().map(|&c| p.predict(c).0))]
    };
    SearchResult { evaluated, chosen }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line of 20 candidates along D, the recorded fitness favouring low D.
    fn line() -> SearchSpace {
        SearchSpace {
            inputs: (0..20).map(|k| vec![k as f64 / 19.0, 0.5, 0.5]).collect(),
            prior: (0..20).map(|k| 0.9 - 0.02 * k as f64).collect(),
            first: None,
        }
    }

    #[test]
    fn with_no_budget_the_champion_is_kept() {
        let space = SearchSpace {
            inputs: vec![vec![0.1; 3], vec![0.5; 3], vec![0.9; 3]],
            prior: vec![0.2, 0.9, 0.5],
            first: None,
        };
        for settings in [IteSettings::descriptors(0), IteSettings::archive(0)] {
            let r = ite(&space, settings, |_, _| unreachable!());
            assert_eq!(r.chosen, 1);
        }
    }

    #[test]
    fn a_champion_that_a_fault_broke_is_replaced_by_a_distant_one_that_still_works() {
        // The fault breaks every behaviour with D < 0.5, the champion's among them.
        let space = line();
        let truth = |c: usize| if space.inputs[c][0] < 0.5 { 0.05 } else { 0.6 };
        for settings in [IteSettings::descriptors(10), IteSettings::archive(10)] {
            let r = ite(&space, settings, |c, _| vec![truth(c); 3]);
            assert_eq!(r.evaluated[0].0, 0, "the champion first");
            assert!(
                truth(r.chosen) > 0.5,
                "chose {} ({:?})",
                r.chosen,
                r.evaluated
            );
            assert_eq!(r.evaluated.len(), 10, "the whole budget is spent");
        }
    }

    #[test]
    fn an_unbroken_champion_is_kept() {
        let space = line();
        for settings in [IteSettings::descriptors(10), IteSettings::archive(10)] {
            let r = ite(&space, settings, |c, _| vec![space.prior[c]; 3]);
            assert_eq!(r.chosen, 0);
        }
    }

    #[test]
    fn the_first_evaluation_goes_where_the_space_says() {
        let space = SearchSpace {
            first: Some(7),
            ..line()
        };
        let r = ite(&space, IteSettings::archive(3), |c, _| {
            vec![space.prior[c]; 3]
        });
        assert_eq!(r.evaluated[0].0, 7);
    }

    #[test]
    fn the_noise_is_the_pooled_variance_of_a_mean() {
        let noise = Noise::Estimated {
            initial: 0.5,
            floor: 1e-4,
        };
        assert_eq!(noise_variance(noise, &[]), 0.5);
        assert_eq!(noise_variance(noise, &[vec![0.3]]), 0.5);
        // Squares about the means: 0.02 + 0.08 = 0.1 over 2 + 2 degrees of freedom, a
        // trial's variance 0.025, a 3-trial mean's 0.025 / 3.
        let v = noise_variance(noise, &[vec![0.1, 0.2, 0.3], vec![0.0, 0.2, 0.4]]);
        assert!((v - 0.025 / 3.0).abs() < 1e-15, "{v}");
        assert_eq!(noise_variance(noise, &[vec![0.4; 3]]), 1e-4);
        assert_eq!(noise_variance(Noise::Fixed(0.01), &[vec![0.0, 1.0]]), 0.01);
    }
}
