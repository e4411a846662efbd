//! The Newmark β–γ family of the notes, with acceleration consistent with the
//! force (`a_{n+1} = a(x_{n+1}, v_{n+1})`):
//!
//! ```text
//! x₊ = x + Δt·v + Δt²/2·[(1 − 2β)·a + 2β·a₊]
//! v₊ = v + Δt·[(1 − γ)·a + γ·a₊]
//! ```
//!
//! Solved for the unknown `v₊` by the shared Newton stage (γ > 0). Eliminating
//! `a₊ = (v₊ − v − Δt(1 − γ)a)/(γΔt)` gives
//!
//! ```text
//! x₊ = x + Δt(1 − β/γ)·v + Δt²(γ/2 − β)/γ·a + (βΔt/γ)·v₊
//! v₊ = v + Δt(1 − γ)·a + γΔt·a(x₊, v₊)
//! ```
//!
//! Why this form and not the textbook one in `a₊`: there `x₊` is a sum of
//! terms of size Ω² that cancel to a result of size 1, costing `2·log₁₀ Ω`
//! digits (Ω = 1e4 already gave ρ = 1 + 1e-9 for β = 1/4); here the `a` term
//! vanishes for β = γ/2 and `v₊` comes out of a division.
//! Explicit when β = 0 and the force does not depend on velocity.

use super::newton::{ImplicitStage, StageSolution};
use super::{Integrator, MethodInfo, Solve, State, StepResult};
use crate::model::{Force, StepError, Vector};

/// A member of the Newmark family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newmark {
    /// Weight of `a₊` in the position update.
    pub beta: f64,
    /// Weight of `a₊` in the velocity update, > 0.
    pub gamma: f64,
}

impl Newmark {
    /// The catalogue's name for this member, if it has one (`fox-goodwin`).
    pub fn named(&self) -> Option<&'static str> {
        super::catalogue::named_member("newmark", &super::Method::Newmark(*self)).map(|e| e.name)
    }

    /// One line about a named member.
    fn named_description(name: &str) -> Option<&'static str> {
        Some(match name {
            "newmark-average-acceleration" => {
                "Newmark β=1/4, γ=1/2: unconditionally stable, no damping; equals the trapezoidal rule"
            }
            "central-difference" => {
                "Newmark β=0, γ=1/2 (velocity Verlet): explicit for velocity-free forces, Ω < 2"
            }
            "linear-acceleration" => {
                "Newmark β=1/6, γ=1/2: acceleration linear over the step, Ω < 2√3"
            }
            "fox-goodwin" => "Newmark β=1/12, γ=1/2: fourth-order period error, Ω < √6",
            _ => return None,
        })
    }

    /// Unconditional stability on the undamped oscillator: `2β ≥ γ ≥ 1/2`.
    pub fn unconditionally_stable(&self) -> bool {
        2.0 * self.beta >= self.gamma && self.gamma >= 0.5
    }

    /// The closed-form critical `Ω = Δt·√K` for `γ ≥ 1/2`, `2β < γ`:
    /// `Ω_crit = 1/√(γ/2 − β)`. `None` outside that range.
    pub fn omega_crit_closed_form(&self) -> Option<f64> {
        (self.gamma >= 0.5 && 2.0 * self.beta < self.gamma)
            .then(|| 1.0 / (0.5 * self.gamma - self.beta).sqrt())
    }
}

impl Integrator for Newmark {
    fn info(&self) -> MethodInfo {
        let named = self
            .named()
            .and_then(|n| Some((n, Newmark::named_description(n)?)));
        let (name, description) = match named {
            Some((name, description)) => (name.to_string(), description.to_string()),
            None => (
                super::catalogue::member_name("newmark", &[self.beta, self.gamma]),
                format!(
                    "Newmark β={}, γ={}",
                    super::catalogue::value_text(self.beta),
                    super::catalogue::value_text(self.gamma)
                ),
            ),
        };
        MethodInfo {
            name,
            family: "newmark",
            solve: if self.beta == 0.0 {
                Solve::ExplicitIfVelocityFree
            } else {
                Solve::Implicit
            },
            // β = 0, γ = 1/2 is velocity Verlet, symplectic in the canonical sense;
            // other γ = 1/2 members preserve area on linear problems only.
            symplectic: self.beta == 0.0 && self.gamma == 0.5,
            order: Some(if self.gamma == 0.5 { 2 } else { 1 }),
            description,
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let a = state.accel_now(force);
        let Newmark { beta, gamma } = *self;
        let b = state.v.plus(&[(dt * (1.0 - gamma), &a)]);
        let end = solve_for_velocity(force, state, &a, (beta, gamma), dt, (&b, gamma * dt))?;
        state.set(end.x, end.v, Some(end.a), dt);
        Ok(())
    }
}

/// Newmark's position update with `a₊` eliminated, solved for the unknown
/// `u = v₊ + c·a + (γ/β − 1)·v` with `c = Δt(γ/2 − β)/β`:
///
/// ```text
/// x₊ = x + (βΔt/γ)·u,   v₊ = u − c·a − (γ/β − 1)·v,
/// u = b + c·a + (γ/β − 1)·v + s·f(x₊, v₊, t + Δt)
/// ```
///
/// where `a` is the acceleration the update carries and `(b, s)` say how the
/// balance weights the new force (Newmark: `b = v + Δt(1 − γ)·a`, `s = γΔt`;
/// the α family weights old and new).
///
/// Why this unknown: at large stiffness `x₊` is small (down to |x|/Ω²) and `a`
/// is large (Ω²·|x|). In any form `x₊ = x̂ + (βΔt/γ)·v₊` with the `v` and `a`
/// terms in the predictor `x̂`, `x₊` is a difference of numbers of size 1 (or
/// Ω²) and carries an absolute error ε (or ε·Ω²); multiplied by G's large
/// entries that moved ρ∞ of β = 0.3025, γ = 1/2 to 0.907 (exact: 1) at Ω = 1e8.
/// Here `x₊` comes out of the solve with a relative error. The price is a
/// cancellation in `v₊` of terms of size γ/β: about log₁₀(γ/β) digits, none
/// for the named members (γ/β ≤ 6). β = 0 (explicit) keeps the predictor form,
/// where nothing is solved for.
#[inline(always)]
pub(crate) fn solve_for_velocity<V: Vector, F: Force<V>>(
    force: &F,
    state: &State<V>,
    a: &V,
    (beta, gamma): (f64, f64),
    dt: f64,
    (b, s): (&V, f64),
) -> Result<StageSolution<V>, StepError> {
    let (x_hat, v_hat, b, guess) = if beta > 0.0 {
        let c = dt * (0.5 * gamma - beta) / beta;
        let r = gamma / beta - 1.0;
        (
            state.x.clone(),
            a.scaled(-c).plus(&[(-r, &state.v)]),
            b.plus(&[(c, a), (r, &state.v)]),
            state.v.plus(&[(dt + c, a), (r, &state.v)]),
        )
    } else {
        (
            state.x.plus(&[
                (dt * (1.0 - beta / gamma), &state.v),
                (dt * dt * (0.5 * gamma - beta) / gamma, a),
            ]),
            state.v.zeros_like(),
            b.clone(),
            state.v.plus(&[(dt, a)]),
        )
    };
    let stage = ImplicitStage {
        x_hat: &x_hat,
        cx: beta * dt / gamma,
        v_hat: &v_hat,
        cv: 1.0,
        b: &b,
        s,
        t: state.t + dt,
    };
    stage.solve(force, guess)
}
