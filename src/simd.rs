//! What the lane kernels share: a vector of `L` lanes ([`Lanes`]) and the
//! run-time choice of instruction set. The kernels and their forces live
//! beside their one use — counting and filling a sweep's rows
//! (`analysis/sweep/lanes.rs`), stepping the fireworks' particles
//! (`scene/fireworks/lanes.rs`) — and nothing outside the crate, nor any
//! caller of those two, sees a lane.
//!
//! The build targets baseline x86-64 (no `-C target-cpu=native`: a binary
//! must run on any x86-64), so a kernel is compiled for baseline and AVX2
//! instructions — and, with the cargo feature `avx512`, for AVX-512 too —
//! and the widest one the CPU has is picked once, at run time. AVX-512 is a
//! feature because every copy of a kernel is compiled for every method
//! family: a third copy costs build time on every machine and pays only on
//! CPUs that have it (docs/performance.md). Every kernel runs [`LANES`] = 8 lanes on every instruction set
//! (one AVX-512 register, two AVX2 or four SSE2 registers per lane vector),
//! not fewer on the narrower ones: with four lanes LLVM compiles the AVX2
//! and baseline kernels to scalar code, and sixteen spill.
//!
//! Results do not depend on the choice: lanes never mix, every operation is
//! an IEEE-754 add, multiply, divide or square root (correctly rounded on
//! every instruction set; Rust never fuses a multiply and an add on its own),
//! so each lane computes what a scalar would, bit for bit. Set
//! `STEPLAB_SIMD=off` to force the baseline kernels (the tests compare both).

use std::sync::OnceLock;

/// `L` independent scalars stepped together: one pass of a method's scalar
/// step code on a `Lanes` computes `L` steps, each lane bit for bit the
/// scalar step (elementwise arithmetic on a fixed-size array compiles to
/// vector instructions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lanes<const L: usize>(pub [f64; L]);

crate::model::array_vector!([const L: usize] Lanes<L>, Lanes, L);

/// The instruction sets the kernels are compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Isa {
    /// x86-64 baseline (SSE2), or any other architecture.
    Baseline,
    /// AVX2.
    Avx2,
    /// AVX-512 (F, VL, DQ); only with the cargo feature `avx512`.
    #[cfg(feature = "avx512")]
    Avx512,
}

/// The instruction set the kernels run with: the widest the CPU has, or
/// [`Isa::Baseline`] when the environment sets `STEPLAB_SIMD=off`. Decided once.
pub(crate) fn isa() -> Isa {
    static ISA: OnceLock<Isa> = OnceLock::new();
    *ISA.get_or_init(|| {
        if std::env::var("STEPLAB_SIMD").is_ok_and(|v| v == "off") {
            return Isa::Baseline;
        }
        detect()
    })
}

#[cfg(target_arch = "x86_64")]
fn detect() -> Isa {
    #[cfg(feature = "avx512")]
    if is_x86_feature_detected!("avx512f")
        && is_x86_feature_detected!("avx512vl")
        && is_x86_feature_detected!("avx512dq")
    {
        return Isa::Avx512;
    }
    if is_x86_feature_detected!("avx2") {
        Isa::Avx2
    } else {
        Isa::Baseline
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn detect() -> Isa {
    Isa::Baseline
}

/// The lane count every kernel runs with, on every instruction set (see the module's notes).
pub(crate) const LANES: usize = 8;

/// A computation written once for any lane count, run by [`dispatch`].
pub(crate) trait LaneKernel {
    /// What it returns.
    type Output;
    /// The computation on `L` lanes. Implementations mark it
    /// `#[inline(always)]`, so that it (and the method's step inside it) is
    /// compiled with the caller's instruction set.
    fn run<const L: usize>(self) -> Self::Output;
}

/// Runs `kernel` with the instruction set of [`isa`].
#[inline]
pub(crate) fn dispatch<K: LaneKernel>(kernel: K) -> K::Output {
    match isa() {
        #[cfg(all(target_arch = "x86_64", feature = "avx512"))]
        // SAFETY: `isa` returned these only after detecting the features.
        Isa::Avx512 => unsafe { run_avx512(kernel) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Isa::Avx2 => unsafe { run_avx2(kernel) },
        _ => kernel.run::<LANES>(),
    }
}

#[cfg(all(target_arch = "x86_64", feature = "avx512"))]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2")]
fn run_avx512<K: LaneKernel>(kernel: K) -> K::Output {
    kernel.run::<LANES>()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2<K: LaneKernel>(kernel: K) -> K::Output {
    kernel.run::<LANES>()
}

/// Put at the top of a loop whose body already works on `L` lanes: an empty
/// `asm!` (no memory, no flags, no effect) that the loop vectoriser cannot
/// widen, so it leaves the loop alone instead of vectorising *across*
/// iterations with gathers and scatters, and the lanes of one iteration are
/// vectorised together.
#[inline(always)]
pub(crate) fn keep_lanes_in_registers() {
    // SAFETY: an empty instruction sequence that touches no memory, stack or flags.
    unsafe { std::arch::asm!("", options(nomem, nostack, preserves_flags)) }
}
