//! Implicit one-step rules on the first-order system `q' = f(q) = (v, a(x, v, t))`:
//! backward Euler and the trapezoidal rule. Both are solved for `v₊`
//! (then `x₊` follows linearly) by the shared Newton stage.

use super::newton::ImplicitStage;
use super::{Integrator, MethodInfo, Solve, State, StepResult};
use crate::model::{Force, Vector};

/// Backward Euler, `q₊ = q + Δt·f(q₊)`.
///
/// With `u = v₊`: `x₊ = x + Δt·u` and `u = v + Δt·a(x₊, u)`.
#[derive(Clone, Copy, Debug, Default)]
pub struct BackwardEuler;

/// The trapezoidal rule, `q₊ = q + Δt/2·(f(q) + f(q₊))`.
///
/// With `u = v₊`: `x₊ = x + Δt/2·(v + u)` and `u = v + Δt/2·(a(x, v) + a(x₊, u))`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Trapezoidal;

impl Integrator for BackwardEuler {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "backward-euler".into(),
            family: "implicit-rule",
            solve: Solve::Implicit,
            symplectic: false,
            order: Some(1),
            description: "q₊ = q + Δt·f(q₊); unconditionally stable and monotone, damps".into(),
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let stage = ImplicitStage {
            x_hat: &state.x,
            cx: dt,
            v_hat: &state.v.zeros_like(),
            cv: 1.0,
            b: &state.v,
            s: dt,
            t: state.t + dt,
        };
        let end = stage.solve(force, state.v.clone())?;
        state.set(end.x, end.v, Some(end.a), dt);
        Ok(())
    }
}

impl Integrator for Trapezoidal {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "trapezoidal".into(),
            family: "implicit-rule",
            solve: Solve::Implicit,
            symplectic: false,
            order: Some(2),
            description: "q₊ = q + Δt/2·(f(q) + f(q₊)); stable, no damping".into(),
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let a = state.accel_now(force);
        let h2 = 0.5 * dt;
        let stage = ImplicitStage {
            x_hat: &state.x.plus(&[(h2, &state.v)]),
            cx: h2,
            v_hat: &state.v.zeros_like(),
            cv: 1.0,
            b: &state.v.plus(&[(h2, &a)]),
            s: h2,
            t: state.t + dt,
        };
        let end = stage.solve(force, state.v.plus(&[(dt, &a)]))?;
        state.set(end.x, end.v, Some(end.a), dt);
        Ok(())
    }
}
