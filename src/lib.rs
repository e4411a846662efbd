#![warn(missing_docs)]
//! steplab: how time integrators for particle motion `x'' = a(x, v, t)` behave.
//!
//! Every method is written once, as its step ([`method::Integrator`]). The
//! analysis applies that step to basis vectors on the linear test equation
//! `a = −K·x − D·v`, giving the amplification matrix `G(Ω, δ)` with
//! `Ω = Δt·√K`, `δ = Δt·D`, and reads stability and monotonicity limits,
//! period error, numerical damping and `det G` (phase-space area per step)
//! off its eigenvalues.
//!
//! Assert an integrator's limits in your own `cargo test`:
//!
//! ```
//! use steplab::method::Method;
//! use steplab::{Limit, LimitOptions};
//!
//! let rk4: Method = "rk4".parse().unwrap();
//! let l = steplab::limits(&rk4, &LimitOptions::default());
//! assert!((l.omega_stable.value().unwrap() - 2.0 * 2f64.sqrt()).abs() < 1e-9);
//! let be: Method = "backward-euler".parse().unwrap();
//! assert_eq!(steplab::limits(&be, &LimitOptions::default()).omega_stable, Limit::Unbounded);
//! ```
//!
//! Your own integrator gets the same analysis by implementing
//! [`method::Integrator`]: write its step generically over
//! [`model::Vector`] and [`model::Force`] (the trait's page has one), and
//! assert its limits and what it declares with [`check::check`].
//! `examples/custom_integrator.rs` does all of it and draws the map
//! (`cargo run --release --example custom_integrator`).
//!
//! With `default-features = false` the crate is the analysis alone: no
//! command line, no figures (the feature `plot` adds `figure`, `plot` and
//! `report`; `cli`, the default, the `steplab` binary).

pub mod analysis;
#[cfg(feature = "cli")]
#[doc(hidden)]
pub mod app;
pub mod check;
#[cfg(feature = "plot")]
pub mod figure;
pub mod input;
pub mod linalg;
pub(crate) mod math;
pub mod method;
pub mod model;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "plot")]
pub mod report;
pub mod scene;
pub(crate) mod simd;

// The command line (feature `cli`), run by `app::run`.
#[cfg(feature = "cli")]
mod cli;
#[cfg(feature = "cli")]
mod commands;
#[cfg(feature = "cli")]
mod export;
#[cfg(feature = "cli")]
mod outfile;

/// A limit in Ω or δ: the value up to which a predicate holds, or unbounded
/// up to the search maximum.
///
/// ```
/// use steplab::Limit;
///
/// let l = Limit::Finite(2.0);
/// assert_eq!((l.value(), l.admits(1.5), l.admits(2.5)), (Some(2.0), true, false));
/// assert!(Limit::Unbounded.value().is_none() && Limit::Unbounded.admits(1e300));
/// ```
#[doc(inline)]
pub use analysis::Limit;
/// How far and how finely limits are searched.
///
/// ```
/// use steplab::method::Leapfrog;
/// use steplab::{Limit, LimitOptions, limits};
///
/// // Leapfrog's Ω limit is 2: a scan that stops at 1.5 still finds it, from
/// // the probe at 15 (past `max` only decades are probed).
/// let short = LimitOptions { max: 1.5, ..LimitOptions::default() };
/// let w = limits(&Leapfrog, &short).omega_stable.value().unwrap();
/// assert!((w - 2.0).abs() < 1e-9);
/// // The trapezoidal rule fails nowhere up to 1e8: unbounded.
/// let tr: steplab::Method = "trapezoidal".parse().unwrap();
/// assert_eq!(limits(&tr, &short).omega_stable, Limit::Unbounded);
/// ```
#[doc(inline)]
pub use analysis::LimitOptions;
/// The three limits of one method ([`limits()`]).
///
/// ```
/// use steplab::method::Method;
/// use steplab::{Limit, LimitOptions, limits};
///
/// // The trapezoidal rule is A-stable; on the damper alone
/// // v₊ = (1 − δ/2)/(1 + δ/2)·v changes sign beyond δ = 2.
/// let tr: Method = "trapezoidal".parse().unwrap();
/// let l = limits(&tr, &LimitOptions::default());
/// assert_eq!(l.method, "trapezoidal");
/// assert_eq!((l.omega_stable, l.delta_stable), (Limit::Unbounded, Limit::Unbounded));
/// assert!((l.delta_monotone.value().unwrap() - 2.0).abs() < 1e-9);
/// ```
#[doc(inline)]
pub use analysis::Limits;
#[doc(inline)]
pub use analysis::limits;
/// What one point `(Ω, δ)` says of a method: `G`, its eigenvalues, ρ,
/// `det G`, period error, damping ratio and class.
///
/// ```
/// use steplab::analysis::Class;
/// use steplab::method::SymplecticEuler;
///
/// // Symplectic Euler on a = −Ω²x − δv: tr G = 2 − Ω² − δ, det G = 1 − δ.
/// // At (1, 1/2) the pair is complex, |λ|² = det G = 1/2.
/// let s = steplab::spectrum(&SymplecticEuler, 1.0, 0.5).unwrap();
/// assert_eq!(s.state, ["x_n", "v_n"]);
/// assert!((s.det - 0.5).abs() < 1e-15);
/// assert!((s.spectral_radius - 0.5f64.sqrt()).abs() < 1e-15);
/// assert_eq!(s.class, Class::StableOscillating);
/// // ζ = −ln ρ / θ with cos θ = tr G / (2ρ).
/// let theta = (0.5 / (2.0 * 0.5f64.sqrt())).acos();
/// let zeta = 0.5 * 2f64.ln() / theta;
/// assert!((s.damping_ratio.unwrap() - zeta).abs() < 1e-12);
/// ```
#[doc(inline)]
pub use analysis::spectrum;
#[doc(inline)]
pub use method::{Integrator, Method};

/// The Rust examples of README.md, compiled and run as doctests: the README
/// cannot claim an API that does not exist.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
