//! Stability and monotonicity limits, by bracketing and bisection.
//!
//! Each limit is the largest value `s` such that a predicate holds for every
//! `0 < s′ ≤ s`. The predicate is scanned on a fine geometric ladder from
//! [`LADDER_START`] to `max`; the first failure is bracketed and bisected to
//! [`BISECTION_RELATIVE`].
//!
//! Round-off: a method with `ρ = 1` in exact arithmetic (trapezoidal,
//! symplectic Euler below its limit) computes `ρ = 1 ± few ε`, so "stable"
//! means `ρ ≤ 1 + tol` with a documented tolerance (default
//! [`DEFAULT_TOLERANCE`], flag `--tolerance`). The price is that a method which
//! is unstable for every Δt but only by `ρ − 1 = O(Ω²)` (forward Euler on the
//! oscillator) looks stable below `Ω ≈ √tol`. Such a boundary is an artefact of
//! the tolerance, and is recognised as one: it moves when the tolerance does.
//! The limit is searched again with a looser tolerance ([`artefact_tolerance`]:
//! `tol × ARTEFACT_TOLERANCE_FACTOR`, at most 10⁻⁶, at least `10·tol`); a real
//! boundary stays put (it moves by about the loose tolerance over its slope),
//! an artefact moves by a power of the ratio (√10 at least for `ρ − 1 = O(Ω²)`).
//! When it moves by more than [`ARTEFACT_SHIFT`] the limit is reported as 0:
//! unstable for every Δt > 0.
//!
//! That test needs a tolerance small beside the slopes of real boundaries:
//! a boundary where `ρ` crosses 1 at a slope `s` moves by about
//! `9·tol/s` when the tolerance grows tenfold, and a shallow crossing
//! (dopri5's Ω limit, the trapezoidal rule's δ_monotone) moves by more than
//! [`ARTEFACT_SHIFT`] once the tolerance is large. So the test runs at the
//! tolerance or at [`ARTEFACT_REFERENCE`],
//! whichever is smaller: a limit that is an artefact there is 0 at every
//! larger tolerance, and a real one is searched out at the tolerance asked
//! for. A larger tolerance thus never gives a smaller limit.

use serde::{Serialize, Serializer};

use super::linearise::amplification_matrix;
use super::spectrum::{Class, classify};
use crate::method::Integrator;

/// Default tolerance on `ρ ≤ 1 + tol` (and on realness and sign of eigenvalues).
///
/// The leapfrog is stable at its limit Ω = 2 only within round-off:
///
/// ```
/// use steplab::analysis::{Class, DEFAULT_TOLERANCE, amplification_matrix, classify};
/// use steplab::method::Method;
///
/// let lf: Method = "leapfrog".parse().unwrap();
/// let g = amplification_matrix(&lf, 2.0, 0.0).unwrap();
/// assert_ne!(classify(&g, 2.0, DEFAULT_TOLERANCE), Class::Unstable);
/// ```
pub const DEFAULT_TOLERANCE: f64 = 1e-12;
/// Default end of the scan (past it only decades to 1e8 are probed; a limit
/// with no failure there is unbounded).
///
/// ```
/// use steplab::analysis::{Limit, LimitOptions, limits};
/// use steplab::method::Method;
///
/// // The trapezoidal rule is A-stable: no limit up to 100, nor up to 10.
/// let tr: Method = "trapezoidal".parse().unwrap();
/// assert_eq!(LimitOptions::default().max, 100.0);
/// assert_eq!(limits(&tr, &LimitOptions::default()).omega_stable, Limit::Unbounded);
/// let near = LimitOptions { max: 10.0, ..LimitOptions::default() };
/// assert_eq!(limits(&tr, &near).omega_stable, Limit::Unbounded);
/// ```
pub const DEFAULT_MAX: f64 = 100.0;
/// Smallest value of the scan.
pub(crate) const LADDER_START: f64 = 1e-8;
/// Ratio between successive points of the scan.
pub(crate) const LADDER_RATIO: f64 = 1.02;
/// Relative width at which bisection stops.
pub(crate) const BISECTION_RELATIVE: f64 = 1e-12;
/// The tolerance is multiplied by this to tell real limits from artefacts.
pub(crate) const ARTEFACT_TOLERANCE_FACTOR: f64 = 1e3;
/// A limit that moves by more than this fraction with the tolerance is an artefact.
pub(crate) const ARTEFACT_SHIFT: f64 = 0.01;
/// The largest tolerance at which a limit is tested for being an artefact
/// of it; a larger tolerance keeps this one's verdict (see the module docs).
pub(crate) const ARTEFACT_REFERENCE: f64 = 1e-7;

/// A limit: a value (0 when the method fails for every Δt > 0) or unbounded.
///
/// Forward Euler is unstable for every Δt on the undamped oscillator, and
/// stable on the damper alone up to δ = 2:
///
/// ```
/// use steplab::analysis::{Limit, LimitOptions, limits};
/// use steplab::method::Method;
///
/// let fe: Method = "forward-euler".parse().unwrap();
/// let l = limits(&fe, &LimitOptions::default());
/// assert_eq!(l.omega_stable, Limit::Finite(0.0));
/// assert!((l.delta_stable.value().unwrap() - 2.0).abs() < 1e-9);
/// assert!(l.delta_stable.admits(1.5) && !l.delta_stable.admits(2.5));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// The predicate holds on `(0, value]` and fails just above.
    Finite(f64),
    /// No failure up to the search maximum.
    Unbounded,
}

impl Limit {
    /// The value, `None` when unbounded.
    pub fn value(&self) -> Option<f64> {
        match self {
            Limit::Finite(v) => Some(*v),
            Limit::Unbounded => None,
        }
    }

    /// True when `x` is inside the limit (`x ≤ value`).
    pub fn admits(&self, x: f64) -> bool {
        self.value().is_none_or(|v| x <= v)
    }
}

impl Serialize for Limit {
    /// A number, or `null` when unbounded.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.value().serialize(s)
    }
}

/// How limits are searched.
///
/// ```
/// use steplab::analysis::{LimitOptions, limits};
/// use steplab::method::Method;
///
/// // RK4's Ω limit is 2√2, at a looser tolerance too.
/// let rk4: Method = "rk4".parse().unwrap();
/// let loose = LimitOptions { tolerance: 1e-9, ..LimitOptions::default() };
/// let w = limits(&rk4, &loose).omega_stable.value().unwrap();
/// assert!((w - 8f64.sqrt()).abs() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitOptions {
    /// Scan up to this value. Past it the predicate is probed a decade at a
    /// time up to [`SCALED_MAX`](super::SCALED_MAX) (1e8), and a failure there
    /// is searched out; with none, the limit is [`Limit::Unbounded`]. Values
    /// above 1e8 scan to 1e8 (the command line refuses them).
    pub max: f64,
    /// Tolerance of `ρ ≤ 1 + tol`.
    pub tolerance: f64,
    /// First value of the scan (1e-8 by default).
    pub ladder_start: f64,
    /// Ratio between scanned values (1.02 by default); coarser is faster
    /// but may step over a narrow unstable band.
    pub ladder_ratio: f64,
}

impl Default for LimitOptions {
    fn default() -> Self {
        LimitOptions {
            max: DEFAULT_MAX,
            tolerance: DEFAULT_TOLERANCE,
            ladder_start: LADDER_START,
            ladder_ratio: LADDER_RATIO,
        }
    }
}

/// A method's three limits.
///
/// Symplectic Euler: Ω < 2 and δ < 1 (monotone up to 1 too):
///
/// ```
/// use steplab::analysis::{LimitOptions, limits};
/// use steplab::method::Method;
///
/// let se: Method = "symplectic-euler".parse().unwrap();
/// let l = limits(&se, &LimitOptions::default());
/// assert_eq!(l.method, "symplectic-euler");
/// assert!((l.omega_stable.value().unwrap() - 2.0).abs() < 1e-9);
/// assert!((l.delta_stable.value().unwrap() - 2.0).abs() < 1e-9);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Limits {
    /// Method spec name.
    pub method: String,
    /// Largest `Ω = Δt·√K` with `ρ(G(Ω′, 0)) ≤ 1` for all `0 < Ω′ ≤ Ω`.
    pub omega_stable: Limit,
    /// Largest `δ = Δt·D` with `ρ(G(0, δ′)) ≤ 1` for all `0 < δ′ ≤ δ`.
    pub delta_stable: Limit,
    /// Largest `δ` with every eigenvalue of `G(0, δ′)` but the rigid-body 1 real
    /// in `[0, 1]` for all `δ′ ≤ δ` (0 when a spurious root starts negative).
    pub delta_monotone: Limit,
}

/// Largest `s ≤ max` with `holds(s′, tol)` for all scanned `s′ ≤ s`, to
/// [`BISECTION_RELATIVE`].
fn boundary(holds: &impl Fn(f64, f64) -> bool, tol: f64, options: &LimitOptions) -> Limit {
    let max = options.max.min(super::SCALED_MAX);
    if !holds(options.ladder_start, tol) {
        return Limit::Finite(0.0);
    }
    let mut lo = options.ladder_start;
    while lo < max {
        let hi = (lo * options.ladder_ratio).min(max);
        if !holds(hi, tol) {
            let mut hi = hi;
            while hi - lo > BISECTION_RELATIVE * hi {
                let mid = 0.5 * (lo + hi);
                if holds(mid, tol) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Limit::Finite(lo);
        }
        lo = hi;
    }
    // No failure up to `max`. A failure beyond it is still probed for, a
    // decade at a time up to SCALED_MAX, and searched out where one is
    // found: a Newmark member with β just below 1/4 is stable up to a large
    // Ω and unstable beyond (ρ∞ > 1), and "unbounded" would be wrong.
    let mut probe = max;
    while probe < super::SCALED_MAX {
        probe = (probe * 10.0).min(super::SCALED_MAX);
        if !holds(probe, tol) {
            let beyond = LimitOptions {
                ladder_start: max,
                max: probe,
                ..*options
            };
            return boundary(holds, tol, &beyond);
        }
    }
    Limit::Unbounded
}

/// The looser tolerance a limit is searched with again to tell a real
/// boundary from an artefact of `tol` (see the module docs).
pub(crate) fn artefact_tolerance(tol: f64) -> f64 {
    (tol * ARTEFACT_TOLERANCE_FACTOR).min(1e-6).max(10.0 * tol)
}

/// The limit of `holds`, with tolerance artefacts reported as 0 (see the module docs).
pub fn limit_of(holds: impl Fn(f64, f64) -> bool, options: &LimitOptions) -> Limit {
    let reference = options.tolerance.min(ARTEFACT_REFERENCE);
    let verdict = unless_artefact(&holds, reference, options);
    if reference == options.tolerance || verdict == Limit::Finite(0.0) {
        return verdict;
    }
    boundary(&holds, options.tolerance, options)
}

/// The limit of `holds` at `tol`, or 0 where it moves with the tolerance.
fn unless_artefact(holds: &impl Fn(f64, f64) -> bool, tol: f64, options: &LimitOptions) -> Limit {
    let strict = boundary(holds, tol, options);
    let Limit::Finite(value) = strict else {
        return strict;
    };
    if value == 0.0 {
        return strict;
    }
    let loose = boundary(holds, artefact_tolerance(tol), options);
    let moved = match loose {
        Limit::Finite(l) => (l - value).abs() > ARTEFACT_SHIFT * value,
        Limit::Unbounded => true,
    };
    if moved { Limit::Finite(0.0) } else { strict }
}

/// `ρ(G(Ω, δ)) ≤ 1 + tol`; a failed step counts as unstable. At Ω = 0 one
/// copy of the rigid-body root 1 is left out and every other root decides
/// (see [`crate::analysis::deciding_eigenvalues`]).
#[inline]
pub fn is_stable<M: Integrator + ?Sized>(method: &M, omega: f64, delta: f64, tol: f64) -> bool {
    amplification_matrix(method, omega, delta)
        .is_ok_and(|g| classify(&g, omega, tol) != Class::Unstable)
}

/// Every deciding eigenvalue of `G(Ω, δ)` real (`|Im λ| ≤ tol`) and in
/// `[−tol, 1 + tol]`: spurious and history roots included, the rigid-body
/// root at Ω = 0 left out once.
#[inline]
pub fn is_monotone<M: Integrator + ?Sized>(method: &M, omega: f64, delta: f64, tol: f64) -> bool {
    amplification_matrix(method, omega, delta)
        .is_ok_and(|g| classify(&g, omega, tol) == Class::StableMonotone)
}

/// The oscillation limit: largest `Ω` stable on `a = −Kx` (δ = 0).
pub fn omega_stable<M: Integrator + ?Sized>(method: &M, options: &LimitOptions) -> Limit {
    limit_of(|omega, tol| is_stable(method, omega, 0.0, tol), options)
}

/// The damping stability limit: largest `δ` stable on `a = −Dv` (K = 0).
pub fn delta_stable<M: Integrator + ?Sized>(method: &M, options: &LimitOptions) -> Limit {
    limit_of(|delta, tol| is_stable(method, 0.0, delta, tol), options)
}

/// The monotone limit: largest `δ` with monotone decay on `a = −Dv` (K = 0).
pub fn delta_monotone<M: Integrator + ?Sized>(method: &M, options: &LimitOptions) -> Limit {
    limit_of(|delta, tol| is_monotone(method, 0.0, delta, tol), options)
}

/// All three limits of a method.
///
/// ```
/// use steplab::analysis::{limits, Limit, LimitOptions};
/// use steplab::method::Method;
///
/// let se: Method = "symplectic-euler".parse().unwrap();
/// let l = limits(&se, &LimitOptions::default());
/// assert!((l.omega_stable.value().unwrap() - 2.0).abs() < 1e-9);   // Δt < 2/√K
/// assert!((l.delta_monotone.value().unwrap() - 1.0).abs() < 1e-9); // Δt < 1/D
/// let fe: Method = "forward-euler".parse().unwrap();
/// assert_eq!(limits(&fe, &LimitOptions::default()).omega_stable, Limit::Finite(0.0));
/// ```
pub fn limits<M: Integrator + ?Sized>(method: &M, options: &LimitOptions) -> Limits {
    Limits {
        method: method.info().name,
        omega_stable: omega_stable(method, options),
        delta_stable: delta_stable(method, options),
        delta_monotone: delta_monotone(method, options),
    }
}

/// A linear spring–damper in physical units: `M·x'' = −K·x − D·v`, so that
/// a step `Δt` sits at `Ω = Δt·√(K/M)`, `δ = Δt·D/M` of the (Ω, δ) plane.
///
/// ```
/// use steplab::analysis::SpringDamper;
///
/// let o = SpringDamper { k: 400.0, d: 6.0, mass: 4.0 };
/// assert_eq!(o.rates(), (10.0, 1.5));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringDamper {
    /// Stiffness `K ≥ 0`.
    pub k: f64,
    /// Damping `D ≥ 0`.
    pub d: f64,
    /// Mass `M > 0`.
    pub mass: f64,
}

impl SpringDamper {
    /// `√(K/M)` and `D/M`: Ω and δ per unit of Δt.
    pub fn rates(&self) -> (f64, f64) {
        ((self.k / self.mass).sqrt(), self.d / self.mass)
    }
}

/// The limits of a method as time steps for one oscillator.
///
/// The leapfrog on K = 100, M = 1 (no damping): Δt < 2/√K = 0.2, and no
/// limit from a damper that is absent:
///
/// ```
/// use steplab::analysis::{Limit, LimitOptions, SpringDamper, limits, step_limits};
/// use steplab::method::Method;
///
/// let lf: Method = "leapfrog".parse().unwrap();
/// let o = SpringDamper { k: 100.0, d: 0.0, mass: 1.0 };
/// let options = LimitOptions::default();
/// let l = step_limits(&lf, &limits(&lf, &options), &o, &options);
/// assert!((l.dt_omega_stable.value().unwrap() - 0.2).abs() < 1e-10);
/// assert_eq!(l.dt_delta_stable, Limit::Unbounded);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepLimits {
    /// `omega_stable / √(K/M)`: the largest Δt stable on the spring alone.
    pub dt_omega_stable: Limit,
    /// `delta_stable / (D/M)`: the largest Δt stable on the damper alone.
    pub dt_delta_stable: Limit,
    /// `delta_monotone / (D/M)`: the largest Δt that decays monotonically on the damper alone.
    pub dt_delta_monotone: Limit,
    /// The largest Δt with the method stable at every smaller step on the
    /// oscillator itself: along the ray `(Ω, δ) = Δt·(√(K/M), D/M)`.
    pub dt_stable: Limit,
}

/// A limit in Ω or δ as a time step, at `rate` units per second (unbounded
/// for a rate of 0: the term is absent).
fn per_rate(limit: Limit, rate: f64) -> Limit {
    match limit {
        Limit::Finite(v) if rate > 0.0 => Limit::Finite(v / rate),
        _ => Limit::Unbounded,
    }
}

/// The limits of `limits` as time steps for `oscillator`, and the limit
/// along its own ray, searched as the others are: on `s = Δt·r` with
/// `r = max(√(K/M), D/M)` (the larger of Ω and δ), so that `options.max`
/// bounds the same plane.
///
/// ```
/// use steplab::analysis::{LimitOptions, SpringDamper, limits, step_limits};
/// use steplab::method::Method;
///
/// // Symplectic Euler on K = 1e4, D = 10, M = 1: Ω² + 2δ < 4 along the ray
/// // gives Δt = (−10 + √(100 + 4·10⁴))/10⁴.
/// let se: Method = "symplectic-euler".parse().unwrap();
/// let o = SpringDamper { k: 1e4, d: 10.0, mass: 1.0 };
/// let l = step_limits(&se, &limits(&se, &LimitOptions::default()), &o, &LimitOptions::default());
/// let exact = (-10.0 + (100.0f64 + 4e4).sqrt()) / 1e4;
/// assert!((l.dt_stable.value().unwrap() / exact - 1.0).abs() < 1e-9);
/// assert!((l.dt_omega_stable.value().unwrap() - 0.02).abs() < 1e-12);
/// ```
pub fn step_limits<M: Integrator + ?Sized>(
    method: &M,
    limits: &Limits,
    oscillator: &SpringDamper,
    options: &LimitOptions,
) -> StepLimits {
    let (w, d) = oscillator.rates();
    let r = w.max(d);
    let dt_stable = if r > 0.0 {
        per_rate(ray_limit(method, w / r, d / r, options), r)
    } else {
        Limit::Unbounded
    };
    StepLimits {
        dt_omega_stable: per_rate(limits.omega_stable, w),
        dt_delta_stable: per_rate(limits.delta_stable, d),
        dt_delta_monotone: per_rate(limits.delta_monotone, d),
        dt_stable,
    }
}

/// The largest `s` with the method stable at every `(s′·Ω, s′·δ)`, `0 < s′ ≤ s`:
/// how far a step at `(Ω, δ)` may grow on its oscillator (`Δt_max = s·Δt`).
/// Searched as every limit is ([`limit_of`]), up to where the larger of
/// `s·Ω`, `s·δ` reaches `options.max`; unbounded at `(0, 0)`.
///
/// ```text
/// use steplab::analysis::{Limit, LimitOptions, ray_limit};
/// use steplab::method::Method;
///
/// // rk4 at Ω = 1 on the undamped oscillator may grow to Ω = 2√2.
/// let rk4: Method = "rk4".parse().unwrap();
/// let s = ray_limit(&rk4, 1.0, 0.0, &LimitOptions::default());
/// assert!((s.value().unwrap() - 2.0 * 2f64.sqrt()).abs() < 1e-9);
/// ```
pub(crate) fn ray_limit<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
    options: &LimitOptions,
) -> Limit {
    let r = omega.max(delta);
    if r <= 0.0 {
        return Limit::Unbounded;
    }
    let scaled = LimitOptions {
        max: options.max.min(super::SCALED_MAX) / r,
        ..*options
    };
    limit_of(
        |s, tol| is_stable(method, s * omega, s * delta, tol),
        &scaled,
    )
}
