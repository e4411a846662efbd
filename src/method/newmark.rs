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
use super::{Integrator, MethodInfo, Solve, State};
use crate::model::{Force, StepError, Vector};

/// A member of the Newmark family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newmark {
    /// Weight of `a₊` in the position update.
    pub beta: f64,
    /// Weight of `a₊` in the velocity update, > 0.
    pub gamma: f64,
}

/// The named members: `(name, β, γ, description)`.
pub const NAMED_MEMBERS: [(&str, f64, f64, &str); 4] = [
    (
        "newmark-average-acceleration",
        0.25,
        0.5,
        "Newmark β=1/4, γ=1/2: unconditionally stable, no damping; equals the trapezoidal rule",
    ),
    (
        "central-difference",
        0.0,
        0.5,
        "Newmark β=0, γ=1/2 (velocity Verlet): explicit for velocity-free forces, Ω < 2",
    ),
    (
        "linear-acceleration",
        1.0 / 6.0,
        0.5,
        "Newmark β=1/6, γ=1/2: acceleration linear over the step, Ω < 2√3",
    ),
    (
        "fox-goodwin",
        1.0 / 12.0,
        0.5,
        "Newmark β=1/12, γ=1/2: fourth-order period error, Ω < √6",
    ),
];

impl Newmark {
    /// The named member with these parameters, if any.
    pub fn named(&self) -> Option<(&'static str, &'static str)> {
        NAMED_MEMBERS
            .iter()
            .find(|(_, b, g, _)| *b == self.beta && *g == self.gamma)
            .map(|(name, _, _, description)| (*name, *description))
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
        let (name, description) = match self.named() {
            Some((name, description)) => (name.to_string(), description.to_string()),
            None => (
                format!("newmark:beta={},gamma={}", self.beta, self.gamma),
                format!("Newmark β={}, γ={}", self.beta, self.gamma),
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

    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError> {
        let a = state.accel_now(force);
        let Newmark { beta, gamma } = *self;
        let b = state.v.plus(&[(dt * (1.0 - gamma), &a)]);
        let end = solve_for_velocity(force, state, &a, (beta, gamma), dt, (&b, gamma * dt))?;
        state.set(end.x, end.v, Some(end.a), dt);
        Ok(())
    }
}

/// Newmark's position update with `a₊` eliminated, solved for `u = v₊`:
/// `x₊ = x̂ + (βΔt/γ)·u` with `x̂ = x + Δt(1 − β/γ)·v + Δt²(γ/2 − β)/γ·a`, and
/// `u = b + s·f(x₊, u, t + Δt)`, where `a` is the acceleration the update
/// carries and `(b, s)` say how the balance weights the new force (Newmark:
/// `b = v + Δt(1 − γ)·a`, `s = γΔt`; the α family weights old and new).
pub(crate) fn solve_for_velocity<V: Vector, F: Force<V>>(
    force: &F,
    state: &State<V>,
    a: &V,
    (beta, gamma): (f64, f64),
    dt: f64,
    (b, s): (&V, f64),
) -> Result<StageSolution<V>, StepError> {
    let stage = ImplicitStage {
        x_hat: &state.x.plus(&[
            (dt * (1.0 - beta / gamma), &state.v),
            (dt * dt * (0.5 * gamma - beta) / gamma, a),
        ]),
        cx: beta * dt / gamma,
        v_hat: &state.v.zeros_like(),
        cv: 1.0,
        b,
        s,
        t: state.t + dt,
    };
    stage.solve(force, state.v.plus(&[(dt, a)]))
}
