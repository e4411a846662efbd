//! Wilson's θ method (Wilson, Farhoomand and Bathe 1973): the acceleration is
//! assumed linear over the extended interval `τ = θΔt`, equilibrium is
//! enforced at `t + τ`, and the step is then cut back to Δt.
//!
//! ```text
//! x_θ = x + τ·v + τ²/6·(2a + a_θ),   v_θ = v + τ/2·(a + a_θ),   a_θ = f(x_θ, v_θ, t + τ)
//! a₊ = a + (a_θ − a)/θ
//! v₊ = v + Δt/2·(a + a₊),            x₊ = x + Δt·v + Δt²/6·(2a + a₊)
//! ```
//!
//! `a₊` is the linear interpolant, not `f(x₊, v₊)`, so the method carries
//! `a_n`: the state is `(x, v, a)` and `G` is 3×3. θ = 1 is Newmark's linear
//! acceleration method; θ ≥ 1.37 is unconditionally stable (Bathe, *Finite
//! Element Procedures*, §9.2).

use super::newton::ImplicitStage;
use super::{Component, Integrator, MethodInfo, Solve, State, StepResult, XVA};
use crate::model::{Force, Vector};

/// Wilson-θ with its θ ≥ 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WilsonTheta {
    /// The extension factor θ ≥ 1.
    pub theta: f64,
}

impl Integrator for WilsonTheta {
    const LAYOUT: Option<&'static [Component]> = Some(XVA);

    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: super::catalogue::member_name("wilson-theta", &[self.theta]),
            family: "wilson-theta",
            solve: Solve::Implicit,
            symplectic: false,
            order: Some(2),
            description: format!(
                "Wilson θ={}: linear acceleration over θΔt, equilibrium at t+θΔt; carries a_n",
                super::catalogue::value_text(self.theta)
            ),
        }
    }

    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, _: f64) -> State<V> {
        State::with_consistent_acceleration(force, x0, v0, t0)
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let a = state.carried[0].clone();
        let tau = self.theta * dt;
        // The unknown is a_θ: x_θ = x̂ + τ²/6·a_θ, v_θ = v̂ + τ/2·a_θ.
        let stage = ImplicitStage {
            x_hat: &state.x.plus(&[(tau, &state.v), (tau * tau / 3.0, &a)]),
            cx: tau * tau / 6.0,
            v_hat: &state.v.plus(&[(0.5 * tau, &a)]),
            cv: 0.5 * tau,
            b: &a.zeros_like(),
            s: 1.0,
            t: state.t + tau,
        };
        let end = stage.solve(force, a.clone())?;
        let inv = 1.0 / self.theta;
        // `u = a_θ` itself: `f(x_θ)` would multiply the cancellation in `x_θ` by K.
        let a_next = a.plus(&[(inv, &end.u), (-inv, &a)]);
        let x = state.x.plus(&[
            (dt, &state.v),
            (dt * dt / 3.0, &a),
            (dt * dt / 6.0, &a_next),
        ]);
        let v = state.v.plus(&[(0.5 * dt, &a), (0.5 * dt, &a_next)]);
        state.carried[0] = a_next;
        state.set(x, v, None, dt);
        Ok(())
    }
}
