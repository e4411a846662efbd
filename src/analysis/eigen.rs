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

/// The eigenvalues of a real 2×2 matrix, `λ = τ/2 ± √(τ²/4 − det)`.
///
/// The discriminant is formed as `((a − d)/2)² + b·c` (no cancellation between
/// `τ²/4` and `det`); for a real pair the smaller root is `det/λ₁`
/// (no cancellation in `τ/2 − √…`). A complex pair is returned with the
/// positive imaginary part first.
#[inline]
pub fn eigenvalues_2x2(m: &Mat2) -> [Complex64; 2] {
    let [[a, b], [c, d]] = *m;
    let half_trace = 0.5 * (a + d);
    let half_diff = 0.5 * (a - d);
    let disc = half_diff * half_diff + b * c;
    if disc >= 0.0 {
        let root = disc.sqrt();
        let big = half_trace + root.copysign(half_trace);
        let small = if big != 0.0 { det2(m) / big } else { 0.0 };
        [Complex64::new(big, 0.0), Complex64::new(small, 0.0)]
    } else {
        let root = (-disc).sqrt();
        [Complex64::new(half_trace, root), Complex64::new(half_trace, -root)]
    }
}

/// The eigenvalues of a square matrix of any size (faer's real Schur form).
pub fn eigenvalues(m: &Mat<f64>) -> Result<Vec<Complex64>, String> {
    m.eigenvalues().map_err(|e| format!("eigenvalue computation failed: {e:?}"))
}

/// `ρ = max |λ|`.
#[inline]
pub fn spectral_radius(eigenvalues: &[Complex64]) -> f64 {
    eigenvalues.iter().fold(0.0, |r, l| r.max(l.norm()))
}
