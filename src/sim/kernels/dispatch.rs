//! The hot loops compiled for AVX2 where the processor has it, chosen at run time, so that
//! one binary runs everywhere. Compiled for AVX2, the same code gets three-operand
//! instructions, blends for selects and four-lane vectors. It does the same IEEE operations
//! in the same order either way (nothing fuses a multiply and an add), so a machine with
//! AVX2 and one without compute the same bits: the golden pins (`tests/golden_trials.rs`)
//! hold both builds to the same outcomes, and a test compares every state of the two.

/// Defines a method `$name(&self, args…)` that runs the method `$body` (of the same
/// arguments, marked `#[inline(always)]` like everything it calls that should be compiled
/// for AVX2) in a twin `$avx2` compiled for AVX2 where the processor has it, and as built
/// elsewhere:
///
/// ```text
/// avx2_dispatch! {
///     /// Docs of `step`.
///     pub fn step / step_avx2 => step_body(&self, world: &mut World)
/// }
/// ```
///
/// The arguments stay arguments of the AVX2 function (rather than being captured by a
/// closure), which keeps what the compiler knows of references, such as that a `&mut`
/// aliases nothing else.
macro_rules! avx2_dispatch {
    (
        $(#[$doc:meta])*
        $vis:vis fn $name:ident / $avx2:ident => $body:ident(&self $(, $arg:ident: $ty:ty)* $(,)?)
    ) => {
        $(#[$doc])*
        $vis fn $name(&self $(, $arg: $ty)*) {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor has AVX2, as just checked.
                unsafe { self.$avx2($($arg),*) };
                return;
            }
            self.$body($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn $avx2(&self $(, $arg: $ty)*) {
            self.$body($($arg),*)
        }
    };
}

pub(crate) use avx2_dispatch;
