//! Choosing between two numbers without a branch, for conditions no branch predictor can
//! learn: whether a ray hits, and whether a hit is nearer than the best so far.
//!
//! On x86, LLVM compiles a choice between two f64 whose condition combines comparisons
//! into a branch, `if` and `select_unpredictable` alike: in the radar, a mispredicted
//! branch on about every other ray test, which cost about 8% of the whole step. A `Mask` here is
//! the result of an SSE2 comparison (SSE2 is part of every x86_64 processor) and choosing
//! with it is three logic operations, which the compiler keeps as they are. Elsewhere a
//! `Mask` is a `bool` and the choice `select_unpredictable`. Either way the result is the
//! chosen number, bit for bit.

use std::ops::{BitAnd, BitOr};

/// The truth of a comparison, to choose with.
#[derive(Clone, Copy)]
pub struct Mask(imp::Mask);

/// a < b.
#[inline(always)]
pub fn lt(a: f64, b: f64) -> Mask {
    Mask(imp::lt(a, b))
}

/// a ≤ b.
#[inline(always)]
pub fn le(a: f64, b: f64) -> Mask {
    Mask(imp::le(a, b))
}

/// a = b.
#[inline(always)]
pub fn eq(a: f64, b: f64) -> Mask {
    Mask(imp::eq(a, b))
}

impl Mask {
    /// `yes` where the comparison held, else `no`.
    #[inline(always)]
    pub fn select(self, yes: f64, no: f64) -> f64 {
        imp::select(self.0, yes, no)
    }
}

impl BitAnd for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitand(self, o: Mask) -> Mask {
        Mask(imp::and(self.0, o.0))
    }
}

impl BitOr for Mask {
    type Output = Mask;
    #[inline(always)]
    fn bitor(self, o: Mask) -> Mask {
        Mask(imp::or(self.0, o.0))
    }
}

#[cfg(target_arch = "x86_64")]
mod imp {
    // SAFETY (every `unsafe` below): these SSE2 instructions exist on every x86_64
    // processor, and they only compute on their arguments.
    use std::arch::x86_64::{
        __m128d, _mm_and_pd, _mm_andnot_pd, _mm_cmpeq_sd, _mm_cmple_sd, _mm_cmplt_sd,
        _mm_cvtsd_f64, _mm_or_pd, _mm_set1_pd,
    };

    pub type Mask = __m128d;

    #[inline(always)]
    pub fn lt(a: f64, b: f64) -> Mask {
        unsafe { _mm_cmplt_sd(_mm_set1_pd(a), _mm_set1_pd(b)) }
    }

    #[inline(always)]
    pub fn le(a: f64, b: f64) -> Mask {
        unsafe { _mm_cmple_sd(_mm_set1_pd(a), _mm_set1_pd(b)) }
    }

    #[inline(always)]
    pub fn eq(a: f64, b: f64) -> Mask {
        unsafe { _mm_cmpeq_sd(_mm_set1_pd(a), _mm_set1_pd(b)) }
    }

    #[inline(always)]
    pub fn and(a: Mask, b: Mask) -> Mask {
        unsafe { _mm_and_pd(a, b) }
    }

    #[inline(always)]
    pub fn or(a: Mask, b: Mask) -> Mask {
        unsafe { _mm_or_pd(a, b) }
    }

    #[inline(always)]
    pub fn select(m: Mask, yes: f64, no: f64) -> f64 {
        unsafe {
            let (yes, no) = (_mm_set1_pd(yes), _mm_set1_pd(no));
            _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(m, yes), _mm_andnot_pd(m, no)))
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    pub type Mask = bool;

    #[inline(always)]
    pub fn lt(a: f64, b: f64) -> Mask {
        a < b
    }

    #[inline(always)]
    pub fn le(a: f64, b: f64) -> Mask {
        a <= b
    }

    #[inline(always)]
    pub fn eq(a: f64, b: f64) -> Mask {
        a == b
    }

    #[inline(always)]
    pub fn and(a: Mask, b: Mask) -> Mask {
        a & b
    }

    #[inline(always)]
    pub fn or(a: Mask, b: Mask) -> Mask {
        a | b
    }

    #[inline(always)]
    pub fn select(m: Mask, yes: f64, no: f64) -> f64 {
        std::hint::select_unpredictable(m, yes, no)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_choose_as_the_comparisons_say() {
        let values = [-1.5, -0.0, 0.0, 2.0, f64::INFINITY, f64::NAN];
        for &a in &values {
            for &b in &values {
                let pick = |m: Mask| m.select(10.0, 20.0) == 10.0;
                assert_eq!(pick(lt(a, b)), a < b, "{a} < {b}");
                assert_eq!(pick(le(a, b)), a <= b, "{a} <= {b}");
                assert_eq!(pick(eq(a, b)), a == b, "{a} == {b}");
                assert_eq!(pick(lt(a, b) | eq(a, b)), a <= b);
                assert_eq!(pick(le(a, b) & eq(a, b)), a <= b && a == b);
            }
        }
        // The chosen number is returned bit for bit, −0 and NaN included.
        let (minus_zero, nan) = (-0.0f64, f64::from_bits(0x7ff8_0000_0000_1234));
        assert_eq!(
            lt(1.0, 2.0).select(minus_zero, 1.0).to_bits(),
            minus_zero.to_bits()
        );
        assert_eq!(lt(2.0, 1.0).select(1.0, nan).to_bits(), nan.to_bits());
    }
}
