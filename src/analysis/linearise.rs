//! The amplification matrix `G` of one step, obtained by stepping basis vectors.
//!
//! On `a = −K·x − D·v` a step is linear, `q₊ = G·q` with `q = (x, v)`. Column
//! `j` of `G` is the step applied to the basis vector `e_j`; no separate
//! formula for `G` exists anywhere.

use faer::Mat;

use crate::method::{Integrator, State};
use crate::model::{Force, LaneSprings, LinearForce, StepError, VecN, Vector};

/// A 2×2 matrix, row-major: `m[i][j]`.
pub type Mat2 = [[f64; 2]; 2];

/// `G(Ω, δ)` for one degree of freedom: one step with Δt = 1 on
/// `a = −Ω²·x − δ·v` (so `Ω = Δt·√K`, `δ = Δt·D`), on the method's own
/// variables `(x, v)`.
#[inline]
pub fn amplification_matrix<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
) -> Result<Mat2, StepError> {
    let force = LinearForce::spring(omega * omega, delta);
    let mut g = [[0.0; 2]; 2];
    for (j, (x, v)) in [(1.0, 0.0), (0.0, 1.0)].into_iter().enumerate() {
        let mut state = State::new(x, v, 0.0);
        method.step(&force, &mut state, 1.0)?;
        g[0][j] = state.x;
        g[1][j] = state.v;
    }
    Ok(g)
}

/// `G(Ω_l, δ_l)` for `L` points at once: the same step code on [`VecN`];
/// `g[i][j].0[l]` is entry `(i, j)` of point `l`'s matrix.
#[inline]
pub fn amplification_matrices<M: Integrator + ?Sized, const L: usize>(
    method: &M,
    omega: &[f64; L],
    delta: &[f64; L],
) -> Result<[[VecN<L>; 2]; 2], StepError> {
    let force = LaneSprings {
        k: std::array::from_fn(|l| omega[l] * omega[l]),
        d: *delta,
    };
    let (one, zero) = (VecN([1.0; L]), VecN([0.0; L]));
    let mut g = [[zero; 2]; 2];
    for (j, (x, v)) in [(one, zero), (zero, one)].into_iter().enumerate() {
        let mut state = State::new(x, v, 0.0);
        method.step(&force, &mut state, 1.0)?;
        g[0][j] = state.x;
        g[1][j] = state.v;
    }
    Ok(g)
}

/// `G` for any linear force on any dimension: the `2n × 2n` matrix of one step
/// of length `dt` on the state `(x, v)` (positions first), where `n` is the
/// dimension of `zero` (the zero vector of the problem).
///
/// The force must be linear (homogeneous) for `G` to mean anything.
pub fn amplification_matrix_n<M, V, F>(
    method: &M,
    force: &F,
    zero: &V,
    dt: f64,
) -> Result<Mat<f64>, StepError>
where
    M: Integrator + ?Sized,
    V: Vector,
    F: Force<V>,
{
    let n = zero.dim();
    let mut g = Mat::<f64>::zeros(2 * n, 2 * n);
    for j in 0..2 * n {
        let (mut x, mut v) = (zero.clone(), zero.clone());
        if j < n {
            x.set_component(j, 1.0);
        } else {
            v.set_component(j - n, 1.0);
        }
        let mut state = State::new(x, v, 0.0);
        method.step(force, &mut state, dt)?;
        for i in 0..n {
            g[(i, j)] = state.x.component(i);
            g[(n + i, j)] = state.v.component(i);
        }
    }
    Ok(g)
}
