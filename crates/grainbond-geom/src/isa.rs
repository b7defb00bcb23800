//! Hot loops compiled for the widest vector instructions the processor offers.
//!
//! The engine is built for the baseline of its target (SSE2 on x86-64) so that one binary
//! runs on every processor of it. [`widest`] runs a closure through a copy of it compiled for
//! AVX2 where the processor has it (detected at run time, once): 256-bit lanes for the
//! kernels of [`crate::lanes`], and the three-operand VEX encoding, which spares scalar code
//! most of its register copies. Only AVX2 is enabled, not FMA: every operation is the same
//! IEEE operation either way, so results are bitwise those of the baseline build.
//!
//! ```
//! use grainbond_geom::isa::widest;
//! let x = [1.5, 2.0, 3.25];
//! let sum_of_squares = widest(#[inline(always)] || x.iter().map(|v| v * v).sum::<f64>());
//! assert_eq!(sum_of_squares, 1.5 * 1.5 + 2.0 * 2.0 + 3.25 * 3.25);
//! ```

/// Runs `body` compiled for AVX2 where the processor has it, else as built. Everything
/// `body` inlines is compiled for it: wrap whole loops, not single operations, and mark the
/// closure `#[inline(always)]`, or the compiler may leave a large one out of line, built for
/// the baseline.
#[inline(always)]
pub fn widest<R>(body: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { avx2(body) };
    }
    body()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn avx2<R>(body: impl FnOnce() -> R) -> R {
    body()
}
