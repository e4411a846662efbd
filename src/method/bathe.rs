//! The Bathe–Baig composite method (Bathe and Baig 2005; Bathe 2007): a
//! trapezoidal sub-step to `t + Δt/2`, then the three-point backward
//! (Euler) formula over the whole step, with `γ = 1/2`:
//!
//! ```text
//! v₊ = (x − 4·x_½ + 3·x₊)/Δt,    a(x₊, v₊) = (v − 4·v_½ + 3·v₊)/Δt
//! ```
//!
//! Δt is the whole composite step (two implicit solves). Second order,
//! unconditionally stable, with ρ∞ = 0: it damps the unresolved high
//! frequencies out in one step without a carried acceleration (the state is `(x, v)`).
//!
//! The second sub-step is solved for `u = v₊`: `x₊ = (4x_½ − x)/3 + Δt/3·u` and
//! `u = (4v_½ − v)/3 + Δt/3·a(x₊, u)`.

use super::newton::ImplicitStage;
use super::{Integrator, MethodInfo, Solve, State, StepResult, Trapezoidal};
use crate::model::{Force, Vector};

/// The Bathe–Baig composite scheme.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bathe;

impl Integrator for Bathe {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "bathe".into(),
            family: "composite",
            solve: Solve::Implicit,
            symplectic: false,
            order: Some(2),
            description: "Bathe–Baig: trapezoidal half step, then three-point backward; ρ∞ = 0"
                .into(),
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let (x, v, t) = (state.x.clone(), state.v.clone(), state.t);
        Trapezoidal.step(force, state, 0.5 * dt)?;
        let third = dt / 3.0;
        let stage = ImplicitStage {
            x_hat: &x
                .zeros_like()
                .plus(&[(4.0 / 3.0, &state.x), (-1.0 / 3.0, &x)]),
            cx: third,
            v_hat: &v.zeros_like(),
            cv: 1.0,
            b: &v
                .zeros_like()
                .plus(&[(4.0 / 3.0, &state.v), (-1.0 / 3.0, &v)]),
            s: third,
            t: t + dt,
        };
        let end = stage.solve(force, state.v.clone())?;
        state.x = end.x;
        state.v = end.v;
        state.accel = Some(end.a);
        state.t = t + dt;
        Ok(())
    }
}
