//! CMA-ES as CMA-ME's emitters use it (docs/MODEL.md §9, "CMA-ME"): a Gaussian over the
//! genes, sampled in batches and moved by the weighted recombination of the parents its
//! emitter ranks first, with Hansen's cumulative step-size adaptation and rank-one plus
//! rank-μ covariance updates. The eigendecomposition the sampling needs is redone only
//! when enough evaluations have passed since the last (as pycma and pyribs do). Every draw
//! comes from the run's own generator, so a run stays a pure function of its experiment.

use crate::sim::rng::Rng;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// One CMA-ES, between batches: plain data, so a checkpoint holds it whole.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CmaEs {
    pub mean: Vec<f64>,
    pub sigma: f64,
    /// The evolution paths of the covariance and of the step size.
    pub pc: Vec<f64>,
    pub ps: Vec<f64>,
    /// The covariance matrix, row by row.
    pub cov: Vec<f64>,
    /// Its last eigendecomposition: eigenvectors as columns (row by row), and the absolute
    /// eigenvalues.
    pub basis: Vec<f64>,
    pub eigenvalues: Vec<f64>,
    /// Solutions told since the last reset, and at the last eigendecomposition.
    pub told: u64,
    pub decomposed_at: u64,
}

/// The strategy's constants for `parents` parents in `n` dimensions (Hansen's defaults).
#[derive(Clone, Debug, PartialEq)]
pub struct Rates {
    /// Recombination weights, positive, summing to 1, the first parent's the largest.
    pub weights: Vec<f64>,
    pub mueff: f64,
    pub cc: f64,
    pub cs: f64,
    pub c1: f64,
    pub cmu: f64,
    pub damps: f64,
}

impl Rates {
    pub fn new(n: usize, parents: usize) -> Rates {
        let n = n as f64;
        let raw: Vec<f64> = (1..=parents)
            .map(|i| (parents as f64 + 0.5).ln() - (i as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let sum: f64 = weights.iter().sum();
        let mueff = sum * sum / weights.iter().map(|w| w * w).sum::<f64>();
        let cc = (4.0 + mueff / n) / (n + 4.0 + 2.0 * mueff / n);
        let cs = (mueff + 2.0) / (n + mueff + 5.0);
        let c1 = 2.0 / ((n + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((n + 2.0).powi(2) + mueff));
        let damps = 1.0 + 2.0 * (((mueff - 1.0) / (n + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        Rates {
            weights,
            mueff,
            cc,
            cs,
            c1,
            cmu,
            damps,
        }
    }
}

impl CmaEs {
    /// A fresh strategy at `x0` with step size `sigma0` and the identity covariance.
    pub fn new(x0: &[f64], sigma0: f64) -> CmaEs {
        let n = x0.len();
        let identity: Vec<f64> = (0..n * n)
            .map(|k| if k / n == k % n { 1.0 } else { 0.0 })
            .collect();
        CmaEs {
            mean: x0.to_vec(),
            sigma: sigma0,
            pc: vec![0.0; n],
            ps: vec![0.0; n],
            cov: identity.clone(),
            basis: identity,
            eigenvalues: vec![1.0; n],
            told: 0,
            decomposed_at: 0,
        }
    }

    pub fn dimension(&self) -> usize {
        self.mean.len()
    }

    /// Evaluations between eigendecompositions for batches of `batch`: pycma's
    /// 0.5 · n · λ / ((c1 + cμ) · n²), with the rates of ⌊λ/2⌋ parents.
    pub fn decomposition_gap(n: usize, batch: usize) -> f64 {
        let r = Rates::new(n, (batch / 2).max(1));
        0.5 * n as f64 * batch as f64 / (r.c1 + r.cmu) / (n * n) as f64
    }

    /// The ratio of its largest eigenvalue to its smallest, at the last decomposition.
    pub fn condition(&self) -> f64 {
        let (lo, hi) = self
            .eigenvalues
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        hi / lo
    }

    /// Decomposes the covariance if more than the gap for batches of `batch` has passed
    /// since the last decomposition: done before a batch is asked and before it is told.
    pub fn prepare(&mut self, batch: usize) {
        let gap = Self::decomposition_gap(self.dimension(), batch);
        if self.told as f64 > self.decomposed_at as f64 + gap {
            self.decompose();
        }
    }

    /// A batch of `batch` solutions: for each, n draws of σ·normal() in order, then
    /// x = m + B·(√λ ⊙ u), through the last decomposition.
    pub fn ask(&self, batch: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
        let n = self.dimension();
        let scale: Vec<f64> = self.eigenvalues.iter().map(|v| v.sqrt()).collect();
        (0..batch)
            .map(|_| {
                let u: Vec<f64> = (0..n)
                    .map(|i| self.sigma * rng.normal() * scale[i])
                    .collect();
                (0..n)
                    .map(|r| {
                        let row = &self.basis[r * n..(r + 1) * n];
                        self.mean[r] + row.iter().zip(&u).map(|(b, x)| b * x).sum::<f64>()
                    })
                    .collect()
            })
            .collect()
    }

    /// Redoes the eigendecomposition of the covariance (made symmetric first).
    pub fn decompose(&mut self) {
        let n = self.dimension();
        let symmetric = DMatrix::from_fn(n, n, |r, c| self.cov[r * n + c].max(self.cov[c * n + r]));
        let eigen = symmetric.symmetric_eigen();
        self.eigenvalues = eigen.eigenvalues.iter().map(|v| v.abs()).collect();
        self.basis = (0..n * n)
            .map(|k| eigen.eigenvectors[(k / n, k % n)])
            .collect();
        self.decomposed_at = self.told;
    }

    /// C^(−1/2)·y through the last decomposition: B·diag(1/√λ)·Bᵀ·y.
    fn inverse_sqrt_times(&self, y: &[f64]) -> Vec<f64> {
        let n = self.dimension();
        let b = DMatrix::from_row_slice(n, n, &self.basis);
        let scaled: DVector<f64> = DVector::from_iterator(
            n,
            (b.transpose() * DVector::from_column_slice(y))
                .iter()
                .zip(&self.eigenvalues)
                .map(|(v, l)| v / l.sqrt()),
        );
        (b * scaled).iter().copied().collect()
    }

    /// Takes a batch of `batch` evaluated solutions, `parents` the best of them in rank
    /// order (none: only the count moves on), and moves mean, paths, covariance and step;
    /// prepared as the batch was asked.
    pub fn tell(&mut self, batch: usize, parents: &[Vec<f64>]) {
        self.told += batch as u64;
        if parents.is_empty() {
            return;
        }
        let n = self.dimension();
        let nf = n as f64;
        let r = Rates::new(n, parents.len());
        let old = self.mean.clone();
        self.mean = (0..n)
            .map(|i| parents.iter().zip(&r.weights).map(|(p, w)| w * p[i]).sum())
            .collect();
        let y: Vec<f64> = self.mean.iter().zip(&old).map(|(m, o)| m - o).collect();
        let z = self.inverse_sqrt_times(&y);
        let ps_gain = (r.cs * (2.0 - r.cs) * r.mueff).sqrt() / self.sigma;
        for (p, zi) in self.ps.iter_mut().zip(&z) {
            *p = (1.0 - r.cs) * *p + ps_gain * zi;
        }
        let ps2: f64 = self.ps.iter().map(|p| p * p).sum();
        let generations = self.told as f64 / batch as f64;
        let left = ps2 / nf / (1.0 - (1.0 - r.cs).powf(2.0 * generations));
        let hsig = if left < 2.0 + 4.0 / (nf + 1.0) {
            1.0
        } else {
            0.0
        };
        let pc_gain = hsig * (r.cc * (2.0 - r.cc) * r.mueff).sqrt();
        for (p, yi) in self.pc.iter_mut().zip(&y) {
            *p = (1.0 - r.cc) * *p + pc_gain * yi;
        }
        let c1a = r.c1 * (1.0 - (1.0 - hsig * hsig) * r.cc * (2.0 - r.cc));
        let keep = 1.0 - c1a - r.cmu * r.weights.iter().sum::<f64>();
        let steps: Vec<Vec<f64>> = parents
            .iter()
            .map(|p| p.iter().zip(&old).map(|(x, o)| x - o).collect())
            .collect();
        let s2 = self.sigma * self.sigma;
        for row in 0..n {
            for col in 0..n {
                let rank_mu: f64 = steps
                    .iter()
                    .zip(&r.weights)
                    .map(|(d, w)| w * d[row] * d[col])
                    .sum();
                let k = row * n + col;
                self.cov[k] =
                    keep * self.cov[k] + r.c1 * self.pc[row] * self.pc[col] + r.cmu * rank_mu / s2;
            }
        }
        let cn = r.cs / r.damps;
        self.sigma *= (cn * (ps2 / nf - 1.0) / 2.0).min(1.0).exp();
    }

    /// Whether it has run its course (pycma's tolerances): its covariance too badly
    /// conditioned, its spread too small, or its ranked batch's best and worst too alike.
    pub fn stopped(&self, best_and_worst: Option<([f64; 2], [f64; 2])>) -> bool {
        let spread = self.sigma
            * self
                .eigenvalues
                .iter()
                .fold(0.0_f64, |m, &v| m.max(v))
                .sqrt();
        let flat = best_and_worst
            .is_some_and(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() < 1e-12);
        self.condition() > 1e14 || spread < 1e-11 || flat
    }

    /// Why a strategy read back cannot be one of `n` dimensions, if it cannot.
    pub fn problem(&self, n: usize) -> Option<String> {
        let lengths = [
            ("mean", self.mean.len(), n),
            ("pc", self.pc.len(), n),
            ("ps", self.ps.len(), n),
            ("cov", self.cov.len(), n * n),
            ("basis", self.basis.len(), n * n),
            ("eigenvalues", self.eigenvalues.len(), n),
        ];
        if let Some((name, got, want)) = lengths.iter().find(|(_, got, want)| got != want) {
            return Some(format!("{name} holds {got} numbers where {want} belong"));
        }
        let finite = [&self.mean, &self.pc, &self.ps, &self.cov, &self.basis];
        if finite.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
            return Some("holds a number that is not finite".into());
        }
        if !(self.sigma.is_finite() && self.sigma > 0.0) {
            return Some(format!(
                "a step size of {} is not a positive number",
                self.sigma
            ));
        }
        if self
            .eigenvalues
            .iter()
            .any(|v| !(v.is_finite() && *v >= 0.0))
        {
            return Some("an eigenvalue is not a number of at least 0".into());
        }
        if self.decomposed_at > self.told {
            return Some(format!(
                "decomposed after {} solutions, of {} told",
                self.decomposed_at, self.told
            ));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + b.abs())
    }

    #[test]
    fn the_rates_of_two_parents_in_two_dimensions_are_hansens() {
        let r = Rates::new(2, 2);
        // w ∝ ln 2.5 − ln 1, ln 2.5 − ln 2.
        let (a, b) = (2.5_f64.ln(), 2.5_f64.ln() - 2.0_f64.ln());
        assert!(close(r.weights[0], a / (a + b)) && close(r.weights[1], b / (a + b)));
        let mueff = 1.0 / (r.weights[0].powi(2) + r.weights[1].powi(2));
        assert!(close(r.mueff, mueff));
        assert!(close(r.cs, (mueff + 2.0) / (2.0 + mueff + 5.0)));
        assert!(close(r.c1, 2.0 / (3.3_f64.powi(2) + mueff)));
        assert!(close(
            r.cc,
            (4.0 + mueff / 2.0) / (2.0 + 4.0 + 2.0 * mueff / 2.0)
        ));
        // (μeff − 1)/(n + 1) < 1, so the damping is 1 + cσ.
        assert!(close(r.damps, 1.0 + r.cs));
    }

    #[test]
    fn one_tell_moves_mean_paths_covariance_and_step_as_worked_by_hand() {
        // n = 2, from the origin with σ = 0.5 and C = I; one parent at (1, 0).
        let mut es = CmaEs::new(&[0.0, 0.0], 0.5);
        es.tell(4, &[vec![1.0, 0.0]]);
        let r = Rates::new(2, 1);
        assert_eq!(r.weights, vec![1.0]);
        assert_eq!(r.mueff, 1.0);
        assert_eq!(es.mean, vec![1.0, 0.0]);
        // pσ = √(cσ(2 − cσ)·1)/σ · C^(−1/2)·y, with C = I and y = (1, 0).
        let ps0 = (r.cs * (2.0 - r.cs)).sqrt() / 0.5;
        assert!(close(es.ps[0], ps0) && es.ps[1] == 0.0);
        // hσ: ‖pσ‖²/n / (1 − (1 − cσ)^(2·4/4)) against 2 + 4/3.
        let left = ps0 * ps0 / 2.0 / (1.0 - (1.0 - r.cs).powi(2));
        let hsig = if left < 2.0 + 4.0 / 3.0 { 1.0 } else { 0.0 };
        let pc0 = hsig * (r.cc * (2.0 - r.cc)).sqrt();
        assert!(close(es.pc[0], pc0) && es.pc[1] == 0.0);
        let c1a = r.c1 * (1.0 - (1.0 - hsig) * r.cc * (2.0 - r.cc));
        let keep = 1.0 - c1a - r.cmu;
        // C₀₀ = keep + c1·pc₀² + cμ·1/σ²; C₁₁ = keep; off the diagonal 0.
        assert!(close(es.cov[0], keep + r.c1 * pc0 * pc0 + r.cmu / 0.25));
        assert!(close(es.cov[3], keep));
        assert_eq!((es.cov[1], es.cov[2]), (0.0, 0.0));
        let step = (r.cs / r.damps * (ps0 * ps0 / 2.0 - 1.0) / 2.0)
            .min(1.0)
            .exp();
        assert!(close(es.sigma, 0.5 * step));
        assert_eq!(es.told, 4);
        // No parents: only the count moves.
        let before = es.clone();
        es.tell(4, &[]);
        assert_eq!(es.told, 8);
        assert_eq!(
            CmaEs {
                told: 4,
                ..es.clone()
            },
            before
        );
    }

    #[test]
    fn sampling_follows_the_decomposition() {
        // A diagonal covariance (4, 1): solutions spread twice as far along the first axis.
        let mut es = CmaEs::new(&[1.0, -1.0], 1.0);
        es.cov = vec![4.0, 0.0, 0.0, 1.0];
        es.decompose();
        let mut rng = Rng::new(7);
        let xs = es.ask(4000, &mut rng);
        let var = |i: usize, m: f64| xs.iter().map(|x| (x[i] - m).powi(2)).sum::<f64>() / 4000.0;
        assert!((var(0, 1.0) - 4.0).abs() < 0.4, "{}", var(0, 1.0));
        assert!((var(1, -1.0) - 1.0).abs() < 0.1, "{}", var(1, -1.0));
        // The same generator state samples the same batch.
        let mut again = Rng::new(7);
        assert_eq!(es.clone().ask(4000, &mut again), xs);
    }

    #[test]
    fn it_converges_on_a_convex_bowl() {
        // f(x) = Σ i·(x_i − 0.3)², in 8 dimensions, minimised with batches of 12.
        let n = 8;
        let f = |x: &[f64]| -> f64 {
            x.iter()
                .enumerate()
                .map(|(i, v)| (i + 1) as f64 * (v - 0.3).powi(2))
                .sum()
        };
        let mut es = CmaEs::new(&vec![-0.5; n], 0.3);
        let mut rng = Rng::new(11);
        for _ in 0..400 {
            es.prepare(12);
            let mut xs = es.ask(12, &mut rng);
            xs.sort_by(|a, b| f(a).total_cmp(&f(b)));
            es.tell(12, &xs[..6]);
        }
        assert!(f(&es.mean) < 1e-10, "f(mean) = {}", f(&es.mean));
        assert!(
            es.condition() > 2.0,
            "the covariance learned the bowl's shape"
        );
    }

    #[test]
    fn a_damaged_strategy_is_told() {
        let es = CmaEs::new(&[0.0; 3], 0.2);
        assert_eq!(es.problem(3), None);
        assert!(
            es.problem(4)
                .unwrap()
                .contains("mean holds 3 numbers where 4")
        );
        let bad = CmaEs {
            sigma: -1.0,
            ..es.clone()
        };
        assert!(bad.problem(3).unwrap().contains("step size"));
        let bad = CmaEs {
            decomposed_at: 5,
            ..es
        };
        assert!(bad.problem(3).unwrap().contains("decomposed after 5"));
    }
}
