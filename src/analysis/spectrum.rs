//! Everything one point `(Ω, δ)` of the plane says about a method.

use crate::math;
use num_complex::Complex64;
use serde::Serialize;

use super::decision::{Decision2, polynomial_decision};
use super::eigen::{
    Eig2, deflated_eigenvalues, deflated_quadratic, deflated_roots, eigenvalues_of, spectral_radius,
};
use super::linearise::{Amplification, amplification_matrix};
use crate::method::Integrator;
use crate::model::StepError;

/// An eigenvalue, as JSON `{re, im}`.
///
/// ```
/// use steplab::analysis::spectrum;
/// use steplab::method::Method;
///
/// // Backward Euler's at Ω = 1: 1/(1 ± i), modulus 1/√2.
/// let be: Method = "backward-euler".parse().unwrap();
/// let l = spectrum(&be, 1.0, 0.0).unwrap().eigenvalues[0];
/// assert!((l.re - 0.5).abs() < 1e-15 && (l.im - 0.5).abs() < 1e-15);
/// ```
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
///
/// ```
/// use steplab::analysis::{Class, spectrum};
/// use steplab::method::Method;
///
/// // Symplectic Euler on a = −δv: monotone for δ < 1, oscillating beyond.
/// let se: Method = "symplectic-euler".parse().unwrap();
/// assert_eq!(spectrum(&se, 0.0, 0.5).unwrap().class, Class::StableMonotone);
/// assert_eq!(spectrum(&se, 0.0, 1.5).unwrap().class, Class::StableOscillating);
/// assert_eq!(Class::StableMonotone.name(), "stable-monotone");
/// ```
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

/// Serialises a point's class or its failed step as two keys: `status`
/// (`"ok"` or [`StepError::kind`]) and `class` (`null` where the step
/// failed). For `#[serde(flatten, serialize_with = …)]`.
pub(crate) fn serialize_outcome<S: serde::Serializer>(
    class: &Result<Class, StepError>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeStruct;
    let mut outcome = serializer.serialize_struct("Outcome", 2)?;
    outcome.serialize_field("status", outcome_status(class))?;
    outcome.serialize_field("class", &class.as_ref().ok())?;
    outcome.end()
}

/// `"ok"`, or why the step failed ([`StepError::kind`]).
pub(crate) fn outcome_status(class: &Result<Class, StepError>) -> &'static str {
    class.as_ref().map_or_else(StepError::kind, |_| "ok")
}

/// The class's name, or `failed (why)` where the step failed: for tables.
pub(crate) fn outcome_text(class: &Result<Class, StepError>) -> String {
    match class {
        Ok(c) => c.name().to_string(),
        Err(e) => format!("failed ({})", e.kind()),
    }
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

impl Class {
    /// The class from "stable" and "every eigenvalue real and non-negative".
    #[inline(always)]
    pub(crate) fn from_decision(stable: bool, real_non_negative: bool) -> Class {
        if !stable {
            Class::Unstable
        } else if real_non_negative {
            Class::StableMonotone
        } else {
            Class::StableOscillating
        }
    }
}

/// The class of `G` at `(Ω, ·)`, by the rule: unstable when `ρ > 1 + tol`
/// (or NaN, from a diverged or failed step), monotone when every eigenvalue
/// is real (`|Im λ| ≤ tol`) and in `[−tol, 1 + tol]`, oscillating otherwise.
///
/// The one classification every analysis uses (`eig`, `limits`, `sweep`
/// and `check`), so they agree bit for bit. A 2×2 `G` is decided without
/// roots by comparisons of squares (with `hypot`'s eigenvalues where those
/// overflow); a 3×3 or 4×4 one by its characteristic polynomial where that
/// decides beyond round-off, by its eigenvalues elsewhere. At Ω = 0 one copy
/// of the rigid-body root 1 is deflated and each remaining root is judged
/// with `tol` widened by its own round-off bound.
///
/// Symplectic Euler is stable and oscillates at Ω = 1 (`|λ| = 1`, complex),
/// unstable past Ω = 2; backward Euler decays monotonically when overdamped
/// (its roots `1/(1 − μ)` of the real `μ = −δ/2 ± √(δ²/4 − Ω²)`):
///
/// ```
/// use steplab::analysis::{Class, amplification_matrix, classify};
/// use steplab::method::Method;
///
/// let tol = steplab::analysis::DEFAULT_TOLERANCE;
/// let se: Method = "symplectic-euler".parse().unwrap();
/// let g = amplification_matrix(&se, 1.0, 0.0).unwrap();
/// assert_eq!(classify(&g, 1.0, tol), Class::StableOscillating);
/// let g = amplification_matrix(&se, 2.1, 0.0).unwrap();
/// assert_eq!(classify(&g, 2.1, tol), Class::Unstable);
/// let be: Method = "backward-euler".parse().unwrap();
/// let g = amplification_matrix(&be, 1.0, 10.0).unwrap();
/// assert_eq!(classify(&g, 1.0, tol), Class::StableMonotone);
/// ```
#[inline]
pub fn classify(g: &Amplification, omega: f64, tol: f64) -> Class {
    if omega == 0.0 {
        let roots = deflated_roots(g);
        let stable = roots.iter().all(|(l, e)| math::norm(l) <= 1.0 + tol + e);
        let monotone = match deflated_quadratic(g) {
            Some((q, e)) => quadratic_roots_non_negative(q, e, tol),
            None => roots
                .iter()
                .all(|(l, e)| l.im.abs() <= tol + e && l.re >= -(tol + e)),
        };
        return Class::from_decision(stable, monotone);
    }
    // NaN compares false: a NaN radius is unstable.
    let (stable, real_non_negative) = match g.mat2() {
        Some(m) => {
            let d = Decision2::new(&m, tol);
            if d.finite {
                (d.stable, d.real_non_negative)
            } else {
                let e = Eig2::new(&m);
                (e.spectral_radius() <= 1.0 + tol, e.real_non_negative(tol))
            }
        }
        None => match polynomial_decision(g.size(), |i, j| g[i][j], tol) {
            Some((stable, real_non_negative, true)) => (stable, real_non_negative),
            _ => {
                let eig = eigenvalues_of(g);
                let real_non_negative = eig.iter().all(|l| l.im.abs() <= tol && l.re >= -tol);
                (spectral_radius(&eig) <= 1.0 + tol, real_non_negative)
            }
        },
    };
    Class::from_decision(stable, real_non_negative)
}

/// Whether both roots of `λ² + q₁λ + q₀` (`q = [q₀, q₁]`, each coefficient
/// within its round-off bound `e`) are real and non-negative — or complex
/// with `|Im λ| ≤ tol` and a non-negative real part — decided from the
/// coefficients, not the roots: by Descartes' rule of signs, a quadratic with
/// real roots has both ≥ 0 exactly when `q₁ ≤ 0 ≤ q₀`. Roots are no use here:
/// at the edge of monotone decay a method that carries a redundant
/// acceleration has a double root at 0, where a round-off of ε in `q₀` moves
/// the roots by √ε, and a root-by-root test would err by √ε in δ (HHT-α with
/// α = 0 decays monotonically exactly up to δ = 2).
fn quadratic_roots_non_negative([q0, q1]: [f64; 2], [e0, e1]: [f64; 2], tol: f64) -> bool {
    let discriminant = q1 * q1 - 4.0 * q0;
    let slack = 2.0 * q1.abs() * e1 + 4.0 * e0 + 4.0 * f64::EPSILON * (q1 * q1 + 4.0 * q0.abs());
    if discriminant < -(4.0 * tol * tol + slack) {
        // Complex, |Im λ| = √(−discriminant)/2 > tol: oscillating.
        return false;
    }
    q1 <= e1 && q0 >= -e0
}

/// ρ(G) at `(Ω, ·)` as [`classify`] sees it: the closed-form 2×2 radius, the
/// eigenvalues' beyond, and at Ω = 0 the deflated roots' with the rigid-body
/// root's 1.
pub(crate) fn deciding_spectral_radius(g: &Amplification, omega: f64) -> f64 {
    if omega == 0.0 {
        return deflated_roots(g)
            .iter()
            .fold(1.0_f64, |r, (l, _)| r.max(math::norm(l)));
    }
    match g.mat2() {
        Some(m) => Eig2::new(&m).spectral_radius(),
        None => spectral_radius(&eigenvalues_of(g)),
    }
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

/// The exact one-step eigenvalues `e^{(−δ/2 ± √(δ²/4 − Ω²))}`, positive imaginary part first.
pub fn exact_eigenvalues(omega: f64, delta: f64) -> [Complex64; 2] {
    let root = Complex64::new(0.25 * delta * delta - omega * omega, 0.0).sqrt();
    let half = Complex64::new(-0.5 * delta, 0.0);
    let (a, b) = (
        math::exp_complex(half + root),
        math::exp_complex(half - root),
    );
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
            let cost =
                math::norm(eigenvalues[i] - exact[0]) + math::norm(eigenvalues[j] - exact[1]);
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
///
/// The leapfrog conserves area and has no numerical damping below Ω = 2:
///
/// ```
/// use steplab::analysis::spectrum;
/// use steplab::method::Method;
///
/// let lf: Method = "leapfrog".parse().unwrap();
/// let s = spectrum(&lf, 1.0, 0.0).unwrap();
/// assert!((s.det - 1.0).abs() < 1e-15 && (s.spectral_radius - 1.0).abs() < 1e-15);
/// assert!(s.damping_ratio.unwrap().abs() < 1e-15);
/// // θ = 2·asin(Ω/2) = π/3: the period error is 3/π − 1.
/// assert!((s.period_error.unwrap() - (3.0 / std::f64::consts::PI - 1.0)).abs() < 1e-14);
/// ```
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
    /// The class of this point at tolerance `tol` ([`classify`]).
    pub fn class(&self, tol: f64) -> Class {
        classify(&self.amplification, self.omega, tol)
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
    (l.im != 0.0).then(|| (math::norm(l), math::atan2(l.im.abs(), l.re)))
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
            (period, Some(-math::ln(rho) / theta))
        }
    }
}

/// Analyses `method` at `(Ω, δ)`.
///
/// The trapezoidal rule's ρ is exactly 1 without damping, at any Ω:
///
/// ```
/// use steplab::analysis::spectrum;
/// use steplab::method::Method;
///
/// let tr: Method = "trapezoidal".parse().unwrap();
/// for omega in [0.1, 10.0, 1e4] {
///     assert!((spectrum(&tr, omega, 0.0).unwrap().spectral_radius - 1.0).abs() < 1e-12);
/// }
/// ```
pub fn spectrum<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
) -> Result<Spectrum, StepError> {
    let g = amplification_matrix(method, omega, delta)?;
    let all = eigenvalues_of(&g);
    let (principal, spurious) = principal_pair(&all, omega, delta);
    let (period_error, damping_ratio) = period_and_damping(complex_pair(&principal), omega, delta);
    let class = classify(&g, omega, super::DEFAULT_TOLERANCE);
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
    amplification_matrix(method, omega, delta).map_or(f64::NAN, |g| g.spectral_radius())
}

/// The velocity's decay per step on `a = −Dv` (K = 0) at `δ = Δt·D`: the
/// root of `G(0, δ)` beside the rigid-body 1 (`det G` for a method on
/// `(x, v)`). For larger states: at K = 0 nothing feeds back from positions,
/// so the velocity's roots are those of `G` restricted to the components that
/// are not positions (`v_n`, `a_n`, `v_{n−1}`); of these, the one of largest
/// modulus (its real part) — the slowest velocity mode. (Nearest to the exact
/// `e^{−δ}` would pick HHT α = 0's redundant root 0 at δ = 3 instead of −0.2;
/// the largest of all roots would pick BDF2's position-history root 1/3 at δ = 5.)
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
            .max_by(|a, b| math::norm(a).total_cmp(&math::norm(b)))
            .map_or(f64::NAN, |l| l.re)
    })
}

/// The Ω at which [`rho_infinity`] evaluates the limit: `G(Ω)` is rational in
/// Ω² and reaches its limit like Ω⁻², so at 1e8 it equals the limit to round-off.
pub(crate) const OMEGA_INFINITY: f64 = SCALED_MAX;

/// The largest Ω = Δt·√K and δ = Δt·D any analysis accepts (every command
/// refuses larger ones): past 1e8, Ω² > 1/ε, `1 + Ω²` rounds to `Ω²` and every
/// method is at its Ω → ∞ limit in double precision, so nothing new is learnt;
/// far past it the steps overflow (an explicit s-stage step forms Ω^s).
///
/// ```
/// use steplab::analysis::internals::SCALED_MAX;
/// use steplab::analysis::spectrum;
/// use steplab::method::Method;
///
/// let be: Method = "backward-euler".parse().unwrap();
/// let s = spectrum(&be, SCALED_MAX, 0.0).unwrap();
/// assert!(s.spectral_radius < 2.0 / SCALED_MAX); // 1/√(1 + Ω²)
/// ```
pub const SCALED_MAX: f64 = 1e8;

/// `ρ∞ = lim ρ(G(Ω, 0))` as Ω → ∞ (unresolved stiff modes, Δt ≫ T): ρ of
/// `G(OMEGA_INFINITY, 0)` with coalescing eigenvalues merged into their
/// mean (see `merge_clusters`), since the roots of the α family meet at
/// `−ρ∞` and split by `ε^{1/3}` under round-off. Meaningful for methods stable
/// at every Ω; for others it is the (large) ρ at 1e8. NaN when the step fails.
///
/// ```
/// use steplab::analysis::rho_infinity;
/// use steplab::method::Method;
///
/// // Backward Euler annihilates stiff modes; the trapezoidal rule keeps them.
/// let be: Method = "backward-euler".parse().unwrap();
/// let tr: Method = "trapezoidal".parse().unwrap();
/// assert!(rho_infinity(&be) < 1e-7); // 1/Ω at Ω = 1e8
/// assert!((rho_infinity(&tr) - 1.0).abs() < 1e-12);
/// let ga: Method = "generalized-alpha:rho=0.5".parse().unwrap();
/// assert!((rho_infinity(&ga) - 0.5).abs() < 1e-6);
/// ```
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
