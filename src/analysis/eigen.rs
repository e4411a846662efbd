//! Eigenvalues of amplification matrices: closed form for 2×2 (a few
//! nanoseconds, what sweeps need), faer's dense eigensolver beyond.

use faer::Mat;
use num_complex::Complex64;

use super::linearise::Mat2;

/// `det m = m₀₀·m₁₁ − m₀₁·m₁₀`.
#[inline]
pub fn det2(m: &Mat2) -> f64 {
    m[0][0] * m[1][1] - m[0][1] * m[1][0]
}

/// The eigenvalues of a real 2×2 matrix, `λ = τ/2 ± √(τ²/4 − det)`, kept in
/// the form the analysis needs them.
///
/// The discriminant is formed as `((a − d)/2)² + b·c` (no cancellation between
/// `τ²/4` and `det`); for a real pair the smaller root is `det/λ₁`
/// (no cancellation in `τ/2 − √…`). Every quantity is computed with the same
/// operations whatever the sign of the discriminant, and selected at the
/// end, so `L` matrices side by side vectorise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eig2 {
    half_trace: f64,
    /// `√|disc|`: the imaginary part of a complex pair, the half-gap of a real one.
    root: f64,
    real: bool,
    /// Real pair: the root of larger magnitude, and `det/big`.
    big: f64,
    small: f64,
}

impl Eig2 {
    /// Eigenvalues of `m`.
    #[inline]
    pub fn new(m: &Mat2) -> Self {
        let [[a, b], [c, d]] = *m;
        let half_trace = 0.5 * (a + d);
        let half_diff = 0.5 * (a - d);
        let disc = half_diff * half_diff + b * c;
        let root = disc.abs().sqrt();
        let big = half_trace + root.copysign(half_trace);
        let small = if big != 0.0 { det2(m) / big } else { 0.0 };
        Eig2 {
            half_trace,
            root,
            real: disc >= 0.0,
            big,
            small,
        }
    }

    /// The two eigenvalues (a complex pair with the positive imaginary part first).
    #[inline]
    pub fn eigenvalues(&self) -> [Complex64; 2] {
        if self.real {
            [
                Complex64::new(self.big, 0.0),
                Complex64::new(self.small, 0.0),
            ]
        } else {
            [
                Complex64::new(self.half_trace, self.root),
                Complex64::new(self.half_trace, -self.root),
            ]
        }
    }

    /// `ρ = max |λ|`.
    #[inline]
    pub fn spectral_radius(&self) -> f64 {
        let rho = self.spectral_radius_unscaled();
        // `hypot` costs more than a step: only where the square overflowed.
        if rho.is_finite() || !self.half_trace.is_finite() {
            rho
        } else {
            self.half_trace.hypot(self.root)
        }
    }

    /// `ρ` with `√(re² + im²)` for a complex pair: infinite where the square
    /// overflows (|λ| > 1e154), and free of branches, so that lanes of a sweep
    /// vectorise; [`Eig2::spectral_radius`] repairs the overflow.
    #[inline]
    pub fn spectral_radius_unscaled(&self) -> f64 {
        let complex = (self.half_trace * self.half_trace + self.root * self.root).sqrt();
        let real = self.big.abs().max(self.small.abs());
        if self.real { real } else { complex }
    }

    /// Every eigenvalue real (`|Im λ| ≤ tol`) and `≥ −tol`.
    #[inline]
    pub fn real_non_negative(&self, tol: f64) -> bool {
        // `&`, not `&&`: no branches, so that lanes vectorise.
        let real = (self.big >= -tol) & (self.small >= -tol);
        let complex = (self.root <= tol) & (self.half_trace >= -tol);
        if self.real { real } else { complex }
    }
}

/// The eigenvalues of a real 2×2 matrix (see [`Eig2`]).
#[inline]
pub fn eigenvalues_2x2(m: &Mat2) -> [Complex64; 2] {
    Eig2::new(m).eigenvalues()
}

/// The eigenvalues of a square matrix of any size (faer's real Schur form).
pub fn eigenvalues(m: &Mat<f64>) -> Result<Vec<Complex64>, String> {
    m.eigenvalues()
        .map_err(|e| format!("eigenvalue computation failed: {e:?}"))
}

/// `ρ = max |λ|`.
#[inline]
pub fn spectral_radius(eigenvalues: &[Complex64]) -> f64 {
    eigenvalues.iter().fold(0.0, |r, l| r.max(modulus(l)))
}

/// `|λ|` as `√(re² + im²)`: a square root instead of `hypot`, which costs
/// more than the whole step in a sweep; `hypot` only where the square overflows.
#[inline]
fn modulus(l: &Complex64) -> f64 {
    let sq = l.norm_sqr();
    if sq.is_finite() { sq.sqrt() } else { l.norm() }
}
