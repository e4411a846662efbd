//! Eigenvalues of amplification matrices: closed form for 2×2 (a few
//! nanoseconds, what sweeps need), a dense QR iteration beyond
//! ([`eigenvalues`]), with the two rules that keep larger states honest:
//!
//! - **Clusters.** A perturbation ε of a matrix moves a `k`-fold defective
//!   eigenvalue by `ε^{1/k}` (a triple root by 6e-6 at ε = 2e-16), but the
//!   mean of the cluster only by `O(ε)`. Eigenvalues closer than
//!   [`CLUSTER_FACTOR`]`·ε^{1/k}·s` to each other (`k` the size of the
//!   group they would form; `s = max(1, max|b_ij|)` of the balanced matrix) are reported as their mean: where the roots of
//!   generalized-α meet at `−ρ∞` as Ω → ∞, ρ comes out as ρ∞, not ρ∞ ± 1e-5.
//! - **The rigid-body root.** At K = 0 one eigenvalue is exactly 1 (nothing
//!   pulls `x` back). [`deflated_eigenvalues`] divides the characteristic
//!   polynomial by `(λ − 1)` once and returns the roots of the quotient, so a
//!   root near 1 (the velocity's decay `1 − δ` at small δ) is not spoiled by
//!   its coalescence with the rigid one.

use crate::linalg::{Matrix, eigenvalues};
use crate::math;
use num_complex::Complex64;

use super::linearise::{Amplification, MAX_STATE, Mat2};

/// `det m = m₀₀·m₁₁ − m₀₁·m₁₀`.
#[inline]
pub fn det2(m: &Mat2) -> f64 {
    m[0][0] * m[1][1] - m[0][1] * m[1][0]
}

/// A 2×2 discriminant this small relative to its terms is a double root (see [`Eig2::new`]).
pub const DOUBLE_ROOT_RELATIVE: f64 = 64.0 * f64::EPSILON;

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
    ///
    /// A double root moves by `√ε` under a perturbation `ε` of `G`, so a
    /// discriminant within round-off of zero, `|disc| ≤ DOUBLE_ROOT_RELATIVE·s`
    /// with `s = (τ/2)² + ((a − d)/2)² + |b·c|` (the size of the terms it is
    /// made of), is a double real root: on the critical line δ = 2Ω the pair
    /// is real, not complex with |Im λ| ≈ 1e-9 and an absurd damping ratio.
    ///
    /// Where those squares overflow (entries past about 1e154) the matrix is
    /// scaled by a power of two first, which changes no digit.
    #[inline]
    pub fn new(m: &Mat2) -> Self {
        let (e, scale_overflows) = Self::unscaled(m);
        if scale_overflows { Self::scaled(m) } else { e }
    }

    /// The eigenvalues, and whether the size of the discriminant's terms
    /// overflowed (a finite matrix whose double-root test is void).
    #[inline]
    fn unscaled(m: &Mat2) -> (Self, bool) {
        let [[a, b], [c, d]] = *m;
        let half_trace = 0.5 * (a + d);
        let half_diff = 0.5 * (a - d);
        let disc = half_diff * half_diff + b * c;
        let scale = half_trace * half_trace + half_diff * half_diff + (b * c).abs();
        let scale_overflows = !scale.is_finite() && m.iter().flatten().all(|x| x.is_finite());
        let double = disc.abs() <= DOUBLE_ROOT_RELATIVE * scale;
        // Branch-free selects, so that lanes vectorise.
        let disc = if double { 0.0 } else { disc };
        let root = disc.abs().sqrt();
        let big = half_trace + root.copysign(half_trace);
        let small = if big != 0.0 { det2(m) / big } else { 0.0 };
        let e = Eig2 {
            half_trace,
            root,
            real: disc >= 0.0,
            big,
            small,
        };
        (e, scale_overflows)
    }

    /// [`Eig2::new`] of `m / 2^k`, `2^k` the power of two at `m`'s largest
    /// entry, scaled back.
    #[cold]
    fn scaled(m: &Mat2) -> Self {
        let largest = m.iter().flatten().fold(0.0_f64, |l, x| l.max(x.abs()));
        // The exponent bits alone: the power of two at or below `largest`.
        let power = f64::from_bits(largest.to_bits() & 0x7ff0_0000_0000_0000);
        let (e, _) = Self::unscaled(&m.map(|row| row.map(|x| x / power)));
        Eig2 {
            half_trace: e.half_trace * power,
            root: e.root * power,
            real: e.real,
            big: e.big * power,
            small: e.small * power,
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
            math::hypot(self.half_trace, self.root)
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
    if sq.is_finite() {
        sq.sqrt()
    } else {
        math::norm(l)
    }
}

/// Eigenvalues closer than `CLUSTER_FACTOR·ε^{1/k}·scale` form a cluster (see the module docs).
pub const CLUSTER_FACTOR: f64 = 16.0;

/// Replaces each cluster of eigenvalues by its mean (see the module docs);
/// `scale` is `max(1, max|g_ij|)`. Largest clusters first: for `k` from `n`
/// down to 2, any `k` or more not yet merged that lie within
/// `CLUSTER_FACTOR·ε^{1/k}·scale` of one of them form a cluster.
pub fn merge_clusters(eigenvalues: &mut [Complex64], scale: f64) {
    let n = eigenvalues.len();
    let mut merged = vec![false; n];
    for k in (2..=n).rev() {
        let radius = CLUSTER_FACTOR * math::powf(f64::EPSILON, 1.0 / k as f64) * scale;
        for i in 0..n {
            if merged[i] {
                continue;
            }
            let members: Vec<usize> = (0..n)
                .filter(|&j| !merged[j] && math::norm(eigenvalues[j] - eigenvalues[i]) <= radius)
                .collect();
            if members.len() >= k {
                let mean = members.iter().map(|&j| eigenvalues[j]).sum::<Complex64>()
                    / members.len() as f64;
                for &j in &members {
                    eigenvalues[j] = mean;
                    merged[j] = true;
                }
            }
        }
    }
}

impl Amplification {
    /// The eigenvalues of `G`: closed form for 2×2; beyond, the QR
    /// iteration's on the balanced matrix with coalescing roots merged,
    /// ordered by decreasing modulus (then by imaginary part, positive first).
    ///
    /// Symplectic Euler's at Ω = 1 lie on the unit circle, at
    /// `λ = (2 − Ω² ± iΩ√(4 − Ω²))/2`:
    ///
    /// ```
    /// use steplab::analysis::amplification_matrix;
    /// use steplab::method::Method;
    ///
    /// let se: Method = "symplectic-euler".parse().unwrap();
    /// let l = amplification_matrix(&se, 1.0, 0.0).unwrap().eigenvalues();
    /// assert!((l[0].re - 0.5).abs() < 1e-15 && (l[0].im - 0.75f64.sqrt()).abs() < 1e-15);
    /// assert!((l[1].im + 0.75f64.sqrt()).abs() < 1e-15);
    /// ```
    pub fn eigenvalues(&self) -> Vec<Complex64> {
        eigenvalues_of(self)
    }

    /// `ρ(G) = max |λ|` of [`Amplification::eigenvalues`] (closed form for 2×2).
    ///
    /// Forward Euler's is `√(1 + Ω²)` on the undamped oscillator:
    ///
    /// ```
    /// use steplab::analysis::amplification_matrix;
    /// use steplab::method::Method;
    ///
    /// let fe: Method = "forward-euler".parse().unwrap();
    /// let rho = amplification_matrix(&fe, 0.5, 0.0).unwrap().spectral_radius();
    /// assert!((rho - 1.25f64.sqrt()).abs() < 1e-15);
    /// ```
    pub fn spectral_radius(&self) -> f64 {
        match self.mat2() {
            Some(m) => Eig2::new(&m).spectral_radius(),
            None => spectral_radius(&eigenvalues_of(self)),
        }
    }
}

/// The eigenvalues of `G`: [`Eig2`] for 2×2; the QR iteration with clusters
/// merged beyond, ordered by decreasing modulus (then by imaginary part, positive first).
pub fn eigenvalues_of(g: &Amplification) -> Vec<Complex64> {
    if let Some(m) = g.mat2() {
        return Eig2::new(&m).eigenvalues().to_vec();
    }
    let b = balanced(g);
    let mut eig = match eigenvalues(&b) {
        Ok(e) => e,
        Err(_) => vec![Complex64::new(f64::NAN, 0.0); g.size()],
    };
    // The balanced matrix's entries are the scale of the round-off: G's own
    // reach Ω² in the acceleration's row and would merge distinct roots.
    let scale = (0..b.nrows())
        .flat_map(|i| (0..b.ncols()).map(move |j| (i, j)))
        .fold(1.0_f64, |m, (i, j)| m.max(b[(i, j)].abs()));
    merge_clusters(&mut eig, scale);
    sort_eigenvalues(&mut eig);
    eig
}

/// `D⁻¹·G·D` with `D` diagonal in powers of two (Parlett–Reinsch balancing, as
/// LAPACK's `gebal`): the same eigenvalues exactly, rows and columns of equal
/// norm. Without it the mixed units of `(x, v, a)` (entries from Δt to Ω²)
/// make `G` far from normal and cost its eigenvalues digits: ρ = 1 + 6e-13
/// instead of 1 for generalized-α with ρ∞ = 1 at Ω = 40.
pub fn balanced(g: &Amplification) -> Matrix {
    let n = g.size();
    let mut m = g.to_matrix();
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| m[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| m[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let mut f = 1.0;
            let (mut c2, mut r2) = (c, r);
            while c2 < r2 / 2.0 {
                c2 *= 2.0;
                r2 /= 2.0;
                f *= 2.0;
            }
            while c2 >= r2 * 2.0 {
                c2 /= 2.0;
                r2 *= 2.0;
                f /= 2.0;
            }
            if (c2 + r2) < 0.95 * (c + r) {
                changed = true;
                for k in 0..n {
                    m[(i, k)] /= f;
                    m[(k, i)] *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    m
}

/// Decreasing modulus, then positive imaginary part first: a fixed order for output.
pub fn sort_eigenvalues(eig: &mut [Complex64]) {
    eig.sort_by(|a, b| {
        modulus(b)
            .total_cmp(&modulus(a))
            .then(b.im.total_cmp(&a.im))
            .then(b.re.total_cmp(&a.re))
    });
}

/// The coefficients `c₀ … c_{m−1}` of `det(λI − G) = λ^m + c_{m−1}λ^{m−1} + … + c₀`
/// (Faddeev–LeVerrier: `M_k = G·M_{k−1} + c_{m−k+1}·I`, `c_{m−k} = −tr(G·M_k)/k`).
pub fn characteristic_polynomial(g: &Amplification) -> Vec<f64> {
    let m = g.size();
    let mut c = vec![0.0; m + 1];
    c[m] = 1.0;
    let mut prev = [[0.0; MAX_STATE]; MAX_STATE];
    for k in 1..=m {
        // M_k = G·M_{k−1} + c_{m−k+1}·I
        let mut mk = [[0.0; MAX_STATE]; MAX_STATE];
        for i in 0..m {
            for j in 0..m {
                mk[i][j] = (0..m).map(|l| g[i][l] * prev[l][j]).sum::<f64>();
            }
            mk[i][i] += c[m - k + 1];
        }
        let trace: f64 = (0..m)
            .map(|i| (0..m).map(|l| g[i][l] * mk[l][i]).sum::<f64>())
            .sum();
        c[m - k] = -trace / k as f64;
        prev = mk;
    }
    c.truncate(m);
    c
}

/// The roots of the monic `λ^n + c_{n−1}λ^{n−1} + … + c₀` (`c` low order first):
/// closed form for degree 1 and 2 (no cancellation), the QR iteration on the
/// companion matrix beyond.
pub fn polynomial_roots(c: &[f64]) -> Vec<Complex64> {
    match c.len() {
        0 => vec![],
        1 => vec![Complex64::new(-c[0], 0.0)],
        2 => Eig2::new(&[[-c[1], -c[0]], [1.0, 0.0]])
            .eigenvalues()
            .to_vec(),
        n => {
            let companion = Matrix::from_fn(n, n, |i, j| {
                if i == 0 {
                    -c[n - 1 - j]
                } else if i == j + 1 {
                    1.0
                } else {
                    0.0
                }
            });
            let mut roots =
                eigenvalues(&companion).unwrap_or_else(|_| vec![Complex64::new(f64::NAN, 0.0); n]);
            let scale = c.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
            merge_clusters(&mut roots, scale);
            roots
        }
    }
}

/// The eigenvalues of `G` at K = 0 with one copy of the rigid-body root 1
/// removed: the roots of `det(λI − G)/(λ − 1)` (synthetic division, the
/// remainder, zero in exact arithmetic, dropped). For 2×2 the remaining root
/// is `tr G − 1`.
pub fn deflated_eigenvalues(g: &Amplification) -> Vec<Complex64> {
    deflated_roots(g).into_iter().map(|(l, _)| l).collect()
}

/// [`deflated_eigenvalues`], each with a bound on its round-off: first-order
/// perturbation of a polynomial root, `|δλ| ≤ Σ_k δq_k·|λ|^k / |q′(λ)|`.
/// The coefficient `p_k` of `det(λI − G)` is a sum of the principal minors
/// of order `m − k`, so its round-off is at most `m·ε·C(m, k)·(m − k)!·s^(m−k)`
/// with `s = max(1, max|g_ij|)`; `q`'s coefficients are sums of `p`'s, and
/// carry the sum of their errors. Each coefficient's bound grows with the
/// power of the entries it is made of, not with `s^m` for all: at Ω = 0 and
/// a large δ an explicit method's entries are huge, and a bound of `s^m`
/// would swallow the growing root itself and call the point stable. A
/// root that is 0 in exact arithmetic (a redundant carried acceleration)
/// computes as ±ε/gap; this bound says so.
pub fn deflated_roots(g: &Amplification) -> Vec<(Complex64, f64)> {
    if let Some(m) = g.mat2() {
        // det(λI − G)/(λ − 1) = λ − (tr G − 1): the same arithmetic as below, without the lists.
        // q₀ = 1 − tr G: a sum of order-1 minors, its error of the order ε·s.
        let l = m[0][0] + m[1][1] - 1.0;
        let s = g.max_abs().max(1.0);
        let bound = 2.0 * f64::EPSILON * (2.0 * s + 1.0 + l.abs());
        return vec![(Complex64::new(l, 0.0), bound)];
    }
    let p = characteristic_polynomial(g);
    let m = p.len();
    // p(λ) = λ^m + Σ p_k λ^k = (λ − 1)·q(λ): q_{m−1} = 1, q_{k−1} = p_k + q_k.
    let mut q = vec![0.0; m];
    let mut carry = 1.0;
    for k in (1..m).rev() {
        carry += p[k];
        q[k - 1] = carry;
    }
    let q = &q[..m - 1];
    let mut roots = polynomial_roots(q);
    sort_eigenvalues(&mut roots);
    let q_errors = deflated_coefficient_errors(&p, g.max_abs().max(1.0));
    roots
        .iter()
        .enumerate()
        .map(|(i, &l)| {
            let powers: f64 = q_errors
                .iter()
                .enumerate()
                .map(|(k, e)| e * math::powi(math::norm(l), k as i32))
                .sum();
            let derivative: f64 = roots
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, r)| math::norm(l - r))
                .product();
            (l, powers / derivative.max(f64::MIN_POSITIVE))
        })
        .collect()
}

/// For a 3×3 `G` at K = 0: the deflated quadratic `λ² + q₁λ + q₀ =
/// det(λI − G)/(λ − 1)` as `[q₀, q₁]`, and the round-off bounds of both
/// (see [`deflated_roots`]); `None` for other sizes.
pub fn deflated_quadratic(g: &Amplification) -> Option<([f64; 2], [f64; 2])> {
    if g.size() != 3 {
        return None;
    }
    let p = characteristic_polynomial(g);
    let q1 = 1.0 + p[2];
    let q0 = q1 + p[1];
    let e = deflated_coefficient_errors(&p, g.max_abs().max(1.0));
    Some(([q0, q1], [e[0], e[1]]))
}

/// Round-off bounds on the coefficients `q_0 … q_{m−2}` of
/// `det(λI − G)/(λ − 1)`, from `p` (`p[k]` the coefficient of `λ^k`, monic,
/// `p.len() = m`) and the entries' size `s` (see [`deflated_roots`]).
fn deflated_coefficient_errors(p: &[f64], s: f64) -> Vec<f64> {
    let m = p.len();
    let eps = f64::EPSILON * m as f64;
    // C(m, k)·(m − k)! principal minors' terms of order m − k, each ≤ s^(m−k).
    let terms = |k: usize| -> f64 {
        let order = m - k;
        let mut count = 1.0;
        for j in 0..order {
            count *= (m - j) as f64;
        }
        count * math::powi(s, order as i32)
    };
    let mut errors = vec![0.0; m - 1];
    let (mut carried, mut sum) = (0.0, 1.0);
    for k in (1..m).rev() {
        sum += p[k];
        carried += eps * terms(k) + f64::EPSILON * sum.abs();
        errors[k - 1] = carried;
    }
    errors
}
