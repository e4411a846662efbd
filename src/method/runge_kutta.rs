//! Explicit Runge–Kutta methods on the first-order system `q' = (v, a(x, v, t))`:
//! forward Euler (one stage), Kutta's third-order method and classical RK4.

use super::{Integrator, MethodInfo, Solve, State};
use crate::model::{Force, StepError, Vector};

/// An explicit Runge–Kutta method with `S` stages, given by its Butcher tableau.
///
/// Stage `i` evaluates `k_i = f(q + Δt·Σ_{j<i} a_ij k_j, t + c_i Δt)`;
/// the step is `q₊ = q + Δt·Σ b_i k_i`. Applied to `q' = λq` this gives the
/// stability polynomial `R(z) = 1 + z·bᵀ(I − zA)⁻¹𝟙`, which is all the
/// analysis sees (through the step, never through `R`).
#[derive(Clone, Debug)]
pub struct ExplicitRk<const S: usize> {
    /// Name the method is known by.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Order of accuracy.
    pub order: u32,
    /// Strictly lower-triangular coupling coefficients `a_ij`.
    pub a: [[f64; S]; S],
    /// Weights `b_i`.
    pub b: [f64; S],
    /// Nodes `c_i`.
    pub c: [f64; S],
}

/// Forward Euler, `q₊ = q + Δt·f(q)`: the one-stage Runge–Kutta method.
pub const FORWARD_EULER: ExplicitRk<1> = ExplicitRk {
    name: "forward-euler",
    description: "q₊ = q + Δt·f(q); unconditionally unstable on oscillation",
    order: 1,
    a: [[0.0]],
    b: [1.0],
    c: [0.0],
};

/// Kutta's third-order method (b = 1/6, 2/3, 1/6).
pub const RK3: ExplicitRk<3> = ExplicitRk {
    name: "rk3",
    description: "Kutta's third-order Runge–Kutta method",
    order: 3,
    a: [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [-1.0, 2.0, 0.0]],
    b: [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 1.0],
};

/// The classical fourth-order Runge–Kutta method.
pub const RK4: ExplicitRk<4> = ExplicitRk {
    name: "rk4",
    description: "classical fourth-order Runge–Kutta method",
    order: 4,
    a: [
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
};

impl<const S: usize> Integrator for ExplicitRk<S> {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: self.name.to_string(),
            family: "runge-kutta",
            solve: Solve::Explicit,
            symplectic: false,
            order: self.order,
            description: self.description.to_string(),
        }
    }

    #[inline]
    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError> {
        // k_i = (kx_i, kv_i) = (v_i, a(x_i, v_i)).
        let mut kx: [V; S] = std::array::from_fn(|_| state.x.zeros_like());
        let mut kv: [V; S] = std::array::from_fn(|_| state.x.zeros_like());
        for i in 0..S {
            let mut xi = state.x.clone();
            let mut vi = state.v.clone();
            for j in 0..i {
                let aij = self.a[i][j];
                if aij != 0.0 {
                    xi.axpy(dt * aij, &kx[j]);
                    vi.axpy(dt * aij, &kv[j]);
                }
            }
            kv[i] = match (i, state.accel.take()) {
                // The first stage is a(x_n, v_n): reuse it when the caller has it.
                (0, Some(a)) => a,
                _ => force.accel(&xi, &vi, state.t + self.c[i] * dt),
            };
            kx[i] = vi;
        }
        for i in 0..S {
            state.x.axpy(dt * self.b[i], &kx[i]);
            state.v.axpy(dt * self.b[i], &kv[i]);
        }
        state.t += dt;
        Ok(())
    }
}
