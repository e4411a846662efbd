//! Runge–Kutta–Nyström methods, written for the second-order equation
//! `x'' = a(x, v, t)` itself (Hairer, Nørsett and Wanner, *Solving ODEs I*,
//! §II.14). An explicit `s`-stage method in the general form is
//!
//! ```text
//! Xᵢ = x + cᵢ·Δt·v + Δt²·Σⱼ āᵢⱼ·kⱼ,   Vᵢ = v + Δt·Σⱼ aᵢⱼ·kⱼ,   kᵢ = a(Xᵢ, Vᵢ, t + cᵢΔt)
//! x₊ = x + Δt·v + Δt²·Σᵢ b̄ᵢ·kᵢ,        v₊ = v + Δt·Σᵢ bᵢ·kᵢ
//! ```
//!
//! with `ā`, `a` strictly lower triangular. A method without `a` is the
//! special form for `x'' = a(x)`: it refuses a velocity-dependent force
//! ([`StepError::VelocityDependent`]) rather than guess stage velocities.
//! For a velocity-free force the
//! stage velocities are never read, and a stage whose `cᵢ` and row of `ā`
//! repeat an earlier one's is that stage: its force is not evaluated again.
//! That is how the classical fourth-order method takes four evaluations with
//! a velocity-dependent force and three without (the special form for
//! `x'' = a(x)`).

use super::{ErrorEstimate, Integrator, MethodInfo, Solve, State, StepResult};
use crate::model::{Force, StepError, Vector};

/// An embedded solution's position and velocity weights `(b̄̂, b̂)` and its order.
pub type EmbeddedWeights = (Vec<f64>, Vec<f64>, u32);

/// An explicit Runge–Kutta–Nyström method in the general form (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Nystrom {
    /// Spec name.
    pub name: String,
    /// One line.
    pub description: String,
    /// Order of accuracy, in the general form.
    pub order: Option<u32>,
    /// Nodes `cᵢ`.
    pub c: Vec<f64>,
    /// Position coefficients `āᵢⱼ` (row `i` has `i` entries).
    pub a_bar: Vec<Vec<f64>>,
    /// Velocity coefficients `aᵢⱼ` (row `i` has `i` entries); `None`: the
    /// special form, for velocity-free forces only.
    pub a: Option<Vec<Vec<f64>>>,
    /// Position weights `b̄ᵢ`.
    pub b_bar: Vec<f64>,
    /// Velocity weights `bᵢ`.
    pub b: Vec<f64>,
    /// An embedded pair's weights `(b̄̂, b̂)` and their order, for an error
    /// estimate from the same stages.
    pub embedded: Option<EmbeddedWeights>,
    /// For each stage, an earlier stage with the same `cᵢ` and row of `ā`:
    /// the same force on a velocity-free problem.
    same_position: Vec<Option<usize>>,
    /// The last stage is `a(x₊, v₊)` (`c = 1`, its rows the weights): on a
    /// velocity-free force it is the next step's first (first same as last).
    first_same_as_last: bool,
}

impl Nystrom {
    /// A method from its coefficients: row `i` of `a_bar` and of `a` keeps
    /// its first `i` entries (shorter rows are filled with 0; entries on
    /// and above the diagonal are not read: the method is explicit).
    #[allow(
        clippy::too_many_arguments,
        reason = "the five coefficient arrays of the method's definition, each named as in the literature"
    )]
    pub fn new(
        name: &str,
        description: &str,
        order: Option<u32>,
        c: Vec<f64>,
        a_bar: Vec<Vec<f64>>,
        a: Option<Vec<Vec<f64>>>,
        b_bar: Vec<f64>,
        b: Vec<f64>,
    ) -> Self {
        let padded = |rows: Vec<Vec<f64>>| -> Vec<Vec<f64>> {
            rows.into_iter()
                .enumerate()
                .map(|(i, mut row)| {
                    row.resize(i, 0.0);
                    row
                })
                .collect()
        };
        let (a_bar, a) = (padded(a_bar), a.map(padded));
        let same_position = (0..c.len())
            .map(|i| {
                (0..i).find(|&j| {
                    c[j] == c[i]
                        && a_bar[i][j..].iter().all(|x| *x == 0.0)
                        && a_bar[i][..j] == a_bar[j][..]
                })
            })
            .collect();
        let s = c.len();
        let first_same_as_last = s > 1
            && c[0] == 0.0
            && c[s - 1] == 1.0
            && b_bar[s - 1] == 0.0
            && a_bar[s - 1][..] == b_bar[..s - 1];
        Nystrom {
            name: name.into(),
            description: description.into(),
            order,
            c,
            a_bar,
            a,
            b_bar,
            b,
            embedded: None,
            same_position,
            first_same_as_last,
        }
    }

    /// The same method with embedded weights `(b̄̂, b̂)` of order `order`.
    pub fn with_embedded(self, b_bar: Vec<f64>, b: Vec<f64>, order: u32) -> Self {
        Nystrom {
            embedded: Some((b_bar, b, order)),
            ..self
        }
    }

    /// Nyström's classical fourth-order method (1925), the general form of
    /// Kreyszig's and Hairer–Nørsett–Wanner's §II.14:
    /// `c = (0, ½, ½, 1)`, `ā₂₁ = ā₃₁ = ⅛`, `ā₄₃ = ½`, `a₂₁ = a₃₂ = ½`,
    /// `a₄₃ = 1`, `b̄ = (⅙, ⅙, ⅙, 0)`, `b = (⅙, ⅓, ⅓, ⅙)`. Its second and
    /// third stages share a position, so on `x'' = a(x)` it is the
    /// three-stage special method `c = (0, ½, 1)`, `b̄ = (⅙, ⅓, 0)`,
    /// `b = (⅙, ⅔, ⅙)`: on `a = −ω²x`, `tr G = 2 − H² + H⁴/12` and
    /// `det G = 1 − H⁶/288`.
    pub fn classical4() -> Self {
        let sixth = 1.0 / 6.0;
        Self::new(
            "nystrom4",
            "Nyström's classical fourth-order RKN method for x'' = a(x, v): three evaluations per step on a velocity-free force, four otherwise",
            Some(4),
            vec![0.0, 0.5, 0.5, 1.0],
            vec![vec![], vec![0.125], vec![0.125, 0.0], vec![0.0, 0.0, 0.5]],
            Some(vec![vec![], vec![0.5], vec![0.0, 0.5], vec![0.0, 0.0, 1.0]]),
            vec![sixth, sixth, sixth, 0.0],
            vec![sixth, 2.0 * sixth, 2.0 * sixth, sixth],
        )
    }
}

impl Nystrom {
    /// Suris' conditions (Hairer, Lubich and Wanner, *Geometric Numerical
    /// Integration*, Theorem VI.4.1) on `x'' = a(x)`: `b̄ᵢ = bᵢ(1 − cᵢ)` and
    /// `bᵢ(b̄ⱼ − āᵢⱼ) = bⱼ(b̄ᵢ − āⱼᵢ)` for all `i, j`, to round-off.
    pub fn is_symplectic(&self) -> bool {
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-14 * (1.0 + x.abs().max(y.abs()));
        let s = self.b.len();
        let bar = |i: usize, j: usize| if j < i { self.a_bar[i][j] } else { 0.0 };
        (0..s).all(|i| close(self.b_bar[i], self.b[i] * (1.0 - self.c[i])))
            && (0..s).all(|i| {
                (0..s).all(|j| {
                    close(
                        self.b[i] * (self.b_bar[j] - bar(i, j)),
                        self.b[j] * (self.b_bar[i] - bar(j, i)),
                    )
                })
            })
    }
}

impl Integrator for Nystrom {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: self.name.clone(),
            family: "nystrom",
            solve: Solve::Explicit,
            symplectic: self.is_symplectic(),
            order: self.order,
            description: self.description.clone(),
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let k = self.stages(force, state, dt)?;
        self.finish(force, state, dt, &k);
        Ok(())
    }

    fn embedded_order(&self) -> Option<u32> {
        self.embedded.as_ref().map(|e| e.2)
    }

    fn step_with_error<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<Option<ErrorEstimate<V>>, StepError> {
        let k = self.stages(force, state, dt)?;
        let error = self.embedded.as_ref().map(|(b_bar_hat, b_hat, _)| {
            let mut x = state.x.zeros_like();
            let mut v = state.v.zeros_like();
            for (i, ki) in k.iter().enumerate() {
                x.axpy((self.b_bar[i] - b_bar_hat[i]) * dt * dt, ki);
                v.axpy((self.b[i] - b_hat[i]) * dt, ki);
            }
            ErrorEstimate::Embedded(x, v)
        });
        self.finish(force, state, dt, &k);
        Ok(error)
    }
}

impl Nystrom {
    /// The stage forces `kᵢ` of a step from `state`.
    #[inline(always)]
    fn stages<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<Vec<V>, StepError> {
        let velocity_free = force.is_velocity_free();
        if self.a.is_none() && !velocity_free {
            return Err(StepError::VelocityDependent);
        }
        let cached = state.accel.take().filter(|_| velocity_free);
        let mut k: Vec<V> = Vec::with_capacity(self.c.len());
        for (i, &c) in self.c.iter().enumerate() {
            if velocity_free && let Some(j) = self.same_position[i] {
                let again = k[j].clone();
                k.push(again);
                continue;
            }
            if i == 0
                && let Some(a0) = &cached
            {
                k.push(a0.clone());
                continue;
            }
            let mut x = state.x.clone();
            x.axpy(c * dt, &state.v);
            for (j, kj) in k.iter().enumerate() {
                x.axpy(self.a_bar[i][j] * dt * dt, kj);
            }
            // A velocity-free force never reads the stage velocity.
            let v = match &self.a {
                Some(a) if !velocity_free => {
                    let mut v = state.v.clone();
                    for (j, kj) in k.iter().enumerate() {
                        v.axpy(a[i][j] * dt, kj);
                    }
                    Some(v)
                }
                _ => None,
            };
            k.push(force.accel(&x, v.as_ref().unwrap_or(&state.v), state.t + c * dt));
        }
        Ok(k)
    }

    /// `x₊`, `v₊` and the time from the stage forces; the last stage's force
    /// left for the next step where it is `a(x₊)`.
    #[inline(always)]
    fn finish<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64, k: &[V]) {
        state.x.axpy(dt, &state.v);
        for (i, ki) in k.iter().enumerate() {
            state.x.axpy(self.b_bar[i] * dt * dt, ki);
            state.v.axpy(self.b[i] * dt, ki);
        }
        state.t += dt;
        state.accel =
            (self.first_same_as_last && force.is_velocity_free()).then(|| k[k.len() - 1].clone());
    }
}
