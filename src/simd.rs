//! Run-time choice of the instruction set for the lane kernels (sweeps, fireworks).
//!
//! The build targets baseline x86-64 (no `-C target-cpu=native`: a binary must
//! run on any x86-64), so the kernels are compiled three times — baseline,
//! AVX2 and AVX-512 — and the widest one the CPU has is picked once, at run
//! time. The kernels are generic over their lane count `L` and all run with
//! [`LANES`] = 8: one AVX-512 register, two AVX2 or four SSE2 registers per
//! lane vector. Fewer lanes on the narrower sets looked natural and was
//! measured to be wrong: with 4 lanes LLVM compiled the AVX2 and baseline
//! kernels to scalar code (`vmulsd`, 71 % of rk4's samples), and 8 lanes
//! made them 1.5–3.5× faster (rk4 on AVX2 64 → 218 M points/s, baseline
//! 0.29 → 0.13 s for 4000²); 16 lanes on AVX2 spill (rk4 1.6× slower).
//!
//! Results do not depend on the choice: lanes never mix, every operation is
//! an IEEE-754 add, multiply, divide or square root (correctly rounded on
//! every instruction set; Rust never fuses a multiply and an add on its own),
//! so each lane computes what a scalar would, bit for bit. Set
//! `STEPLAB_SIMD=off` to force the baseline kernels (the tests compare both).

use std::sync::OnceLock;

/// The instruction sets the kernels are compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// x86-64 baseline (SSE2), or any other architecture.
    Baseline,
    /// AVX2.
    Avx2,
    /// AVX-512 (F, VL, DQ).
    Avx512,
}

impl Isa {
    /// The name printed by benchmarks.
    pub fn name(&self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }
}

/// The instruction set the kernels run with: the widest the CPU has, or
/// [`Isa::Baseline`] when the environment sets `STEPLAB_SIMD=off`. Decided once.
pub fn isa() -> Isa {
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
    if is_x86_feature_detected!("avx512f")
        && is_x86_feature_detected!("avx512vl")
        && is_x86_feature_detected!("avx512dq")
    {
        Isa::Avx512
    } else if is_x86_feature_detected!("avx2") {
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
pub const LANES: usize = 8;

/// A computation written once for any lane count, run by [`dispatch`].
pub trait LaneKernel {
    /// What it returns.
    type Output;
    /// The computation on `L` lanes. Implementations mark it
    /// `#[inline(always)]`, so that it (and the method's step inside it) is
    /// compiled with the caller's instruction set.
    fn run<const L: usize>(self) -> Self::Output;
}

/// Runs `kernel` with the instruction set of [`isa`].
#[inline]
pub fn dispatch<K: LaneKernel>(kernel: K) -> K::Output {
    match isa() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `isa` returned these only after detecting the features.
        Isa::Avx512 => unsafe { run_avx512(kernel) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Isa::Avx2 => unsafe { run_avx2(kernel) },
        _ => kernel.run::<LANES>(),
    }
}

#[cfg(target_arch = "x86_64")]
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
/// iterations with gathers and scatters — measured 2× slower for
/// symplectic Euler's particle update — and the lanes of one iteration are
/// vectorised together.
#[inline(always)]
pub fn keep_lanes_in_registers() {
    // SAFETY: an empty instruction sequence that touches no memory, stack or flags.
    unsafe { std::arch::asm!("", options(nomem, nostack, preserves_flags)) }
}
