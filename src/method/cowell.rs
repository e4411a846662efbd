//! Second-order linear multistep methods for `x'' = a(x)`, written for the
//! second-order equation itself (Hairer, Nørsett and Wanner, Solving ODEs I,
//! §III.10),
//!
//! `Σ_{i=0}^{k} α_i·x_{n+1−i} = Δt²·Σ_{i=0}^{k} β_i·a_{n+1−i}`, `α₀ = 1`.
//!
//! Störmer–Cowell methods have `α = (1, −2, 1)`: `β₀ = 0` is explicit
//! (Störmer's formulas), `β₀ ≠ 0` implicit (Cowell's, Numerov's among them).
//! An implicit step solves for `x_{n+1}` by Newton's method on the force's
//! Jacobian, one iteration for a linear force. The state is the last
//! positions `(x_n, x_{n−1}, …)`, so `G` is the companion matrix of the
//! characteristic polynomial `Σ (α_i + β_i·H²)·ζ^{k−i}`, with its parasitic
//! roots; `lmm2:FILE.toml` files ([`super::file`]) give other `α` (the
//! symmetric methods of Lambert and Watson, 1976, with parasitic roots on the
//! unit circle).
//!
//! **Order.** With ascending indices `j = k − i` the method has order `p`
//! when `C_q = Σ α·j^q/q! − Σ β·j^{q−2}/(q−2)!` vanishes for `q ≤ p + 1`
//! (Henrici 1962; HNW I, III.10); it is zero-stable when `ρ(ζ) = Σ α_i ζ^{k−i}`
//! has its roots in the closed unit disc, those on the circle simple except
//! the double root 1.
//!
//! **Velocity.** The methods are for velocity-free forces. On a
//! velocity-dependent one each acceleration is evaluated at the difference
//! quotient of its positions (`(x_j − x_{j−1})/Δt`, as the Störmer–Verlet
//! two-step form does), so the order drops to 1 there. The velocity read
//! back is `v_n = (x_n − x_{n−1})/Δt + Δt·(7a_n + 6a_{n−1} − a_{n−2})/24`,
//! whose error is O(Δt⁴) like fourth-order positions' (the state keeps three
//! back positions for it even where the recursion needs fewer): a
//! higher-order recursion has higher-order positions, its velocities stay
//! fourth order. On a velocity-dependent force it is
//! `(x_n − x_{n−1})/Δt + Δt/2·a_n`.
//!
//! **Start.** The back positions come from steps of a one-step method
//! backwards from `(x₀, v₀)` ([`Start`]): RK4's errors of O(Δt⁵), which the
//! recursion accumulates to O(Δt⁴), keep order 4; DOP853's keep order 8.

use num_complex::Complex64;

use super::newton::ImplicitStage;
use super::trees::COEFFICIENT_PRECISION;
use super::{
    Component, Integrator, MAX_CARRIED, MethodInfo, RK4, Slot, Solve, State, StepResult, Tableau,
};
use crate::math;
use crate::model::{Force, Vector};

/// The most steps a method may span: the state holds `x_n` and
/// [`MAX_CARRIED`] positions before it.
pub const MAX_STEPS: usize = MAX_CARRIED + 1;

/// The one-step method whose backward steps give the back positions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// Classical RK4: keeps order 4.
    Rk4,
    /// Hairer's DOP853 tableau: keeps order 8.
    Dop853,
}

impl Start {
    /// The starts by name, as `lmm2:` files write them.
    pub const ALL: [Start; 2] = [Start::Rk4, Start::Dop853];

    /// The name a file writes (`start = "rk4"`).
    pub fn name(self) -> &'static str {
        match self {
            Start::Rk4 => "rk4",
            Start::Dop853 => "dop853",
        }
    }

    /// The highest order of a recursion this start keeps: a start of local
    /// error O(Δt^{q+1}) leaves a global error O(Δt^q).
    pub fn order(self) -> u32 {
        match self {
            Start::Rk4 => 4,
            Start::Dop853 => 8,
        }
    }
}

/// A second-order linear multistep method by its coefficients (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Cowell {
    /// Spec name.
    pub name: String,
    /// One line.
    pub description: String,
    /// Order of accuracy on velocity-free forces.
    pub order: u32,
    /// The coefficients `α_i` of `x_{n+1−i}`, `α₀ = 1` first; at most
    /// [`MAX_STEPS`] + 1.
    pub alpha: Vec<f64>,
    /// The weights `β_i` of `a_{n+1−i}`, `β₀` first; at most [`MAX_STEPS`] + 1.
    pub beta: Vec<f64>,
    /// How the back positions are made.
    pub start: Start,
}

/// How far from the unit circle a parasitic root of ρ may lie and count as
/// on it: well above the round-off of the deflation, well below any
/// coefficient a file would mean.
const ROOT_PRECISION: f64 = 1e-12;

/// `α = (1, −2, 1)`: Störmer–Cowell's left-hand side.
const STORMER_ALPHA: [f64; 3] = [1.0, -2.0, 1.0];

/// The positions a state of up to [`MAX_STEPS`] steps holds, newest first.
pub(crate) static POSITIONS: [Component; MAX_STEPS] = [
    Component::new(Slot::X, "x_n"),
    Component::new(Slot::Carried(0), "x_{n−1}"),
    Component::new(Slot::Carried(1), "x_{n−2}"),
    Component::new(Slot::Carried(2), "x_{n−3}"),
];

impl Cowell {
    /// Numerov's method (1924): `β = (1, 10, 1)/12`, implicit, order 4,
    /// periodic for `H² < 6` (`cos θ = (1 − 5H²/12)/(1 + H²/12)`).
    pub fn numerov() -> Self {
        Cowell {
            name: "numerov".into(),
            description: "Numerov: x₊ − 2x + x₋ = Δt²/12·(a₊ + 10a + a₋), implicit, order 4, periodic for Ω² < 6".into(),
            order: 4,
            alpha: STORMER_ALPHA.to_vec(),
            beta: vec![1.0 / 12.0, 10.0 / 12.0, 1.0 / 12.0],
            start: Start::Rk4,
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
            alpha: STORMER_ALPHA.to_vec(),
            beta: vec![0.0, 14.0 / 12.0, -5.0 / 12.0, 4.0 / 12.0, -1.0 / 12.0],
            start: Start::Rk4,
        }
    }

    /// The steps `k` the recursion spans: `x_{n+1}` back to `x_{n+1−k}`.
    fn steps(&self) -> usize {
        self.alpha.len().max(self.beta.len()) - 1
    }

    /// How many positions the state holds: `x_n` and the `k − 1` before it,
    /// at least two (the read-back uses `x_{n−1}`).
    fn positions(&self) -> usize {
        self.steps().max(2)
    }

    /// `(α, β)` in ascending order, `j = k − i`, both of length `k + 1`.
    fn ascending(&self) -> (Vec<f64>, Vec<f64>) {
        let k = self.steps();
        let at = |c: &[f64], j: usize| c.get(k - j).copied().unwrap_or(0.0);
        let alpha = (0..=k).map(|j| at(&self.alpha, j)).collect();
        let beta = (0..=k).map(|j| at(&self.beta, j)).collect();
        (alpha, beta)
    }

    /// The error constants `C_q = Σ α_j·j^q/q! − Σ β_j·j^{q−2}/(q−2)!`
    /// (ascending `j`) for `q = 0 … q_max`, each with the size of its terms.
    pub fn error_constants(&self, q_max: u32) -> Vec<(f64, f64)> {
        let (alpha, beta) = self.ascending();
        // j^q/q! by the recurrence t_q = t_{q−1}·j/q (0⁰ = 1).
        let scaled_power =
            |j: usize, q: u32| -> f64 { (1..=q).fold(1.0, |t, r| t * j as f64 / f64::from(r)) };
        (0..=q_max)
            .map(|q| {
                let mut value = 0.0;
                let mut size = 0.0;
                for j in 0..alpha.len() {
                    let term = alpha[j] * scaled_power(j, q);
                    value += term;
                    size += term.abs();
                    if q >= 2 {
                        let term = beta[j] * scaled_power(j, q - 2);
                        value -= term;
                        size += term.abs();
                    }
                }
                (value, size)
            })
            .collect()
    }

    /// The order by the conditions `C_0 = … = C_{p+1} = 0`, each to
    /// [`COEFFICIENT_PRECISION`] of its terms' size, up to `max`; 0 when
    /// the method is not consistent (`C_0`, `C_1` or `C_2` ≠ 0).
    pub fn recursion_order(&self, max: u32) -> u32 {
        let constants = self.error_constants(max + 1);
        let holds =
            |(value, size): &(f64, f64)| value.abs() <= COEFFICIENT_PRECISION * size.max(1.0);
        let satisfied = constants.iter().take_while(|c| holds(c)).count() as u32;
        satisfied.saturating_sub(2)
    }

    /// The roots of `ρ(ζ)/(ζ − 1)²` (degree `k − 2` ≤ 2), where
    /// `ρ(ζ) = Σ α_j ζ^j`: the parasitic roots at `H = 0`. `None` when
    /// `(ζ − 1)²` does not divide `ρ` (an inconsistent method).
    pub fn parasitic_roots(&self) -> Option<Vec<Complex64>> {
        let (alpha, _) = self.ascending();
        // Divide twice by (ζ − 1), highest power first.
        let mut p: Vec<f64> = alpha.iter().rev().copied().collect();
        for _ in 0..2 {
            let mut quotient = Vec::with_capacity(p.len() - 1);
            let mut carry = 0.0;
            for &c in &p[..p.len() - 1] {
                carry += c;
                quotient.push(carry);
            }
            let remainder = carry + p[p.len() - 1];
            let size: f64 = p.iter().map(|c| c.abs()).sum();
            if remainder.abs() > COEFFICIENT_PRECISION * size {
                return None;
            }
            p = quotient;
        }
        Some(match p.as_slice() {
            [_] => Vec::new(),
            [a, b] => vec![Complex64::new(-b / a, 0.0)],
            [a, b, c] => {
                let disc = Complex64::new(b * b - 4.0 * a * c, 0.0).sqrt();
                let lead = Complex64::new(-b, 0.0);
                vec![(lead + disc) / (2.0 * a), (lead - disc) / (2.0 * a)]
            }
            longer => unreachable!("at most {MAX_STEPS} steps, not {}", longer.len() + 1),
        })
    }

    /// Why the method is not zero-stable, if it is not: a parasitic root
    /// outside the unit disc, a double one on the circle, or one at 1 (a
    /// triple root there).
    pub fn zero_instability(&self) -> Option<String> {
        let Some(roots) = self.parasitic_roots() else {
            return Some(
                "ρ(ζ) = Σ α_j ζ^j does not have the double root ζ = 1 of a consistent method"
                    .into(),
            );
        };
        // The deflated roots of a consistent ρ carry errors of a few ε.
        let on_circle = |z: &Complex64| (math::norm(z) - 1.0).abs() <= ROOT_PRECISION;
        for (i, z) in roots.iter().enumerate() {
            let text = format!("{:.6}{:+.6}i", z.re, z.im);
            if math::norm(z) > 1.0 + ROOT_PRECISION {
                return Some(format!(
                    "ρ has the root {text} outside the unit circle (|ζ| − 1 = {:.1e})",
                    math::norm(z) - 1.0
                ));
            }
            if math::norm(z - 1.0) <= ROOT_PRECISION {
                return Some("ρ has ζ = 1 as a triple root".into());
            }
            if on_circle(z) && roots[i + 1..].iter().any(|w| math::norm(w - z) <= 1e-6) {
                return Some(format!("ρ has the double root {text} on the unit circle"));
            }
        }
        None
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

    const LAYOUT: Option<&'static [Component]> = None;

    fn layout(&self) -> &'static [Component] {
        &POSITIONS[..self.positions()]
    }

    fn conditions_order(&self) -> Option<u32> {
        Some(self.order.min(self.start.order()))
    }

    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        match self.start {
            Start::Rk4 => back_positions(&RK4, force, x0, v0, t0, dt),
            Start::Dop853 => back_positions(&Tableau::dop853(), force, x0, v0, t0, dt),
        }
    }

    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let k = self.positions();
        let [x1, x2, x3] = &state.carried;
        let all = [&state.x, x1, x2, x3];
        let xs = &all[..k];
        let h2 = dt * dt;
        // −Σ_{i≥1} α_i x_{n+1−i} + Δt²·Σ_{i≥1} β_i a_{n+1−i}.
        let mut rhs = xs[0].scaled(-self.alpha[1]);
        for (i, &a) in self.alpha.iter().enumerate().skip(2) {
            if a != 0.0 {
                rhs.axpy(-a, xs[i - 1]);
            }
        }
        for (j, &b) in self.beta.iter().enumerate().skip(1) {
            if b != 0.0 {
                let a = self.accel_at(force, xs, j - 1, state.t, dt);
                rhs.axpy(h2 * b, &a);
            }
        }
        let b0 = self.beta[0];
        let x_next = if b0 == 0.0 {
            rhs
        } else {
            // The unknown is x_{n+1} itself: u = rhs + β₀Δt²·a(u, (u − x_n)/Δt).
            // For a linear force Newton from 0 is then the division
            // rhs/(1 + β₀H²); with a₊ as the unknown, x₊ = rhs + β₀Δt²·a₊
            // would be the difference of two numbers of size H² and lose
            // every digit at large Ω.
            let zero = rhs.zeros_like();
            let stage = ImplicitStage {
                x_hat: &zero,
                cx: 1.0,
                v_hat: &xs[0].scaled(-1.0 / dt),
                cv: 1.0 / dt,
                b: &rhs,
                s: h2 * b0,
                t: state.t + dt,
            };
            stage.solve(force, rhs.clone())?.u
        };
        // Beyond the layout the shift keeps the back positions the read-back needs.
        state.carried.rotate_right(1);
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

/// A state at `(x₀, v₀, t₀)` whose back positions come from backward steps
/// of `method`.
fn back_positions<M: Integrator, V: Vector, F: Force<V>>(
    method: &M,
    force: &F,
    x0: V,
    v0: V,
    t0: f64,
    dt: f64,
) -> State<V> {
    let mut back = State::new(x0.clone(), v0.clone(), t0);
    let mut state = State::new(x0, v0, t0);
    for i in 0..MAX_CARRIED {
        // A one-step method on a linear or smooth force never fails; a
        // failing force leaves the back positions where they were, and the
        // first step reports it.
        if method.step(force, &mut back, -dt).is_err() {
            break;
        }
        state.carried[i] = back.x.clone();
    }
    state
}
