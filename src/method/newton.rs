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
    pub x: V,
    pub v: V,
    /// `a(x, v, t)` evaluated at the solution (reused by the next step).
    pub a: V,
}

impl<V: Vector> ImplicitStage<'_, V> {
    fn end_state(&self, u: &V) -> (V, V) {
        (
            self.x_hat.plus(&[(self.cx, u)]),
            self.v_hat.plus(&[(self.cv, u)]),
        )
    }

    /// Solves the stage by Newton's method from `guess` (ignored for a linear force).
    ///
    /// For a linear force one iteration is exact, so exactly one is taken
    /// (no convergence test that round-off at large stiffness could fail).
    /// When the unknown does not enter the force (`cx = 0` and a velocity-free
    /// force) the equation is explicit and takes one evaluation.
    pub fn solve<F: Force<V>>(&self, force: &F, guess: V) -> Result<StageSolution<V>, StepError> {
        if self.cx == 0.0 && force.is_velocity_free() {
            let a = force.accel(self.x_hat, self.v_hat, self.t);
            let u = self.b.plus(&[(self.s, &a)]);
            let (x, v) = self.end_state(&u);
            return Ok(StageSolution { x, v, a });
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
                return Ok(StageSolution { x, v, a });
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
