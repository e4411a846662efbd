//! Two-step methods: they carry the previous step, so their state is larger
//! than the problem's `(x, v)`.
//!
//! - BDF2 on the first-order system `q' = f(q)`, `q = (x, v)`:
//!   `3/2·q₊ − 2q + 1/2·q₋ = Δt·f(q₊)`. State `(x_n, v_n, x_{n−1}, v_{n−1})`, `G` 4×4.
//! - Störmer–Verlet in its original two-step form on positions only:
//!   `x₊ = 2x − x₋ + Δt²·a(x, v)` with `v = (x − x₋)/Δt`. State `(x_n, x_{n−1})`, `G` 2×2.

use super::newton::ImplicitStage;
use super::{Component, Integrator, MethodInfo, Slot, Solve, State, StepResult};
use crate::model::{Force, Vector};

/// The two-step backward differentiation formula.
///
/// Solved for `u = v₊`: with `x̂ = (4x − x₋)/3`, `v̂ = (4v − v₋)/3` and `h = 2Δt/3`,
/// `x₊ = x̂ + h·u` and `u = v̂ + h·a(x₊, u)`.
///
/// It starts from `(x₀, v₀)` with the history from a Taylor step back,
/// `x₋₁ = x₀ − Δt·v₀ + Δt²/2·a₀`, `v₋₁ = v₀ − Δt·a₀`: an `O(Δt²)` error once,
/// which keeps the method second order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bdf2;

/// Two-step Störmer–Verlet on `(x_n, x_{n−1})`.
///
/// Starts with `x₋₁ = x₀ − Δt·v₀ + Δt²/2·a₀` (so that `(x₀ − x₋₁)/Δt` is
/// leapfrog's `v_{−1/2}`); reads the velocity back as
/// `v_n = (x_n − x_{n−1})/Δt + Δt/2·a(x_n, (x_n − x_{n−1})/Δt)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stormer;

/// The state of a two-step method on positions: Cowell's first two.
const STORMER_LAYOUT: &[Component] = super::cowell::POSITIONS.as_slice().split_at(2).0;

const BDF2_LAYOUT: &[Component] = &[
    Component::new(Slot::X, "x_n"),
    Component::new(Slot::V, "v_n"),
    Component::new(Slot::Carried(0), "x_{n−1}"),
    Component::new(Slot::Carried(1), "v_{n−1}"),
];

/// `x₀ − Δt·v₀ + Δt²/2·a₀` and `a₀`.
fn position_back<V: Vector, F: Force<V>>(force: &F, x0: &V, v0: &V, t0: f64, dt: f64) -> (V, V) {
    let a0 = force.accel(x0, v0, t0);
    (x0.plus(&[(-dt, v0), (0.5 * dt * dt, &a0)]), a0)
}

impl Integrator for Bdf2 {
    const LAYOUT: Option<&'static [Component]> = Some(BDF2_LAYOUT);

    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "bdf2".into(),
            family: "multistep",
            solve: Solve::Implicit,
            symplectic: false,
            order: Some(2),
            description:
                "two-step BDF on q' = f(q); carries q_{n−1}, started by a Taylor step back".into(),
        }
    }

    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        let (x_back, a0) = position_back(force, &x0, &v0, t0, dt);
        let v_back = v0.plus(&[(-dt, &a0)]);
        let mut state = State::new(x0, v0, t0);
        state.carried[0] = x_back;
        state.carried[1] = v_back;
        state
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let h = 2.0 * dt / 3.0;
        let [x_back, v_back, _] = &state.carried;
        let stage = ImplicitStage {
            x_hat: &state.x.plus(&[(1.0 / 3.0, &state.x), (-1.0 / 3.0, x_back)]),
            cx: h,
            v_hat: &state.v.zeros_like(),
            cv: 1.0,
            b: &state.v.plus(&[(1.0 / 3.0, &state.v), (-1.0 / 3.0, v_back)]),
            s: h,
            t: state.t + dt,
        };
        let end = stage.solve(force, state.v.clone())?;
        let x = std::mem::replace(&mut state.x, end.x);
        let v = std::mem::replace(&mut state.v, end.v);
        state.carried[0] = x;
        state.carried[1] = v;
        state.accel = Some(end.a);
        state.t += dt;
        Ok(())
    }
}

impl Integrator for Stormer {
    const LAYOUT: Option<&'static [Component]> = Some(STORMER_LAYOUT);

    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "stormer-verlet".into(),
            family: "multistep",
            solve: Solve::Explicit,
            symplectic: true,
            order: Some(2),
            description: "two-step x₊ = 2x − x₋ + Δt²·a(x, (x − x₋)/Δt) on (x_n, x_{n−1})".into(),
        }
    }

    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        let (x_back, _) = position_back(force, &x0, &v0, t0, dt);
        let mut state = State::new(x0, v0, t0);
        state.carried[0] = x_back;
        state
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let x_back = &state.carried[0];
        let v = state.x.plus(&[(-1.0, x_back)]).scaled(1.0 / dt);
        let a = force.accel(&state.x, &v, state.t);
        let x_next = state
            .x
            .plus(&[(1.0, &state.x), (-1.0, x_back), (dt * dt, &a)]);
        let x = std::mem::replace(&mut state.x, x_next);
        // `v` is not part of the state: it keeps the difference quotient for reading.
        state.v = state.x.plus(&[(-1.0, &x)]).scaled(1.0 / dt);
        state.carried[0] = x;
        state.t += dt;
        Ok(())
    }

    fn observe<V: Vector, F: Force<V>>(&self, force: &F, state: &State<V>, dt: f64) -> (V, V) {
        let v_half = state.x.plus(&[(-1.0, &state.carried[0])]).scaled(1.0 / dt);
        let a = force.accel(&state.x, &v_half, state.t);
        (state.x.clone(), v_half.plus(&[(0.5 * dt, &a)]))
    }
}
