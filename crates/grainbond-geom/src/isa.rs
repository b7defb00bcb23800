//! Hot loops compiled for the widest vector instructions the processor offers.
//!
//! The engine is built for the baseline of its target (SSE2 on x86-64) so that one binary
//! runs on every processor of it. [`widest`] runs a closure through a copy of it compiled for
//! the widest [`Build`] the processor has (detected at run time, once): AVX-512 (F and VL),
//! else AVX2, else the baseline. AVX2 brings the three-operand VEX encoding, which spares
//! scalar code most of its register copies, and the inlined AVX2 instructions of the lanes'
//! [`Avx2`] instruction set; AVX-512 adds sixteen more vector registers, in which the 256-bit
//! lanes of a long kernel stay instead of spilling to the stack. FMA is never used: every
//! operation is the same IEEE operation in each build, so results are bitwise those of the
//! baseline build.
//!
//! The four-lane kernels ([`crate::lanes`]) do not leave their vectorisation to the compiler,
//! which made a poor job of it (lanes and the components of 3-vectors mixed in half-filled
//! registers, a third of the instructions spills): they are generic over an [`Isa`], written
//! once, and run with the widest the processor has ([`with_lanes!`](crate::with_lanes)).
//!
//! ```
//! use grainbond_geom::isa::{Build, widest};
//! let x = [1.5, 2.0, 3.25];
//! let sum_of_squares = widest(#[inline(always)] || x.iter().map(|v| v * v).sum::<f64>());
//! assert_eq!(sum_of_squares, 1.5 * 1.5 + 2.0 * 2.0 + 3.25 * 3.25);
//! // Every build the processor has gives the same bits.
//! for build in Build::available() {
//!     let sum = build.run(#[inline(always)] || x.iter().map(|v| v * v).sum::<f64>());
//!     assert_eq!(sum.to_bits(), sum_of_squares.to_bits(), "{build:?}");
//! }
//! ```

use crate::lanes::LANES;
use crate::math::{Real, Vector};

/// Runs `body` compiled for the widest [`Build`] of the processor. Everything `body` inlines
/// is compiled for it: wrap whole loops, not single operations, and mark the closure
/// `#[inline(always)]`, or the compiler may leave a large one out of line, built for the
/// baseline.
#[inline(always)]
pub fn widest<R>(body: impl FnOnce() -> R) -> R {
    Build::widest().run(body)
}

/// A copy of the hot loops, compiled for one set of instructions; a value is proof that the
/// processor has them ([`Build::widest`] and [`Build::available`] are the only ways to get
/// one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Build(Tier);

/// The sets of instructions a [`Build`] may be compiled for, narrowest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Tier {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// AVX2 (the VEX encoding and 256-bit integer operations), no FMA.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// AVX2 with AVX-512 F and VL (32 vector registers, EVEX encoding), no FMA.
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

thread_local! {
    /// The widest tier [`Build::widest`] may pick on this thread ([`Build::cap_this_thread`]).
    static CAP: std::cell::Cell<Tier> = const { std::cell::Cell::new(Tier::WIDEST) };
}

impl Tier {
    /// The widest tier of the target.
    #[cfg(target_arch = "x86_64")]
    const WIDEST: Tier = Tier::Avx512;
    #[cfg(not(target_arch = "x86_64"))]
    const WIDEST: Tier = Tier::Baseline;

    /// The widest tier the processor has (detected once, then cached flags).
    #[inline(always)]
    fn detected() -> Tier {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("avx512vl") {
                return Tier::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Tier::Avx2;
            }
        }
        Tier::Baseline
    }
}

impl Build {
    /// The widest build the processor has, or the cap of this thread where that is narrower.
    #[inline(always)]
    pub fn widest() -> Build {
        Build(Tier::detected().min(CAP.with(std::cell::Cell::get)))
    }

    /// From now on [`Build::widest`] (so [`widest`]) picks no build wider than this one on the
    /// calling thread: to hold a run to the bits of a narrower build, or to time one. Give it
    /// to a rayon pool's `start_handler` to cap the pool's threads.
    ///
    /// ```
    /// use grainbond_geom::isa::Build;
    /// let narrowest = Build::available()[0];
    /// narrowest.cap_this_thread();
    /// assert_eq!(Build::widest(), narrowest);
    /// ```
    pub fn cap_this_thread(self) {
        CAP.with(|cap| cap.set(self.0));
    }

    /// Every build the processor has, narrowest first (for tests that hold them to the same
    /// bits), whatever the cap of the thread.
    pub fn available() -> Vec<Build> {
        let widest = Tier::detected();
        let tiers = [
            Tier::Baseline,
            #[cfg(target_arch = "x86_64")]
            Tier::Avx2,
            #[cfg(target_arch = "x86_64")]
            Tier::Avx512,
        ];
        tiers.into_iter().filter(|&tier| tier <= widest).map(Build).collect()
    }

    /// Runs `body` compiled for this build (see [`widest`]).
    #[inline(always)]
    pub fn run<R>(self, body: impl FnOnce() -> R) -> R {
        match self.0 {
            Tier::Baseline => body(),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: a `Build` of this tier exists only where the processor has its
            // instructions (`Build::widest`).
            Tier::Avx2 => unsafe { avx2(body) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            Tier::Avx512 => unsafe { avx512(body) },
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn avx2<R>(body: impl FnOnce() -> R) -> R {
    body()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx512f,avx512vl")]
fn avx512<R>(body: impl FnOnce() -> R) -> R {
    body()
}

/// The instruction set that the four-lane numbers of [`crate::lanes`] compute with.
///
/// A value of an `Isa` is a token: holding an [`Avx2`] proves that the processor has AVX2, so
/// the lanes' operations on it may use AVX2 instructions outright, and a kernel written once,
/// generic over `S: Isa`, compiles to 256-bit instructions rather than to whatever the
/// compiler's auto-vectoriser makes of four scalar operations. [`Portable`] is the same
/// arithmetic lane by lane, everywhere. Both are the IEEE operations of `f64` with no fused
/// multiply-add: every lane is bitwise the scalar result.
pub trait Isa: Copy + std::fmt::Debug + sealed::Sealed {
    /// A lane mask (the result of a comparison).
    type Bits: Copy + std::fmt::Debug;
    /// `a + b` in every lane.
    fn add(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES];
    /// `a - b` in every lane.
    fn sub(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES];
    /// `a * b` in every lane.
    fn mul(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES];
    /// `a / b` in every lane.
    fn div(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES];
    /// The square root of every lane.
    fn sqrt(self, a: [Real; LANES]) -> [Real; LANES];
    /// `-a` in every lane (the sign flipped, as `f64`'s `-`).
    fn neg(self, a: [Real; LANES]) -> [Real; LANES];
    /// The lanes where `a > b` (false where either is NaN).
    fn gt(self, a: [Real; LANES], b: [Real; LANES]) -> Self::Bits;
    /// The lanes where `a >= b`.
    fn ge(self, a: [Real; LANES], b: [Real; LANES]) -> Self::Bits;
    /// The lanes where `a <= b`.
    fn le(self, a: [Real; LANES], b: [Real; LANES]) -> Self::Bits;
    /// The lanes where `a == b`.
    fn eq(self, a: [Real; LANES], b: [Real; LANES]) -> Self::Bits;
    /// The lanes set in both masks.
    fn and(self, a: Self::Bits, b: Self::Bits) -> Self::Bits;
    /// Whether every lane is set.
    fn all(self, mask: Self::Bits) -> bool;
    /// The mask as bits, lane `l` in bit `l`.
    fn bits(self, mask: Self::Bits) -> u32;
    /// `a` where `mask` is set, else `b`.
    fn select(self, mask: Self::Bits, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES];
    /// The components of `vectors`, `(x, y, z)`, one vector a lane.
    fn transpose(self, vectors: [&Vector; LANES]) -> [[Real; LANES]; 3];
    /// The twelve components of `vectors` in their order in memory, four a register.
    fn load_run(self, vectors: &[Vector; LANES]) -> [[Real; LANES]; 3];
    /// Stores twelve components, in the order of [`Isa::load_run`], into `vectors`.
    fn store_run(self, run: [[Real; LANES]; 3], vectors: &mut [Vector; LANES]);
    /// Every lane's number three times in a row, `[a a a b] [b b c c] [c d d d]`: one a
    /// component of the lane's vector in a run.
    fn spread(self, a: [Real; LANES]) -> [[Real; LANES]; 3];
}

/// The component `c` (0 to 11) of a run of four vectors, in memory order.
#[inline(always)]
fn run_component(vectors: &[Vector; LANES], c: usize) -> Real {
    vectors[c / 3][c % 3]
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::Portable {}
    #[cfg(target_arch = "x86_64")]
    impl Sealed for super::Avx2 {}
}

/// Lanes computed one by one, on any processor.
#[derive(Clone, Copy, Debug, Default)]
pub struct Portable;

impl Isa for Portable {
    type Bits = [bool; LANES];
    #[inline(always)]
    fn add(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES] {
        std::array::from_fn(|l| a[l] + b[l])
    }
    #[inline(always)]
    fn sub(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES] {
        std::array::from_fn(|l| a[l] - b[l])
    }
    #[inline(always)]
    fn mul(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES] {
        std::array::from_fn(|l| a[l] * b[l])
    }
    #[inline(always)]
    fn div(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES] {
        std::array::from_fn(|l| a[l] / b[l])
    }
    #[inline(always)]
    fn sqrt(self, a: [Real; LANES]) -> [Real; LANES] {
        a.map(Real::sqrt)
    }
    #[inline(always)]
    fn neg(self, a: [Real; LANES]) -> [Real; LANES] {
        a.map(|x| -x)
    }
    #[inline(always)]
    fn gt(self, a: [Real; LANES], b: [Real; LANES]) -> [bool; LANES] {
        std::array::from_fn(|l| a[l] > b[l])
    }
    #[inline(always)]
    fn ge(self, a: [Real; LANES], b: [Real; LANES]) -> [bool; LANES] {
        std::array::from_fn(|l| a[l] >= b[l])
    }
    #[inline(always)]
    fn le(self, a: [Real; LANES], b: [Real; LANES]) -> [bool; LANES] {
        std::array::from_fn(|l| a[l] <= b[l])
    }
    #[inline(always)]
    fn eq(self, a: [Real; LANES], b: [Real; LANES]) -> [bool; LANES] {
        std::array::from_fn(|l| a[l] == b[l])
    }
    #[inline(always)]
    fn and(self, a: [bool; LANES], b: [bool; LANES]) -> [bool; LANES] {
        std::array::from_fn(|l| a[l] && b[l])
    }
    #[inline(always)]
    fn all(self, mask: [bool; LANES]) -> bool {
        mask == [true; LANES]
    }
    #[inline(always)]
    fn bits(self, mask: [bool; LANES]) -> u32 {
        (0..LANES).map(|l| u32::from(mask[l]) << l).sum()
    }
    #[inline(always)]
    fn select(self, mask: [bool; LANES], a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES] {
        std::array::from_fn(|l| if mask[l] { a[l] } else { b[l] })
    }
    #[inline(always)]
    fn transpose(self, v: [&Vector; LANES]) -> [[Real; LANES]; 3] {
        [v.map(|v| v.x), v.map(|v| v.y), v.map(|v| v.z)]
    }
    #[inline(always)]
    fn load_run(self, vectors: &[Vector; LANES]) -> [[Real; LANES]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|l| run_component(vectors, LANES * r + l)))
    }
    #[inline(always)]
    fn store_run(self, run: [[Real; LANES]; 3], vectors: &mut [Vector; LANES]) {
        for c in 0..3 * LANES {
            vectors[c / 3][c % 3] = run[c / LANES][c % LANES];
        }
    }
    #[inline(always)]
    fn spread(self, a: [Real; LANES]) -> [[Real; LANES]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|l| a[(LANES * r + l) / 3]))
    }
}

/// Lanes in the 256-bit registers of AVX2; a value is proof that the processor has it
/// ([`Avx2::detect`] is the only way to get one).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct Avx2(());

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// The token, where the processor has AVX2 (detected once, then a cached flag).
    #[inline(always)]
    pub fn detect() -> Option<Avx2> {
        std::arch::is_x86_feature_detected!("avx2").then_some(Avx2(()))
    }
}

// SAFETY (every `unsafe` block below): the intrinsics run in methods of an `Avx2`, which
// exists only where the processor has AVX2 (`Avx2::detect`); `[Real; 4]` and `__m256d` have
// the same size, and every bit pattern is valid for both.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{Avx2, Isa, LANES, Real, Vector};
    use std::arch::x86_64::*;
    use std::mem::transmute;

    /// The lanes as a register (the same 256 bits).
    #[inline(always)]
    fn reg(lanes: [Real; LANES]) -> __m256d {
        // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
        unsafe { transmute::<[Real; LANES], __m256d>(lanes) }
    }

    /// The register as lanes.
    #[inline(always)]
    fn lanes(reg: __m256d) -> [Real; LANES] {
        // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
        unsafe { transmute::<__m256d, [Real; LANES]>(reg) }
    }

    macro_rules! binary {
        ($name:ident, $intrinsic:ident) => {
            #[inline(always)]
            fn $name(self, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES] {
                // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
                unsafe { lanes($intrinsic(reg(a), reg(b))) }
            }
        };
    }
    macro_rules! compare {
        ($name:ident, $predicate:ident) => {
            #[inline(always)]
            fn $name(self, a: [Real; LANES], b: [Real; LANES]) -> __m256d {
                // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
                unsafe { _mm256_cmp_pd::<$predicate>(reg(a), reg(b)) }
            }
        };
    }

    impl Isa for Avx2 {
        type Bits = __m256d;
        binary!(add, _mm256_add_pd);
        binary!(sub, _mm256_sub_pd);
        binary!(mul, _mm256_mul_pd);
        binary!(div, _mm256_div_pd);
        compare!(gt, _CMP_GT_OQ);
        compare!(ge, _CMP_GE_OQ);
        compare!(le, _CMP_LE_OQ);
        compare!(eq, _CMP_EQ_OQ);
        #[inline(always)]
        fn sqrt(self, a: [Real; LANES]) -> [Real; LANES] {
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe { lanes(_mm256_sqrt_pd(reg(a))) }
        }
        #[inline(always)]
        fn neg(self, a: [Real; LANES]) -> [Real; LANES] {
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe { lanes(_mm256_xor_pd(reg(a), _mm256_set1_pd(-0.0))) }
        }
        #[inline(always)]
        fn and(self, a: __m256d, b: __m256d) -> __m256d {
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe { _mm256_and_pd(a, b) }
        }
        #[inline(always)]
        fn all(self, mask: __m256d) -> bool {
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe { _mm256_movemask_pd(mask) == 0b1111 }
        }
        #[inline(always)]
        fn bits(self, mask: __m256d) -> u32 {
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe { _mm256_movemask_pd(mask) as u32 }
        }
        #[inline(always)]
        fn select(self, mask: __m256d, a: [Real; LANES], b: [Real; LANES]) -> [Real; LANES] {
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe { lanes(_mm256_blendv_pd(reg(b), reg(a), mask)) }
        }
        #[inline(always)]
        fn transpose(self, [a, b, c, d]: [&Vector; LANES]) -> [[Real; LANES]; 3] {
            // (x, y) of the four vectors, two 128-bit loads a register, then interleaved.
            #[inline(always)]
            fn xy_of(lo: &Vector, hi: &Vector) -> __m256d {
                // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
                unsafe {
                    let low = _mm256_castpd128_pd256(_mm_loadu_pd(lo.as_ptr()));
                    _mm256_insertf128_pd::<1>(low, _mm_loadu_pd(hi.as_ptr()))
                }
            }
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe {
                let (ac, bd) = (xy_of(a, c), xy_of(b, d));
                [lanes(_mm256_unpacklo_pd(ac, bd)), lanes(_mm256_unpackhi_pd(ac, bd)), [a.z, b.z, c.z, d.z]]
            }
        }
        #[inline(always)]
        fn load_run(self, vectors: &[Vector; LANES]) -> [[Real; LANES]; 3] {
            let at = vectors.as_ptr().cast::<Real>();
            // In bounds: the four vectors are twelve `Real`s in a row (`VECTOR_IS_THREE_REALS`).
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe { std::array::from_fn(|r| lanes(_mm256_loadu_pd(at.add(LANES * r)))) }
        }
        #[inline(always)]
        fn store_run(self, run: [[Real; LANES]; 3], vectors: &mut [Vector; LANES]) {
            let at = vectors.as_mut_ptr().cast::<Real>();
            for (r, four) in run.into_iter().enumerate() {
                // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
                unsafe { _mm256_storeu_pd(at.add(LANES * r), reg(four)) }
            }
        }
        #[inline(always)]
        fn spread(self, a: [Real; LANES]) -> [[Real; LANES]; 3] {
            // Lanes (0 0 0 1), (1 1 2 2), (2 3 3 3) of `a`, two bits an index.
            // SAFETY: in a method of an `Avx2`, so the processor has AVX2 (the note above `mod avx2`).
            unsafe {
                let a = reg(a);
                [
                    lanes(_mm256_permute4x64_pd::<0b01_00_00_00>(a)),
                    lanes(_mm256_permute4x64_pd::<0b10_10_01_01>(a)),
                    lanes(_mm256_permute4x64_pd::<0b11_11_11_10>(a)),
                ]
            }
        }
    }

    /// A vector is its three components in a row, no padding: four of them are twelve.
    const VECTOR_IS_THREE_REALS: () = assert!(std::mem::size_of::<Vector>() == 3 * std::mem::size_of::<Real>());
    const _: () = VECTOR_IS_THREE_REALS;
}

/// The widest [`Isa`] of this processor, for [`with_lanes!`](crate::with_lanes).
#[derive(Clone, Copy, Debug)]
pub enum Lanes {
    /// AVX2 registers.
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2),
    /// Lane by lane.
    Portable(Portable),
}

impl Lanes {
    /// AVX2 where the processor has it, else portable lanes.
    #[inline(always)]
    pub fn detect() -> Lanes {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = Avx2::detect() {
            return Lanes::Avx2(avx2);
        }
        Lanes::Portable(Portable)
    }
}

/// Evaluates `body` with `$isa` bound to the widest [`Isa`] of the processor (a copy of `body`
/// for each instruction set, monomorphised). Put it inside a [`widest`] region so that the
/// AVX2 operations inline.
///
/// ```
/// use grainbond_geom::lanes::F;
/// let sum = grainbond_geom::with_lanes!(|isa| (F::splat(isa, 1.5) + F::splat(isa, 2.0)).0);
/// assert_eq!(sum, [3.5; 4]);
/// ```
#[macro_export]
macro_rules! with_lanes {
    (|$isa:ident| $body:expr) => {
        match $crate::isa::Lanes::detect() {
            #[cfg(target_arch = "x86_64")]
            $crate::isa::Lanes::Avx2($isa) => $body,
            $crate::isa::Lanes::Portable($isa) => $body,
        }
    };
}
