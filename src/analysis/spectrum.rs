//! Everything one point `(Ω, δ)` of the plane says about a method.

use num_complex::Complex64;
use serde::Serialize;

use super::decision::{Decision2, polynomial_decision};
use super::eigen::{Eig2, deflated_eigenvalues, deflated_roots, eigenvalues_of, spectral_radius};
use super::linearise::{Amplification, Mat2, amplification_matrix};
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

impl From<Complex64> for Eigenvalue {
    fn from(l: Complex64) -> Self {
        Eigenvalue { re: l.re, im: l.im }
    }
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
    class_of_decision(spectral_radius <= 1.0 + tol, real_non_negative)
}

/// Classifies a list of eigenvalues by [`class_of`].
pub fn classify(eigenvalues: &[Complex64], tol: f64) -> Class {
    let real_non_negative = eigenvalues
        .iter()
        .all(|l| l.im.abs() <= tol && l.re >= -tol);
    class_of(spectral_radius(eigenvalues), real_non_negative, tol)
}

/// The class of a 2×2 amplification matrix by the rule of [`class_of`],
/// decided by [`Decision2`] (no square roots); where its squares overflow,
/// from [`Eig2`]'s eigenvalues with `hypot`. Sweeps, `eig` and `limits` all
/// decide through here, so they agree bit for bit.
#[inline(always)]
pub fn class_2x2(g: &Mat2, tol: f64) -> Class {
    let d = Decision2::new(g, tol);
    if d.finite {
        class_of_decision(d.stable, d.real_non_negative)
    } else {
        let e = Eig2::new(g);
        class_of(e.spectral_radius(), e.real_non_negative(tol), tol)
    }
}

/// The class of a 3×3 or 4×4 amplification matrix where its characteristic
/// polynomial decides it beyond round-off ([`Decision3`], [`Decision4`]);
/// `None` for other sizes and where it does not (then the eigenvalues decide).
#[inline(always)]
pub fn class_by_polynomial(g: &Amplification, tol: f64) -> Option<Class> {
    let (stable, real_non_negative, decided) = polynomial_decision(g.size(), |i, j| g[i][j], tol)?;
    decided.then(|| class_of_decision(stable, real_non_negative))
}

/// The class from "stable" and "every eigenvalue real and non-negative".
#[inline(always)]
pub fn class_of_decision(stable: bool, real_non_negative: bool) -> Class {
    if !stable {
        Class::Unstable
    } else if real_non_negative {
        Class::StableMonotone
    } else {
        Class::StableOscillating
    }
}

/// Classifies a 2×2 amplification matrix ([`class_2x2`]): returns the class and ρ.
#[inline]
pub fn classify_2x2(g: &Mat2, tol: f64) -> (Class, f64) {
    (class_2x2(g, tol), Eig2::new(g).spectral_radius())
}

/// The eigenvalues that decide stability and monotonicity at `(Ω, δ)`: all of
/// them, except at Ω = 0, where one copy of the rigid-body root 1 is removed
/// ([`deflated_eigenvalues`]).
pub fn deciding_eigenvalues(g: &Amplification, omega: f64) -> Vec<Complex64> {
    if omega == 0.0 {
        deflated_eigenvalues(g)
    } else {
        eigenvalues_of(g)
    }
}

/// Classifies `G` at `(Ω, ·)`: returns the class and ρ. A 2×2 `G` away from
/// Ω = 0 goes through [`classify_2x2`] (what sweeps do, so `eig` and `sweep`
/// agree bit for bit); a larger one through [`classify`] on its eigenvalues.
/// At Ω = 0 the deflated roots decide, each with `tol` widened by its own
/// round-off bound ([`deflated_roots`]).
pub fn classify_matrix(g: &Amplification, omega: f64, tol: f64) -> (Class, f64) {
    classify_matrix_with(g, omega, tol, true)
}

/// The class of [`classify_matrix`] alone, for counting: a 3×3 or 4×4 `G`
/// that its polynomial decides (`class_by_polynomial`) needs no
/// eigenvalues at all (they are only for ρ).
#[inline]
pub fn class_of_matrix(g: &Amplification, omega: f64, tol: f64) -> Class {
    classify_matrix_with(g, omega, tol, false).0
}

/// [`classify_matrix`], with ρ only when `want_rho` (NaN otherwise, for 3×3
/// and 4×4 matrices the polynomial decides). The class is the same either way.
#[inline]
fn classify_matrix_with(g: &Amplification, omega: f64, tol: f64, want_rho: bool) -> (Class, f64) {
    if omega == 0.0 {
        let roots = deflated_roots(g);
        // ρ(G) counts the rigid-body root too: it is exactly 1.
        let rho = roots.iter().fold(1.0_f64, |r, (l, _)| r.max(l.norm()));
        let stable = roots.iter().all(|(l, e)| l.norm() <= 1.0 + tol + e);
        let monotone = roots
            .iter()
            .all(|(l, e)| l.im.abs() <= tol + e && l.re >= -(tol + e));
        let class = if !stable {
            Class::Unstable
        } else if monotone {
            Class::StableMonotone
        } else {
            Class::StableOscillating
        };
        return (class, rho);
    }
    match g.mat2() {
        Some(m) => classify_2x2(&m, tol),
        None => match class_by_polynomial(g, tol) {
            Some(class) if !want_rho => (class, f64::NAN),
            Some(class) => (class, spectral_radius(&eigenvalues_of(g))),
            None => {
                let eig = eigenvalues_of(g);
                (classify(&eig, tol), spectral_radius(&eig))
            }
        },
    }
}

/// The exact one-step eigenvalues `e^{(−δ/2 ± √(δ²/4 − Ω²))}`, positive imaginary part first.
pub fn exact_eigenvalues(omega: f64, delta: f64) -> [Complex64; 2] {
    let root = Complex64::new(0.25 * delta * delta - omega * omega, 0.0).sqrt();
    let half = Complex64::new(-0.5 * delta, 0.0);
    let (a, b) = ((half + root).exp(), (half - root).exp());
    if a.im >= b.im { [a, b] } else { [b, a] }
}

/// Splits eigenvalues into the principal pair (the two closest, as a pair, to
/// the exact `e^{λΔt}`: the pair that tends to `e^{±iΩ}` as Ω → 0) and the
/// spurious rest. Returns `(principal, spurious)`.
pub fn principal_pair(
    eigenvalues: &[Complex64],
    omega: f64,
    delta: f64,
) -> ([Complex64; 2], Vec<Complex64>) {
    let exact = exact_eigenvalues(omega, delta);
    let n = eigenvalues.len();
    if n <= 2 {
        let mut p = [Complex64::new(f64::NAN, 0.0); 2];
        p[..n].copy_from_slice(eigenvalues);
        return (p, vec![]);
    }
    let mut best = (f64::INFINITY, 0, 1);
    for i in 0..n {
        for j in 0..n {
            if i == j {
                continue;
            }
            let cost = (eigenvalues[i] - exact[0]).norm() + (eigenvalues[j] - exact[1]).norm();
            if cost < best.0 {
                best = (cost, i, j);
            }
        }
    }
    let (_, i, j) = best;
    let (mut a, mut b) = (eigenvalues[i], eigenvalues[j]);
    if b.im > a.im {
        std::mem::swap(&mut a, &mut b);
    }
    let spurious = (0..n)
        .filter(|k| *k != i && *k != j)
        .map(|k| eigenvalues[k])
        .collect();
    ([a, b], spurious)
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
    /// Names of the state's components (rows and columns of `matrix`).
    pub state: Vec<&'static str>,
    /// The amplification matrix `G`, row-major, on the method's state.
    pub matrix: Vec<Vec<f64>>,
    /// Eigenvalues of `G`: the principal pair first, then the spurious ones.
    pub eigenvalues: Vec<Eigenvalue>,
    /// Eigenvalues beyond the principal pair (a carried acceleration's, the
    /// previous step's); empty for methods on `(x, v)`.
    pub spurious: Vec<Eigenvalue>,
    /// `ρ = max |λ|` over every eigenvalue.
    pub spectral_radius: f64,
    /// Largest modulus of the spurious eigenvalues, if any.
    pub spurious_radius: Option<f64>,
    /// `det G`: the factor by which a step scales volume in the method's state
    /// (phase-space area for `(x, v)`).
    pub det: f64,
    /// For a complex principal pair `ρe^{±iθ}` where the exact motion oscillates:
    /// `Ω_d/θ − 1`, the relative error of the numerical period `2π/θ` against
    /// the exact `2π/Ω_d`, with `Ω_d = √(Ω² − δ²/4)` (= Ω without damping).
    pub period_error: Option<f64>,
    /// For a complex principal pair: the algorithmic damping ratio `−ln ρ / θ`.
    pub damping_ratio: Option<f64>,
    /// Unstable, stable-oscillating or stable-monotone (default tolerance).
    pub class: Class,
    #[serde(skip)]
    amplification: Amplification,
}

impl Spectrum {
    /// The class of this point at tolerance `tol` (see [`classify_matrix`]).
    pub fn class(&self, tol: f64) -> Class {
        classify_matrix(&self.amplification, self.omega, tol).0
    }

    /// `G`.
    pub fn amplification(&self) -> &Amplification {
        &self.amplification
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
    let all = eigenvalues_of(&g);
    let (principal, spurious) = principal_pair(&all, omega, delta);
    let (period_error, damping_ratio) = period_and_damping(complex_pair(&principal), omega, delta);
    let (class, _) = classify_matrix(&g, omega, super::DEFAULT_TOLERANCE);
    let rho = match g.mat2() {
        Some(m) => Eig2::new(&m).spectral_radius(),
        None => spectral_radius(&all),
    };
    Ok(Spectrum {
        method: method.info().name,
        omega,
        delta,
        state: method.layout().iter().map(|c| c.name).collect(),
        matrix: g.rows(),
        eigenvalues: principal
            .iter()
            .chain(&spurious)
            .map(|l| Eigenvalue::from(*l))
            .collect(),
        spurious_radius: (!spurious.is_empty()).then(|| spectral_radius(&spurious)),
        spurious: spurious.iter().map(|l| Eigenvalue::from(*l)).collect(),
        spectral_radius: rho,
        det: g.det(),
        period_error,
        damping_ratio,
        class,
        amplification: g,
    })
}

/// `ρ(G(Ω, δ))` of any method; NaN when the step fails.
pub fn spectral_radius_at<M: Integrator + ?Sized>(method: &M, omega: f64, delta: f64) -> f64 {
    amplification_matrix(method, omega, delta).map_or(f64::NAN, |g| match g.mat2() {
        Some(m) => Eig2::new(&m).spectral_radius(),
        None => spectral_radius(&eigenvalues_of(&g)),
    })
}

/// The velocity's decay per step on `a = −Dv` (K = 0) at `δ = Δt·D`: the
/// root of `G(0, δ)` beside the rigid-body 1 (`det G` for a method on
/// `(x, v)`). For larger states: at K = 0 nothing feeds back from positions,
/// so the velocity's roots are those of `G` restricted to the components that
/// are not positions (`v_n`, `a_n`, `v_{n−1}`); of these, the one of largest
/// modulus (its real part) — the slowest velocity mode. (Nearest to the exact
/// `e^{−δ}` picked HHT α = 0's redundant root 0 at δ = 3 instead of −0.2; the
/// largest of all roots picked BDF2's position-history root 1/3 at δ = 5.)
/// NaN when the step fails.
pub fn velocity_decay<M: Integrator + ?Sized>(method: &M, delta: f64) -> f64 {
    amplification_matrix(method, 0.0, delta).map_or(f64::NAN, |g| {
        if g.size() == 2 {
            return g.det();
        }
        let keep: Vec<usize> = (0..g.size())
            .filter(|&i| !method.layout()[i].name.starts_with('x'))
            .collect();
        let roots = if keep.is_empty() {
            deflated_eigenvalues(&g)
        } else {
            let rows: Vec<Vec<f64>> = keep
                .iter()
                .map(|&i| keep.iter().map(|&j| g[i][j]).collect())
                .collect();
            let rows: Vec<&[f64]> = rows.iter().map(Vec::as_slice).collect();
            eigenvalues_of(&Amplification::from_rows(&rows))
        };
        roots
            .into_iter()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .map_or(f64::NAN, |l| l.re)
    })
}

/// The Ω at which [`rho_infinity`] evaluates the limit: `G(Ω)` is rational in
/// Ω² and reaches its limit like Ω⁻², so at 1e8 it equals the limit to round-off.
pub const OMEGA_INFINITY: f64 = SCALED_MAX;

/// The largest Ω = Δt·√K and δ = Δt·D any analysis accepts (every command
/// refuses larger ones): past 1e8, Ω² > 1/ε, `1 + Ω²` rounds to `Ω²` and every
/// method is at its Ω → ∞ limit in double precision, so nothing new is learnt;
/// far past it the steps overflow (an explicit s-stage step forms Ω^s).
pub const SCALED_MAX: f64 = 1e8;

/// `ρ∞ = lim ρ(G(Ω, 0))` as Ω → ∞ (unresolved stiff modes, Δt ≫ T): ρ of
/// `G(`[`OMEGA_INFINITY`]`, 0)` with coalescing eigenvalues merged into their
/// mean (see [`super::merge_clusters`]), since the roots of the α family meet at
/// `−ρ∞` and split by `ε^{1/3}` under round-off. Meaningful for methods stable
/// at every Ω; for others it is the (large) ρ at 1e8. NaN when the step fails.
pub fn rho_infinity<M: Integrator + ?Sized>(method: &M) -> f64 {
    amplification_matrix(method, OMEGA_INFINITY, 0.0).map_or(f64::NAN, |g| {
        let mut eig = eigenvalues_of(&g);
        // 2×2 roots come unmerged from the closed form.
        if g.size() == 2 {
            super::eigen::merge_clusters(&mut eig, 1.0);
        }
        spectral_radius(&eig)
    })
}
