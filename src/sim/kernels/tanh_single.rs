//! tanh in f32, for one number or eight lanes (`Single`): a rational function, with no
//! table and so no lookup per lane, within 3.6e-7 of the exact value relative to it (the
//! tests hold it to that), about six times f32's spacing just below 1.

use super::single_lanes::Single;

/// tanh x. For |x| ≤ 9, x · P(x²) / Q(x²), both polynomials of degree 4 by Horner's rule,
/// and at most 1; beyond 9 that gives 1, which tanh rounds to in f32 from about 8.7.
///
/// P and Q are a minimax fit of tanh x / x on [0, 9] (relative error weighted, by
/// Lawson's iteration on 25,000 points), their coefficients rounded to f32.
#[inline(always)]
pub fn tanh<T: Single>(x: T) -> T {
    let k = T::splat;
    let y = x.abs().min(k(CAP));
    let t = y * y;
    let p = horner(t, &P);
    let q = horner(t, &Q);
    (y * p / q).min(k(1.0)).copysign(x)
}

const CAP: f32 = 9.0;

/// Coefficients of t⁰ … t⁴.
const P: [f32; 5] = [1.0, 0.13381013, 0.0034955738, 2.0608863e-5, 1.3354393e-8];
const Q: [f32; 5] = [1.0, 0.4671433, 0.025876926, 0.0003285612, 7.7764406e-7];

#[inline(always)]
fn horner<T: Single>(t: T, c: &[f32; 5]) -> T {
    let k = T::splat;
    let mut acc = k(c[4]);
    for &ci in c[..4].iter().rev() {
        acc = acc * t + k(ci);
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::super::single_lanes::{F32x8, SINGLE_LANES};
    use super::*;

    /// The worst absolute and relative errors over `xs`, against the library's f64 tanh.
    fn worst(xs: impl Iterator<Item = f32>) -> (f64, f64) {
        xs.fold((0.0, 0.0), |(abs, rel), x| {
            let exact = (x as f64).tanh();
            let e = (tanh(x) as f64 - exact).abs();
            let r = if exact == 0.0 { 0.0 } else { e / exact.abs() };
            (f64::max(abs, e), f64::max(rel, r))
        })
    }

    #[test]
    fn tanh_is_within_3_6e_7_of_the_exact_value() {
        // Every f32 of [0.25, 9.5] at a stride of 7 representations, and a geometric
        // sweep of the small ones.
        let (lo, hi) = (0.25f32.to_bits(), 9.5f32.to_bits());
        let dense = (lo..=hi).step_by(7).map(f32::from_bits);
        let (abs, rel) = worst(dense);
        assert!(
            abs <= 3.6e-7 && rel <= 3.6e-7,
            "absolute {abs:e}, relative {rel:e}"
        );
        let small = (0..200_000).map(|k| (1e-30f64 * 1e30f64.powf(k as f64 / 2e5)) as f32);
        let (_, rel) = worst(small.filter(|&x| x < 0.25));
        assert!(rel <= 3.6e-7, "relative {rel:e} below 0.25");
    }

    #[test]
    fn tanh_is_odd_bounded_and_exact_at_its_ends() {
        let mut rng = crate::sim::rng::Rng::new(12);
        for _ in 0..100_000 {
            let x = rng.uniform(-12.0, 12.0) as f32;
            assert_eq!(tanh(-x).to_bits(), (-tanh(x)).to_bits());
            assert!(tanh(x).abs() <= 1.0);
        }
        assert_eq!(tanh(0.0f32), 0.0);
        assert_eq!(tanh(-0.0f32).to_bits(), (-0.0f32).to_bits());
        assert_eq!(tanh(9.0f32), 1.0);
        assert_eq!(tanh(1e30f32), 1.0);
        assert_eq!(tanh(-1e30f32), -1.0);
    }

    #[test]
    fn tanh_of_lanes_is_tanh_of_each_lane_alone() {
        let mut rng = crate::sim::rng::Rng::new(13);
        for _ in 0..20_000 {
            let x = F32x8(std::array::from_fn(|_| {
                (rng.uniform(-1.0, 1.0) * 10f64.powf(rng.uniform(-6.0, 1.2))) as f32
            }));
            let lanes = tanh(x);
            for l in 0..SINGLE_LANES {
                assert_eq!(lanes.0[l].to_bits(), tanh(x.0[l]).to_bits());
            }
        }
    }
}
