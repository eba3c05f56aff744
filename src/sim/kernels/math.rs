//! Fast replacements for the library's maths, each within a stated bound of the library
//! function it stands for, which its test compares it with: sin and cos and atan2 (within
//! an ulp or two), and a coarse atan2 that only chooses which rays to test. The
//! exact ones run on one f64 or on four lanes (`Real`) by the same operations, so one
//! source serves both and a lane's result is the scalar's to the last bit.
//!
//! They avoid calls and branches: every agent turns, and every dog reads the pen's
//! bearing, every step. (The networks' tanh is f32: `tanh_single`.)

use super::branchless::lt;
use super::lanes::Real;
use std::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4, PI, TAU};

/// 1.5·2⁵²: adding it to a number of magnitude below 2⁵¹ rounds that number to the nearest
/// integer (ties to even), which then sits in the low bits of the sum's representation.
/// Quicker than a conversion, and the same in lanes.
pub const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;

/// sin and cos of an angle, within an ulp or so of libm's `sin_cos`, several times cheaper
/// for the angles the model uses (every agent turns every step): within ±4 rad, a
/// reduction by the nearest multiple of π/2 (a two-part π/2, exact for these multiples)
/// and the polynomial kernels of fdlibm (as in musl's `__sin` and `__cos`), with the
/// quadrant applied by selects rather than branches. Other angles go to libm.
pub fn sin_cos(angle: f64) -> (f64, f64) {
    if angle.is_nan() || angle.abs() > 4.0 {
        return angle.sin_cos();
    }
    sin_cos_near(angle)
}

/// `sin_cos` of an angle within ±4 rad (of each lane), by the same operations; as exact
/// up to ±2π, where the noise's Box–Muller pairs take it (`kernels::gaussian`).
#[inline(always)]
pub fn sin_cos_near<T: Real>(angle: T) -> (T, T) {
    let k = T::splat;
    // n = angle·2/π rounded to the nearest integer (`ROUND_SHIFT`); r = angle − n·π/2 in [−π/4, π/4] (and a hair beyond).
    let shifted = angle * k(FRAC_2_PI) + k(ROUND_SHIFT);
    let n = shifted - k(ROUND_SHIFT);
    let r = (angle - n * k(PIO2_HI)) - n * k(PIO2_LO);
    let z = r * r;
    let w = z * z;
    let s = {
        let (s1, s2, s3, s4, s5, s6) = SIN_COEFFICIENTS;
        let tail = k(s2) + z * (k(s3) + z * k(s4)) + z * w * (k(s5) + z * k(s6));
        r + z * r * (k(s1) + z * tail)
    };
    let c = {
        let (c1, c2, c3, c4, c5, c6) = COS_COEFFICIENTS;
        let tail =
            z * (k(c1) + z * (k(c2) + z * k(c3))) + w * w * (k(c4) + z * (k(c5) + z * k(c6)));
        let hz = k(0.5) * z;
        let one_minus_hz = k(1.0) - hz;
        one_minus_hz + (((k(1.0) - one_minus_hz) - hz) + z * tail)
    };
    // angle = n·π/2 + r, n's quadrant in the sum's two lowest bits: sin and cos of r,
    // swapped in odd quadrants (bit 0), sin negated in quadrants 2 and 3 (bit 1), cos in
    // 1 and 2 (bits 0 and 1 differ).
    let (odd, high) = (shifted.bit(0), shifted.bit(1));
    let (s, c) = (T::select(odd, c, s), T::select(odd, s, c));
    let negate = |v: T, yes: T::Mask| T::select(yes, -v, v);
    (negate(s, high), negate(c, (high & !odd) | (odd & !high)))
}

/// π/2 = PIO2_HI + PIO2_LO, PIO2_HI with 33 significant bits (n·PIO2_HI is exact).
const PIO2_HI: f64 = 1.5707963267341256;
const PIO2_LO: f64 = 6.077100506506192e-11;
/// fdlibm's minimax coefficients for sin and cos on [−π/4, π/4].
const SIN_COEFFICIENTS: (f64, f64, f64, f64, f64, f64) = (
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
);
const COS_COEFFICIENTS: (f64, f64, f64, f64, f64, f64) = (
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
);

/// atan2(y, x) in [−π, π], within two ulps of libm's, a few times cheaper (every dog needs
/// the pen's bearing every step) and with no branch but for zero, infinite or NaN input,
/// which goes to libm, except at the origin, where the angle is undefined: 0 there (libm
/// gives ±0 or ±π by the zeros' signs). The ratio z of the smaller to the larger of |x| and
/// |y| is taken to its nearest sixteenth c, whose atan comes from a table (in two parts),
/// and atan z = atan c + atan((z − c)/(1 + cz)), the last by a short series (its argument
/// is at most 1/32); the octant is then restored.
pub fn atan2(y: f64, x: f64) -> f64 {
    if !atan2_is_finite(y, x) {
        return if x == 0.0 && y == 0.0 {
            0.0
        } else {
            y.atan2(x)
        };
    }
    atan2_finite(y, x)
}

/// Whether `atan2_finite` applies: the larger of |x| and |y| is positive and finite.
#[inline(always)]
pub fn atan2_is_finite(y: f64, x: f64) -> bool {
    let (ax, ay) = (x.abs(), y.abs());
    let den = if ay > ax { ay } else { ax };
    den > 0.0 && den < f64::INFINITY
}

/// `atan2` where the larger of |x| and |y| is positive and finite (of each lane), by the
/// same operations.
#[inline(always)]
pub fn atan2_finite<T: Real>(y: T, x: T) -> T {
    let k = T::splat;
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ax.lt(ay);
    let (num, den) = (T::select(steep, ax, ay), T::select(steep, ay, ax));
    let z = num / den;
    // 16z rounded to the nearest integer j (`ROUND_SHIFT`).
    let shifted = z * k(16.0) + k(ROUND_SHIFT);
    let c = (shifted - k(ROUND_SHIFT)) * k(1.0 / 16.0);
    let t = (z - c) / (k(1.0) + c * z);
    // atan t by its series to t⁹ (the next term is below 3e-18), in Estrin's order.
    let (t2, t4) = (t * t, t * t * t * t);
    let atan_t =
        t - t * t2 * ((k(1.0 / 3.0) - t2 * k(1.0 / 5.0)) + t4 * (k(1.0 / 7.0) - t2 * k(1.0 / 9.0)));
    let [hi, lo] = shifted.lookup(31, &ATAN_TABLE);
    let a = hi + (lo + atan_t);
    // π/2 and π in two parts, so that restoring the octant rounds once more at most.
    let a = T::select(steep, (k(FRAC_PI_2) - a) + k(FRAC_PI_2_LO), a);
    let a = T::select(x.lt(k(0.0)), (k(PI) - a) + k(PI_LO), a);
    a.copysign(y)
}

/// π/2 − FRAC_PI_2 and π − PI, rounded: the parts of π/2 and π that f64 drops.
const FRAC_PI_2_LO: f64 = 6.123233995736766e-17;
const PI_LO: f64 = 1.2246467991473532e-16;

/// atan(j/16) for j = 0..=16 as the nearest double and the remainder (mpmath, 200 bits).
const ATAN_SIXTEENTHS: [[f64; 2]; 17] = [
    [0.0, 0.0],
    [0.06241880999595735, -1.5490756308295046e-18],
    [0.12435499454676144, -3.1253241424539383e-18],
    [0.18534794999569476, 4.180692268843079e-18],
    [0.24497866312686414, 1.0698755618734451e-17],
    [0.3028848683749714, -1.1010827903001369e-17],
    [0.35877067027057225, -2.4623815582638635e-17],
    [0.4124104415973873, -1.587652227770689e-17],
    [0.4636476090008061, 2.2698777452961687e-17],
    [0.5123894603107377, -2.5462781472855804e-17],
    [0.5585993153435624, -5.4556305485916264e-18],
    [0.6022873461349642, 2.950430737228402e-17],
    [0.6435011087932844, 1.5834785051444286e-17],
    [0.6823165548747481, 6.943223671560008e-18],
    [0.7188299996216245, -2.1478388444456983e-17],
    [0.7531512809621944, -2.4256934659182068e-17],
    [FRAC_PI_4, 3.061616997868383e-17],
];

/// `ATAN_SIXTEENTHS` padded with zeros to 32 entries, so that any 5-bit index is in bounds
/// and the lookup needs no check (only 0..=16 occur).
const ATAN_TABLE: [[f64; 2]; 32] = {
    let mut table = [[0.0; 2]; 32];
    let mut j = 0;
    while j < ATAN_SIXTEENTHS.len() {
        table[j] = ATAN_SIXTEENTHS[j];
        j += 1;
    }
    table
};

/// atan2 to within 8.2e-5 rad (a minimax polynomial on [0, 1] and octant folding): only
/// used to choose which rays to test, several times cheaper than the exact function. It sits on
/// the critical path of every disc's test, so its polynomial is no longer than the slack
/// (ten times its error) needs.
pub fn approx_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den) = if ax >= ay { (ay, ax) } else { (ax, ay) };
    if den == 0.0 {
        return 0.0;
    }
    let z = num / den;
    let (z2, c) = (z * z, &ATAN_COEFFICIENTS);
    // Estrin's order: a shorter chain of dependent operations than Horner's.
    let z4 = z2 * z2;
    let mut a = z * ((c[0] + c[1] * z2) + z4 * (c[2] + c[3] * z2));
    if ay > ax {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    lt(y, 0.0).select(-a, a)
}

/// The minimax polynomial of `approx_atan2`: atan z ≈ z·Σ cₙ z²ⁿ on [0, 1], within
/// 8.2e-5 (fitted by iteratively reweighted least squares).
const ATAN_COEFFICIENTS: [f64; 4] = [
    0.999_213_881,
    -0.321_175_684,
    0.146_266_231,
    -0.038_987_716_1,
];

/// `x` rounded to the nearest integer (ties to even), for |x| < 2³¹ (`ROUND_SHIFT`):
/// quicker than a saturating conversion.
pub fn round(x: f64) -> i64 {
    ((x + ROUND_SHIFT).to_bits() as u32 as i32).into()
}

/// `wrap_angle` of an angle within (−3π, 3π] (of each lane): at most one turn to undo.
#[inline(always)]
pub fn wrap_near<T: Real>(angle: T) -> T {
    let (pi, tau) = (T::splat(PI), T::splat(TAU));
    let above = pi.lt(angle);
    let below = !(-pi).lt(angle);
    let r = T::select(above, angle - tau, T::select(below, angle + tau, angle));
    // Rounding can leave 3π − 2π a hair above π.
    T::select(pi.lt(r), r - tau, r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::geometry::wrap_angle;
    use std::f64::consts::TAU;

    #[test]
    fn sin_cos_matches_the_library_function() {
        let mut rng = crate::sim::rng::Rng::new(11);
        let mut worst: f64 = 0.0;
        for k in 0..400_000 {
            // Evenly over (−4, 4], then at random, then near the multiples of π/4 where
            // the reduction and the quadrant change.
            let a = match k % 3 {
                0 => -4.0 + 8.0 * (k as f64 + 1.0) / 400_000.0,
                1 => rng.uniform(-4.0, 4.0),
                _ => (k % 33) as f64 * FRAC_PI_4 - 4.0 * FRAC_PI_4 + rng.uniform(-1e-6, 1e-6),
            };
            let (s, c) = sin_cos(a);
            let (ls, lc) = a.sin_cos();
            worst = worst.max((s - ls).abs()).max((c - lc).abs());
        }
        assert!(worst <= 2.3e-16, "worst absolute error {worst}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(7.0), 7f64.sin_cos());
        let (s, c) = sin_cos(PI);
        assert!(s.abs() < 1e-15 && c == -1.0, "{s} {c}");
    }

    #[test]
    fn atan2_matches_the_library_function() {
        let mut rng = crate::sim::rng::Rng::new(12);
        let mut worst: f64 = 0.0;
        for k in 0..400_000 {
            // Random directions at random scales, and exact octant boundaries.
            let (y, x) = if k % 10 == 0 {
                let a = (k / 10 % 16) as f64 * FRAC_PI_4 / 2.0 - PI;
                (a.sin(), a.cos())
            } else {
                let (a, r) = (rng.uniform(-PI, PI), 10f64.powf(rng.uniform(-3.0, 3.0)));
                (r * a.sin(), r * a.cos())
            };
            worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
        }
        assert!(worst <= 4.5e-16, "worst absolute error {worst}");
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (f64::INFINITY, 1.0),
        ] {
            assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits(), "{y} {x}");
        }
        for (y, x) in [(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0)] {
            assert_eq!(
                atan2(y, x).to_bits(),
                0f64.to_bits(),
                "at the origin, {y} {x}"
            );
        }
        assert_eq!(atan2(1.0, 1.0), FRAC_PI_4);
    }

    #[test]
    fn approx_atan2_is_within_its_slack_everywhere() {
        let mut worst: f64 = 0.0;
        for k in 0..20_000 {
            let a = -PI + TAU * (k as f64 + 0.5) / 20_000.0;
            for r in [0.01, 1.0, 300.0] {
                let (y, x) = (r * a.sin(), r * a.cos());
                worst = worst.max(wrap_angle(approx_atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 8.5e-5, "worst error {worst}");
    }
}
