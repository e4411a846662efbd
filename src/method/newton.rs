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

use crate::linalg::{Lu, Matrix};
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

/// `L` independent 2×2 systems at once (lane `l`: `m[·][·][l]·y[l] = r[l]`)
/// by Cramer's rule: `y₀ = (m₁₁r₀ − m₀₁r₁)/det`, `y₁ = (m₀₀r₁ − m₁₀r₀)/det`,
/// `det = m₀₀m₁₁ − m₀₁m₁₀`. For n = 2 it is forward stable though not
/// backward stable (Moler 1974; Higham, *Accuracy and Stability of Numerical
/// Algorithms*): the error in `y` is of elimination's order, `cond(m)·ε·|y|`,
/// which is what `G` needs (its residual can be larger; nothing here uses
/// it). Its two divisions are independent, where elimination chains three
/// (a chain that would be the longest of a Gauss–Legendre 2 step). Its
/// products of two entries overflow past entries of about 1e154 (Ω ≈ 1e77, far past the 1e8 the commands accept); a zero
/// determinant leaves infinities or NaN, which the caller reports as a
/// singular step. Each operation is a loop over the lanes of its own, which
/// the compiler turns into vector instructions.
#[inline(always)]
fn solve_two<const L: usize>(m: [[[f64; L]; 2]; 2], r: [[f64; L]; 2]) -> [[f64; L]; 2] {
    use std::array::from_fn;
    let [[m00, m01], [m10, m11]] = m;
    let det: [f64; L] = from_fn(|l| m00[l] * m11[l] - m01[l] * m10[l]);
    let y0 = from_fn(|l| (m11[l] * r[0][l] - m01[l] * r[1][l]) / det[l]);
    let y1 = from_fn(|l| (m00[l] * r[1][l] - m10[l] * r[0][l]) / det[l]);
    [y0, y1]
}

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

/// Entry `(i, j)` of a Newton matrix block of [`coupled_stages`]:
/// `δ − Δt²·(A²)_ij·∂a/∂x − Δt·a_ij·∂a/∂v`, `δ` one on the diagonal.
#[inline(always)]
fn newton_entry(diagonal: bool, a2: f64, a: f64, dt: f64, (jx, jv): (f64, f64)) -> f64 {
    let identity = if diagonal { 1.0 } else { 0.0 };
    identity - dt * dt * a2 * jx - dt * a * jv
}

/// The force Jacobians a coupled solve needs: diagonal (independent
/// components, the lanes of a sweep) as two vectors, or dense.
enum Jacobians<V> {
    Diagonal(V, V),
    Dense(Matrix, Matrix),
}

impl<V: Vector> Jacobians<V> {
    /// [`Force::diagonal_jacobians`] where the force has them (no
    /// allocation), else [`Force::jacobians`], kept diagonal where it is.
    #[inline(always)]
    fn of<F: Force<V>>(force: &F, x: &V, v: &V, t: f64) -> Result<Self, StepError> {
        if let Some((jx, jv)) = force.diagonal_jacobians(x, v, t) {
            return Ok(Jacobians::Diagonal(jx, jv));
        }
        let (jx, jv) = force.jacobians(x, v, t).ok_or(StepError::NoJacobian)?;
        let n = x.dim();
        let off_diagonal_zero =
            (0..n).all(|p| (0..n).all(|q| p == q || (jx[(p, q)] == 0.0 && jv[(p, q)] == 0.0)));
        if !off_diagonal_zero {
            return Ok(Jacobians::Dense(jx, jv));
        }
        let (mut dx, mut dv) = (x.zeros_like(), x.zeros_like());
        for p in 0..n {
            dx.set_component(p, jx[(p, p)]);
            dv.set_component(p, jv[(p, p)]);
        }
        Ok(Jacobians::Diagonal(dx, dv))
    }

    /// `(∂a_p/∂x_q, ∂a_p/∂v_q)`.
    #[inline(always)]
    fn at(&self, p: usize, q: usize) -> (f64, f64) {
        match self {
            Jacobians::Diagonal(jx, jv) if p == q => (jx.component(p), jv.component(p)),
            Jacobians::Diagonal(..) => (0.0, 0.0),
            Jacobians::Dense(jx, jv) => (jx[(p, q)], jv[(p, q)]),
        }
    }
}

/// Solves the coupled stages of a fully implicit Runge–Kutta method on
/// `q' = (v, a(x, v, t))` by simplified Newton (the force Jacobians taken once,
/// at `(x, v, t)`; exact in one iteration for a linear force, started from
/// `K = 0` so that it is the direct solve).
///
/// With `V_i = v + Δt·Σ_j a_ij·K_j` and `X_i = x + Δt·Σ_j a_ij·V_j`, the
/// unknowns `K_i = a(X_i, V_i, t + c_iΔt)` have the Newton matrix with blocks
/// `δ_ij·I − Δt²·(A²)_ij·∂a/∂x − Δt·a_ij·∂a/∂v`. Diagonal Jacobians give `n`
/// independent `s × s` systems, one per component (so that a component's
/// result does not depend on its neighbours, bit for bit): two stages by
/// Cramer's rule on lanes ([`solve_two`]), up to [`SMALL`] by Gaussian
/// elimination on the stack, beyond by an LU ([`Lu`]); dense
/// ones one `sn × sn` LU per step. Writes the stage velocities `V_i`
/// to `velocities` and the accelerations `K_i` to `k` (both `s` long).
#[inline(always)]
pub(crate) fn coupled_stages<V: Vector, F: Force<V>>(
    force: &F,
    (x, v, t): (&V, &V, f64),
    dt: f64,
    a: &[Vec<f64>],
    c: &[f64],
    velocities: &mut [V],
    k: &mut [V],
) -> Result<(), StepError> {
    let s = c.len();
    let n = x.dim();
    let jacobians = Jacobians::of(force, x, v, t)?;
    let diagonal = matches!(jacobians, Jacobians::Diagonal(..));
    let a2 = |i: usize, j: usize| (0..s).map(|k| a[i][k] * a[k][j]).sum::<f64>();
    let entry = |p: usize, q: usize, i: usize, j: usize| {
        newton_entry(i == j && p == q, a2(i, j), a[i][j], dt, jacobians.at(p, q))
    };
    // Up to SMALL stages with diagonal Jacobians, nothing is allocated: a
    // sweep steps millions of times, and a heap-held LU, matrices of Jacobians or
    // stages in `Vec`s would cost more than the arithmetic of the step.
    let small = diagonal && s <= SMALL;
    let lus: Vec<_> = if small {
        Vec::new()
    } else if diagonal {
        (0..n)
            .map(|p| Lu::new(Matrix::from_fn(s, s, |i, j| entry(p, p, i, j))))
            .collect()
    } else {
        let full = Matrix::from_fn(s * n, s * n, |r, col| entry(r % n, col % n, r / n, col / n));
        vec![Lu::new(full)]
    };
    let mut a2s = [[0.0; SMALL]; SMALL];
    if small {
        for (i, row) in a2s.iter_mut().enumerate().take(s) {
            for (j, e) in row.iter_mut().enumerate().take(s) {
                *e = a2(i, j);
            }
        }
    }
    let newton = NewtonSystem {
        jacobians: &jacobians,
        a,
        a2s,
        dt,
        lus: (!small).then_some((diagonal, &lus[..])),
    };
    // Scratch for the stage positions and the Newton right-hand sides.
    let zero = x.zeros_like();
    let (mut xs_stack, mut rhs_stack, mut xs_heap, mut rhs_heap);
    let (xs, rhs): (&mut [V], &mut [V]) = if s <= SMALL {
        // Literal arrays, not `array::from_fn`: its closure stays a call out
        // of the sweep's target-feature kernel, compiled for baseline
        // instructions.
        xs_stack = [zero.clone(), zero.clone(), zero.clone(), zero.clone()];
        rhs_stack = [zero.clone(), zero.clone(), zero.clone(), zero.clone()];
        (&mut xs_stack[..s], &mut rhs_stack[..s])
    } else {
        xs_heap = vec![zero.clone(); s];
        rhs_heap = vec![zero.clone(); s];
        (&mut xs_heap[..], &mut rhs_heap[..])
    };
    let linear = force.is_linear();
    let start = if linear {
        zero.clone()
    } else {
        force.accel(x, v, t)
    };
    for ki in k.iter_mut() {
        *ki = start.clone();
    }
    for _ in 0..MAX_NEWTON_ITERATIONS {
        stage_values((x, v), dt, a, k, xs, velocities);
        for i in 0..s {
            let f = force.accel(&xs[i], &velocities[i], t + c[i] * dt);
            rhs[i] = k[i].plus(&[(-1.0, &f)]);
        }
        newton.solve(rhs);
        // `kᵢ − du` as `kᵢ + (−1)·du` (the same bits), whole vectors at a
        // time: component by component it kept a sweep's lanes scalar.
        let mut finite = true;
        for (ki, du) in k.iter_mut().zip(rhs.iter()) {
            ki.axpy(-1.0, du);
            finite &= ki.is_finite();
        }
        // A singular system leaves infinities or NaN (which `max` in the
        // norms below would pass over).
        if !finite {
            return Err(StepError::Singular);
        }
        // For a linear force the one iteration is exact: no norms to compute.
        let converged = linear || {
            let (mut step, mut size) = (0.0_f64, 0.0_f64);
            for (ki, du) in k.iter().zip(rhs.iter()) {
                step = step.max(du.norm_inf());
                size = size.max(ki.norm_inf());
            }
            step <= NEWTON_RELATIVE_TOLERANCE * size.max(f64::MIN_POSITIVE)
        };
        if converged {
            stage_values((x, v), dt, a, k, xs, velocities);
            return Ok(());
        }
    }
    Err(StepError::NoConvergence {
        iterations: MAX_NEWTON_ITERATIONS,
    })
}

/// Components [`NewtonSystem::solve_two_block`] takes at once: eight `f64`,
/// one AVX-512 register or two AVX2 ones per operation, a block the compiler
/// vectorises whatever vector the components come from.
const TWO_BLOCK: usize = 8;

/// The Newton system of [`coupled_stages`], factored once per step.
/// Functions, not closures: a closure called from a sweep's target-feature
/// kernel is compiled for baseline instructions and not inlined.
struct NewtonSystem<'a, V> {
    jacobians: &'a Jacobians<V>,
    a: &'a [Vec<f64>],
    /// `A²` for up to [`SMALL`] stages.
    a2s: [[f64; SMALL]; SMALL],
    dt: f64,
    /// Beyond the small case: whether diagonal, and the LUs (one per
    /// component, or one for the whole `sn × sn` system).
    lus: Option<(bool, &'a [Lu])>,
}

impl<V: Vector> NewtonSystem<'_, V> {
    /// Solves the Newton system for `rhs[i][p]` (stage i, component p) in place.
    #[inline(always)]
    fn solve(&self, rhs: &mut [V]) {
        let (s, n, dt, a, a2s) = (rhs.len(), rhs[0].dim(), self.dt, self.a, &self.a2s);
        let Some((diagonal, lus)) = self.lus else {
            // `entry(p, p, i, j)`, with A² and the component's Jacobians read once.
            if s == 2 {
                // Blocks of components solved together,
                // the rest one at a time: the same bits either way.
                let mut p = 0;
                while p + TWO_BLOCK <= n {
                    self.solve_two_block::<TWO_BLOCK>(p, rhs);
                    p += TWO_BLOCK;
                }
                while p < n {
                    self.solve_two_block::<1>(p, rhs);
                    p += 1;
                }
                return;
            }
            for p in 0..n {
                let (jxp, jvp) = self.jacobians.at(p, p);
                let mut m = [[0.0; SMALL]; SMALL];
                let mut r = [0.0; SMALL];
                for i in 0..s {
                    for j in 0..s {
                        m[i][j] = newton_entry(i == j, a2s[i][j], a[i][j], dt, (jxp, jvp));
                    }
                    r[i] = rhs[i].component(p);
                }
                solve_small(&mut m, &mut r, s);
                for (i, ri) in r.iter().enumerate().take(s) {
                    rhs[i].set_component(p, *ri);
                }
            }
            return;
        };
        let mut column: Vec<f64> = (0..s * n).map(|r| rhs[r / n].component(r % n)).collect();
        if diagonal {
            let mut part = vec![0.0; s];
            for (p, lu) in lus.iter().enumerate() {
                for (i, e) in part.iter_mut().enumerate() {
                    *e = column[i * n + p];
                }
                lu.solve_in_place(&mut part);
                for (i, e) in part.iter().enumerate() {
                    column[i * n + p] = *e;
                }
            }
        } else {
            lus[0].solve_in_place(&mut column);
        }
        for (r, value) in column.iter().enumerate() {
            rhs[r / n].set_component(r % n, *value);
        }
    }

    /// The two-stage systems of components `p..p + B`: their Newton matrices
    /// (`entry(p, p, i, j)`) and right-hand sides read into lanes, solved by
    /// [`solve_two`], written back.
    #[inline(always)]
    fn solve_two_block<const B: usize>(&self, p: usize, rhs: &mut [V]) {
        let (dt, a, a2s) = (self.dt, self.a, &self.a2s);
        // Loops filling arrays, not nested `array::from_fn` (its closures
        // stayed calls out of the sweep's target-feature kernel, see
        // `coupled_stages`), and the coefficients and Jacobians read
        // first, so that the loops over the lanes hold arithmetic only (a
        // load through `a`'s rows or a match on the Jacobians kept them scalar).
        let a2 = [[a2s[0][0], a2s[0][1]], [a2s[1][0], a2s[1][1]]];
        let aij = [[a[0][0], a[0][1]], [a[1][0], a[1][1]]];
        let (mut jx, mut jv) = ([0.0; B], [0.0; B]);
        for l in 0..B {
            (jx[l], jv[l]) = self.jacobians.at(p + l, p + l);
        }
        let mut m = [[[0.0; B]; 2]; 2];
        let mut r = [[0.0; B]; 2];
        for i in 0..2 {
            for j in 0..2 {
                for l in 0..B {
                    m[i][j][l] = newton_entry(i == j, a2[i][j], aij[i][j], dt, (jx[l], jv[l]));
                }
            }
            for (l, ril) in r[i].iter_mut().enumerate() {
                *ril = rhs[i].component(p + l);
            }
        }
        let y = solve_two(m, r);
        for (i, yi) in y.iter().enumerate() {
            for (l, value) in yi.iter().enumerate() {
                rhs[i].set_component(p + l, *value);
            }
        }
    }
}

/// `V_i = v + Δt·Σ_j a_ij·K_j`, then `X_i = x + Δt·Σ_j a_ij·V_j`.
#[inline(always)]
fn stage_values<V: Vector>(
    (x, v): (&V, &V),
    dt: f64,
    a: &[Vec<f64>],
    k: &[V],
    xs: &mut [V],
    vs: &mut [V],
) {
    for (i, vs_i) in vs.iter_mut().enumerate() {
        let mut vi = v.clone();
        for (j, kj) in k.iter().enumerate() {
            vi.axpy(dt * a[i][j], kj);
        }
        *vs_i = vi;
    }
    for (i, xs_i) in xs.iter_mut().enumerate() {
        let mut xi = x.clone();
        for (j, vj) in vs.iter().enumerate() {
            xi.axpy(dt * a[i][j], vj);
        }
        *xs_i = xi;
    }
}
