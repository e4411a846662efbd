//! Conserved quadratic forms of a linear step (a "modified energy").

use super::linearise::{Mat2, amplification_matrix_n};
use crate::math;
use crate::method::{Integrator, State};
use crate::model::LinearForce;

/// The symmetric positive-definite `Q` with `GᵀQG = Q`, if one exists
/// (normalised to `Q₁₁ = 1`): `qᵀQq` is then conserved exactly by every step.
///
/// With `Q = [[p, s], [s, r]]` the condition is three linear equations in
/// `(p, s, r)`; a conserved form exists when they have rank 2, and is the
/// null vector, the cross product of two of the rows. For a step with
/// `det G = 1` and a complex pair on the unit circle (symplectic Euler below
/// its limit) it exists; where the step damps or amplifies it does not.
pub fn invariant_quadratic(g: &Mat2) -> Option<Mat2> {
    let [[a, b], [c, d]] = *g;
    let rows = [
        [a * a - 1.0, 2.0 * a * c, c * c],
        [a * b, a * d + b * c - 1.0, c * d],
        [b * b, 2.0 * b * d, d * d - 1.0],
    ];
    let cross = |u: &[f64; 3], v: &[f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let norm = |v: &[f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let scale = rows
        .iter()
        .map(norm)
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    // The best-conditioned pair of rows gives the null vector.
    let n = [
        cross(&rows[0], &rows[1]),
        cross(&rows[0], &rows[2]),
        cross(&rows[1], &rows[2]),
    ]
    .into_iter()
    .max_by(|u, v| norm(u).total_cmp(&norm(v)))?;
    let size = norm(&n);
    let nontrivial = size > 1e-12 * scale * scale;
    if !nontrivial || n[0] == 0.0 {
        return None;
    }
    // Rank 2: the null vector must also satisfy the third equation.
    let residual = rows
        .iter()
        .map(|r| (r[0] * n[0] + r[1] * n[1] + r[2] * n[2]).abs())
        .fold(0.0, f64::max);
    if residual > 1e-9 * scale * size {
        return None;
    }
    let (s, r) = (n[1] / n[0], n[2] / n[0]);
    (r > 0.0 && r - s * s > 0.0).then_some([[1.0, s], [s, r]])
}

/// For a conserved `Q` and energy `E(q) = qᵀ·E·q`: the range of `E/E(q₀) − 1`
/// over the ellipse `qᵀQq = q₀ᵀQq₀` (the generalised eigenvalues of `E` w.r.t. `Q`).
///
/// The eigenvalues are those of `M = L⁻¹·E·L⁻ᵀ` with `Q = L·Lᵀ` (Cholesky),
/// `m̄ ± √(((m₁₁ − m₂₂)/2)² + m₁₂²)`: the square root of a sum of squares. The
/// quadratic formula on `det(E − μQ) = 0` subtracts two nearly equal squares
/// where `E` is nearly a multiple of `Q` (a step that conserves the energy
/// itself) and loses half the digits: a spread of 1e-8 where it is 1e-16.
pub fn energy_error_bounds(q: &Mat2, e: &Mat2, q0: [f64; 2]) -> (f64, f64) {
    let form = |m: &Mat2, x: [f64; 2]| {
        m[0][0] * x[0] * x[0] + 2.0 * m[0][1] * x[0] * x[1] + m[1][1] * x[1] * x[1]
    };
    let l11 = q[0][0].sqrt();
    let l21 = q[0][1] / l11;
    let l22 = (q[1][1] - l21 * l21).sqrt();
    // L⁻¹ = [[1/l11, 0], [−l21/(l11·l22), 1/l22]]; M = L⁻¹·E·L⁻ᵀ.
    let inv = [[1.0 / l11, 0.0], [-l21 / (l11 * l22), 1.0 / l22]];
    let row = |i: usize| {
        [
            inv[i][0] * e[0][0] + inv[i][1] * e[1][0],
            inv[i][0] * e[0][1] + inv[i][1] * e[1][1],
        ]
    };
    let (a0, a1) = (row(0), row(1));
    let m11 = a0[0] * inv[0][0] + a0[1] * inv[0][1];
    let m12 = a0[0] * inv[1][0] + a0[1] * inv[1][1];
    let m22 = a1[0] * inv[1][0] + a1[1] * inv[1][1];
    let mean = 0.5 * (m11 + m22);
    let spread = math::hypot(0.5 * (m11 - m22), m12);
    let c = form(q, q0) / form(e, q0);
    (c * (mean - spread) - 1.0, c * (mean + spread) - 1.0)
}

/// The largest `|E − E₀|/E₀` a run of `method` with step `dt` on the
/// oscillator `x'' = −K·x` from `(x₀, v₀)` can reach, where the step
/// conserves a quadratic form of its own state: `E = (v² + K·x²)/2` of the
/// observed state is a quadratic form in the method's variables (through
/// [`Integrator::observe`], linear on this force), and it ranges over the
/// invariant ellipse `qᵀQq = q₀ᵀQq₀` through the start ([`energy_error_bounds`];
/// Hairer, Lubich and Wanner, *Geometric Numerical Integration*, §I.1 and
/// §IX.3 on the modified energy of a symplectic step).
///
/// `None` when no form is conserved ([`invariant_quadratic`]: the step damps
/// or amplifies, or is past its stability limit) and for methods whose state
/// is more than `(x, v)`.
pub fn conserved_form_energy_bound<M: Integrator + ?Sized>(
    method: &M,
    k: f64,
    dt: f64,
    (x0, v0): (f64, f64),
) -> Option<f64> {
    if method.layout().len() != 2 {
        return None;
    }
    // G of the run itself (K, Δt), so that Q is in the variables the run steps.
    let force = LinearForce::spring(k, 0.0);
    let m = amplification_matrix_n(method, &force, &0.0, dt).ok()?;
    let g: Mat2 = [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]];
    let q = invariant_quadratic(&g)?;
    // P maps the method's state to the observed (x, v); E = ½·qᵀPᵀ·diag(K, 1)·Pq.
    let observe = |x: f64, v: f64| method.observe(&force, &State::new(x, v, 0.0), dt);
    let (c0, c1) = (observe(1.0, 0.0), observe(0.0, 1.0));
    let p: Mat2 = [[c0.0, c1.0], [c0.1, c1.1]];
    let entry = |i: usize, j: usize| 0.5 * (k * p[0][i] * p[0][j] + p[1][i] * p[1][j]);
    let e: Mat2 = [[entry(0, 0), entry(0, 1)], [entry(1, 0), entry(1, 1)]];
    let s0 = method.start(&force, x0, v0, 0.0, dt);
    let (lo, hi) = energy_error_bounds(&q, &e, [s0.x, s0.v]);
    Some(lo.abs().max(hi.abs()))
}

/// [`conserved_form_energy_bound`] on `x'' = −x` with `Δt = Ω`, from `(1, 0)`:
/// the bound [`energy_errors`] stays within.
pub fn modified_energy_bound<M: Integrator + ?Sized>(method: &M, omega: f64) -> Option<f64> {
    conserved_form_energy_bound(method, 1.0, omega, (1.0, 0.0))
}

/// `|E_n − E₀|/E₀` after each of `steps` steps of `Δt = Ω` on `x'' = −x` from
/// `(1, 0)`, `E = (v² + x²)/2` of the observed state; NaN from a failed step on.
pub fn energy_errors<M: Integrator + ?Sized>(method: &M, omega: f64, steps: usize) -> Vec<f64> {
    let force = LinearForce::spring(1.0, 0.0);
    let mut s = method.start(&force, 1.0, 0.0, 0.0, omega);
    let e0 = 0.5;
    let mut failed = false;
    (0..steps)
        .map(|_| {
            failed = failed || method.step(&force, &mut s, omega).is_err();
            if failed {
                return f64::NAN;
            }
            let (x, v) = method.observe(&force, &s, omega);
            ((0.5 * (x * x + v * v)) - e0).abs() / e0
        })
        .collect()
}
