//! Choosing between two numbers without a branch, for conditions no branch predictor can
//! learn: whether a ray hits, and whether a hit is nearer than the best so far.
//!
//! On x86, LLVM compiles a choice between two f64 whose condition combines comparisons
//! into a branch, `if` and `select_unpredictable` alike: in the radar, a branch that goes
//! either way about every other ray test, and so is mispredicted as often. A `Mask`
//! here is the result of an SSE2 comparison (SSE2 is part of every x86_64 processor), and
//! choosing with it is three logic operations, which the compiler keeps as they are.
//! Elsewhere a `Mask` is a `bool` and the choice `select_unpredictable`. Either way the
//! result is the chosen number, bit for bit.
//!
//! A `Num` is a number kept where masks choose (a vector register on x86_64): the nearest
//! hit so far, compared and chosen again on every ray test, stays there instead of being
//! copied in for each comparison, which would put the copies on the chain of dependent
//! operations of every agent's readings.

use std::ops::{BitAnd, BitOr};

/// The truth of a comparison, to choose with.
#[derive(Clone, Copy)]
pub struct Mask(imp::Mask);

/// A number held where masks choose (a vector register on x86_64): a value chosen again
/// and again, like the nearest hit so far, then stays there rather than being moved in for
/// every comparison and out after every choice.
#[derive(Clone, Copy)]
pub struct Num(imp::Num);

impl Num {
    #[inline(always)]
    pub fn new(x: f64) -> Num {
        Num(imp::num(x))
    }

    #[inline(always)]
    pub fn get(self) -> f64 {
        imp::get(self.0)
    }

    /// self < o.
    #[inline(always)]
    pub fn lt(self, o: Num) -> Mask {
        Mask(imp::lt(self.0, o.0))
    }

    /// self ≤ o.
    #[inline(always)]
    pub fn le(self, o: Num) -> Mask {
        Mask(imp::le(self.0, o.0))
    }

    /// self = o.
    #[inline(always)]
    pub fn eq(self, o: Num) -> Mask {
        Mask(imp::eq(self.0, o.0))
    }
}

/// a < b.
#[inline(always)]
pub fn lt(a: f64, b: f64) -> Mask {
    Num::new(a).lt(Num::new(b))
}

/// a ≤ b.
#[inline(always)]
pub fn le(a: f64, b: f64) -> Mask {
    Num::new(a).le(Num::new(b))
}

impl Mask {
    /// `yes` where the comparison held, else `no`.
    #[inline(always)]
    pub fn choose(self, yes: Num, no: Num) -> Num {
        Num(imp::choose(self.0, yes.0, no.0))
    }

    /// `choose` of numbers not held as `Num`.
    #[inline(always)]
    pub fn select(self, yes: f64, no: f64) -> f64 {
        self.choose(Num::new(yes), Num::new(no)).get()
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
    /// The number in the low lane. Set in both (not with `_mm_set_sd`, whose `vmovq`
    /// the valgrind of the project's machines cannot run, so that instructions can be
    /// counted), though only the low lane is ever read.
    pub type Num = __m128d;

    #[inline(always)]
    pub fn num(x: f64) -> Num {
        unsafe { _mm_set1_pd(x) }
    }

    #[inline(always)]
    pub fn get(x: Num) -> f64 {
        unsafe { _mm_cvtsd_f64(x) }
    }

    #[inline(always)]
    pub fn lt(a: Num, b: Num) -> Mask {
        unsafe { _mm_cmplt_sd(a, b) }
    }

    #[inline(always)]
    pub fn le(a: Num, b: Num) -> Mask {
        unsafe { _mm_cmple_sd(a, b) }
    }

    #[inline(always)]
    pub fn eq(a: Num, b: Num) -> Mask {
        unsafe { _mm_cmpeq_sd(a, b) }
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
    pub fn choose(m: Mask, yes: Num, no: Num) -> Num {
        unsafe { _mm_or_pd(_mm_and_pd(m, yes), _mm_andnot_pd(m, no)) }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    pub type Mask = bool;
    pub type Num = f64;

    #[inline(always)]
    pub fn num(x: f64) -> Num {
        x
    }

    #[inline(always)]
    pub fn get(x: Num) -> f64 {
        x
    }

    #[inline(always)]
    pub fn lt(a: Num, b: Num) -> Mask {
        a < b
    }

    #[inline(always)]
    pub fn le(a: Num, b: Num) -> Mask {
        a <= b
    }

    #[inline(always)]
    pub fn eq(a: Num, b: Num) -> Mask {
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
    pub fn choose(m: Mask, yes: Num, no: Num) -> Num {
        std::hint::select_unpredictable(m, yes, no)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_choose_as_the_comparisons_say() {
        let values = [-1.5, -0.0, 0.0, 2.0, f64::INFINITY, f64::NAN];
        let eq = |a: f64, b: f64| Num::new(a).eq(Num::new(b));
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
        for &a in &values {
            for &b in &values {
                let (x, y) = (Num::new(a), Num::new(b));
                let pick = |m: Mask| m.choose(Num::new(10.0), Num::new(20.0)).get() == 10.0;
                assert_eq!(pick(x.lt(y)), a < b, "{a} < {b} held as numbers");
                assert_eq!(pick(x.le(y)), a <= b, "{a} <= {b} held as numbers");
                assert_eq!(pick(x.eq(y)), a == b, "{a} == {b} held as numbers");
                assert_eq!(x.get().to_bits(), a.to_bits());
            }
        }
        // The chosen number is returned bit for bit, −0 and NaN included.
        let (minus_zero, nan) = (-0.0f64, f64::from_bits(0x7ff8_0000_0000_1234));
        assert_eq!(
            lt(1.0, 2.0).select(minus_zero, 1.0).to_bits(),
            minus_zero.to_bits()
        );
        assert_eq!(lt(2.0, 1.0).select(1.0, nan).to_bits(), nan.to_bits());
        let chosen = lt(1.0, 2.0).choose(Num::new(minus_zero), Num::new(1.0));
        assert_eq!(chosen.get().to_bits(), minus_zero.to_bits());
    }
}
