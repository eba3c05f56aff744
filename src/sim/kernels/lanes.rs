//! Four f64 lanes side by side (`F4`), for kernels that run four agents at once (the dogs'
//! networks, inputs and pen sensors, every agent's move, the descriptor samples), and
//! `Real`, what those kernels need of their numbers, so that one source serves one f64 and
//! four lanes alike.
//!
//! Every lane operation is the same IEEE operation as on one f64, so a lane's result is
//! bit for bit that of scalar code. The operations are written lane by lane for the
//! compiler to turn into vector instructions (four lanes to a register in the AVX2 build
//! of the step, two without). No `unsafe` and no platform code: elsewhere the same source
//! compiles to that platform's vectors or to scalar code.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Lanes per vector.
pub const LANES: usize = 4;

/// Four f64.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct F4(pub [f64; LANES]);

/// Four lane masks, each all ones (true) or all zeros (false).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct M4(pub [u64; LANES]);

/// The items (indices among `n`) that lanes 0..4 of the group from `first` hold: past the
/// last item, the last again, whose results are then dropped.
#[inline(always)]
pub fn lane_items(first: usize, n: usize) -> [usize; LANES] {
    let at = |l: usize| (first + l).min(n - 1);
    [at(0), at(1), at(2), at(3)]
}

#[inline(always)]
fn map<T: Copy, U>(a: [T; LANES], f: impl Fn(T) -> U) -> [U; LANES] {
    [f(a[0]), f(a[1]), f(a[2]), f(a[3])]
}

#[inline(always)]
fn zip<T: Copy, U>(a: [T; LANES], b: [T; LANES], f: impl Fn(T, T) -> U) -> [U; LANES] {
    [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])]
}

#[inline(always)]
fn mask(b: bool) -> u64 {
    if b { u64::MAX } else { 0 }
}

impl F4 {
    /// Lane l is `f(l)`.
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> f64) -> F4 {
        F4([f(0), f(1), f(2), f(3)])
    }

    #[inline(always)]
    pub fn sqrt(self) -> F4 {
        F4(map(self.0, f64::sqrt))
    }

    #[inline(always)]
    pub fn eq(self, o: F4) -> M4 {
        M4(zip(self.0, o.0, |a, b| mask(a == b)))
    }
}

impl M4 {
    /// Lane by lane, `yes` where this mask is set, else `no`.
    #[inline(always)]
    pub fn select(self, yes: F4, no: F4) -> F4 {
        let pick = |m: u64, y: f64, n: f64| f64::from_bits((y.to_bits() & m) | (n.to_bits() & !m));
        F4([
            pick(self.0[0], yes.0[0], no.0[0]),
            pick(self.0[1], yes.0[1], no.0[1]),
            pick(self.0[2], yes.0[2], no.0[2]),
            pick(self.0[3], yes.0[3], no.0[3]),
        ])
    }
}

macro_rules! lane_op {
    ($trait:ident, $f:ident, $op:tt) => {
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                F4(zip(self.0, o.0, |a, b| a $op b))
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        F4(map(self.0, |a| -a))
    }
}

impl BitAnd for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitand(self, o: M4) -> M4 {
        M4(zip(self.0, o.0, |a, b| a & b))
    }
}

impl BitOr for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitor(self, o: M4) -> M4 {
        M4(zip(self.0, o.0, |a, b| a | b))
    }
}

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        M4(map(self.0, |a| !a))
    }
}

/// What the model's numeric kernels (tanh, sin and cos, atan2, angle wrapping) need of a
/// number: one f64, or four lanes of them with each operation done lane by lane. Masks
/// are the comparisons' results.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    fn splat(x: f64) -> Self;
    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    /// For a positive normal number, (k, m) with self = 2^k · m and m in (√½, √2] (the
    /// doubles nearest √½ and √2 included): both exact.
    fn exponent_and_fraction(self) -> (Self, Self);
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    fn lt(self, o: Self) -> Self::Mask;
    /// `yes` where `mask` holds, else `no`.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// Where bit `bit` of the representation is set.
    fn bit(self, bit: u32) -> Self::Mask;
    /// Entry `bits & index_mask` of `table`, `bits` being the representation; the table
    /// must have an entry for every index the mask lets through.
    fn lookup<const N: usize>(self, index_mask: u64, table: &[[f64; 2]; N]) -> [Self; 2];
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn exponent_and_fraction(self) -> (f64, f64) {
        // Integer operations and one exact subtraction, without a branch or an integer
        // conversion, so that four lanes of it are vector instructions.
        const FRACTION: u64 = (1 << 52) - 1;
        const ONE: u64 = 0x3ff0_0000_0000_0000;
        const TWO_52: f64 = (1u64 << 52) as f64;
        let bits = self.to_bits();
        // The fraction's bits under the exponent of 1 (m in [1, 2)), or of ½ above √2
        // (positive doubles order as their bits do).
        let in_one_two = (bits & FRACTION) | ONE;
        let high = 0u64.wrapping_sub((in_one_two > std::f64::consts::SQRT_2.to_bits()) as u64);
        let m = f64::from_bits(in_one_two - (high & (1 << 52)));
        // The biased exponent e read as a double: 2⁵² + e exactly, less 2⁵² + 1023.
        let biased = f64::from_bits(TWO_52.to_bits() | (bits >> 52));
        let k = biased - (TWO_52 + 1023.0);
        (k + f64::from_bits(high & ONE), m)
    }
    #[inline(always)]
    fn copysign(self, sign: f64) -> f64 {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn select(mask: bool, yes: f64, no: f64) -> f64 {
        if mask { yes } else { no }
    }
    #[inline(always)]
    fn bit(self, bit: u32) -> bool {
        (self.to_bits() >> bit) & 1 == 1
    }
    #[inline(always)]
    fn lookup<const N: usize>(self, index_mask: u64, table: &[[f64; 2]; N]) -> [f64; 2] {
        table[(self.to_bits() & index_mask) as usize]
    }
}

impl Real for F4 {
    type Mask = M4;
    #[inline(always)]
    fn splat(x: f64) -> F4 {
        F4([x; LANES])
    }
    #[inline(always)]
    fn abs(self) -> F4 {
        F4(map(self.0, f64::abs))
    }
    #[inline(always)]
    fn sqrt(self) -> F4 {
        F4::sqrt(self)
    }
    #[inline(always)]
    fn exponent_and_fraction(self) -> (F4, F4) {
        let parts = map(self.0, f64::exponent_and_fraction);
        (F4(parts.map(|p| p.0)), F4(parts.map(|p| p.1)))
    }
    #[inline(always)]
    fn copysign(self, sign: F4) -> F4 {
        F4(zip(self.0, sign.0, f64::copysign))
    }
    #[inline(always)]
    fn lt(self, o: F4) -> M4 {
        M4(zip(self.0, o.0, |a, b| mask(a < b)))
    }
    #[inline(always)]
    fn select(m: M4, yes: F4, no: F4) -> F4 {
        m.select(yes, no)
    }
    #[inline(always)]
    fn bit(self, bit: u32) -> M4 {
        M4(map(self.0, |x| 0u64.wrapping_sub((x.to_bits() >> bit) & 1)))
    }
    #[inline(always)]
    fn lookup<const N: usize>(self, index_mask: u64, table: &[[f64; 2]; N]) -> [F4; 2] {
        let entry = |l: usize| table[(self.0[l].to_bits() & index_mask) as usize];
        let entries = [entry(0), entry(1), entry(2), entry(3)];
        [F4(entries.map(|e| e[0])), F4(entries.map(|e| e[1]))]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_what_scalars_compute() {
        let a = F4([1.5, -2.0, 0.0, 7.25]);
        let b = F4([0.5, 3.0, -0.0, 7.25]);
        assert_eq!((a + b).0, [2.0, 1.0, 0.0, 14.5]);
        assert_eq!((a - b).0, [1.0, -5.0, 0.0, 0.0]);
        assert_eq!((a * b).0, [0.75, -6.0, -0.0, 52.5625]);
        assert_eq!((a / b).0[0], 3.0);
        assert_eq!((-a).0, [-1.5, 2.0, -0.0, -7.25]);
        assert_eq!(a.abs().0, [1.5, 2.0, 0.0, 7.25]);
        assert_eq!(
            F4([4.0, 9.0, 2.0, 0.0]).sqrt().0,
            [2.0, 3.0, 2f64.sqrt(), 0.0]
        );
        let lt = a.lt(b);
        assert_eq!(lt.0, [0, u64::MAX, 0, 0]);
        assert_eq!(lt.select(a, b).0, [0.5, -2.0, -0.0, 7.25]);
        assert_eq!(F4::select(!lt, a, b).0, [1.5, 3.0, 0.0, 7.25]);
        assert_eq!(a.eq(b).0, [0, 0, u64::MAX, u64::MAX], "0 == −0");
        assert_eq!((lt | a.eq(b)).0, [0, u64::MAX, u64::MAX, u64::MAX]);
        assert_eq!((lt & a.eq(b)).0, [0; 4]);
        assert_eq!(
            F4([1.0, -1.0, 0.0, -0.0])
                .copysign(F4([-2.0, 3.0, -0.0, 1.0]))
                .0,
            [-1.0, 1.0, -0.0, 0.0]
        );
        // NaN fails every comparison.
        let nan = F4::splat(f64::NAN);
        assert_eq!((nan.lt(a) | a.lt(nan) | nan.eq(nan)).0, [0; 4]);
    }

    #[test]
    fn exponent_and_fraction_split_a_number_exactly() {
        let mut rng = crate::sim::rng::Rng::new(3);
        let sqrt_half = std::f64::consts::FRAC_1_SQRT_2;
        let mut numbers: Vec<f64> = (0..100_000)
            .map(|_| f64::from_bits(rng.below(0x7fe0_0000_0000_0000) + (1 << 52)))
            .collect();
        for k in -1021..1023 {
            let p = 2f64.powi(k);
            numbers.extend([p, p * std::f64::consts::SQRT_2, p * sqrt_half, p * 1.5]);
        }
        numbers.extend([f64::MIN_POSITIVE, f64::MAX, 1.0 - f64::EPSILON / 2.0]);
        for x in numbers {
            let (k, m) = x.exponent_and_fraction();
            assert_eq!(k, k.trunc(), "{x}: k {k}");
            assert!(m > sqrt_half && m <= std::f64::consts::SQRT_2, "{x}: m {m}");
            // m · 2^k is exact: powi of an integer k within the range of normals.
            let back = if k > 1000.0 {
                m * 2f64.powi(k as i32 - 1) * 2.0
            } else {
                m * 2f64.powi(k as i32)
            };
            assert_eq!(back, x, "{x}: 2^{k} · {m}");
            let lanes = F4::splat(x).exponent_and_fraction();
            assert_eq!(
                (lanes.0.0[2].to_bits(), lanes.1.0[2].to_bits()),
                (k.to_bits(), m.to_bits())
            );
        }
        assert_eq!(1.0f64.exponent_and_fraction(), (0.0, 1.0));
        assert_eq!(2.0f64.exponent_and_fraction(), (1.0, 1.0));
        assert_eq!(0.75f64.exponent_and_fraction(), (0.0, 0.75));
        assert_eq!(0.5f64.exponent_and_fraction(), (-1.0, 1.0));
        assert_eq!(1.5f64.exponent_and_fraction(), (1.0, 0.75));
    }

    #[test]
    fn bits_and_lookups_are_those_of_each_lane() {
        // 1.5·2⁵² + k holds k in its low bits.
        let k = F4::from_fn(|l| 6_755_399_441_055_744.0 + l as f64);
        assert_eq!(k.bit(0).0, [0, u64::MAX, 0, u64::MAX]);
        assert_eq!(k.bit(1).0, [0, 0, u64::MAX, u64::MAX]);
        let table = [[10.0, 11.0], [20.0, 21.0], [30.0, 31.0], [40.0, 41.0]];
        let [first, second] = k.lookup(3, &table);
        assert_eq!(first.0, [10.0, 20.0, 30.0, 40.0]);
        assert_eq!(second.0, [11.0, 21.0, 31.0, 41.0]);
        for l in 0..LANES {
            assert_eq!(k.0[l].bit(1), k.bit(1).0[l] != 0);
            assert_eq!(k.0[l].lookup(3, &table), [first.0[l], second.0[l]]);
        }
    }
}
