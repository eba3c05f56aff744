//! Recovery from what a run produced (docs/MODEL.md §15): choose, under a perturbation and
//! with a budget of evaluations, a replacement among the run's candidates (its archive's
//! elites, or its final population), by the map-based Bayesian optimisation of Intelligent
//! Trial and Error (Cully et al., Nature 2015): a Gaussian process over the candidates'
//! behaviour descriptors whose prior mean is each candidate's recorded fitness.

/// The search's constants (docs/MODEL.md §15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchSettings {
    /// Evaluations the search may make; every one counts.
    pub budget: u32,
    /// The Matérn 5/2 kernel's length scale, in descriptor units ([0, 1] per axis).
    pub length_scale: f64,
    /// The variance of one evaluation's noise around a candidate's true fitness.
    pub noise_variance: f64,
    /// The weight of uncertainty in the choice of what to evaluate next (UCB).
    pub exploration: f64,
}

impl SearchSettings {
    pub fn with_budget(budget: u32) -> Self {
        SearchSettings {
            budget,
            length_scale: 0.4,
            noise_variance: 0.01,
            exploration: 0.05,
        }
    }
}

/// What the search did: every evaluation in order (candidate, fitness observed), and the
/// candidate it chose.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchResult {
    pub evaluated: Vec<(usize, f64)>,
    pub chosen: usize,
}

/// The Matérn 5/2 kernel of two descriptor vectors, 1 at distance 0.
pub fn matern52(a: &[f64; 3], b: &[f64; 3], length_scale: f64) -> f64 {
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt();
    let r = 5f64.sqrt() * d / length_scale;
    (1.0 + r + r * r / 3.0) * (-r).exp()
}

/// The Gaussian process of the observations so far, for predictions at any candidate.
struct Posterior<'a> {
    descriptors: &'a [[f64; 3]],
    prior: &'a [f64],
    settings: SearchSettings,
    /// Candidates observed, in order (a candidate may be observed more than once).
    at: Vec<usize>,
    /// Lower Cholesky factor of K + σ²I over the observations.
    chol: Vec<Vec<f64>>,
    /// (K + σ²I)⁻¹ (y − prior).
    alpha: Vec<f64>,
}

impl<'a> Posterior<'a> {
    fn new(
        descriptors: &'a [[f64; 3]],
        prior: &'a [f64],
        settings: SearchSettings,
        evaluated: &[(usize, f64)],
    ) -> Self {
        let at: Vec<usize> = evaluated.iter().map(|e| e.0).collect();
        let m = at.len();
        let k = |i: usize, j: usize| {
            matern52(
                &descriptors[at[i]],
                &descriptors[at[j]],
                settings.length_scale,
            )
        };
        let mut chol = vec![vec![0.0; m]; m];
        for i in 0..m {
            for j in 0..=i {
                let noise = if i == j { settings.noise_variance } else { 0.0 };
                let known: f64 = (0..j).map(|p| chol[i][p] * chol[j][p]).sum();
                let sum = k(i, j) + noise - known;
                chol[i][j] = if i == j { sum.sqrt() } else { sum / chol[j][j] };
            }
        }
        let residuals: Vec<f64> = evaluated.iter().map(|&(c, y)| y - prior[c]).collect();
        let alpha = back_substitute(&chol, &forward_substitute(&chol, &residuals));
        Posterior {
            descriptors,
            prior,
            settings,
            at,
            chol,
            alpha,
        }
    }

    /// The posterior mean and standard deviation of candidate `c`'s fitness.
    fn predict(&self, c: usize) -> (f64, f64) {
        let kv: Vec<f64> = self
            .at
            .iter()
            .map(|&o| {
                matern52(
                    &self.descriptors[c],
                    &self.descriptors[o],
                    self.settings.length_scale,
                )
            })
            .collect();
        let mean = self.prior[c] + kv.iter().zip(&self.alpha).map(|(a, b)| a * b).sum::<f64>();
        let v = forward_substitute(&self.chol, &kv);
        let variance = (1.0 - v.iter().map(|x| x * x).sum::<f64>()).max(0.0);
        (mean, variance.sqrt())
    }
}

fn forward_substitute(l: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let mut x = vec![0.0; b.len()];
    for i in 0..b.len() {
        let s: f64 = (0..i).map(|j| l[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / l[i][i];
    }
    x
}

fn back_substitute(l: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| l[j][i] * x[j]).sum();
        x[i] = (b[i] - s) / l[i][i];
    }
    x
}

/// The index of the largest value, the first of equals.
fn argmax(values: impl Iterator<Item = f64>) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (k, v) in values.enumerate() {
        if v > best.1 {
            best = (k, v);
        }
    }
    best.0
}

/// Searches the candidates (their descriptors and recorded fitness, the prior) with
/// `evaluate(candidate, k)`, the fitness of the k-th evaluation of the search. Each
/// evaluation goes to the candidate of highest upper confidence bound, mean + κ·sd,
/// given everything observed so far (the first, with nothing observed, to the best
/// recorded: the champion). The whole budget is spent; the choice is the evaluated
/// candidate of highest posterior mean, so one lucky evaluation weighs no more than the
/// noise allows.
pub fn search(
    descriptors: &[[f64; 3]],
    prior: &[f64],
    settings: SearchSettings,
    mut evaluate: impl FnMut(usize, u32) -> f64,
) -> SearchResult {
    assert_eq!(descriptors.len(), prior.len());
    assert!(!prior.is_empty(), "a search needs candidates");
    let mut evaluated: Vec<(usize, f64)> = Vec::new();
    for k in 0..settings.budget {
        let posterior = Posterior::new(descriptors, prior, settings, &evaluated);
        let next = argmax((0..prior.len()).map(|c| {
            let (mean, sd) = posterior.predict(c);
            mean + settings.exploration * sd
        }));
        evaluated.push((next, evaluate(next, k)));
    }
    let chosen = if evaluated.is_empty() {
        argmax(prior.iter().copied())
    } else {
        let posterior = Posterior::new(descriptors, prior, settings, &evaluated);
        let tested: Vec<usize> = evaluated.iter().map(|e| e.0).collect();
        tested[argmax(tested.iter().map(|&c| posterior.predict(c).0))]
    };
    SearchResult { evaluated, chosen }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kernel_is_one_at_zero_and_falls_with_distance() {
        let a = [0.2, 0.3, 0.4];
        assert_eq!(matern52(&a, &a, 0.4), 1.0);
        let near = matern52(&a, &[0.25, 0.3, 0.4], 0.4);
        let far = matern52(&a, &[0.9, 0.9, 0.9], 0.4);
        assert!(1.0 > near && near > far && far > 0.0);
    }

    #[test]
    fn with_no_budget_the_champion_is_kept() {
        let d = [[0.1; 3], [0.5; 3], [0.9; 3]];
        let r = search(
            &d,
            &[0.2, 0.9, 0.5],
            SearchSettings::with_budget(0),
            |_, _| unreachable!(),
        );
        assert_eq!(r.chosen, 1);
    }

    #[test]
    fn a_champion_that_a_fault_broke_is_replaced_by_a_distant_one_that_still_works() {
        // A line of candidates along D; the fault breaks every behaviour with D < 0.5,
        // the champion's among them. The recorded fitness favours the broken end.
        let d: Vec<[f64; 3]> = (0..20).map(|k| [k as f64 / 19.0, 0.5, 0.5]).collect();
        let prior: Vec<f64> = (0..20).map(|k| 0.9 - 0.02 * k as f64).collect();
        let truth = |c: usize| if d[c][0] < 0.5 { 0.05 } else { 0.6 };
        let r = search(&d, &prior, SearchSettings::with_budget(10), |c, _| truth(c));
        assert_eq!(r.evaluated[0].0, 0, "the champion first");
        assert!(
            truth(r.chosen) > 0.5,
            "chose {} ({:?})",
            r.chosen,
            r.evaluated
        );
        assert_eq!(r.evaluated.len(), 10, "the whole budget is spent");
    }

    #[test]
    fn an_unbroken_champion_is_kept() {
        let d: Vec<[f64; 3]> = (0..20).map(|k| [k as f64 / 19.0, 0.5, 0.5]).collect();
        let prior: Vec<f64> = (0..20).map(|k| 0.9 - 0.02 * k as f64).collect();
        let r = search(&d, &prior, SearchSettings::with_budget(10), |c, _| prior[c]);
        assert_eq!(r.chosen, 0);
    }
}
