//! The Gaussian process of the ITE searches (docs/MODEL.md §15): a Matérn 5/2 kernel
//! with a constant term over the candidates' inputs, and its posterior given noisy
//! observations of some of them.

/// The kernel k(x, y) = offset + signal · Matérn 5/2(|x − y| / length scale).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernel {
    /// The Matérn kernel's length scale, in input units ([0, 1] per axis).
    pub length_scale: f64,
    /// The prior variance of how a candidate differs from its neighbours' residuals.
    pub signal_variance: f64,
    /// The prior variance of one residual shared by every candidate: what a change does to
    /// all of them alike.
    pub offset_variance: f64,
}

impl Kernel {
    pub fn of(&self, a: &[f64], b: &[f64]) -> f64 {
        self.offset_variance + self.signal_variance * matern52(a, b, self.length_scale)
    }
}

/// The Matérn 5/2 correlation of two input vectors, 1 at distance 0.
pub fn matern52(a: &[f64], b: &[f64], length_scale: f64) -> f64 {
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
pub struct Posterior<'a> {
    inputs: &'a [Vec<f64>],
    prior: &'a [f64],
    kernel: Kernel,
    /// Candidates observed, in order (a candidate may be observed more than once).
    at: Vec<usize>,
    /// Lower Cholesky factor of K + σ²I over the observations.
    chol: Vec<Vec<f64>>,
    /// (K + σ²I)⁻¹ (y − prior).
    alpha: Vec<f64>,
}

impl<'a> Posterior<'a> {
    /// The posterior of the observations `observed` (candidate, value), each of noise
    /// variance `noise_variance`, around the prior mean `prior`.
    pub fn new(
        inputs: &'a [Vec<f64>],
        prior: &'a [f64],
        kernel: Kernel,
        noise_variance: f64,
        observed: &[(usize, f64)],
    ) -> Self {
        let at: Vec<usize> = observed.iter().map(|e| e.0).collect();
        let m = at.len();
        let k = |i: usize, j: usize| kernel.of(&inputs[at[i]], &inputs[at[j]]);
        let mut chol = vec![vec![0.0; m]; m];
        for i in 0..m {
            for j in 0..=i {
                let noise = if i == j { noise_variance } else { 0.0 };
                let known: f64 = (0..j).map(|p| chol[i][p] * chol[j][p]).sum();
                let sum = k(i, j) + noise - known;
                chol[i][j] = if i == j { sum.sqrt() } else { sum / chol[j][j] };
            }
        }
        let residuals: Vec<f64> = observed.iter().map(|&(c, y)| y - prior[c]).collect();
        let alpha = back_substitute(&chol, &forward_substitute(&chol, &residuals));
        Posterior {
            inputs,
            prior,
            kernel,
            at,
            chol,
            alpha,
        }
    }

    /// The posterior mean and standard deviation of candidate `c`'s fitness.
    pub fn predict(&self, c: usize) -> (f64, f64) {
        let kv: Vec<f64> = self
            .at
            .iter()
            .map(|&o| self.kernel.of(&self.inputs[c], &self.inputs[o]))
            .collect();
        let mean = self.prior[c] + kv.iter().zip(&self.alpha).map(|(a, b)| a * b).sum::<f64>();
        let v = forward_substitute(&self.chol, &kv);
        let own = self.kernel.of(&self.inputs[c], &self.inputs[c]);
        let variance = (own - v.iter().map(|x| x * x).sum::<f64>()).max(0.0);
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
    fn the_posterior_after_two_observations_is_the_one_worked_by_hand() {
        // Inputs 0, d and 2d on one axis with d = 0.4/√5, so r = 1 between neighbours and
        // m := Matérn(r = 1) = (7/3)e⁻¹, q := Matérn(r = 2) = (13/3)e⁻².
        let d = 0.4 / 5f64.sqrt();
        let inputs = vec![vec![0.0], vec![d], vec![2.0 * d]];
        let prior = [0.5, 0.5, 0.5];
        let kernel = Kernel {
            length_scale: 0.4,
            signal_variance: 0.1,
            offset_variance: 0.1,
        };
        let noise = 0.02;
        // Observed: candidate 0 at 0.1, candidate 2 at 0.3 (residuals −0.4 and −0.2).
        let posterior = Posterior::new(&inputs, &prior, kernel, noise, &[(0, 0.1), (2, 0.3)]);
        let m = 7.0 / 3.0 * (-1f64).exp();
        let q = 13.0 / 3.0 * (-2f64).exp();
        // K + σ²I = [[a, b], [b, a]] with a = 0.1 + 0.1 + 0.02, b = 0.1 + 0.1q; its
        // inverse is [[a, −b], [−b, a]] / (a² − b²). Candidate 1 is at kernel c = 0.1 + 0.1m
        // from both, so its mean is 0.5 + c(a − b)(−0.4 − 0.2) / (a² − b²)
        // = 0.5 − 0.6c / (a + b), and its variance 0.2 − 2c² / (a + b).
        let (a, b, c) = (0.22, 0.1 + 0.1 * q, 0.1 + 0.1 * m);
        let (mean, sd) = posterior.predict(1);
        assert!((mean - (0.5 - 0.6 * c / (a + b))).abs() < 1e-12, "{mean}");
        assert!(
            (sd * sd - (0.2 - 2.0 * c * c / (a + b))).abs() < 1e-12,
            "{sd}"
        );
        // At an observed candidate the mean is pulled most of the way to what was seen.
        let (at_0, _) = posterior.predict(0);
        assert!(0.1 < at_0 && at_0 < 0.5 * (0.1 + 0.5), "{at_0}");
    }
}
