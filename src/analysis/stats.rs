//! Descriptive statistics and two-sample hypothesis tests for comparing
//! experimental conditions (e.g. final fitness of evolutionary runs).
//!
//! Std-only and dependency-free. The tests reproduce SciPy / statsmodels:
//! Student's and Welch's t-test (`scipy.stats.ttest_ind`), the Mann–Whitney U
//! test (`scipy.stats.mannwhitneyu`, asymptotic, continuity-corrected) and
//! Holm's step-down correction (`statsmodels` `multipletests(method="holm")`).
//!
//! Convention: nothing here panics or returns NaN. Functions return `None` on
//! empty or too-small samples, on inputs containing NaN or infinities, and
//! where the statistic is undefined (e.g. zero variance in both samples).
//!
//! One file, long because of its unit tests alone: the hypothesis tests are built
//! on the distribution functions below them, which nothing else uses, and the unit tests
//! pin each function to the reference values it reproduces.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Result of a two-sided t-test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TTest {
    /// t statistic; positive when the first sample has the larger mean.
    pub t: f64,
    /// Degrees of freedom (non-integer for Welch's test).
    pub df: f64,
    /// Two-sided p-value.
    pub p_value: f64,
}

/// Result of a two-sided Mann–Whitney U test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MannWhitney {
    /// U of the *first* sample, `R1 - n1(n1+1)/2` (as SciPy reports it).
    /// Swapping the samples gives `n1*n2 - u`.
    pub u: f64,
    /// Two-sided p-value (normal approximation, tie and continuity corrected).
    pub p_value: f64,
}

fn all_finite(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

/// Arithmetic mean. `None` if empty or non-finite.
pub fn mean(xs: &[f64]) -> Option<f64> {
    if xs.is_empty() || !all_finite(xs) {
        return None;
    }
    Some(xs.iter().sum::<f64>() / xs.len() as f64)
}

/// Sample variance (ddof = 1). `None` if fewer than 2 values.
///
/// A constant sample yields exactly 0 (a naive two-pass sum can leave a tiny
/// rounding residue, which would turn a degenerate t-test into a huge t).
pub fn variance(xs: &[f64]) -> Option<f64> {
    if xs.len() < 2 {
        return None;
    }
    let m = mean(xs)?;
    if xs.iter().all(|&x| x == xs[0]) {
        return Some(0.0);
    }
    let ss: f64 = xs.iter().map(|&x| (x - m) * (x - m)).sum();
    Some(ss / (xs.len() - 1) as f64)
}

/// Sample standard deviation (ddof = 1). `None` if fewer than 2 values.
pub fn std_dev(xs: &[f64]) -> Option<f64> {
    variance(xs).map(f64::sqrt)
}

/// Quantile `q` in `[0, 1]` with linear interpolation between order
/// statistics (numpy's default `method="linear"`, R type 7).
pub fn quantile(xs: &[f64], q: f64) -> Option<f64> {
    if xs.is_empty() || !all_finite(xs) || !(0.0..=1.0).contains(&q) {
        return None;
    }
    let mut s = xs.to_vec();
    s.sort_by(f64::total_cmp);
    let h = (s.len() - 1) as f64 * q;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(s.len() - 1);
    let (a, b, w) = (s[lo], s[hi], h - lo as f64);
    // Same two-sided lerp as numpy, so results match to the last bit.
    Some(if w >= 0.5 {
        b - (b - a) * (1.0 - w)
    } else {
        a + (b - a) * w
    })
}

/// Median (the 0.5 quantile). `None` if empty.
pub fn median(xs: &[f64]) -> Option<f64> {
    quantile(xs, 0.5)
}

/// Interquartile range `Q3 - Q1` with [`quantile`]'s interpolation.
pub fn iqr(xs: &[f64]) -> Option<f64> {
    Some(quantile(xs, 0.75)? - quantile(xs, 0.25)?)
}

/// Student's two-sample t-test assuming equal variances (two-sided).
///
/// `None` if either sample has fewer than 2 values, contains non-finite
/// values, or both samples have zero variance (t undefined).
pub fn student_t_test(a: &[f64], b: &[f64]) -> Option<TTest> {
    let (n1, n2) = (a.len() as f64, b.len() as f64);
    let (v1, v2) = (variance(a)?, variance(b)?);
    let df = n1 + n2 - 2.0;
    let pooled = ((n1 - 1.0) * v1 + (n2 - 1.0) * v2) / df;
    if pooled <= 0.0 {
        return None;
    }
    let t = (mean(a)? - mean(b)?) / (pooled * (1.0 / n1 + 1.0 / n2)).sqrt();
    t_test_result(t, df)
}

/// Welch's unequal-variance t-test (two-sided) with Welch–Satterthwaite df.
/// Prefer this over [`student_t_test`] unless equal variances are known.
///
/// `None` under the same conditions as [`student_t_test`].
pub fn welch_t_test(a: &[f64], b: &[f64]) -> Option<TTest> {
    let (n1, n2) = (a.len() as f64, b.len() as f64);
    let (s1, s2) = (variance(a)? / n1, variance(b)? / n2);
    let se2 = s1 + s2;
    if se2 <= 0.0 {
        return None;
    }
    // Work with the shares of se2 so tiny variances cannot underflow when squared.
    let (r1, r2) = (s1 / se2, s2 / se2);
    let df = 1.0 / (r1 * r1 / (n1 - 1.0) + r2 * r2 / (n2 - 1.0));
    let t = (mean(a)? - mean(b)?) / se2.sqrt();
    t_test_result(t, df)
}

fn t_test_result(t: f64, df: f64) -> Option<TTest> {
    if !t.is_finite() || !df.is_finite() {
        return None;
    }
    Some(TTest {
        t,
        df,
        p_value: t_two_sided_p(t, df),
    })
}

/// Two-sided Mann–Whitney U test, matching SciPy's
/// `mannwhitneyu(a, b, alternative="two-sided", method="asymptotic",
/// use_continuity=True)`: midranks for ties, tie-corrected variance and a
/// 0.5 continuity correction. The normal approximation is rough for very
/// small samples (n < ~8 per group); SciPy's exact method differs there.
///
/// `None` if a sample is empty, contains non-finite values, or all values
/// across both samples are equal (zero variance of U).
pub fn mann_whitney_u(a: &[f64], b: &[f64]) -> Option<MannWhitney> {
    if a.is_empty() || b.is_empty() || !all_finite(a) || !all_finite(b) {
        return None;
    }
    let (n1, n2) = (a.len() as f64, b.len() as f64);
    let n = n1 + n2;
    let mut pooled: Vec<(f64, bool)> = a.iter().map(|&x| (x, true)).collect();
    pooled.extend(b.iter().map(|&x| (x, false)));
    pooled.sort_by(|x, y| x.0.total_cmp(&y.0));

    let (mut r1, mut tie_term, mut i) = (0.0, 0.0, 0);
    while i < pooled.len() {
        let mut j = i;
        while j + 1 < pooled.len() && pooled[j + 1].0 == pooled[i].0 {
            j += 1;
        }
        let midrank = (i + j) as f64 / 2.0 + 1.0;
        r1 += midrank * pooled[i..=j].iter().filter(|p| p.1).count() as f64;
        let t = (j - i + 1) as f64;
        tie_term += t * t * t - t;
        i = j + 1;
    }
    let u1 = r1 - n1 * (n1 + 1.0) / 2.0;
    let u = u1.max(n1 * n2 - u1);
    let sigma = (n1 * n2 / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)))).sqrt();
    if sigma.is_nan() || sigma <= 0.0 {
        return None;
    }
    let z = (u - n1 * n2 / 2.0 - 0.5) / sigma;
    Some(MannWhitney {
        u: u1,
        p_value: erfc(z * FRAC_1_SQRT_2).min(1.0),
    })
}

/// Holm–Bonferroni step-down adjustment; adjusted p-values are returned in
/// the input order, made monotone and capped at 1 (statsmodels' `holm`).
/// Controls the family-wise error rate and is uniformly more powerful than
/// plain Bonferroni. `None` if any p-value is NaN or outside `[0, 1]`.
pub fn holm(p_values: &[f64]) -> Option<Vec<f64>> {
    if p_values.iter().any(|p| !(0.0..=1.0).contains(p)) {
        return None;
    }
    let m = p_values.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| p_values[i].total_cmp(&p_values[j]));
    let mut adjusted = vec![0.0; m];
    let mut running_max: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        running_max = running_max.max((m - rank) as f64 * p_values[i]);
        adjusted[i] = running_max.min(1.0);
    }
    Some(adjusted)
}

/// CDF of Student's t distribution with `df > 0` (non-integer allowed,
/// `f64::INFINITY` gives the normal). `None` for NaN `t` or invalid `df`.
///
/// Relative accuracy is ~1e-13 for moderate df, also far in the tail; it
/// degrades roughly like `df * 1e-16` (1e-10 at df = 1e6) because `I_x` is
/// ill-conditioned in `x = df / (df + t²)` when df is huge.
pub fn student_t_cdf(t: f64, df: f64) -> Option<f64> {
    if t.is_nan() || df.is_nan() || df <= 0.0 {
        return None;
    }
    let tail = 0.5 * t_two_sided_p(t, df);
    Some(if t < 0.0 { tail } else { 1.0 - tail })
}

/// `P(|T| >= |t|)`, computed directly (not as `1 - cdf`) to keep relative
/// precision for tiny p-values: `I_x(df/2, 1/2)` with `x = df / (df + t²)`.
fn t_two_sided_p(t: f64, df: f64) -> f64 {
    if df.is_infinite() {
        return erfc(t.abs() * FRAC_1_SQRT_2);
    }
    if t.is_infinite() {
        return 0.0;
    }
    let t2 = t * t;
    // Both x and 1 - x computed without cancellation (matters for large df).
    reg_inc_beta(df / 2.0, 0.5, df / (df + t2), t2 / (df + t2))
}

/// Standard normal CDF, `Φ(x) = erfc(-x/√2) / 2`. NaN in, NaN out.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x * FRAC_1_SQRT_2)
}

/// Complementary error function with ~1e-14 relative accuracy over the whole
/// range (also deep in the tail, unlike `1 - erf`). NaN in, NaN out.
///
/// `|x| < 2`: positive-term series `erf(x) = 2/√π e^{-x²} Σ (2x²)^n x/(2n+1)!!`;
/// otherwise the Laplace continued fraction evaluated with Lentz's method.
pub fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x > 27.3 {
        return 0.0; // below the smallest subnormal
    }
    let two_over_sqrt_pi = 2.0 / PI.sqrt();
    if x < 2.0 {
        let (mut term, mut sum, mut n) = (x, x, 0.0);
        while term > sum * 1e-17 {
            n += 1.0;
            term *= 2.0 * x * x / (2.0 * n + 1.0);
            sum += term;
        }
        return 1.0 - two_over_sqrt_pi * (-x * x).exp() * sum;
    }
    // erfc(x) = e^{-x²}/√π · 1/(x + (1/2)/(x + (2/2)/(x + (3/2)/(x + ...))))
    let (mut f, mut c, mut d) = (x, x, 0.0);
    for n in 1..500 {
        let a = f64::from(n) / 2.0;
        d = 1.0 / (x + a * d);
        c = x + a / c;
        f *= c * d;
        if (c * d - 1.0).abs() < 1e-16 {
            break;
        }
    }
    0.5 * two_over_sqrt_pi * (-x * x).exp() / f
}

/// ln Γ(x) for x > 0: Lanczos (g = 7, n = 9), ~1e-15 relative; reflection
/// formula below 0.5.
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let sum = C[1..]
        .iter()
        .enumerate()
        .fold(C[0], |s, (i, &c)| s + c / (x + i as f64 + 1.0));
    let t = x + G + 0.5;
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// ln B(a, b). For a large argument, `ln Γ(big) - ln Γ(big + small)` comes
/// from Stirling's series: subtracting two huge ln Γ values would cost
/// ~`df * ln(df) * 1e-16` relative accuracy in t p-values at large df.
fn ln_beta(a: f64, b: f64) -> f64 {
    let (small, big) = if a < b { (a, b) } else { (b, a) };
    if big < 10.0 {
        return ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b);
    }
    // Stirling remainder of ln Γ(x) for x >= 10, truncation error < 1e-13.
    let corr = |x: f64| {
        let r = 1.0 / (x * x);
        (1.0 / 12.0 - r * (1.0 / 360.0 - r * (1.0 / 1260.0 - r * (1.0 / 1680.0 - r / 1188.0)))) / x
    };
    let s = big + small;
    let diff = -(big - 0.5) * (small / big).ln_1p() - small * s.ln() + small + corr(big) - corr(s);
    ln_gamma(small) + diff
}

/// Regularized incomplete beta `I_x(a, b)`; the caller passes `y = 1 - x`
/// computed without cancellation. Numerical Recipes' `betai` scheme.
fn reg_inc_beta(a: f64, b: f64, x: f64, y: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if y <= 0.0 {
        return 1.0;
    }
    let ln_x = if x > 0.5 { (-y).ln_1p() } else { x.ln() };
    let ln_y = if y > 0.5 { (-x).ln_1p() } else { y.ln() };
    let front = (a * ln_x + b * ln_y - ln_beta(a, b)).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, y) / b
    }
}

/// Continued fraction for the incomplete beta (modified Lentz's method).
/// Iterations grow like sqrt(max(a, b)); the cap covers df up to ~1e10.
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let (mut c, mut d) = (1.0, 1.0 / guard(1.0 - (a + b) * x / (a + 1.0)));
    let mut h = d;
    // One Lentz update; returns the factor applied to h.
    let mut step = |coef: f64| {
        d = 1.0 / guard(1.0 + coef * d);
        c = guard(1.0 + coef / c);
        h *= d * c;
        d * c
    };
    for m in 1..200_000 {
        let m = f64::from(m);
        step(m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)));
        let odd = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
        if (step(odd) - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: [f64; 10] = [0.91, 0.87, 0.95, 0.80, 0.92, 0.88, 0.97, 0.85, 0.90, 0.93];
    const B: [f64; 12] = [
        0.70, 0.82, 0.75, 0.68, 0.91, 0.79, 0.73, 0.77, 0.80, 0.66, 0.72, 0.85,
    ];

    fn close(got: f64, want: f64, rel: f64) {
        assert!(
            (got - want).abs() <= rel * want.abs(),
            "got {got:e}, want {want:e}"
        );
    }

    /// SciPy values (1e-6) plus mpmath high-precision values (1e-10).
    #[test]
    fn reference_values_match_scipy() {
        let s = student_t_test(&A, &B).unwrap();
        close(s.t, 4.861175, 1e-6);
        assert_eq!(s.df, 20.0);
        close(s.p_value, 9.46348e-05, 1e-6);
        close(s.p_value, 9.463_484_085_766_813e-5, 1e-10);

        let w = welch_t_test(&A, &B).unwrap();
        close(w.t, 5.032704, 1e-6);
        close(w.df, 19.351_373_432_175_69, 1e-10);
        close(w.p_value, 7.00928e-05, 1e-6);
        close(w.p_value, 7.009_276_489_626_111e-5, 1e-10);

        let m = mann_whitney_u(&A, &B).unwrap(); // ties: 0.80, 0.85, 0.91
        assert_eq!(m.u, 111.5);
        close(m.p_value, 7.63518e-04, 1e-6);
        close(m.p_value, 7.635_182_860_119_222e-4, 1e-10);
    }

    #[test]
    fn holm_matches_statsmodels() {
        let adj = holm(&[0.01, 0.04, 0.03, 0.005]).unwrap();
        for (g, w) in adj.iter().zip([0.03, 0.06, 0.06, 0.02]) {
            close(*g, w, 1e-12);
        }
        assert_eq!(holm(&[0.6, 0.9]).unwrap(), vec![1.0, 1.0]);
        assert_eq!(holm(&[]).unwrap(), Vec::<f64>::new());
        assert!(holm(&[0.1, f64::NAN]).is_none());
        assert!(holm(&[1.5]).is_none());
    }

    #[test]
    fn swapping_samples_is_symmetric() {
        for f in [student_t_test, welch_t_test] {
            let (x, y) = (f(&A, &B).unwrap(), f(&B, &A).unwrap());
            assert_eq!((x.t, x.df, x.p_value), (-y.t, y.df, y.p_value));
        }
        let (x, y) = (
            mann_whitney_u(&A, &B).unwrap(),
            mann_whitney_u(&B, &A).unwrap(),
        );
        assert_eq!((y.u, y.p_value), (10.0 * 12.0 - x.u, x.p_value));
    }

    #[test]
    fn identical_samples_give_p_one() {
        assert_eq!(student_t_test(&A, &A).unwrap().p_value, 1.0);
        assert_eq!(welch_t_test(&A, &A).unwrap().t, 0.0);
        assert_eq!(welch_t_test(&A, &A).unwrap().p_value, 1.0);
        let m = mann_whitney_u(&A, &A).unwrap();
        assert_eq!((m.u, m.p_value), (50.0, 1.0));
    }

    #[test]
    fn degenerate_inputs_return_none() {
        let c = [0.1, 0.1, 0.1];
        for f in [student_t_test, welch_t_test] {
            assert!(f(&[], &A).is_none());
            assert!(f(&[1.0], &A).is_none());
            assert!(f(&c, &c).is_none()); // zero variance in both samples
            assert!(f(&c, &[0.2, 0.2]).is_none());
            assert!(f(&[1.0, f64::NAN], &A).is_none());
        }
        // One constant sample is fine: the other supplies the variance.
        assert!(welch_t_test(&c, &A).unwrap().p_value < 1e-6);
        assert!(mann_whitney_u(&[], &A).is_none());
        assert!(mann_whitney_u(&c, &c).is_none());
        assert!(mann_whitney_u(&[f64::INFINITY], &A).is_none());
        assert!(mean(&[]).is_none() && median(&[]).is_none() && iqr(&[]).is_none());
        assert!(std_dev(&[1.0]).is_none());
        assert_eq!(std_dev(&c), Some(0.0));
        assert!(quantile(&A, 1.1).is_none() && quantile(&A, f64::NAN).is_none());
        assert!(student_t_cdf(1.0, 0.0).is_none() && student_t_cdf(f64::NAN, 3.0).is_none());
    }

    #[test]
    fn descriptive_statistics() {
        let xs = [3.0, 1.0, 4.0, 1.0, 5.0];
        assert_eq!(mean(&xs), Some(2.8));
        assert_eq!(median(&xs), Some(3.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(quantile(&xs, 0.0), Some(1.0));
        assert_eq!(quantile(&xs, 1.0), Some(5.0));
        assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.1), Some(1.3)); // numpy: 1.3
        assert_eq!(iqr(&xs), Some(3.0)); // Q1 = 1, Q3 = 4
        assert_eq!(iqr(&[7.0]), Some(0.0));
        close(variance(&xs).unwrap(), 3.2, 1e-15);
        let sd = std_dev(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        close(sd, (32.0f64 / 7.0).sqrt(), 1e-15);
    }

    #[test]
    fn t_cdf_known_points() {
        let cases = [
            (1.0, 1.0, 0.75, 1e-14),                         // df = 1 is Cauchy:
            (-3.0, 1.0, 0.5 + (-3.0f64).atan() / PI, 1e-14), // 1/2 + atan(t)/π
            (1.0, 2.0, 0.788_675_134_594_812_9, 1e-14),      // 1/2 + t/(2√(2+t²))
            (0.0, 7.5, 0.5, 0.0),
            (-10.0, 5.0, 8.547_378_787_148_18e-5, 1e-12), // far tails vs mpmath
            (-30.0, 3.5, 1.196_806_599_781_130_5e-5, 1e-10),
        ];
        for (t, df, want, tol) in cases {
            close(student_t_cdf(t, df).unwrap(), want, tol);
        }
        // Large df approaches the normal; df = ∞ is the normal.
        let z = normal_cdf(1.96);
        close(z, 0.975_002_104_851_779_6, 1e-14);
        assert!((student_t_cdf(1.96, 1e6).unwrap() - z).abs() < 1e-6);
        assert_eq!(student_t_cdf(1.96, f64::INFINITY), Some(z));
        close(t_two_sided_p(8.0, 1e8), 1.244_205_250_822_953_8e-15, 1e-8);
    }

    #[test]
    fn erfc_known_values() {
        assert_eq!(erfc(0.0), 1.0);
        close(erfc(0.5), 0.479_500_122_186_953_5, 1e-14);
        close(erfc(1.0), 0.157_299_207_050_285_13, 1e-14);
        close(erfc(2.0), 0.004_677_734_981_047_266, 1e-13);
        close(erfc(5.0), 1.537_459_794_428_035e-12, 1e-13);
        close(erfc(-1.0), 1.842_700_792_949_715, 1e-15);
        assert_eq!((erfc(30.0), erfc(f64::NEG_INFINITY)), (0.0, 2.0));
        assert!(erfc(f64::NAN).is_nan() && normal_cdf(f64::NAN).is_nan());
    }

    #[test]
    fn ln_gamma_known_values() {
        close(ln_gamma(0.5), PI.sqrt().ln(), 1e-14);
        close(ln_gamma(10.0), 362_880f64.ln(), 1e-14);
        close(ln_gamma(0.1), 2.252_712_651_734_206, 1e-14); // reflection branch
        close(ln_gamma(1e4), 82_099.717_496_442_38, 1e-14);
        close(ln_beta(1e6, 0.5), -6.335_390_211_057_437, 1e-14);
        close(ln_beta(10.0, 0.5), -0.566_432_796_397_594, 1e-13);
    }
}
