//! Symplectic Euler and its staggered form, leapfrog: explicit, one force
//! evaluation per step, phase-space area preserved (det G = 1 without damping).

use super::{Integrator, MethodInfo, Solve, State, StepResult};
use crate::model::{Force, Vector};

/// Symplectic Euler: `v₊ = v + Δt·a(x, v)`, then `x₊ = x + Δt·v₊`.
#[derive(Clone, Copy, Debug, Default)]
pub struct SymplecticEuler;

/// Staggered leapfrog. The state carries `(x_n, v_{n−1/2})`:
/// `v_{n+1/2} = v_{n−1/2} + Δt·a(x_n, v_{n−1/2})`, `x_{n+1} = x_n + Δt·v_{n+1/2}`.
///
/// It starts from `v_{−1/2} = v₀ − Δt/2·a(x₀, v₀)`, so that the first step gives
/// the notes' `v_{1/2} = v₀ + Δt/2·a(x₀, v₀)` exactly for velocity-free forces
/// (for velocity-dependent ones to O(Δt²)). The synchronous velocity is read
/// back as `v_n = v_{n−1/2} + Δt/2·a(x_n, v_{n−1/2})`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Leapfrog;

/// The kick-drift update both methods share; they differ only in what `v` means.
#[inline(always)]
fn kick_drift<V: Vector, F: Force<V>>(force: &F, state: &mut State<V>, dt: f64) {
    let a = state.accel_now(force);
    state.v.axpy(dt, &a);
    state.x.axpy(dt, &state.v);
    state.t += dt;
}

impl Integrator for SymplecticEuler {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "symplectic-euler".into(),
            family: "symplectic",
            solve: Solve::Explicit,
            symplectic: true,
            order: Some(1),
            description: "v₊ = v + Δt·a(x, v); x₊ = x + Δt·v₊; preserves phase-space area".into(),
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        kick_drift(force, state, dt);
        Ok(())
    }
}

impl Integrator for Leapfrog {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "leapfrog".into(),
            family: "symplectic",
            solve: Solve::Explicit,
            symplectic: true,
            order: Some(2),
            description: "staggered symplectic Euler on (x_n, v_{n−1/2}); exact position under constant acceleration".into(),
        }
    }

    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        let a0 = force.accel(&x0, &v0, t0);
        let v_half_back = v0.plus(&[(-0.5 * dt, &a0)]);
        State::new(x0, v_half_back, t0)
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        kick_drift(force, state, dt);
        Ok(())
    }

    fn observe<V: Vector, F: Force<V>>(&self, force: &F, state: &State<V>, dt: f64) -> (V, V) {
        let a = force.accel(&state.x, &state.v, state.t);
        (state.x.clone(), state.v.plus(&[(0.5 * dt, &a)]))
    }
}
