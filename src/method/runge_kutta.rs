//! Explicit Runge–Kutta methods on the first-order system `q' = (v, a(x, v, t))`:
//! forward Euler (one stage), Kutta's third-order method, classical RK4 and the
//! embedded pairs Dormand–Prince 5(4) and Bogacki–Shampine 3(2) as fixed-size
//! explicit tableaux, and [`Tableau`]: any Butcher tableau (explicit,
//! diagonally implicit or fully implicit), for the built-in Gauss methods and files.
//!
//! A tableau with embedded weights `b̂` also gives the error estimate of a step,
//! `q₊ − q̂₊ = Δt·Σ (b_i − b̂_i)·k_i`, from the same stages ([`Integrator::step_with_error`]);
//! the step itself always advances with `b` (local extrapolation).

use super::newton::{ImplicitStage, coupled_stages};
use super::trees;
use super::{ErrorEstimate, Integrator, MethodInfo, Solve, State, StepResult};
use crate::model::{Force, StepError, Vector, filled};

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
    /// The embedded solution, for methods that estimate their error.
    pub embedded: Option<Embedded<S>>,
}

/// The embedded solution of a pair: its weights `b̂_i` and its order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Embedded<const S: usize> {
    /// Weights `b̂_i`.
    pub b: [f64; S],
    /// Order of `q̂₊ = q + Δt·Σ b̂_i k_i` (one less than the method's, for these pairs).
    pub order: u32,
}

/// Forward Euler, `q₊ = q + Δt·f(q)`: the one-stage Runge–Kutta method.
pub const FORWARD_EULER: ExplicitRk<1> = ExplicitRk {
    name: "forward-euler",
    description: "q₊ = q + Δt·f(q); unconditionally unstable on oscillation",
    order: 1,
    a: [[0.0]],
    b: [1.0],
    c: [0.0],
    embedded: None,
};

/// Kutta's third-order method (b = 1/6, 2/3, 1/6).
pub const RK3: ExplicitRk<3> = ExplicitRk {
    name: "rk3",
    description: "Kutta's third-order Runge–Kutta method",
    order: 3,
    a: [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [-1.0, 2.0, 0.0]],
    b: [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 1.0],
    embedded: None,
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
    embedded: None,
};

/// Dormand and Prince's 5(4) pair (1980): seven stages, the last evaluated at
/// the new point and reused as the next step's first (first-same-as-last, six
/// evaluations per step); fifth order in `b`, fourth in `b̂`.
pub const DOPRI5: ExplicitRk<7> = ExplicitRk {
    name: "dopri5",
    description: "Dormand–Prince 5(4) embedded pair, first-same-as-last: six evaluations per step, an error estimate for adaptive steps",
    order: 5,
    a: [
        [0.0; 7],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
            0.0,
        ],
        DOPRI5_B,
    ],
    b: DOPRI5_B,
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    embedded: Some(Embedded {
        b: [
            5179.0 / 57600.0,
            0.0,
            7571.0 / 16695.0,
            393.0 / 640.0,
            -92097.0 / 339200.0,
            187.0 / 2100.0,
            1.0 / 40.0,
        ],
        order: 4,
    }),
};

const DOPRI5_B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Bogacki and Shampine's 3(2) pair (1989): four stages, first-same-as-last
/// (three evaluations per step); third order in `b`, second in `b̂`.
pub const BS3: ExplicitRk<4> = ExplicitRk {
    name: "bs3",
    description: "Bogacki–Shampine 3(2) embedded pair, first-same-as-last: three evaluations per step, an error estimate for adaptive steps",
    order: 3,
    a: [[0.0; 4], [0.5, 0.0, 0.0, 0.0], [0.0, 0.75, 0.0, 0.0], BS3_B],
    b: BS3_B,
    c: [0.0, 0.5, 0.75, 1.0],
    embedded: Some(Embedded {
        b: [7.0 / 24.0, 0.25, 1.0 / 3.0, 0.125],
        order: 2,
    }),
};

const BS3_B: [f64; 4] = [2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0];

impl<const S: usize> ExplicitRk<S> {
    /// First-same-as-last: the last stage is evaluated at the new point
    /// (`c_s = 1`, its row of `a` equal to `b`, `b_s = 0`), so its force is the
    /// next step's first.
    #[inline(always)]
    pub fn is_fsal(&self) -> bool {
        is_fsal(&self.a[S - 1], &self.b, self.c[S - 1])
    }

    /// The step, and with `ESTIMATE` the embedded error estimate from the same
    /// stages, written to `error`. Not returned: a `Result<Option<(V, V)>, _>`
    /// return, even inlined, keeps the estimate's work in the sweep kernels
    /// of methods that have none.
    #[inline(always)]
    fn advance_estimating<const ESTIMATE: bool, V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
        error: &mut Option<ErrorEstimate<V>>,
    ) -> Result<(), StepError> {
        const { assert!(S <= 7, "the stages are unrolled up to seven") };
        // k_i = (kx_i, kv_i) = (v_i, a(x_i, v_i)).
        let zero = state.x.zeros_like();
        let mut kx: [V; S] = filled(&zero);
        let mut kv: [V; S] = filled(&zero);
        let fsal = self.is_fsal();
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
                    if $i + 1 == S && fsal {
                        // The last stage point is q₊ (its row of `a` is `b`), and
                        // its force the next step's first.
                        state.set(xi, kx[$i].clone(), Some(kv[$i].clone()), dt);
                    }
                }
            };
        }
        stage!(0);
        stage!(1);
        stage!(2);
        stage!(3);
        stage!(4);
        stage!(5);
        stage!(6);
        if !fsal {
            advance(state, &self.b, &kx, &kv, dt);
        }
        if ESTIMATE && let Some(e) = &self.embedded {
            let (x, v) = embedded_error(&self.b, &e.b, &kx, &kv, dt);
            *error = Some(ErrorEstimate::Embedded(x, v));
        }
        Ok(())
    }
}

/// See [`ExplicitRk::is_fsal`]: `a_s = b`, `c_s = 1`.
#[inline(always)]
fn is_fsal(last_row: &[f64], b: &[f64], c_last: f64) -> bool {
    let s = b.len();
    s > 1 && c_last == 1.0 && b[s - 1] == 0.0 && last_row == b
}

/// `q₊ − q̂₊ = Δt·Σ (b_i − b̂_i)·k_i`: the error estimate of an embedded pair.
#[inline(always)]
fn embedded_error<V: Vector>(b: &[f64], b_hat: &[f64], kx: &[V], kv: &[V], dt: f64) -> (V, V) {
    let mut ex = kx[0].zeros_like();
    let mut ev = kv[0].zeros_like();
    for (i, (bi, bhi)) in b.iter().zip(b_hat).enumerate() {
        let w = dt * (bi - bhi);
        if w != 0.0 {
            ex.axpy(w, &kx[i]);
            ev.axpy(w, &kv[i]);
        }
    }
    (ex, ev)
}

/// `step` and `step_with_error` of a type whose `advance_estimating`
/// gives both from the same stages (with `ESTIMATE`, the embedded error
/// estimate too). `step` is always inlined (a sweep's kernel is compiled for
/// its instruction set only with the step inside it); the attribute given
/// goes on `step_with_error`.
macro_rules! steps_from_advance {
    ($(#[$with_error:meta])?) => {
        #[inline(always)]
        fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
            self.advance_estimating::<false, V, F>(force, state, dt, &mut None)
        }

        $(#[$with_error])?
        fn step_with_error<V: Vector, F: Force<V>>(
            &self,
            force: &F,
            state: &mut State<V>,
            dt: f64,
        ) -> Result<Option<ErrorEstimate<V>>, StepError> {
            let mut error = None;
            self.advance_estimating::<true, V, F>(force, state, dt, &mut error)?;
            Ok(error)
        }
    };
}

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

    steps_from_advance!(#[inline(always)]);

    fn embedded_order(&self) -> Option<u32> {
        self.embedded.map(|e| e.order)
    }

    fn conditions_order(&self) -> Option<u32> {
        trees::ButcherTableau::new(&self.a, &self.b, &self.c)
            .ok()
            .map(|t| t.order())
    }
}

/// A built-in explicit tableau named by a type ([`Builtin`]): its
/// coefficients are the constant [`BuiltinTableau::TABLEAU`].
pub(crate) trait BuiltinTableau<const S: usize>: Sync {
    /// The tableau.
    const TABLEAU: ExplicitRk<S>;
}

/// A built-in explicit Runge–Kutta method whose tableau is part of its type
/// ([`BuiltinTableau`]), not data behind a reference: wherever its step is
/// compiled — a sweep's row, a chunk of particles, behind rayon's and the
/// instruction-set dispatch's function boundaries — the coefficients are
/// constants, so zero entries vanish and no coefficient is loaded or tested
/// (through `&ExplicitRk` each is loaded and compared with zero on every
/// stage of every step). It steps exactly as its [`ExplicitRk`] does; only
/// [`Method`](super::Method) names it.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Builtin<T, const S: usize>(std::marker::PhantomData<T>);

impl<T, const S: usize> Builtin<T, S> {
    /// The method.
    pub(crate) const fn new() -> Self {
        Builtin(std::marker::PhantomData)
    }
}

impl<T: BuiltinTableau<S>, const S: usize> Builtin<T, S> {
    /// The tableau in static memory: used by value, the constant would be
    /// copied to the stack on every step.
    const TABLEAU: &'static ExplicitRk<S> = &T::TABLEAU;
}

impl<T: BuiltinTableau<S>, const S: usize> Integrator for Builtin<T, S> {
    fn info(&self) -> MethodInfo {
        Self::TABLEAU.info()
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        Self::TABLEAU.step(force, state, dt)
    }

    fn embedded_order(&self) -> Option<u32> {
        Self::TABLEAU.embedded_order()
    }

    fn conditions_order(&self) -> Option<u32> {
        Self::TABLEAU.conditions_order()
    }

    #[inline(always)]
    fn step_with_error<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<Option<ErrorEstimate<V>>, StepError> {
        Self::TABLEAU.step_with_error(force, state, dt)
    }
}

/// Declares the type of a built-in tableau.
macro_rules! builtin_tableau {
    ($(#[$doc:meta])* $name:ident, $stages:literal, $tableau:expr) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default)]
        pub(crate) struct $name;
        impl BuiltinTableau<$stages> for $name {
            const TABLEAU: ExplicitRk<$stages> = $tableau;
        }
    };
}

builtin_tableau!(
    /// [`FORWARD_EULER`] as a type.
    ForwardEulerTableau, 1, FORWARD_EULER
);
builtin_tableau!(
    /// [`RK3`] as a type.
    Rk3Tableau, 3, RK3
);
builtin_tableau!(
    /// [`RK4`] as a type.
    Rk4Tableau, 4, RK4
);
builtin_tableau!(
    /// [`BS3`] as a type.
    Bs3Tableau, 4, BS3
);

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
    /// Anything else: all stages coupled, one LU solve per Newton iteration.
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
    /// With `b_embedded`, the weights of a second embedded solution of lower
    /// order still, which stretches the estimate as DOP853's does
    /// ([`ErrorEstimate::Stretched`]); `None` for an ordinary pair.
    pub b_stretch: Option<Vec<f64>>,
}

impl Tableau {
    /// Heun's method (the explicit trapezoidal rule): `c = (0, 1)`,
    /// `a₂₁ = 1`, `b = (1/2, 1/2)`; order 2, `R(z) = 1 + z + z²/2`.
    pub fn heun() -> Self {
        Tableau {
            name: "heun".into(),
            description: "explicit trapezoidal rule: q₊ = q + Δt/2·(f(q) + f(q + Δt·f(q))); unstable on oscillation".into(),
            order: Some(2),
            a: vec![vec![0.0, 0.0], vec![1.0, 0.0]],
            b: vec![0.5, 0.5],
            c: vec![0.0, 1.0],
            b_embedded: None,
            b_stretch: None,
        }
    }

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
            b_stretch: None,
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
            b_stretch: None,
        }
    }

    /// Explicit, diagonally implicit or fully implicit.
    // Inlined: asked once per step, and a call out of the sweep's kernel
    // spills its lanes.
    #[inline(always)]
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

    /// The order the conditions give ([`trees::ButcherTableau::order`]: every
    /// rooted tree up to [`trees::MAX_ORDER`]); 0 when `Σ b_i ≠ 1` or the
    /// nodes are not the row sums of `a`.
    pub fn order_from_conditions(&self) -> u32 {
        self.conditions().map_or(0, |t| t.order())
    }

    /// The order of the embedded solution (its weights `b̂` in the order
    /// conditions with this `a`), where the tableau has one. The estimate's
    /// order ([`Integrator::embedded_order`]) differs where `b_stretch` is given.
    pub fn embedded_solution_order(&self) -> Option<u32> {
        let e = self.b_embedded.as_deref()?;
        Some(self.conditions().map_or(0, |t| t.order_of_weights(e)))
    }

    fn conditions(&self) -> Option<trees::ButcherTableau> {
        trees::ButcherTableau::new(&self.a, &self.b, &self.c).ok()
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

    steps_from_advance!();

    /// The embedded solution's order `q`; with a stretching solution of
    /// order `r`, `2q − r`, since `‖e_q‖²/‖e_r‖` is O(Δt^(2(q+1) − (r+1))).
    fn embedded_order(&self) -> Option<u32> {
        let high = self.embedded_solution_order()?;
        Some(match &self.b_stretch {
            Some(low) => {
                let low = self.conditions().map_or(0, |t| t.order_of_weights(low));
                (2 * high).saturating_sub(low)
            }
            None => high,
        })
    }

    fn conditions_order(&self) -> Option<u32> {
        self.conditions().map(|t| t.order())
    }
}

/// Stages a [`Tableau`] step keeps on the stack (more go to the heap).
const STACK_STAGES: usize = 8;

impl Tableau {
    /// The step, and with `ESTIMATE` the embedded error estimate from the same
    /// stages, written to `error` (see [`ExplicitRk`]'s for why not returned).
    ///
    /// A coupled system of two stages (Gauss–Legendre 2) and a single
    /// sequential stage (implicit midpoint) run with the count as a constant,
    /// so that the loops over the stages are unrolled and the stages stay in
    /// registers (read at run time, the count keeps them in memory behind
    /// bounds checks). Only those two: each constant is another copy of the
    /// step in every sweep kernel.
    #[inline(always)]
    fn advance_estimating<const ESTIMATE: bool, V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
        error: &mut Option<ErrorEstimate<V>>,
    ) -> Result<(), StepError> {
        let structure = self.structure();
        let coupled = structure == Structure::FullyImplicit;
        match (self.b.len(), coupled) {
            (2, true) => {
                self.advance_stages::<ESTIMATE, 2, true, V, F>(force, state, dt, error, structure)
            }
            (_, true) => {
                self.advance_stages::<ESTIMATE, 0, true, V, F>(force, state, dt, error, structure)
            }
            (1, false) => {
                self.advance_stages::<ESTIMATE, 1, false, V, F>(force, state, dt, error, structure)
            }
            (_, false) => {
                self.advance_stages::<ESTIMATE, 0, false, V, F>(force, state, dt, error, structure)
            }
        }
    }

    /// [`Tableau::advance_estimating`] with `N` stages (the tableau's count,
    /// read at run time, where `N = 0`), the stages coupled (`COUPLED`, the
    /// fully implicit structure) or solved one after another.
    #[inline(always)]
    fn advance_stages<
        const ESTIMATE: bool,
        const N: usize,
        const COUPLED: bool,
        V: Vector,
        F: Force<V>,
    >(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
        error: &mut Option<ErrorEstimate<V>>,
        structure: Structure,
    ) -> Result<(), StepError> {
        let s = if N == 0 { self.b.len() } else { N };
        let (a, b, c) = (&self.a[..s], &self.b[..s], &self.c[..s]);
        let mut estimate = |kx: &[V], kv: &[V]| {
            if ESTIMATE && let Some(e) = &self.b_embedded {
                let high = embedded_error(b, e, kx, kv, dt);
                *error = Some(match &self.b_stretch {
                    Some(low) => ErrorEstimate::Stretched {
                        high,
                        low: embedded_error(b, low, kx, kv, dt),
                    },
                    None => ErrorEstimate::Embedded(high.0, high.1),
                });
            }
        };
        // Reused only when explicit: an implicit stage's force is Newton's
        // solution, not a(x₊, v₊) evaluated.
        let fsal = structure == Structure::Explicit && is_fsal(&a[s - 1], b, c[s - 1]);
        let mut x_last = None;
        // The stages on the stack up to STACK_STAGES: a sweep steps millions
        // of times, and two `Vec`s per step would cost more than its arithmetic.
        let zero = state.x.zeros_like();
        let (mut kx_stack, mut kv_stack, mut kx_heap, mut kv_heap);
        let (kx, kv): (&mut [V], &mut [V]) = if s <= STACK_STAGES {
            kx_stack = filled::<V, STACK_STAGES>(&zero);
            kv_stack = filled::<V, STACK_STAGES>(&zero);
            (&mut kx_stack[..s], &mut kv_stack[..s])
        } else {
            kx_heap = vec![zero.clone(); s];
            kv_heap = vec![zero.clone(); s];
            (&mut kx_heap[..], &mut kv_heap[..])
        };
        if COUPLED {
            let start = (&state.x, &state.v, state.t);
            coupled_stages(force, start, dt, a, c, kx, kv)?;
            state.accel = None;
            advance(state, b, kx, kv, dt);
            estimate(kx, kv);
            return Ok(());
        }
        let mut cached = state.accel.take();
        for i in 0..s {
            let (xi, vi) = stage_point(state, &a[i][..i], kx, kv, dt);
            let t = state.t + c[i] * dt;
            let h = dt * a[i][i];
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
                let guess = if i > 0 {
                    kv[i - 1].clone()
                } else {
                    vi.zeros_like()
                };
                let end = stage.solve(force, guess)?;
                // The unknown itself: a(X_i, V_i) re-evaluated would multiply
                // the round-off of X_i by the stiffness.
                (end.v, end.u)
            };
            if fsal && i + 1 == s {
                x_last = Some(xi);
            }
            kx[i] = vi;
            kv[i] = ki;
        }
        estimate(kx, kv);
        match x_last {
            Some(x) => state.set(x, kx[s - 1].clone(), Some(kv[s - 1].clone()), dt),
            None => advance(state, b, kx, kv, dt),
        }
        Ok(())
    }
}
