//! Linearisation of a method on `q' = Aq` (`a = −Kx − Dv`), eigenvalues of its
//! amplification matrix `G(Ω, δ)`, limits, sweeps of the (Ω, δ) plane, advice.
//!
//! `Ω = Δt·√K` and `δ = Δt·D` are the only parameters `G`'s eigenvalues
//! depend on.

mod advise;
mod decision;
mod dispersion;
mod eigen;
mod exact;
mod invariant;
mod limits;
mod linearise;
#[cfg(feature = "plot")]
mod region;
mod spectrum;
mod sweep;

// What a user needs: the limits, one point's spectrum and class, `G`
// itself, the sweep of the plane, advice for a concrete spring.
pub use advise::{Advice, Verdict, advise, cost_per_step};
pub use dispersion::{Dispersion, dispersion};
pub use limits::{
    DEFAULT_TOLERANCE, Limit, LimitOptions, Limits, SpringDamper, StepLimits, limits, step_limits,
};
pub use linearise::{Amplification, amplification_matrix, amplification_matrix_n};
pub use spectrum::{Class, Eigenvalue, Spectrum, classify, rho_infinity, spectrum};
pub use sweep::{BuiltinSweep, ClassCounts, Grid, Interval, SweepPoint, sweep, sweep_counts};

/// Building blocks below the API above, public only so that the test suite
/// can assert the theory at each layer (the decision polynomials, the
/// eigenvalue solvers, the invariants). Not part of the supported API: names
/// here may change in any release.
#[doc(hidden)]
pub mod internals {
    pub use super::decision::{Decision3, Decision4};
    pub use super::eigen::{deflated_eigenvalues, deflated_quadratic};
    pub use super::exact::{exact_propagator, step_error};
    pub use super::invariant::{
        conserved_form_energy_bound, energy_error_bounds, energy_errors, invariant_quadratic,
        modified_energy_bound,
    };
    pub use super::limits::limit_of;
    pub use super::spectrum::SCALED_MAX;
    pub use super::spectrum::{
        deciding_eigenvalues, exact_eigenvalues, principal_pair, velocity_decay,
    };
    pub use super::sweep::classify_point;
}

// For the rest of the crate (plot kinds, scenes, check).
pub(crate) use eigen::{DOUBLE_ROOT_RELATIVE, spectral_radius};
pub(crate) use exact::{exact_propagator, one_step_map};
pub(crate) use invariant::conserved_form_energy_bound;
pub(crate) use limits::DEFAULT_MAX;
#[cfg(feature = "plot")]
pub(crate) use limits::{delta_monotone, delta_stable, omega_stable};
#[cfg(feature = "plot")]
pub(crate) use region::{is_first_order, stability_modulus};
pub(crate) use spectrum::SCALED_MAX;
pub(crate) use spectrum::{deciding_spectral_radius, outcome_text, spectral_radius_at};
