//! Pairs of standard normal draws from two uniforms by Box–Muller (docs/MODEL.md §8),
//! √(−2 ln u₁) · (cos 2πu₂, sin 2πu₂), with a natural logarithm of the kernels' own beside
//! their sin and cos: straight-line arithmetic for one pair or four in lanes (`Real`), the
//! same bits either way and on every machine, within a few ulps of the library's functions
//! (the twin, `Rng::normal_pair`, which the reference model draws with). Sensor noise draws
//! four pairs every step for every dog.

use super::lanes::Real;
use super::math::sin_cos_near;
use std::f64::consts::TAU;

/// ln 2 = LN2_HI + LN2_LO, LN2_HI with 32 significant bits (k · LN2_HI is exact for the
/// exponent k of every double).
const LN2_HI: f64 = 0.6931471803691238;
const LN2_LO: f64 = 1.9082149292705877e-10;

/// The minimax coefficients of fdlibm's `log` (R(z) ≈ Σ Lgᵢ zⁱ for 2·atanh(s)/s − 2, z = s²).
const LG: [f64; 7] = [
    0.6666666666666735,
    0.3999999999940942,
    0.2857142874366239,
    0.22222198432149784,
    0.1818357216161805,
    0.15313837699209373,
    0.14798198605116586,
];

/// The natural logarithm of a positive, normal, finite number (of each lane), within an
/// ulp of the library's: x = 2^k · m with m in (√½, √2], and ln m = 2·atanh(s) with
/// s = (m − 1)/(m + 1), by fdlibm's polynomial, always in the form with ½f² (as musl's
/// `log` has it), without fdlibm's branches for special values and small |m − 1| (none
/// is needed: `box_muller` takes u₁ in (0, 1], at least 2⁻⁵³). Zero, subnormal, negative
/// and non-finite numbers give meaningless results.
#[inline(always)]
pub fn ln<T: Real>(x: T) -> T {
    let c = T::splat;
    let (k, m) = x.exponent_and_fraction();
    let f = m - c(1.0);
    let half_f2 = c(0.5) * f * f;
    let s = f / (c(2.0) + f);
    let z = s * s;
    let w = z * z;
    let odd = w * (c(LG[1]) + w * (c(LG[3]) + w * c(LG[5])));
    let even = z * (c(LG[0]) + w * (c(LG[2]) + w * (c(LG[4]) + w * c(LG[6]))));
    let r = even + odd;
    k * c(LN2_HI) - ((half_f2 - (s * (half_f2 + r) + k * c(LN2_LO))) - f)
}

/// The two standard normal draws of the uniforms u₁ in (0, 1] and u₂ in [0, 1) (of each
/// lane): √(−2 ln u₁) · (cos 2πu₂, sin 2πu₂).
#[inline(always)]
pub fn box_muller<T: Real>(u1: T, u2: T) -> (T, T) {
    let c = T::splat;
    let radius = (c(-2.0) * ln(u1)).sqrt();
    // 2π u₂ is within [0, 2π), where sin_cos_near's reduction holds (its n·π/2 is exact
    // for far larger angles).
    let (sin, cos) = sin_cos_near(c(TAU) * u2);
    (radius * cos, radius * sin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::kernels::lanes::{F4, LANES};
    use crate::sim::rng::Rng;

    /// Distance in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / ulp
    }

    #[test]
    fn ln_is_within_an_ulp_of_the_library_function() {
        let mut rng = Rng::new(5);
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let (fast, library) = (ln(x), x.ln());
            if library == 0.0 {
                assert_eq!(fast, 0.0, "ln({x})");
            } else {
                worst = worst.max(ulps(fast, library));
            }
        };
        for _ in 0..300_000 {
            // Uniform draws as the noise makes them, and numbers spread over exponents.
            check(1.0 - rng.unit());
            check(f64::from_bits(rng.below(0x7fe0_0000_0000_0000) + (1 << 52)));
        }
        // Around the fraction's switch at √2, at powers of two, the extremes of the draws.
        for k in -60..60 {
            let p = 2f64.powi(k);
            for x in [
                p,
                p * std::f64::consts::SQRT_2,
                p * 0.999_999,
                p * 1.000_001,
            ] {
                check(x);
            }
        }
        for x in [
            1.0,
            2f64.powi(-53),
            1.0 - 2f64.powi(-53),
            0.5,
            f64::MIN_POSITIVE,
        ] {
            check(x);
        }
        assert!(worst <= 1.0, "worst error {worst} ulps");
        assert_eq!(ln(1.0), 0.0);
        assert_eq!(ln(2.0), std::f64::consts::LN_2);
    }

    #[test]
    fn box_muller_is_the_library_formula_within_rounding() {
        let (mut rng, mut twin) = (Rng::new(9), Rng::new(9));
        for _ in 0..200_000 {
            let (u1, u2) = rng.normal_uniforms();
            let library = twin.normal_pair();
            let fast = box_muller(u1, u2);
            // A relative error of a few ulps in the radius and an absolute one in sin, cos.
            let radius = (-2.0 * u1.ln()).sqrt();
            for (fast, library) in [(fast.0, library.0), (fast.1, library.1)] {
                let slack = 4.0 * f64::EPSILON * (library.abs() + radius);
                assert!(
                    (fast - library).abs() <= slack,
                    "u₁ {u1}, u₂ {u2}: {fast} against {library}"
                );
            }
        }
        assert_eq!(box_muller(1.0, 0.0), (0.0, 0.0), "u₁ = 1: radius 0");
    }

    #[test]
    fn lanes_draw_what_one_draw_at_a_time_draws() {
        let mut rng = Rng::new(13);
        for _ in 0..10_000 {
            let pairs: [(f64, f64); LANES] = std::array::from_fn(|_| rng.normal_uniforms());
            let four = box_muller(F4::from_fn(|l| pairs[l].0), F4::from_fn(|l| pairs[l].1));
            let fours = ln(F4::from_fn(|l| pairs[l].0));
            for (l, &(u1, u2)) in pairs.iter().enumerate() {
                let one = box_muller(u1, u2);
                assert_eq!(four.0.0[l].to_bits(), one.0.to_bits());
                assert_eq!(four.1.0[l].to_bits(), one.1.to_bits());
                assert_eq!(fours.0[l].to_bits(), ln(u1).to_bits());
            }
        }
    }
}
