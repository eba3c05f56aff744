//! Eight f32 lanes side by side (`F32x8`), for the dogs' networks, which run eight dogs at
//! once, and `Single`, what the networks need of their numbers, so that one source serves
//! one f32 and eight lanes alike.
//!
//! Every lane operation is the same IEEE operation as on one f32 (nothing fuses a multiply
//! and an add), so a lane's result is bit for bit that of scalar code on every machine. The
//! operations are written lane by lane for the compiler to turn into vector
//! instructions (eight lanes to a register in the AVX2 build of the step).

use std::ops::{Add, Div, Mul};

/// Lanes per vector of f32.
pub const SINGLE_LANES: usize = 8;

/// Eight f32.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct F32x8(pub [f32; SINGLE_LANES]);

/// What the networks need of their numbers: one f32, or eight side by side.
pub trait Single: Copy + Add<Output = Self> + Mul<Output = Self> + Div<Output = Self> {
    fn splat(x: f32) -> Self;
    fn abs(self) -> Self;
    /// The smaller of the two (neither is NaN).
    fn min(self, o: Self) -> Self;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
}

impl Single for f32 {
    #[inline(always)]
    fn splat(x: f32) -> f32 {
        x
    }
    #[inline(always)]
    fn abs(self) -> f32 {
        f32::abs(self)
    }
    #[inline(always)]
    fn min(self, o: f32) -> f32 {
        if o < self { o } else { self }
    }
    #[inline(always)]
    fn copysign(self, sign: f32) -> f32 {
        f32::copysign(self, sign)
    }
}

impl F32x8 {
    /// Lane l is `f(l)`.
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> f32) -> F32x8 {
        F32x8([f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)])
    }
}

/// Lane by lane, `f` of the lanes of `a` and `b`.
#[inline(always)]
fn zip(a: F32x8, b: F32x8, f: impl Fn(f32, f32) -> f32) -> F32x8 {
    let mut out = [0.0; SINGLE_LANES];
    for (o, (&a, &b)) in out.iter_mut().zip(a.0.iter().zip(&b.0)) {
        *o = f(a, b);
    }
    F32x8(out)
}

impl Single for F32x8 {
    #[inline(always)]
    fn splat(x: f32) -> F32x8 {
        F32x8([x; SINGLE_LANES])
    }
    #[inline(always)]
    fn abs(self) -> F32x8 {
        zip(self, self, |a, _| f32::abs(a))
    }
    #[inline(always)]
    fn min(self, o: F32x8) -> F32x8 {
        zip(self, o, Single::min)
    }
    #[inline(always)]
    fn copysign(self, sign: F32x8) -> F32x8 {
        zip(self, sign, f32::copysign)
    }
}

macro_rules! lane_op {
    ($trait:ident, $f:ident, $op:tt) => {
        impl $trait for F32x8 {
            type Output = F32x8;
            #[inline(always)]
            fn $f(self, o: F32x8) -> F32x8 {
                zip(self, o, |a, b| a $op b)
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_lane_is_the_scalar_operation() {
        let mut rng = crate::sim::rng::Rng::new(41);
        let mut draw = || F32x8(std::array::from_fn(|_| rng.uniform(-4.0, 4.0) as f32));
        for _ in 0..2_000 {
            let (a, b) = (draw(), draw());
            for l in 0..SINGLE_LANES {
                let (x, y) = (a.0[l], b.0[l]);
                assert_eq!((a + b).0[l].to_bits(), (x + y).to_bits());
                assert_eq!((a * b).0[l].to_bits(), (x * y).to_bits());
                assert_eq!((a / b).0[l].to_bits(), (x / y).to_bits());
                assert_eq!(a.abs().0[l], x.abs());
                assert_eq!(Single::min(a, b).0[l], x.min(y));
                assert_eq!(a.copysign(b).0[l].to_bits(), x.copysign(y).to_bits());
            }
        }
    }
}
