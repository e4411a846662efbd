//! Everything one point `(Ω, δ)` of the plane says about a method.

use num_complex::Complex64;
use serde::Serialize;

use super::eigen::{Eig2, det2, spectral_radius};
use super::linearise::{Mat2, amplification_matrix};
use crate::method::Integrator;
use crate::model::StepError;

/// An eigenvalue, as JSON `{re, im}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Eigenvalue {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// What the motion at one point of the plane does under the method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Class {
    /// `ρ > 1 + tol`: amplitudes grow.
    Unstable,
    /// Stable, with a complex or negative eigenvalue: the numerical motion oscillates.
    StableOscillating,
    /// Stable, every eigenvalue real in `[0, 1]`: monotone decay.
    StableMonotone,
}

impl Class {
    /// Kebab-case name, as in CSV and JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Class::Unstable => "unstable",
            Class::StableOscillating => "stable-oscillating",
            Class::StableMonotone => "stable-monotone",
        }
    }
}

/// The rule: unstable when `ρ > 1 + tol` (or NaN, from a diverged or failed
/// step), monotone when every eigenvalue is real (`|Im λ| ≤ tol`) and in
/// `[−tol, 1 + tol]`, oscillating otherwise.
#[inline]
pub fn class_of(spectral_radius: f64, real_non_negative: bool, tol: f64) -> Class {
    // NaN compares false: a NaN radius is unstable.
    let stable = spectral_radius <= 1.0 + tol;
    if !stable {
        Class::Unstable
    } else if real_non_negative {
        Class::StableMonotone
    } else {
        Class::StableOscillating
    }
}

/// Classifies a list of eigenvalues by [`class_of`].
pub fn classify(eigenvalues: &[Complex64], tol: f64) -> Class {
    let real_non_negative = eigenvalues
        .iter()
        .all(|l| l.im.abs() <= tol && l.re >= -tol);
    class_of(spectral_radius(eigenvalues), real_non_negative, tol)
}

/// Classifies a 2×2 amplification matrix by [`class_of`]: returns the class and ρ.
#[inline]
pub fn classify_2x2(g: &Mat2, tol: f64) -> (Class, f64) {
    let e = Eig2::new(g);
    let rho = e.spectral_radius();
    (class_of(rho, e.real_non_negative(tol), tol), rho)
}

/// The spectral analysis of one method at one point `(Ω, δ)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spectrum {
    /// Method spec name.
    pub method: String,
    /// `Ω = Δt·√K`.
    pub omega: f64,
    /// `δ = Δt·D`.
    pub delta: f64,
    /// The amplification matrix `G`, row-major, on the method's `(x, v)`.
    pub matrix: Mat2,
    /// Eigenvalues of `G`.
    pub eigenvalues: Vec<Eigenvalue>,
    /// `ρ = max |λ|`.
    pub spectral_radius: f64,
    /// `det G`: the factor by which a step scales phase-space area.
    pub det: f64,
    /// For a complex pair `ρe^{±iθ}` where the exact motion oscillates:
    /// `Ω_d/θ − 1`, the relative error of the numerical period `2π/θ` against
    /// the exact `2π/Ω_d`, with `Ω_d = √(Ω² − δ²/4)` (= Ω without damping).
    pub period_error: Option<f64>,
    /// For a complex pair: the algorithmic damping ratio `−ln ρ / θ`.
    pub damping_ratio: Option<f64>,
}

impl Spectrum {
    /// The class of this point (see [`classify`]).
    pub fn class(&self, tol: f64) -> Class {
        classify_2x2(&self.matrix, tol).0
    }
}

/// The complex pair `(ρ, θ)` with `θ ∈ (0, π)`, if `G` has one.
#[inline]
pub fn complex_pair(eigenvalues: &[Complex64; 2]) -> Option<(f64, f64)> {
    let l = eigenvalues[0];
    (l.im != 0.0).then(|| (l.norm(), l.im.abs().atan2(l.re)))
}

/// Period error `Ω_d/θ − 1` and damping ratio `−ln ρ/θ` from a complex pair.
#[inline]
pub fn period_and_damping(
    pair: Option<(f64, f64)>,
    omega: f64,
    delta: f64,
) -> (Option<f64>, Option<f64>) {
    match pair {
        None => (None, None),
        Some((rho, theta)) => {
            let damped_sq = omega * omega - 0.25 * delta * delta;
            let period = (damped_sq > 0.0).then(|| damped_sq.sqrt() / theta - 1.0);
            (period, Some(-rho.ln() / theta))
        }
    }
}

/// Analyses `method` at `(Ω, δ)`.
pub fn spectrum<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
) -> Result<Spectrum, StepError> {
    let g = amplification_matrix(method, omega, delta)?;
    let e = Eig2::new(&g);
    let eig = e.eigenvalues();
    let (period_error, damping_ratio) = period_and_damping(complex_pair(&eig), omega, delta);
    Ok(Spectrum {
        method: method.info().name,
        omega,
        delta,
        matrix: g,
        eigenvalues: eig
            .iter()
            .map(|l| Eigenvalue { re: l.re, im: l.im })
            .collect(),
        spectral_radius: e.spectral_radius(),
        det: det2(&g),
        period_error,
        damping_ratio,
    })
}
