//! Explicit Runge–Kutta methods on the first-order system `q' = (v, a(x, v, t))`:
//! forward Euler (one stage), Kutta's third-order method and classical RK4 as
//! fixed-size explicit tableaux, and [`Tableau`]: any Butcher tableau (explicit,
//! diagonally implicit or fully implicit), for the built-in Gauss methods and files.

use super::newton::{ImplicitStage, coupled_stages};
use super::{Integrator, MethodInfo, Solve, State};
use crate::model::{Force, StepError, Vector};

/// An explicit Runge–Kutta method with `S` stages, given by its Butcher tableau.
///
/// Stage `i` evaluates `k_i = f(q + Δt·Σ_{j<i} a_ij k_j, t + c_i Δt)`;
/// the step is `q₊ = q + Δt·Σ b_i k_i`. Applied to `q' = λq` this gives the
/// stability polynomial `R(z) = 1 + z·bᵀ(I − zA)⁻¹𝟙`, which is all the
/// analysis sees (through the step, never through `R`).
#[derive(Clone, Debug)]
pub struct ExplicitRk<const S: usize> {
    /// Name the method is known by.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Order of accuracy.
    pub order: u32,
    /// Strictly lower-triangular coupling coefficients `a_ij`.
    pub a: [[f64; S]; S],
    /// Weights `b_i`.
    pub b: [f64; S],
    /// Nodes `c_i`.
    pub c: [f64; S],
}

/// Forward Euler, `q₊ = q + Δt·f(q)`: the one-stage Runge–Kutta method.
pub const FORWARD_EULER: ExplicitRk<1> = ExplicitRk {
    name: "forward-euler",
    description: "q₊ = q + Δt·f(q); unconditionally unstable on oscillation",
    order: 1,
    a: [[0.0]],
    b: [1.0],
    c: [0.0],
};

/// Kutta's third-order method (b = 1/6, 2/3, 1/6).
pub const RK3: ExplicitRk<3> = ExplicitRk {
    name: "rk3",
    description: "Kutta's third-order Runge–Kutta method",
    order: 3,
    a: [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [-1.0, 2.0, 0.0]],
    b: [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 1.0],
};

/// The classical fourth-order Runge–Kutta method.
pub const RK4: ExplicitRk<4> = ExplicitRk {
    name: "rk4",
    description: "classical fourth-order Runge–Kutta method",
    order: 4,
    a: [
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
};

impl<const S: usize> Integrator for ExplicitRk<S> {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: self.name.to_string(),
            family: "runge-kutta",
            solve: Solve::Explicit,
            symplectic: false,
            order: Some(self.order),
            description: self.description.to_string(),
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError> {
        const { assert!(S <= 4, "the stages are unrolled up to four") };
        // k_i = (kx_i, kv_i) = (v_i, a(x_i, v_i)).
        let mut kx: [V; S] = std::array::from_fn(|_| state.x.zeros_like());
        let mut kv: [V; S] = std::array::from_fn(|_| state.x.zeros_like());
        // Unrolled (stage `i` written out for each constant `i`), so that the
        // built-in tableaux' coefficients are constants in the compiled step:
        // zero entries vanish and the stages stay in registers.
        macro_rules! stage {
            ($i:literal) => {
                if $i < S {
                    let (xi, vi) = stage_point(state, &self.a[$i][..$i], &kx, &kv, dt);
                    kv[$i] = match ($i, state.accel.take()) {
                        // The first stage is a(x_n, v_n): reuse it when the caller has it.
                        (0, Some(a)) => a,
                        _ => force.accel(&xi, &vi, state.t + self.c[$i] * dt),
                    };
                    kx[$i] = vi;
                }
            };
        }
        stage!(0);
        stage!(1);
        stage!(2);
        stage!(3);
        advance(state, &self.b, &kx, &kv, dt);
        Ok(())
    }
}

/// `(x + Δt·Σ_j a_j·kx_j, v + Δt·Σ_j a_j·kv_j)` over the given coefficients of a stage's row.
#[inline(always)]
fn stage_point<V: Vector>(state: &State<V>, row: &[f64], kx: &[V], kv: &[V], dt: f64) -> (V, V) {
    let mut xi = state.x.clone();
    let mut vi = state.v.clone();
    for (j, &aij) in row.iter().enumerate() {
        if aij != 0.0 {
            xi.axpy(dt * aij, &kx[j]);
            vi.axpy(dt * aij, &kv[j]);
        }
    }
    (xi, vi)
}

/// `q₊ = q + Δt·Σ b_i·k_i`, and the time.
#[inline(always)]
fn advance<V: Vector>(state: &mut State<V>, b: &[f64], kx: &[V], kv: &[V], dt: f64) {
    for (i, &bi) in b.iter().enumerate() {
        state.x.axpy(dt * bi, &kx[i]);
        state.v.axpy(dt * bi, &kv[i]);
    }
    state.t += dt;
}

/// How a tableau's stages are solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Structure {
    /// `a` strictly lower triangular: force evaluations only.
    Explicit,
    /// `a` lower triangular with a nonzero diagonal: one implicit stage at a time.
    DiagonallyImplicit,
    /// Anything else: all stages coupled, one faer solve per Newton iteration.
    FullyImplicit,
}

/// A Runge–Kutta method of any structure, from its Butcher tableau
/// (built in: implicit midpoint, Gauss–Legendre 2; or read from a file).
///
/// On `q' = (v, a(x, v))` stage `i` has velocity `V_i = v + Δt·Σ_j a_ij·K_j`
/// and position `X_i = x + Δt·Σ_j a_ij·V_j`, with `K_i = a(X_i, V_i, t + c_iΔt)`;
/// the step is `x₊ = x + Δt·Σ b_i·V_i`, `v₊ = v + Δt·Σ b_i·K_i`.
#[derive(Clone, Debug, PartialEq)]
pub struct Tableau {
    /// Spec name.
    pub name: String,
    /// One line.
    pub description: String,
    /// Order of accuracy, where known.
    pub order: Option<u32>,
    /// Coefficients `a_ij`, `s` rows of `s`.
    pub a: Vec<Vec<f64>>,
    /// Weights `b_i`.
    pub b: Vec<f64>,
    /// Nodes `c_i`.
    pub c: Vec<f64>,
    /// Weights of an embedded solution of another order, where given.
    pub b_embedded: Option<Vec<f64>>,
}

impl Tableau {
    /// Implicit midpoint: one Gauss–Legendre stage, `a = 1/2`, `b = 1`, `c = 1/2`.
    pub fn implicit_midpoint() -> Self {
        Tableau {
            name: "implicit-midpoint".into(),
            description:
                "one-stage Gauss–Legendre: q₊ = q + Δt·f((q + q₊)/2); symplectic, no damping".into(),
            order: Some(2),
            a: vec![vec![0.5]],
            b: vec![1.0],
            c: vec![0.5],
            b_embedded: None,
        }
    }

    /// Two-stage Gauss–Legendre, order 4, symplectic:
    /// `c = 1/2 ∓ √3/6`, `a = [[1/4, 1/4 − √3/6], [1/4 + √3/6, 1/4]]`, `b = [1/2, 1/2]`.
    pub fn gauss_legendre_2() -> Self {
        let r = 3f64.sqrt() / 6.0;
        Tableau {
            name: "gauss-legendre-2".into(),
            description: "two-stage Gauss–Legendre (fully implicit), order 4, symplectic".into(),
            order: Some(4),
            a: vec![vec![0.25, 0.25 - r], vec![0.25 + r, 0.25]],
            b: vec![0.5, 0.5],
            c: vec![0.5 - r, 0.5 + r],
            b_embedded: None,
        }
    }

    /// Explicit, diagonally implicit or fully implicit.
    pub fn structure(&self) -> Structure {
        let s = self.b.len();
        let upper = (0..s).any(|i| (i + 1..s).any(|j| self.a[i][j] != 0.0));
        let diagonal = (0..s).any(|i| self.a[i][i] != 0.0);
        match (upper, diagonal) {
            (true, _) => Structure::FullyImplicit,
            (false, true) => Structure::DiagonallyImplicit,
            (false, false) => Structure::Explicit,
        }
    }

    /// Symplectic on general Hamiltonian problems: `b_i·a_ij + b_j·a_ji = b_i·b_j`
    /// for all `i, j` (to 1e-14), the condition of Lasagni, Sanz-Serna and Suris.
    pub fn is_symplectic(&self) -> bool {
        let s = self.b.len();
        (0..s).all(|i| {
            (0..s).all(|j| {
                (self.b[i] * self.a[i][j] + self.b[j] * self.a[j][i] - self.b[i] * self.b[j]).abs()
                    <= 1e-14
            })
        })
    }

    /// The highest order `p ≤ 5` whose order conditions (Butcher's rooted trees,
    /// 17 of them up to order 5) the tableau satisfies to 1e-12.
    pub fn order_from_conditions(&self) -> u32 {
        let s = self.b.len();
        let dot = |u: &[f64], w: &[f64]| u.iter().zip(w).map(|(p, q)| p * q).sum::<f64>();
        let mul =
            |u: &[f64], w: &[f64]| -> Vec<f64> { u.iter().zip(w).map(|(p, q)| p * q).collect() };
        let am = |u: &[f64]| -> Vec<f64> { (0..s).map(|i| dot(&self.a[i], u)).collect() };
        let b = &self.b;
        let e = vec![1.0; s];
        let c = am(&e);
        let c2 = mul(&c, &c);
        let c3 = mul(&c2, &c);
        let ac = am(&c);
        let ac2 = am(&c2);
        let aac = am(&ac);
        let holds = |v: f64, exact: f64| (v - exact).abs() <= 1e-12;
        let conditions: [&[(f64, f64)]; 5] = [
            &[(dot(b, &e), 1.0)],
            &[(dot(b, &c), 0.5)],
            &[(dot(b, &c2), 1.0 / 3.0), (dot(b, &ac), 1.0 / 6.0)],
            &[
                (dot(b, &c3), 0.25),
                (dot(b, &mul(&c, &ac)), 1.0 / 8.0),
                (dot(b, &ac2), 1.0 / 12.0),
                (dot(b, &aac), 1.0 / 24.0),
            ],
            &[
                (dot(b, &mul(&c3, &c)), 0.2),
                (dot(b, &mul(&c2, &ac)), 0.1),
                (dot(b, &mul(&c, &ac2)), 1.0 / 15.0),
                (dot(b, &mul(&c, &aac)), 1.0 / 30.0),
                (dot(b, &mul(&ac, &ac)), 1.0 / 20.0),
                (dot(b, &am(&c3)), 1.0 / 20.0),
                (dot(b, &am(&mul(&c, &ac))), 1.0 / 40.0),
                (dot(b, &am(&ac2)), 1.0 / 60.0),
                (dot(b, &am(&aac)), 1.0 / 120.0),
            ],
        ];
        conditions
            .iter()
            .take_while(|group| group.iter().all(|(v, exact)| holds(*v, *exact)))
            .count() as u32
    }
}

impl Integrator for Tableau {
    fn info(&self) -> MethodInfo {
        let structure = self.structure();
        MethodInfo {
            name: self.name.clone(),
            family: "runge-kutta",
            solve: if structure == Structure::Explicit {
                Solve::Explicit
            } else {
                Solve::Implicit
            },
            symplectic: self.is_symplectic(),
            order: self.order,
            description: self.description.clone(),
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError> {
        let s = self.b.len();
        if self.structure() == Structure::FullyImplicit {
            let (kx, kv) =
                coupled_stages(force, &state.x, &state.v, state.t, dt, &self.a, &self.c)?;
            state.accel = None;
            advance(state, &self.b, &kx, &kv, dt);
            return Ok(());
        }
        let mut kx: Vec<V> = Vec::with_capacity(s);
        let mut kv: Vec<V> = Vec::with_capacity(s);
        let mut cached = state.accel.take();
        for i in 0..s {
            let (xi, vi) = stage_point(state, &self.a[i][..i], &kx, &kv, dt);
            let t = state.t + self.c[i] * dt;
            let h = dt * self.a[i][i];
            let (vi, ki) = if h == 0.0 {
                let ki = match (i, cached.take()) {
                    (0, Some(a)) => a,
                    _ => force.accel(&xi, &vi, t),
                };
                (vi, ki)
            } else {
                // u = K_i: V_i = ṽ + h·u, X_i = x̃ + h·ṽ + h²·u.
                let stage = ImplicitStage {
                    x_hat: &xi.plus(&[(h, &vi)]),
                    cx: h * h,
                    v_hat: &vi,
                    cv: h,
                    b: &vi.zeros_like(),
                    s: 1.0,
                    t,
                };
                let guess = kv.last().cloned().unwrap_or_else(|| vi.zeros_like());
                let end = stage.solve(force, guess)?;
                // The unknown itself: a(X_i, V_i) re-evaluated would multiply
                // the round-off of X_i by the stiffness.
                (end.v, end.u)
            };
            kx.push(vi);
            kv.push(ki);
        }
        advance(state, &self.b, &kx, &kv, dt);
        Ok(())
    }
}
