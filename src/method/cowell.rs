//! Störmer–Cowell methods: linear multistep methods for `x'' = a(x)` written
//! for the second-order equation itself (Hairer, Nørsett and Wanner,
//! Solving ODEs I, §III.10),
//!
//! `x_{n+1} − 2x_n + x_{n−1} = Δt²·Σ_{j=0}^{m} β_j·a_{n+1−j}`.
//!
//! `β₀ = 0` is explicit (Störmer's formulas), `β₀ ≠ 0` implicit (Cowell's,
//! Numerov's among them); each step solves for `x_{n+1}` by Newton's method
//! on the force's Jacobian, one iteration for a linear force. The state is
//! the last positions `(x_n, x_{n−1}, …)`, so `G` is the companion matrix of
//! the characteristic polynomial `(1 − β₀H²)ζᵏ − … `, with its parasitic
//! roots. `ρ(ζ) = ζᵏ⁻²(ζ − 1)²` makes every member zero-stable.
//!
//! **Velocity.** The methods are for velocity-free forces. On a
//! velocity-dependent one each acceleration is evaluated at the difference
//! quotient of its positions (`(x_j − x_{j−1})/Δt`, as the Störmer–Verlet
//! two-step form does), so the order drops to 1 there. The velocity read
//! back is `v_n = (x_n − x_{n−1})/Δt + Δt·(7a_n + 6a_{n−1} − a_{n−2})/24`,
//! whose error is O(Δt⁴) like the positions' (the state keeps three back
//! positions for it even where the recursion needs fewer); on a
//! velocity-dependent force it is `(x_n − x_{n−1})/Δt + Δt/2·a_n`.
//!
//! **Start.** The back positions come from steps of RK4 backwards from
//! `(x₀, v₀)`: errors of O(Δt⁵), which a two-step recursion accumulates to
//! O(Δt⁴), so the start keeps the fourth order.

use super::newton::ImplicitStage;
use super::{Component, Integrator, MAX_CARRIED, MethodInfo, RK4, Slot, Solve, State};
use crate::model::{Force, StepError, Vector};

/// A Störmer–Cowell method by its weights `β₀, …, β_m` (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Cowell {
    /// Spec name.
    pub name: String,
    /// One line.
    pub description: String,
    /// Order of accuracy on velocity-free forces.
    pub order: u32,
    /// The weights `β_j` of `a_{n+1−j}`, `β₀` first.
    pub beta: Vec<f64>,
}

const POSITIONS: [Component; 4] = [
    Component {
        slot: Slot::X,
        name: "x_n",
    },
    Component {
        slot: Slot::Carried(0),
        name: "x_{n−1}",
    },
    Component {
        slot: Slot::Carried(1),
        name: "x_{n−2}",
    },
    Component {
        slot: Slot::Carried(2),
        name: "x_{n−3}",
    },
];

impl Cowell {
    /// Numerov's method (1924): `β = (1, 10, 1)/12`, implicit, order 4,
    /// periodic for `H² < 6` (`cos θ = (1 − 5H²/12)/(1 + H²/12)`).
    pub fn numerov() -> Self {
        Cowell {
            name: "numerov".into(),
            description: "Numerov: x₊ − 2x + x₋ = Δt²/12·(a₊ + 10a + a₋), implicit, order 4, periodic for Ω² < 6".into(),
            order: 4,
            beta: vec![1.0 / 12.0, 10.0 / 12.0, 1.0 / 12.0],
        }
    }

    /// Störmer's explicit formula through the third backward difference:
    /// `Δt²·(a + ∇²a/12 + ∇³a/12)_n`, `β = (0, 14, −5, 4, −1)/12`, order 4.
    pub fn stormer_cowell4() -> Self {
        Cowell {
            name: "stormer-cowell4".into(),
            description:
                "explicit Störmer–Cowell: x₊ − 2x + x₋ = Δt²/12·(14a − 5a₋ + 4a₋₂ − a₋₃), order 4"
                    .into(),
            order: 4,
            beta: vec![0.0, 14.0 / 12.0, -5.0 / 12.0, 4.0 / 12.0, -1.0 / 12.0],
        }
    }

    /// How many positions the state holds: `x_n` and the `m − 1` before it,
    /// at least two (the recursion reads `x_{n−1}`).
    fn positions(&self) -> usize {
        (self.beta.len() - 1).max(2)
    }

    /// `a` at position `j` of `xs` (`xs[0] = x_n`), its velocity the
    /// difference quotient to the position before it (after it, for the oldest).
    fn accel_at<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        xs: &[&V],
        j: usize,
        t: f64,
        dt: f64,
    ) -> V {
        let v = if j + 1 < xs.len() {
            xs[j].plus(&[(-1.0, xs[j + 1])])
        } else {
            xs[j - 1].plus(&[(-1.0, xs[j])])
        }
        .scaled(1.0 / dt);
        force.accel(xs[j], &v, t - j as f64 * dt)
    }
}

impl Integrator for Cowell {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: self.name.clone(),
            family: "multistep",
            solve: if self.beta[0] == 0.0 {
                Solve::Explicit
            } else {
                Solve::Implicit
            },
            // Symmetric (Numerov) but not symplectic: on x'' = a(x) the map of
            // (x_n, x_{n−1}) has det (1 − β₀Δt²a′(x_{n−1}))/(1 − β₀Δt²a′(x_{n+1})).
            symplectic: false,
            order: Some(self.order),
            description: self.description.clone(),
        }
    }

    fn layout(&self) -> &'static [Component] {
        match self.positions() {
            2 => &POSITIONS[..2],
            3 => &POSITIONS[..3],
            _ => &POSITIONS[..4],
        }
    }

    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        let mut back = State::new(x0.clone(), v0.clone(), t0);
        let mut state = State::new(x0, v0, t0);
        for i in 0..MAX_CARRIED {
            // RK4 on a linear or smooth force never fails; a failing force
            // leaves the back positions where they were, and the first step reports it.
            if RK4.step(force, &mut back, -dt).is_err() {
                break;
            }
            state.carried[i] = back.x.clone();
        }
        state
    }

    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError> {
        let k = self.positions();
        let mut xs: Vec<&V> = Vec::with_capacity(k);
        xs.push(&state.x);
        xs.extend(state.carried[..k - 1].iter());
        let h2 = dt * dt;
        // 2x_n − x_{n−1} + Δt²·Σ_{j≥1} β_j a_{n+1−j}.
        let mut rhs = xs[0].plus(&[(1.0, xs[0]), (-1.0, xs[1])]);
        for (j, &b) in self.beta.iter().enumerate().skip(1) {
            if b != 0.0 {
                let a = self.accel_at(force, &xs, j - 1, state.t, dt);
                rhs.axpy(h2 * b, &a);
            }
        }
        let b0 = self.beta[0];
        let x_next = if b0 == 0.0 {
            rhs
        } else {
            // u = a_{n+1}: x_{n+1} = rhs + β₀Δt²·u, v_{n+1} = (x_{n+1} − x_n)/Δt.
            let stage = ImplicitStage {
                x_hat: &rhs,
                cx: h2 * b0,
                v_hat: &rhs.plus(&[(-1.0, xs[0])]).scaled(1.0 / dt),
                cv: dt * b0,
                b: &rhs.zeros_like(),
                s: 1.0,
                t: state.t + dt,
            };
            stage.solve(force, rhs.zeros_like())?.x
        };
        drop(xs);
        // Beyond the layout the shift keeps the back positions the read-back needs.
        for i in (1..MAX_CARRIED).rev() {
            state.carried[i] = state.carried[i - 1].clone();
        }
        let x = std::mem::replace(&mut state.x, x_next);
        // The difference quotient; `observe` corrects it.
        state.v = state.x.plus(&[(-1.0, &x)]).scaled(1.0 / dt);
        state.carried[0] = x;
        state.accel = None;
        state.t += dt;
        Ok(())
    }

    fn observe<V: Vector, F: Force<V>>(&self, force: &F, state: &State<V>, dt: f64) -> (V, V) {
        let [x1, x2, x3] = &state.carried;
        let xs = [&state.x, x1, x2, x3];
        let a = |j: usize| self.accel_at(force, &xs, j, state.t, dt);
        let quotient = state.x.plus(&[(-1.0, x1)]).scaled(1.0 / dt);
        let v = if force.is_velocity_free() {
            quotient.plus(&[
                (7.0 * dt / 24.0, &a(0)),
                (6.0 * dt / 24.0, &a(1)),
                (-dt / 24.0, &a(2)),
            ])
        } else {
            // First order there anyway; the one-point correction keeps the
            // sign of the quotient on a damper (δ < 2), as Störmer–Verlet's does.
            quotient.plus(&[(0.5 * dt, &a(0))])
        };
        (state.x.clone(), v)
    }
}
