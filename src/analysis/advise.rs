//! "What integration scheme should you use?" for a concrete `K`, `D`, Δt.

use serde::Serialize;

use rayon::prelude::*;

use super::exact::{exact_oscillates, one_step_map, step_error};
use super::limits::{Limit, LimitOptions, ray_limit};
use super::spectrum::{Class, Spectrum, serialize_outcome, spectrum};
use crate::method::{Integrator, Method, Solve, State};
use crate::model::{LinearForce, StepError, shared_force};

/// One method judged at one point.
///
/// ```
/// use steplab::analysis::{DEFAULT_TOLERANCE, advise};
/// use steplab::method::Method;
///
/// let methods: Vec<Method> = vec!["forward-euler".parse().unwrap()];
/// let v = &advise(&methods, 0.5, 0.0, DEFAULT_TOLERANCE).verdicts[0];
/// assert!(!v.stable && !v.monotone);
/// assert_eq!((v.force_evaluations, v.linear_solves), (1, 0));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    /// Method spec name.
    pub method: String,
    /// What the numerical motion does there; the step's error where it
    /// fails there (a singular stage system, overflow): no class.
    #[serde(flatten, serialize_with = "serialize_outcome")]
    pub class: Result<Class, StepError>,
    /// `ρ ≤ 1 + tol`.
    pub stable: bool,
    /// Every eigenvalue real in `[0, 1]`.
    pub monotone: bool,
    /// Stable, and moving as the exact motion does: where that oscillates,
    /// the principal pair oscillates (a negative spurious root alone does
    /// not count); where it decays without oscillating, every root is real
    /// and non-negative.
    pub qualitatively_right: bool,
    /// Relative period error (see [`super::Spectrum::period_error`]).
    pub period_error: Option<f64>,
    /// Algorithmic damping ratio `−ln ρ/θ`.
    pub damping_ratio: Option<f64>,
    /// One-step error against the exact propagator (see [`super::step_error`]).
    pub step_error: f64,
    /// Force evaluations per step (measured on the step code, steady state).
    pub force_evaluations: u64,
    /// Linear solves per step (measured).
    pub linear_solves: u64,
    /// Explicit or implicit.
    pub solve: Solve,
    /// How far the step may grow and stay stable on this oscillator: the
    /// method is stable at every `(s·Ω, s·δ)` with `s` up to this
    /// (the limit along the ray δ/Ω = D/√K); `Δt_max = step_limit·Δt`.
    pub step_limit: Limit,
}

/// The verdicts for every method at `(Ω, δ)`, recommended first.
///
/// ```
/// use steplab::analysis::{DEFAULT_TOLERANCE, advise};
/// use steplab::method::Method;
///
/// let methods: Vec<Method> = ["forward-euler", "leapfrog"].map(|m| m.parse().unwrap()).to_vec();
/// let a = advise(&methods, 0.5, 0.0, DEFAULT_TOLERANCE);
/// assert!(a.exact_oscillates);
/// assert_eq!(a.verdicts[0].method, "leapfrog"); // stable first
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Advice {
    /// `Ω = Δt·√K`.
    pub omega: f64,
    /// `δ = Δt·D`.
    pub delta: f64,
    /// Whether the exact motion oscillates (`δ < 2Ω`).
    pub exact_oscillates: bool,
    /// Sorted: stable before unstable, qualitatively right before wrong, then by step error, then cost.
    pub verdicts: Vec<Verdict>,
}

/// Force evaluations and linear solves of one steady-state step (after one
/// warm-up step); where the step fails at `(Ω, δ)`, those of a step at
/// `(0, 0)` (on a linear force a step's cost is its structure's).
///
/// ```
/// use steplab::analysis::cost_per_step;
/// use steplab::method::Method;
///
/// let rk4: Method = "rk4".parse().unwrap();
/// assert_eq!(cost_per_step(&rk4, 0.5, 0.1), (4, 0));
/// ```
pub fn cost_per_step<M: Integrator + ?Sized>(method: &M, omega: f64, delta: f64) -> (u64, u64) {
    measured_cost(method, omega, delta)
        .or_else(|| measured_cost(method, 0.0, 0.0))
        .unwrap_or((0, 0))
}

/// [`cost_per_step`] at `(Ω, δ)`; `None` where a step fails.
fn measured_cost<M: Integrator + ?Sized>(method: &M, omega: f64, delta: f64) -> Option<(u64, u64)> {
    let force = LinearForce::spring(omega * omega, delta);
    let mut state: State<f64> = method.start(&force, 1.0, 0.0, 0.0, 1.0);
    method.step(&force, &mut state, 1.0).ok()?;
    let counted = shared_force(&force);
    method.step(&counted, &mut state, 1.0).ok()?;
    Some((counted.evaluations(), counted.solves()))
}

/// The principal pair oscillates: it is not two real non-negative roots.
/// A spurious root (a carried acceleration's, a previous step's) that is
/// negative makes the class oscillating but is no oscillation of the motion
/// itself: the principal pair is what follows the exact motion.
fn principal_oscillates(s: &Spectrum) -> bool {
    !s.eigenvalues[..2]
        .iter()
        .all(|l| l.im == 0.0 && l.re >= 0.0)
}

/// Judges `methods` at `(Ω, δ)` with tolerance `tol`.
///
/// At Ω = 3 (past every explicit limit here) the A-stable trapezoidal rule
/// is recommended over RK4:
///
/// ```
/// use steplab::analysis::{DEFAULT_TOLERANCE, advise};
/// use steplab::method::Method;
///
/// let methods: Vec<Method> = ["rk4", "trapezoidal"].map(|m| m.parse().unwrap()).to_vec();
/// let a = advise(&methods, 3.0, 0.0, DEFAULT_TOLERANCE);
/// assert_eq!(a.verdicts[0].method, "trapezoidal");
/// assert!(a.verdicts[0].stable && !a.verdicts[1].stable);
/// ```
pub fn advise(methods: &[Method], omega: f64, delta: f64, tol: f64) -> Advice {
    let oscillates = exact_oscillates(omega, delta);
    let options = LimitOptions {
        tolerance: tol,
        ..LimitOptions::default()
    };
    let mut verdicts: Vec<Verdict> = methods
        .par_iter()
        .map(|m| {
            let (force_evaluations, linear_solves) = cost_per_step(m, omega, delta);
            let spectrum = spectrum(m, omega, delta);
            let base = Verdict {
                method: m.name(),
                class: spectrum.as_ref().map(|s| s.class(tol)).map_err(|e| *e),
                stable: false,
                monotone: false,
                qualitatively_right: false,
                period_error: None,
                damping_ratio: None,
                step_error: f64::INFINITY,
                force_evaluations,
                linear_solves,
                solve: m.info().solve,
                step_limit: ray_limit(m, omega, delta, &options),
            };
            let (Ok(s), Ok(class)) = (spectrum, base.class) else {
                return base;
            };
            Verdict {
                stable: class != Class::Unstable,
                monotone: class == Class::StableMonotone,
                qualitatively_right: class != Class::Unstable
                    && if oscillates {
                        class == Class::StableOscillating && principal_oscillates(&s)
                    } else {
                        class == Class::StableMonotone
                    },
                period_error: s.period_error,
                damping_ratio: s.damping_ratio,
                step_error: one_step_map(m, omega, delta)
                    .map_or(f64::INFINITY, |p| step_error(&p, omega, delta)),
                ..base
            }
        })
        .collect();
    verdicts.sort_by(|a, b| {
        (!a.stable, !a.qualitatively_right)
            .cmp(&(!b.stable, !b.qualitatively_right))
            .then(a.step_error.total_cmp(&b.step_error))
            .then(
                (a.force_evaluations + a.linear_solves)
                    .cmp(&(b.force_evaluations + b.linear_solves)),
            )
    });
    Advice {
        omega,
        delta,
        exact_oscillates: oscillates,
        verdicts,
    }
}
