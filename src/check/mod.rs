//! `steplab check`: expectations about a method's limits and properties,
//! asserted against the analysis of its own step — for a built-in method,
//! a method file, or your own [`Integrator`] in `cargo test`.
//!
//! ```
//! use steplab::check::{CheckOptions, Expect, check};
//! use steplab::method::Method;
//! use steplab::Limit;
//!
//! let se: Method = "symplectic-euler".parse().unwrap();
//! let mut expects = vec![
//!     Expect::OmegaStable(Limit::Finite(2.0)),
//!     Expect::DeltaMonotone(Limit::Finite(1.0)),
//! ];
//! // And what the method says of itself: order 1, symplectic.
//! expects.extend(Expect::declared(&se));
//! let outcomes = check(&se, &expects, &CheckOptions::default());
//! assert!(outcomes.iter().all(|o| o.pass), "{outcomes:?}");
//! ```
//!
//! A spec file names the methods and expectations in TOML ([`parse_spec`]):
//!
//! ```toml
//! tolerance = 1e-9            # relative, for limits; optional
//! [[expect]]
//! method = "symplectic-euler"
//! omega_stable = 2.0
//! delta_monotone = 1.0
//! area_preserving = true      # det G(Ω, 0) = 1 for every Ω
//! declared = true             # its declared order and symplecticity hold
//! [[expect]]
//! method = "generalized-alpha:rho=0.8"   # or "rk:my-tableau.toml" (relative to the spec)
//! rho_infinity = 0.8                      # lim ρ(G(Ω, 0)) as Ω → ∞
//! spectral_radius = { omega = 1.0, delta = 0.0, value = 0.98931 }
//! order = 2                               # observed on the oscillator, ±0.1
//! unconditionally_stable = true           # stable at every Ω and every δ (1e-4 to 1e8)
//! [[expect]]
//! method = "rk4"                          # on a = −ω²x with H = Ω:
//! dispersion_order = 4                    # H − θ = H⁵/120 + …
//! dispersion_constant = 0.008333333333333333
//! dissipation_order = 5                   # 1 − ρ = H⁶/144 + … ("none" where ρ = 1)
//! periodicity_interval = 0                # |λ| = 1 nowhere: it damps
//! ```

mod declared;
mod spec;

pub use declared::{
    NONLINEAR_ORDER_TOLERANCE, SYMPLECTIC_DEFECT, nonlinear_order, symplectic_defect,
};
pub use spec::{Spec, SpecFileError, parse_spec};

use crate::math;
use serde::Serialize;

use crate::analysis::{
    Class, DEFAULT_MAX, DEFAULT_TOLERANCE, Dispersion, Limit, LimitOptions, amplification_matrix,
    classify, deciding_spectral_radius, dispersion, limits, one_step_map, rho_infinity,
    spectral_radius_at,
};
use crate::method::Integrator;
use crate::scene::{BuiltinScene, Oscillator};

/// Default relative tolerance between an expected and a measured limit.
pub const DEFAULT_CHECK_TOLERANCE: f64 = 1e-9;
/// Ω samples (geometric over `[1e-3, max]`) at which `area_preserving` is tested.
pub const AREA_SAMPLES: usize = 200;
/// Samples (geometric over `[1e-4, 1e8]`) of Ω and of δ at which
/// `unconditionally_stable` is tested.
pub const UNCONDITIONAL_SAMPLES: usize = 240;
/// How far an order observed on the oscillator may be from the expected one.
pub const ORDER_TOLERANCE: f64 = 0.1;
/// Relative tolerance on dispersion and dissipation constants: they are
/// extrapolated from samples that carry round-off (see [`dispersion`]). It
/// holds to order 6; an eighth-order method's constants are read less
/// well (dop853's to 1e-4 and 3e-2), so a check of them fails at this tolerance.
pub const CONSTANT_TOLERANCE: f64 = 1e-6;

/// One expectation about a method, carrying its expected value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "quantity", content = "expected", rename_all = "snake_case")]
pub enum Expect {
    /// The oscillation limit: the largest stable `Ω` on `a = −Kx`.
    OmegaStable(Limit),
    /// The damping limit: the largest stable `δ` on `a = −Dv`.
    DeltaStable(Limit),
    /// The monotone limit on `a = −Dv`.
    DeltaMonotone(Limit),
    /// `det G(Ω, 0) = 1` for [`AREA_SAMPLES`] values of Ω up to the search maximum.
    AreaPreserving(bool),
    /// Stable at every one of [`UNCONDITIONAL_SAMPLES`] Ω (δ = 0) and δ (K = 0) in `[1e-4, 1e8]`.
    UnconditionallyStable(bool),
    /// `lim ρ(G(Ω, 0))` as Ω → ∞ ([`rho_infinity`]).
    RhoInfinity(f64),
    /// `ρ(G(Ω, δ))` at one point.
    SpectralRadius {
        /// Ω.
        omega: f64,
        /// δ.
        delta: f64,
        /// ρ.
        value: f64,
    },
    /// The order observed on the oscillator from `(x, v) = (1, 1)`, ±[`ORDER_TOLERANCE`].
    Order(f64),
    /// The order on a nonlinear problem is at least this, less
    /// [`NONLINEAR_ORDER_TOLERANCE`]: a claim above the order a method has
    /// fails; a higher order does not refute a lower claim. The order is the
    /// one its Butcher tableau satisfies by the order conditions where it has
    /// one ([`Integrator::conditions_order`]), else the one observed on an
    /// orbit ([`nonlinear_order`]).
    NonlinearOrder(f64),
    /// Whether the step's Jacobian on a nonlinear force preserves area
    /// (`|det J − 1| ≤` [`SYMPLECTIC_DEFECT`]): symplectic, for one degree of freedom.
    Symplectic(bool),
    /// The dispersion (phase-lag) order `q`: `H − θ = c·H^{q+1} + …` ([`dispersion`]).
    DispersionOrder(u32),
    /// Its leading constant `c`, to [`CONSTANT_TOLERANCE`] relative.
    DispersionConstant(f64),
    /// The dissipation order `r`: `1 − ρ = c·H^{r+1} + …`; `None` for a
    /// method whose principal pair stays on the unit circle.
    DissipationOrder(Option<u32>),
    /// Its leading constant `c`, to [`CONSTANT_TOLERANCE`] relative.
    DissipationConstant(f64),
    /// The end of the periodicity interval ([`Dispersion::periodicity_interval`]).
    PeriodicityInterval(Limit),
}

impl Expect {
    /// The spec key.
    pub fn key(&self) -> &'static str {
        match self {
            Expect::OmegaStable(_) => "omega_stable",
            Expect::DeltaStable(_) => "delta_stable",
            Expect::DeltaMonotone(_) => "delta_monotone",
            Expect::AreaPreserving(_) => "area_preserving",
            Expect::UnconditionallyStable(_) => "unconditionally_stable",
            Expect::RhoInfinity(_) => "rho_infinity",
            Expect::SpectralRadius { .. } => "spectral_radius",
            Expect::Order(_) => "order",
            Expect::NonlinearOrder(_) => "nonlinear_order",
            Expect::Symplectic(_) => "symplectic",
            Expect::DispersionOrder(_) => "dispersion_order",
            Expect::DispersionConstant(_) => "dispersion_constant",
            Expect::DissipationOrder(_) => "dissipation_order",
            Expect::DissipationConstant(_) => "dissipation_constant",
            Expect::PeriodicityInterval(_) => "periodicity_interval",
        }
    }

    /// What a method declares of itself ([`crate::method::MethodInfo`]),
    /// as expectations: its order on a nonlinear problem (where it declares
    /// one) and its symplecticity (for a state of two components).
    pub fn declared<M: Integrator + ?Sized>(method: &M) -> Vec<Expect> {
        let info = method.info();
        let mut out: Vec<Expect> = info
            .order
            .map(|p| Expect::NonlinearOrder(f64::from(p)))
            .into_iter()
            .collect();
        if method.layout().len() == 2 {
            out.push(Expect::Symplectic(info.symplectic));
        }
        out
    }
}

/// What was measured.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Measured {
    /// A limit.
    Limit(Limit),
    /// A property, with the largest defect seen.
    Holds {
        /// Whether it holds within its tolerance.
        holds: bool,
        /// The largest defect (`|det G − 1|`, `ρ − 1`, `|det J − 1|`).
        defect: f64,
    },
    /// A number; `None` where it could not be measured (no order to fit).
    Value(Option<f64>),
}

/// One checked expectation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Outcome {
    /// The method's spec name.
    pub method: String,
    /// What was expected.
    #[serde(flatten)]
    pub expect: Expect,
    /// What was measured.
    pub measured: Measured,
    /// Whether they agree.
    pub pass: bool,
}

/// How expectations are judged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckOptions {
    /// Relative tolerance between expected and measured limits and values.
    pub tolerance: f64,
    /// How limits are searched (its tolerance is the round-off tolerance on ρ).
    pub limits: LimitOptions,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            tolerance: DEFAULT_CHECK_TOLERANCE,
            limits: LimitOptions {
                max: DEFAULT_MAX,
                tolerance: DEFAULT_TOLERANCE,
                ..LimitOptions::default()
            },
        }
    }
}

/// Relative agreement `|m − e| ≤ tol·|e|` (so an expected 0 must be exactly 0).
fn limits_agree(expected: Limit, measured: Limit, tol: f64) -> bool {
    match (expected, measured) {
        (Limit::Unbounded, Limit::Unbounded) => true,
        (Limit::Finite(e), Limit::Finite(m)) => (m - e).abs() <= tol * e.abs(),
        _ => false,
    }
}

/// Checks `expects` against `method`, your own [`Integrator`] as well as a
/// built-in one; the limits are searched once. One [`Outcome`] per
/// expectation, in order.
///
/// ```
/// use steplab::Limit;
/// use steplab::check::{CheckOptions, Expect, Measured, check};
/// use steplab::method::Leapfrog;
///
/// // Leapfrog (a concrete Integrator, as yours is): stable for Ω < 2, order 2.
/// let expects = [
///     Expect::OmegaStable(Limit::Finite(2.0)),
///     Expect::OmegaStable(Limit::Finite(2.5)),
///     Expect::NonlinearOrder(2.0),
/// ];
/// let o = check(&Leapfrog, &expects, &CheckOptions::default());
/// assert_eq!(o.iter().map(|o| o.pass).collect::<Vec<_>>(), [true, false, true]);
/// let Measured::Limit(measured) = o[1].measured else { panic!("{o:?}") };
/// assert!((measured.value().unwrap() - 2.0).abs() < 1e-9);
/// ```
pub fn check<M: Integrator>(
    method: &M,
    expects: &[Expect],
    options: &CheckOptions,
) -> Vec<Outcome> {
    let name = method.info().name;
    let needs_limits = expects.iter().any(|e| {
        matches!(
            e,
            Expect::OmegaStable(_) | Expect::DeltaStable(_) | Expect::DeltaMonotone(_)
        )
    });
    let limits = needs_limits.then(|| limits(method, &options.limits));
    let needs_dispersion = expects.iter().any(|e| {
        matches!(
            e,
            Expect::DispersionOrder(_)
                | Expect::DispersionConstant(_)
                | Expect::DissipationOrder(_)
                | Expect::DissipationConstant(_)
                | Expect::PeriodicityInterval(_)
        )
    });
    let dispersion: Option<Dispersion> =
        needs_dispersion.then(|| dispersion(method).ok()).flatten();
    let tol = options.tolerance;
    expects
        .iter()
        .map(|expect| {
            let limit = |pick: fn(&crate::analysis::Limits) -> Limit, expected: Limit| {
                let measured = pick(limits.as_ref().expect("searched above"));
                (
                    Measured::Limit(measured),
                    limits_agree(expected, measured, tol),
                )
            };
            let value = |measured: f64, expected: f64| {
                let pass = (measured - expected).abs() <= tol * expected.abs().max(1.0);
                (Measured::Value(Some(measured)), pass)
            };
            let holds = |(holds, defect): (bool, f64), expected: bool| {
                (Measured::Holds { holds, defect }, holds == expected)
            };
            let order = |measured: Option<f64>, expected: f64, within: f64| {
                let pass = measured.is_some_and(|m| (m - expected).abs() <= within);
                (Measured::Value(measured), pass)
            };
            let whole = |measured: Option<u32>, expected: Option<u32>| {
                (
                    Measured::Value(measured.map(f64::from)),
                    dispersion.is_some() && measured == expected,
                )
            };
            let constant = |measured: Option<f64>, expected: f64| {
                let pass = measured
                    .is_some_and(|m| (m - expected).abs() <= CONSTANT_TOLERANCE * expected.abs());
                (Measured::Value(measured), pass)
            };
            let (measured, pass) = match *expect {
                Expect::OmegaStable(e) => limit(|l| l.omega_stable, e),
                Expect::DeltaStable(e) => limit(|l| l.delta_stable, e),
                Expect::DeltaMonotone(e) => limit(|l| l.delta_monotone, e),
                Expect::AreaPreserving(e) => {
                    let defect = area_defect(method, options.limits.max);
                    holds((defect <= tol, defect), e)
                }
                Expect::UnconditionallyStable(e) => {
                    holds(unconditionally_stable(method, options.limits.tolerance), e)
                }
                Expect::RhoInfinity(e) => value(rho_infinity(method), e),
                Expect::SpectralRadius {
                    omega,
                    delta,
                    value: e,
                } => value(spectral_radius_at(method, omega, delta), e),
                Expect::Order(e) => order(
                    BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0))
                        .convergence(method)
                        .order,
                    e,
                    ORDER_TOLERANCE,
                ),
                Expect::NonlinearOrder(e) => {
                    // At least the declared order: a method of order p has
                    // an error O(Δtᵖ), and a tiny leading constant (SRKN6b)
                    // shows the next order down to round-off.
                    let measured = method
                        .conditions_order()
                        .map(f64::from)
                        .or_else(|| nonlinear_order(method));
                    let pass = measured.is_some_and(|m| m >= e - NONLINEAR_ORDER_TOLERANCE);
                    (Measured::Value(measured), pass)
                }
                Expect::Symplectic(e) => {
                    let defect = symplectic_defect(method);
                    holds((defect <= SYMPLECTIC_DEFECT, defect), e)
                }
                Expect::DispersionOrder(e) => whole(
                    dispersion.as_ref().and_then(|d| d.dispersion_order),
                    Some(e),
                ),
                Expect::DissipationOrder(e) => {
                    // "none" means the pair stays on the unit circle, not
                    // that the damping is too small to read.
                    let unreadable = dispersion.as_ref().is_some_and(|d| d.dissipates_unknown());
                    let (measured, pass) =
                        whole(dispersion.as_ref().and_then(|d| d.dissipation_order), e);
                    (measured, pass && !unreadable)
                }
                Expect::DispersionConstant(e) => {
                    constant(dispersion.as_ref().and_then(|d| d.dispersion_constant), e)
                }
                Expect::DissipationConstant(e) => {
                    constant(dispersion.as_ref().and_then(|d| d.dissipation_constant), e)
                }
                Expect::PeriodicityInterval(e) => match &dispersion {
                    Some(d) => (
                        Measured::Limit(d.periodicity_interval),
                        limits_agree(e, d.periodicity_interval, tol),
                    ),
                    None => (Measured::Value(None), false),
                },
            };
            Outcome {
                method: name.clone(),
                expect: *expect,
                measured,
                pass,
            }
        })
        .collect()
}

/// Checks every expectation of a spec, method by method.
pub fn run(spec: &Spec) -> Vec<Outcome> {
    spec.expectations
        .iter()
        .flat_map(|(method, expects)| check(method, expects, &spec.options))
        .collect()
}

/// The largest `|det G(Ω, 0) − 1|` over [`AREA_SAMPLES`] Ω in `[1e-3, max]`
/// (for a larger state, of its map on the observed `(x, v)`, `one_step_map`),
/// relative to the round-off scale `max(1, |g₀₀g₁₁| + |g₀₁g₁₀|)` of the determinant.
pub fn area_defect<M: Integrator + ?Sized>(method: &M, max: f64) -> f64 {
    let (lo, hi) = (1e-3_f64, max.max(1e-3));
    (0..AREA_SAMPLES)
        .map(|i| {
            let omega = lo * math::powf(hi / lo, i as f64 / (AREA_SAMPLES - 1) as f64);
            match one_step_map(method, omega, 0.0) {
                Ok(g) => {
                    let scale = (g[0][0] * g[1][1]).abs() + (g[0][1] * g[1][0]).abs();
                    ((g[0][0] * g[1][1] - g[0][1] * g[1][0]) - 1.0).abs() / scale.max(1.0)
                }
                Err(_) => f64::INFINITY,
            }
        })
        .fold(0.0, f64::max)
}

/// Whether every one of [`UNCONDITIONAL_SAMPLES`] values of Ω (δ = 0) and of
/// δ (K = 0) in `[1e-4, 1e8]` classifies as stable (the rule of `eig` and
/// `limits`, round-off bounds included), and the largest `ρ − 1` seen
/// (infinite when a step fails).
pub fn unconditionally_stable<M: Integrator + ?Sized>(method: &M, tol: f64) -> (bool, f64) {
    let (lo, hi) = (1e-4_f64, 1e8_f64);
    (0..UNCONDITIONAL_SAMPLES)
        .flat_map(|i| {
            let s = lo * math::powf(hi / lo, i as f64 / (UNCONDITIONAL_SAMPLES - 1) as f64);
            [(s, 0.0), (0.0, s)]
        })
        .map(
            |(omega, delta)| match amplification_matrix(method, omega, delta) {
                Ok(g) => {
                    let (class, rho) = (
                        classify(&g, omega, tol),
                        deciding_spectral_radius(&g, omega),
                    );
                    (
                        class != Class::Unstable,
                        if rho.is_nan() {
                            f64::INFINITY
                        } else {
                            rho - 1.0
                        },
                    )
                }
                Err(_) => (false, f64::INFINITY),
            },
        )
        .fold((true, f64::NEG_INFINITY), |(h, d), (hi, di)| {
            (h && hi, d.max(di))
        })
}
