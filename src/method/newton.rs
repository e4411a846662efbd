//! The one implicit solve every implicit method here shares.
//!
//! Backward Euler and the trapezoidal rule (unknown `v₊`) and Newmark
//! (unknown `a₊`) all have the form
//!
//! ```text
//! u = b + s·a(x̂ + cx·u, v̂ + cv·u, t)
//! ```
//!
//! Newton's method on `R(u) = u − b − s·a(…)` needs
//! `∂R/∂u = I − s·cx·∂a/∂x − s·cv·∂a/∂v`, which [`Force::solve_linearised`] inverts.

use crate::model::{Force, StepError, Vector};

/// Most Newton iterations before a step is declared failed.
pub const MAX_NEWTON_ITERATIONS: usize = 50;
/// Newton stops when the update is below this, relative to the unknown.
pub const NEWTON_RELATIVE_TOLERANCE: f64 = 1e-13;

/// The coefficients of one implicit equation `u = b + s·a(x̂ + cx·u, v̂ + cv·u, t)`.
pub(crate) struct ImplicitStage<'a, V> {
    pub x_hat: &'a V,
    pub cx: f64,
    pub v_hat: &'a V,
    pub cv: f64,
    pub b: &'a V,
    pub s: f64,
    pub t: f64,
}

/// The end state an [`ImplicitStage`]'s solution defines.
pub(crate) struct StageSolution<V> {
    /// The unknown `u` itself (more accurate than `a` where `x̂ + cx·u` cancels).
    pub u: V,
    pub x: V,
    pub v: V,
    /// `a(x, v, t)` evaluated at the solution (reused by the next step).
    pub a: V,
}

impl<V: Vector> ImplicitStage<'_, V> {
    #[inline(always)]
    fn end_state(&self, u: &V) -> (V, V) {
        (
            self.x_hat.plus(&[(self.cx, u)]),
            self.v_hat.plus(&[(self.cv, u)]),
        )
    }

    /// Solves the stage by Newton's method from `guess` (ignored for a linear force).
    ///
    /// For a linear force one iteration is exact, so exactly one is taken
    /// (no convergence test that round-off at large stiffness could fail),
    /// with one force evaluation: the force at the solution is `(u − b)/s`.
    /// When the unknown does not enter the force (`cx = 0` and a velocity-free
    /// force) the equation is explicit and takes one evaluation.
    #[inline(always)]
    pub fn solve<F: Force<V>>(&self, force: &F, guess: V) -> Result<StageSolution<V>, StepError> {
        if self.cx == 0.0 && force.is_velocity_free() {
            let a = force.accel(self.x_hat, self.v_hat, self.t);
            let u = self.b.plus(&[(self.s, &a)]);
            let (x, v) = self.end_state(&u);
            return Ok(StageSolution { u, x, v, a });
        }
        let linear = force.is_linear();
        // For a linear force, Newton from u = 0 is the direct solve
        // u = J⁻¹·(b + s·a(x̂, v̂)): one division, no difference of large
        // numbers (a predictor guess of size Ω² would cancel against the
        // update and cost digits at large stiffness).
        let mut u = if linear { guess.zeros_like() } else { guess };
        let mut converged = false;
        for iteration in 0..=MAX_NEWTON_ITERATIONS {
            let (x, v) = self.end_state(&u);
            let a = force.accel(&x, &v, self.t);
            if converged {
                return Ok(StageSolution { u, x, v, a });
            }
            if iteration == MAX_NEWTON_ITERATIONS {
                break;
            }
            let residual = u.plus(&[(-1.0, self.b), (-self.s, &a)]);
            let du = force.solve_linearised(
                &x,
                &v,
                self.t,
                self.s * self.cx,
                self.s * self.cv,
                &residual,
            )?;
            u.axpy(-1.0, &du);
            if linear && self.s != 0.0 {
                // The equation itself gives the new force, a = (u − b)/s: no
                // second evaluation (half the evaluations of a step with a
                // cached start), and no stiffness times the round-off of x̂ + cx·u.
                let (x, v) = self.end_state(&u);
                let a = u.plus(&[(-1.0, self.b)]).scaled(1.0 / self.s);
                return Ok(StageSolution { u, x, v, a });
            }
            converged = linear
                || du.norm_inf() <= NEWTON_RELATIVE_TOLERANCE * u.norm_inf().max(f64::MIN_POSITIVE);
            if !u.is_finite() {
                break;
            }
        }
        Err(StepError::NoConvergence {
            iterations: MAX_NEWTON_ITERATIONS,
        })
    }
}

/// The most stages whose per-component systems [`coupled_stages`] solves on the stack.
const SMALL: usize = 4;

/// Solves `m·y = r` for the leading `s × s` block in place (`r` becomes `y`),
/// by Gaussian elimination with partial pivoting; a zero pivot leaves
/// infinities or NaN, which the caller reports as a singular step.
#[inline]
fn solve_small(m: &mut [[f64; SMALL]; SMALL], r: &mut [f64; SMALL], s: usize) {
    for col in 0..s {
        let pivot = (col..s)
            .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
            .unwrap_or(col);
        m.swap(col, pivot);
        r.swap(col, pivot);
        for row in col + 1..s {
            let factor = m[row][col] / m[col][col];
            let (upper, lower) = m.split_at_mut(row);
            for (e, p) in lower[0][col..s].iter_mut().zip(&upper[col][col..s]) {
                *e -= factor * p;
            }
            r[row] -= factor * r[col];
        }
    }
    for row in (0..s).rev() {
        let mut sum = r[row];
        for j in row + 1..s {
            sum -= m[row][j] * r[j];
        }
        r[row] = sum / m[row][row];
    }
}

/// Solves the coupled stages of a fully implicit Runge–Kutta method on
/// `q' = (v, a(x, v, t))` by simplified Newton (the force Jacobians taken once,
/// at `(x, v, t)`; exact in one iteration for a linear force, started from
/// `K = 0` so that it is the direct solve).
///
/// With `V_i = v + Δt·Σ_j a_ij·K_j` and `X_i = x + Δt·Σ_j a_ij·V_j`, the
/// unknowns `K_i = a(X_i, V_i, t + c_iΔt)` have the Newton matrix with blocks
/// `δ_ij·I − Δt²·(A²)_ij·∂a/∂x − Δt·a_ij·∂a/∂v`, one `sn × sn` LU (faer) per step.
/// Returns the stage velocities `V_i` and accelerations `K_i`.
pub(crate) fn coupled_stages<V: Vector, F: Force<V>>(
    force: &F,
    x: &V,
    v: &V,
    t: f64,
    dt: f64,
    a: &[Vec<f64>],
    c: &[f64],
) -> Result<(Vec<V>, Vec<V>), StepError> {
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    let s = c.len();
    let n = x.dim();
    let (jx, jv) = force.jacobians(x, v, t).ok_or(StepError::NoJacobian)?;
    let a2 = |i: usize, j: usize| (0..s).map(|k| a[i][k] * a[k][j]).sum::<f64>();
    // Diagonal Jacobians (independent components, the lanes of a sweep) give
    // n independent s×s systems: solved one by one, so that a component's
    // result does not depend on its neighbours, bit for bit.
    let diagonal =
        (0..n).all(|p| (0..n).all(|q| p == q || (jx[(p, q)] == 0.0 && jv[(p, q)] == 0.0)));
    let entry = |p: usize, q: usize, i: usize, j: usize| {
        let identity = if i == j && p == q { 1.0 } else { 0.0 };
        identity - dt * dt * a2(i, j) * jx[(p, q)] - dt * a[i][j] * jv[(p, q)]
    };
    // Up to SMALL stages with diagonal Jacobians: each component's system on
    // the stack, by Gaussian elimination (no allocation; faer's LU and its
    // matrices were two thirds of Gauss–Legendre's time in a sweep).
    let small = diagonal && s <= SMALL;
    let lus: Vec<_> = if small {
        Vec::new()
    } else if diagonal {
        (0..n)
            .map(|p| Mat::<f64>::from_fn(s, s, |i, j| entry(p, p, i, j)).partial_piv_lu())
            .collect()
    } else {
        let full =
            Mat::<f64>::from_fn(s * n, s * n, |r, col| entry(r % n, col % n, r / n, col / n));
        vec![full.partial_piv_lu()]
    };
    // Solves the Newton system for `rhs[i][p]` (stage i, component p) in place.
    let solve = |rhs: &mut [V]| {
        if small {
            // `entry(p, p, i, j)`, with A² and the component's Jacobians read once.
            let mut a2s = [[0.0; SMALL]; SMALL];
            for (i, row) in a2s.iter_mut().enumerate().take(s) {
                for (j, e) in row.iter_mut().enumerate().take(s) {
                    *e = a2(i, j);
                }
            }
            for p in 0..n {
                let (jxp, jvp) = (jx[(p, p)], jv[(p, p)]);
                let mut m = [[0.0; SMALL]; SMALL];
                let mut r = [0.0; SMALL];
                for i in 0..s {
                    for j in 0..s {
                        let identity = if i == j { 1.0 } else { 0.0 };
                        m[i][j] = identity - dt * dt * a2s[i][j] * jxp - dt * a[i][j] * jvp;
                    }
                    r[i] = rhs[i].component(p);
                }
                solve_small(&mut m, &mut r, s);
                for (i, ri) in r.iter().enumerate().take(s) {
                    rhs[i].set_component(p, *ri);
                }
            }
        } else {
            let mut column = Mat::<f64>::from_fn(s * n, 1, |r, _| rhs[r / n].component(r % n));
            if diagonal {
                for (p, lu) in lus.iter().enumerate() {
                    let mut part = Mat::<f64>::from_fn(s, 1, |i, _| column[(i * n + p, 0)]);
                    lu.solve_in_place(part.as_mut());
                    for i in 0..s {
                        column[(i * n + p, 0)] = part[(i, 0)];
                    }
                }
            } else {
                lus[0].solve_in_place(column.as_mut());
            }
            for (r, value) in column.col(0).iter().enumerate() {
                rhs[r / n].set_component(r % n, *value);
            }
        }
    };
    // V_i = v + Δt·Σ_j a_ij·K_j, X_i = x + Δt·Σ_j a_ij·V_j (as `plus` sums).
    let stage_values = |k: &[V]| -> (Vec<V>, Vec<V>) {
        let vs: Vec<V> = (0..s)
            .map(|i| {
                let mut vi = v.clone();
                for (j, kj) in k.iter().enumerate() {
                    vi.axpy(dt * a[i][j], kj);
                }
                vi
            })
            .collect();
        let xs: Vec<V> = (0..s)
            .map(|i| {
                let mut xi = x.clone();
                for (j, vj) in vs.iter().enumerate() {
                    xi.axpy(dt * a[i][j], vj);
                }
                xi
            })
            .collect();
        (xs, vs)
    };
    let linear = force.is_linear();
    let mut k: Vec<V> = if linear {
        vec![x.zeros_like(); s]
    } else {
        vec![force.accel(x, v, t); s]
    };
    for _ in 0..MAX_NEWTON_ITERATIONS {
        let (xs, vs) = stage_values(&k);
        let mut rhs: Vec<V> = (0..s)
            .map(|i| {
                let f = force.accel(&xs[i], &vs[i], t + c[i] * dt);
                k[i].plus(&[(-1.0, &f)])
            })
            .collect();
        solve(&mut rhs);
        let (mut step, mut size) = (0.0_f64, 0.0_f64);
        for (ki, du) in k.iter_mut().zip(&rhs) {
            for p in 0..n {
                let du = du.component(p);
                let value = ki.component(p) - du;
                ki.set_component(p, value);
                step = step.max(du.abs());
                size = size.max(value.abs());
            }
        }
        if !(step.is_finite() && size.is_finite()) {
            return Err(StepError::Singular);
        }
        if linear || step <= NEWTON_RELATIVE_TOLERANCE * size.max(f64::MIN_POSITIVE) {
            let (_, vs) = stage_values(&k);
            return Ok((vs, k));
        }
    }
    Err(StepError::NoConvergence {
        iterations: MAX_NEWTON_ITERATIONS,
    })
}
