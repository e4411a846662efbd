//! The exact solution of the linear test equation, for comparison.

use super::linearise::{Mat2, amplification_matrix};
use crate::math;
use crate::method::{Integrator, XV};
use crate::model::{LinearForce, StepError};

/// The exact one-step propagator `e^{A·Δt}` of `x'' = −K·x − D·v` in terms of
/// `Ω = Δt·√K` and `δ = Δt·D`: with `M = [[0, 1], [−Ω², −δ]]`, `s = −δ/2` and
/// `q² = δ²/4 − Ω²`,
///
/// `e^M = e^s·(C·I + S·(M − s·I))`, where `C = cosh q`, `S = sinh q / q`
/// (overdamped, `q² > 0`), `C = cos p`, `S = sin p / p` with `p² = −q²`
/// (underdamped), and `C = S = 1` (critical).
///
/// Overdamped with `q ≥ 1`, the products are formed from the two decaying
/// exponentials `e^{s±q}` instead (`e^s·cosh q` overflows to `0·∞` once
/// `q > 710`, e.g. `D = 1000` over 1.5 s), with `s + q = −Ω²/(δ/2 + q)`
/// free of cancellation.
pub fn exact_propagator(omega: f64, delta: f64) -> Mat2 {
    let s = -0.5 * delta;
    let q2 = 0.25 * delta * delta - omega * omega;
    if q2 >= 1.0 {
        // With r = δ/2 + q and q − δ/2 = −Ω²/r: e^s·(C ± S·δ/2) without cancellation.
        let q = q2.sqrt();
        let r = 0.5 * delta + q;
        let w2 = omega * omega;
        let slow = math::exp(-w2 / r);
        let fast = math::exp(s - q);
        let es = 0.5 * (slow - fast) / q;
        return [
            [0.5 * (slow * r - fast * w2 / r) / q, es],
            [-es * w2, 0.5 * (fast * r - slow * w2 / r) / q],
        ];
    }
    let (c, sq) = if q2 > 0.0 {
        let q = q2.sqrt();
        (math::cosh(q), math::sinh(q) / q)
    } else if q2 < 0.0 {
        let p = (-q2).sqrt();
        (math::cos(p), math::sin(p) / p)
    } else {
        (1.0, 1.0)
    };
    let e = math::exp(s);
    // M − s·I = [[−s, 1], [−Ω², −δ − s]] = [[δ/2, 1], [−Ω², −δ/2]].
    [
        [e * (c + sq * 0.5 * delta), e * sq],
        [-e * sq * omega * omega, e * (c - sq * 0.5 * delta)],
    ]
}

/// True when the exact motion oscillates: `δ < 2Ω` (`D² < 4K`).
pub fn exact_oscillates(omega: f64, delta: f64) -> bool {
    delta < 2.0 * omega
}

/// The one-step error of `G` against the exact propagator in the natural
/// units of the motion: `max_ij |S⁻¹(G − e^{AΔt})S|_ij` with
/// `S = diag(1, ω)`, `ω = max(Ω, δ)` (1 when both vanish).
///
/// The scaling makes the error `O(ω^{p+1})` for a method of order `p`:
/// without it `x` and `v = dx/dt` are in different units and `A`'s entries
/// (1 and Ω²) scale differently, mixing orders.
pub fn step_error(g: &Mat2, omega: f64, delta: f64) -> f64 {
    let e = exact_propagator(omega, delta);
    let w = if omega.max(delta) > 0.0 {
        omega.max(delta)
    } else {
        1.0
    };
    let s = [1.0, w];
    let mut err = 0.0_f64;
    for i in 0..2 {
        for j in 0..2 {
            err = err.max(((g[i][j] - e[i][j]) * s[j] / s[i]).abs());
        }
    }
    err
}

/// The map `(x₀, v₀) ↦ (x₁, v₁)` of one step from consistent start data, in
/// `(x, v)`: `G` itself for a method on `(x, v)`; for any other state (larger,
/// or Störmer's `(x_n, x_{n−1})`), the
/// method's start (which fills the carried acceleration or history from
/// `(x₀, v₀)`), one step, and the read-back of `(x, v)`, with Δt = 1 on
/// `a = −Ω²x − δv`. What [`step_error`] compares with `e^{AΔt}`.
pub fn one_step_map<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
) -> Result<Mat2, StepError> {
    let g = amplification_matrix(method, omega, delta)?;
    if method.layout() == XV
        && let Some(m) = g.mat2()
    {
        return Ok(m);
    }
    let force = LinearForce::spring(omega * omega, delta);
    let mut p = [[0.0; 2]; 2];
    for (j, (x0, v0)) in [(1.0, 0.0), (0.0, 1.0)].into_iter().enumerate() {
        let mut state = method.start(&force, x0, v0, 0.0, 1.0);
        method.step(&force, &mut state, 1.0)?;
        let (x, v) = method.observe(&force, &state, 1.0);
        p[0][j] = x;
        p[1][j] = v;
    }
    Ok(p)
}
