//! Time integrators for `x'' = a(x, v, t)`, each written once as its step.
//!
//! The [`Integrator`] trait is the whole contract: how a method starts from
//! `(x₀, v₀)`, how it steps, how `(x, v)` is read back. The analysis
//! ([`crate::analysis`]) applies the same `step` to basis vectors to get the
//! amplification matrix, and simulation runs it on real forces; nothing else
//! describes a method.
//!
//! [`Method`] holds a built-in method or one read from a file, parsed from
//! spec strings such as `rk4`, `newmark:beta=0.3,gamma=0.6`,
//! `hht-alpha:alpha=-0.1` or `rk:examples/methods/ralston3.toml`.
//!
//! [`trees`] generates the order conditions (rooted trees, Nyström trees)
//! that file methods' orders are checked against; it takes plain slices, so
//! it checks any tableau.

mod alpha;
mod bathe;
pub mod catalogue;
mod cowell;
mod dop853;
mod file;
mod implicit;
mod multistep;
mod newmark;
mod newton;
mod nystrom;
mod runge_kutta;
mod splitting;
mod symplectic;
pub mod trees;
mod wilson;

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use serde::Serialize;

pub use alpha::{Alpha, AlphaKind};
pub use bathe::Bathe;
pub use catalogue::{CATALOGUE, Entry, Parameter, parse_value};
pub use cowell::{Cowell, Start};
pub use file::{
    parse_lmm2, parse_nystrom, parse_tableau, read_lmm2, read_nystrom, read_splitting, read_tableau,
};
pub use implicit::{BackwardEuler, Trapezoidal};
pub use multistep::{Bdf2, Stormer};
pub use newmark::Newmark;
pub use newton::{MAX_NEWTON_ITERATIONS, NEWTON_RELATIVE_TOLERANCE};
pub use nystrom::Nystrom;
pub use runge_kutta::{
    BS3, DOPRI5, Embedded, ExplicitRk, FORWARD_EULER, RK3, RK4, Structure, Tableau,
};
use runge_kutta::{Bs3Tableau, Builtin, ForwardEulerTableau, Rk3Tableau, Rk4Tableau};
pub use splitting::Splitting;
pub use symplectic::{Leapfrog, SymplecticEuler};
pub use wilson::WilsonTheta;

use crate::model::{Force, StepError, Vector};

/// The error estimate of one step, from the step's own stages
/// ([`Integrator::step_with_error`]); an adaptive run judges it in its
/// mixed-tolerance norm (`steplab::scene::estimate_norm`).
#[derive(Clone, Debug, PartialEq)]
pub enum ErrorEstimate<V> {
    /// `(x₊ − x̂₊, v₊ − v̂₊)`: the difference to an embedded solution of
    /// lower order `q`, O(Δt^(q+1)). Judged as its norm `‖e‖`.
    Embedded(V, V),
    /// Hairer's estimate for DOP853 (Hairer, Nørsett and Wanner I, §II.10;
    /// scipy's `DOP853`): the differences `e₅ = high` and `e₃ = low` to
    /// embedded solutions of orders 5 and 3, judged as
    /// `‖e₅‖² / √(‖e₅‖² + 0.01·‖e₃‖²)`. For small steps that is
    /// `10·‖e₅‖²/‖e₃‖²`, O(Δt⁸) like the eighth-order step's own error, so
    /// the controller may take steps as long as the method's order allows.
    Stretched {
        /// The difference to the fifth-order solution.
        high: (V, V),
        /// The difference to the third-order solution.
        low: (V, V),
    },
}

/// How many vectors a method may carry beyond `(x, v)` (see [`State::carried`]).
pub const MAX_CARRIED: usize = 3;

/// Where one component of a method's state lives in a [`State`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// [`State::x`].
    X,
    /// [`State::v`].
    V,
    /// [`State::carried`]`[i]`.
    Carried(usize),
}

/// One component of a method's state: where it lives and what it is called.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Component {
    /// Where it lives.
    pub slot: Slot,
    /// Its name (`x_n`, `v_n`, `a_n`, `x_{n−1}`).
    pub name: &'static str,
}

impl Component {
    /// The component in `slot` called `name`.
    ///
    /// ```
    /// use steplab::method::{Component, Slot, XVA};
    ///
    /// assert_eq!(XVA[2], Component::new(Slot::Carried(0), "a_n"));
    /// ```
    pub const fn new(slot: Slot, name: &'static str) -> Self {
        Component { slot, name }
    }
}

/// The state of a one-step method on `(x, v)`: today's methods, Runge–Kutta,
/// splittings. `m = 2`.
pub const XV: &[Component] = &[
    Component::new(Slot::X, "x_n"),
    Component::new(Slot::V, "v_n"),
];

/// The state of a method that carries an algorithmic acceleration `a_n`
/// (not equal to `a(x_n, v_n)`): the α family, Wilson-θ. `m = 3`.
pub const XVA: &[Component] = &[
    Component::new(Slot::X, "x_n"),
    Component::new(Slot::V, "v_n"),
    Component::new(Slot::Carried(0), "a_n"),
];

/// What a method carries from step to step.
///
/// `x` and `v` are the method's own variables (for [`Leapfrog`], `v` is the
/// staggered `v_{n−1/2}`); read the synchronous pair with [`Integrator::observe`].
/// Methods whose state is more than `(x, v)` keep the rest in `carried`
/// and say so in [`Integrator::layout`].
#[derive(Clone, Debug, PartialEq)]
pub struct State<V> {
    /// Position `x_n`.
    pub x: V,
    /// Velocity as the method defines it.
    pub v: V,
    /// Time `t_n`.
    pub t: f64,
    /// `a(x_n, v_n, t_n)` when the previous step already evaluated it
    /// (first-same-as-last); `None` makes the method evaluate it. A cache,
    /// not state: it is always a function of `(x_n, v_n, t_n)`.
    pub accel: Option<V>,
    /// The quantities a method carries beyond `(x, v)` (an algorithmic
    /// acceleration, the previous step); zero where unused.
    pub carried: [V; MAX_CARRIED],
}

impl<V: Vector> State<V> {
    /// A state with no cached acceleration and nothing carried.
    pub fn new(x: V, v: V, t: f64) -> Self {
        let carried = crate::model::filled(&x.zeros_like());
        State {
            x,
            v,
            t,
            accel: None,
            carried,
        }
    }

    /// `a(x_n, v_n, t_n)`, from the cache when there is one; empties the cache.
    #[inline]
    pub fn accel_now<F: Force<V>>(&mut self, force: &F) -> V {
        match self.accel.take() {
            Some(a) => a,
            None => force.accel(&self.x, &self.v, self.t),
        }
    }

    /// Moves to the end of a step of length `dt`.
    #[inline]
    pub fn set(&mut self, x: V, v: V, accel: Option<V>, dt: f64) {
        self.x = x;
        self.v = v;
        self.accel = accel;
        self.t += dt;
    }

    /// The start of a method that carries an acceleration ([`XVA`]): `a₀ =
    /// a(x₀, v₀, t₀)`, consistent with the force, and the same value cached.
    pub fn with_consistent_acceleration<F: Force<V>>(force: &F, x0: V, v0: V, t0: f64) -> Self {
        let a0 = force.accel(&x0, &v0, t0);
        let mut state = State::new(x0, v0, t0);
        state.accel = Some(a0.clone());
        state.carried[0] = a0;
        state
    }

    /// The vector in `slot`.
    #[inline]
    pub fn slot(&self, slot: Slot) -> &V {
        match slot {
            Slot::X => &self.x,
            Slot::V => &self.v,
            Slot::Carried(i) => &self.carried[i],
        }
    }

    /// The vector in `slot`, to change it.
    #[inline]
    pub fn slot_mut(&mut self, slot: Slot) -> &mut V {
        match slot {
            Slot::X => &mut self.x,
            Slot::V => &mut self.v,
            Slot::Carried(i) => &mut self.carried[i],
        }
    }
}

/// How a method's update is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solve {
    /// Force evaluations only.
    Explicit,
    /// Newton's method with the force Jacobian each step.
    Implicit,
    /// Explicit when the force does not depend on velocity, implicit in `v₊` otherwise.
    ExplicitIfVelocityFree,
}

impl fmt::Display for Solve {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Solve::Explicit => "explicit",
            Solve::Implicit => "implicit",
            Solve::ExplicitIfVelocityFree => "explicit-if-velocity-free",
        })
    }
}

/// What `steplab methods` lists about a method.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodInfo {
    /// Spec name (parses back to the method).
    pub name: String,
    /// Family, as in the module that defines it.
    pub family: &'static str,
    /// Explicit or implicit.
    pub solve: Solve,
    /// Symplectic on general (nonlinear) Hamiltonian problems.
    pub symplectic: bool,
    /// Order of accuracy, where known.
    pub order: Option<u32>,
    /// One line.
    pub description: String,
}

/// What a step returns: nothing, or why it could not be taken.
pub type StepResult = Result<(), StepError>;

/// A time integrator for second-order motion, written once as its step.
///
/// Implement this for your own integrator (generically over [`Vector`] and
/// [`Force`]) and every analysis in [`crate::analysis`] applies to it, and
/// [`check`](crate::check::check) compares what [`info`](Self::info)
/// declares with what the step does. `examples/custom_integrator.rs` is a
/// longer walk through (`cargo run --release --example custom_integrator`).
///
/// ```
/// use steplab::analysis::{LimitOptions, amplification_matrix, limits};
/// use steplab::method::{Integrator, MethodInfo, Solve, State};
/// use steplab::model::{Force, StepError, Vector};
///
/// /// Semi-implicit Euler: kick with a(x, v), then drift with the new velocity.
/// struct KickDrift;
///
/// impl Integrator for KickDrift {
///     fn info(&self) -> MethodInfo {
///         MethodInfo {
///             name: "kick-drift".into(),
///             family: "mine",
///             solve: Solve::Explicit,
///             symplectic: true,
///             order: Some(1),
///             description: "v₊ = v + Δt·a(x, v); x₊ = x + Δt·v₊".into(),
///         }
///     }
///
///     fn step<V: Vector, F: Force<V>>(
///         &self,
///         force: &F,
///         s: &mut State<V>,
///         dt: f64,
///     ) -> Result<(), StepError> {
///         let a = s.accel_now(force);
///         let v = s.v.clone() + a * dt;
///         let x = s.x.clone() + v.clone() * dt;
///         s.set(x, v, None, dt);
///         Ok(())
///     }
/// }
///
/// // On a = −Ω²x − δv with Δt = 1: G = [[1 − Ω², 1 − δ], [−Ω², 1 − δ]].
/// let g = amplification_matrix(&KickDrift, 0.5, 0.25).unwrap();
/// assert_eq!((&g[0], &g[1]), (&[0.75, 0.75][..], &[-0.25, 0.75][..]));
/// // Stable while tr G = 2 − Ω² is in [−2, 2]; on the damper alone
/// // v₊ = (1 − δ)·v decays monotonically for δ ≤ 1.
/// let l = limits(&KickDrift, &LimitOptions::default());
/// assert!((l.omega_stable.value().unwrap() - 2.0).abs() < 1e-9);
/// assert!((l.delta_monotone.value().unwrap() - 1.0).abs() < 1e-9);
/// ```
pub trait Integrator: Sync {
    /// Name, family and properties.
    fn info(&self) -> MethodInfo;

    /// The state after starting from `(x₀, v₀)` at `t₀` with step `dt`.
    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        let _ = (force, dt);
        State::new(x0, v0, t0)
    }

    /// The components of the state when every value of the type has the
    /// same ones: [`XV`], `(x, v)`, for one-step methods, more for methods
    /// that carry an acceleration or the previous step ([`XVA`]). `None`
    /// when they vary from value to value (a multistep formula's number of
    /// steps); [`layout`](Self::layout) then says. Sweeps compile their
    /// kernels for this one size of `G` only.
    const LAYOUT: Option<&'static [Component]> = Some(XV);

    /// The components of the state, in the order of `G`'s rows and columns
    /// ([`LAYOUT`](Self::LAYOUT) where it is given). The linearisation
    /// probes each.
    fn layout(&self) -> &'static [Component] {
        Self::LAYOUT.unwrap_or(XV)
    }

    /// Advances `state` by one step of length `dt`.
    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError>;

    /// For a method that estimates its own error (an embedded pair), the
    /// order `q` of its estimate: the estimate is O(Δt^(q+1)), which sets an
    /// adaptive controller's exponent. For an embedded solution of order `q`
    /// that is `q`; for DOP853's stretched estimate ([`ErrorEstimate::Stretched`])
    /// it is 7. `None` for every other method.
    fn embedded_order(&self) -> Option<u32> {
        None
    }

    /// For a method given by a Butcher tableau, the order its coefficients
    /// satisfy by the order conditions of the rooted trees ([`trees`]),
    /// which hold for every force; `None` for a method known only by its
    /// step. `check` takes it, where there is one, for the order on a
    /// nonlinear problem, which an eighth-order method shows on an orbit
    /// only at errors within a few digits of round-off.
    fn conditions_order(&self) -> Option<u32> {
        None
    }

    /// [`step`](Self::step), also returning the error estimate from the same
    /// stages where the method has one ([`embedded_order`](Self::embedded_order)
    /// is `Some`); `None` otherwise.
    fn step_with_error<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<Option<ErrorEstimate<V>>, StepError> {
        self.step(force, state, dt).map(|()| None)
    }

    /// The synchronous `(x_n, v_n)` of a state.
    fn observe<V: Vector, F: Force<V>>(&self, force: &F, state: &State<V>, dt: f64) -> (V, V) {
        let _ = (force, dt);
        (state.x.clone(), state.v.clone())
    }
}

/// A method: built in, or read from a file (`rk:FILE.toml`, `partitioned:FILE.toml`, `rkn:FILE.toml`, `lmm2:FILE.toml`).
///
/// Cheap to clone (file methods are shared). Parsed from a spec string
/// ([`catalogue::parse`]); an [`Integrator`] like any other.
///
/// ```
/// use steplab::method::{Integrator, Method};
///
/// let rk4: Method = "rk4".parse().unwrap();
/// assert_eq!((rk4.name(), rk4.info().order), ("rk4".to_string(), Some(4)));
/// assert_eq!(rk4.state_size(), 2); // G is 2×2 on (x, v)
/// // The α family carries an algorithmic acceleration: G is 3×3 on (x, v, a).
/// let alpha: Method = "generalized-alpha:rho=0.8".parse().unwrap();
/// assert_eq!(alpha.state_size(), 3);
/// assert!("rk5".parse::<Method>().is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Method {
    /// [`FORWARD_EULER`].
    ForwardEuler,
    /// [`BackwardEuler`].
    BackwardEuler,
    /// [`Trapezoidal`].
    Trapezoidal,
    /// [`RK3`].
    Rk3,
    /// [`RK4`].
    Rk4,
    /// [`SymplecticEuler`].
    SymplecticEuler,
    /// [`Leapfrog`].
    Leapfrog,
    /// A [`Newmark`] member (named or not).
    Newmark(Newmark),
    /// A member of the α family ([`Alpha`]).
    Alpha(Alpha),
    /// [`WilsonTheta`].
    WilsonTheta(WilsonTheta),
    /// [`Bathe`].
    Bathe,
    /// [`Bdf2`].
    Bdf2,
    /// [`Stormer`].
    Stormer,
    /// [`DOPRI5`].
    Dopri5,
    /// [`BS3`].
    Bs3,
    /// A Runge–Kutta method by its tableau ([`Tableau`]).
    Tableau(Arc<Tableau>),
    /// A splitting method by its coefficients ([`Splitting`]).
    Splitting(Arc<Splitting>),
    /// A Runge–Kutta–Nyström method by its coefficients ([`Nystrom`]).
    Nystrom(Arc<Nystrom>),
    /// A Störmer–Cowell multistep method by its weights ([`Cowell`]).
    Cowell(Arc<Cowell>),
}

/// Runs `$body` with `$m` bound to the family value behind a [`Method`]:
/// the value each unit variant stands for, the family value a variant holds.
macro_rules! with_method {
    ($method:expr, $m:ident => $body:expr) => {
        with_method!(@arms $method, $m => $body;
            ForwardEuler = Builtin::<ForwardEulerTableau, 1>::new(),
            BackwardEuler = BackwardEuler,
            Trapezoidal = Trapezoidal,
            Rk3 = Builtin::<Rk3Tableau, 3>::new(),
            Rk4 = Builtin::<Rk4Tableau, 4>::new(),
            SymplecticEuler = SymplecticEuler,
            Leapfrog = Leapfrog,
            Bathe = Bathe,
            Bdf2 = Bdf2,
            Stormer = Stormer,
            // Through a reference, not `Builtin`: with its 7×7 table as
            // constants the compiler mixes scalar and vector code.
            Dopri5 = DOPRI5,
            Bs3 = Builtin::<Bs3Tableau, 4>::new();
            Newmark, Alpha, WilsonTheta, Tableau, Splitting, Nystrom, Cowell)
    };
    (@arms $method:expr, $m:ident => $body:expr;
        $($unit:ident = $value:expr),*; $($holds:ident),*) => {
        match $method {
            $(Method::$unit => {
                let $m = &$value;
                $body
            })*
            $(Method::$holds(held) => {
                let $m: &$holds = held;
                $body
            })*
        }
    };
}

impl Integrator for Method {
    const LAYOUT: Option<&'static [Component]> = None;
    fn info(&self) -> MethodInfo {
        with_method!(self, m => m.info())
    }
    fn layout(&self) -> &'static [Component] {
        with_method!(self, m => m.layout())
    }
    #[inline]
    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        with_method!(self, m => m.start(force, x0, v0, t0, dt))
    }
    #[inline]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        with_method!(self, m => m.step(force, state, dt))
    }
    #[inline]
    fn observe<V: Vector, F: Force<V>>(&self, force: &F, state: &State<V>, dt: f64) -> (V, V) {
        with_method!(self, m => m.observe(force, state, dt))
    }
    fn embedded_order(&self) -> Option<u32> {
        with_method!(self, m => m.embedded_order())
    }
    #[inline]
    fn step_with_error<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<Option<ErrorEstimate<V>>, StepError> {
        with_method!(self, m => m.step_with_error(force, state, dt))
    }

    fn conditions_order(&self) -> Option<u32> {
        with_method!(self, m => m.conditions_order())
    }
}

/// Work to do with a method's family type rather than the [`Method`] enum,
/// so that hot loops are compiled once per family with the step inlined and
/// no dispatch per call (see [`Method::visit`]).
pub trait MethodVisitor {
    /// What the work returns.
    type Output;
    /// Does the work with the concrete family value.
    fn visit<M: Integrator>(self, method: &M) -> Self::Output;
}

impl Method {
    /// Runs `visitor` with the family value behind this method: one dispatch
    /// for a whole sweep instead of one per step.
    pub fn visit<W: MethodVisitor>(&self, visitor: W) -> W::Output {
        with_method!(self, m => visitor.visit(m))
    }

    /// The methods of the lecture notes, in the order the report draws them
    /// (the catalogue's `seed` entries).
    pub fn seed() -> Vec<Method> {
        CATALOGUE
            .iter()
            .filter(|e| e.seed)
            .map(catalogue::default_member)
            .collect()
    }

    /// Every built-in method, in the order `steplab methods` lists them (the
    /// catalogue's listed entries; a family by its default member).
    pub fn builtin() -> Vec<Method> {
        CATALOGUE
            .iter()
            .filter(|e| e.listed)
            .map(catalogue::default_member)
            .collect()
    }

    /// The spec name (`rk4`, `central-difference`, `newmark:beta=0.3,gamma=0.6`;
    /// a file method's `name`).
    pub fn name(&self) -> String {
        self.info().name
    }

    /// Size of the state: the dimension of `G` on one degree of freedom.
    pub fn state_size(&self) -> usize {
        self.layout().len()
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// A method spec string that does not name a method.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecError(pub String);

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SpecError {}

impl FromStr for Method {
    type Err = SpecError;

    /// `name`, `family:key=value,…` (values may be fractions such as `1/12`
    /// or `-1/3`), `rk:FILE.toml` or `partitioned:FILE.toml`: see [`CATALOGUE`].
    fn from_str(spec: &str) -> Result<Self, SpecError> {
        catalogue::parse(spec)
    }
}
