//! Time integrators for `x'' = a(x, v, t)`, each written once as its step.
//!
//! The [`Integrator`] trait is the whole contract: how a method starts from
//! `(x₀, v₀)`, how it steps, how `(x, v)` is read back. The analysis
//! ([`crate::analysis`]) applies the same `step` to basis vectors to get the
//! amplification matrix, and simulation runs it on real forces; nothing else
//! describes a method.
//!
//! [`Method`] is the closed set of built-in methods, parsed from spec strings
//! such as `rk4` or `newmark:beta=0.3,gamma=0.6`.

mod implicit;
mod newmark;
mod newton;
mod runge_kutta;
mod symplectic;

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

pub use implicit::{BackwardEuler, Trapezoidal};
pub use newmark::{NAMED_MEMBERS as NEWMARK_MEMBERS, Newmark};
pub use newton::{MAX_NEWTON_ITERATIONS, NEWTON_RELATIVE_TOLERANCE};
pub use runge_kutta::{ExplicitRk, FORWARD_EULER, RK3, RK4};
pub use symplectic::{Leapfrog, SymplecticEuler};

use crate::model::{Force, StepError, Vector};

/// What a method carries from step to step.
///
/// `x` and `v` are the method's own variables (for [`Leapfrog`], `v` is the
/// staggered `v_{n−1/2}`); read the synchronous pair with [`Integrator::observe`].
#[derive(Clone, Debug, PartialEq)]
pub struct State<V> {
    /// Position `x_n`.
    pub x: V,
    /// Velocity as the method defines it.
    pub v: V,
    /// Time `t_n`.
    pub t: f64,
    /// `a(x_n, v_n, t_n)` when the previous step already evaluated it
    /// (first-same-as-last); `None` makes the method evaluate it.
    pub accel: Option<V>,
}

impl<V: Vector> State<V> {
    /// A state with no cached acceleration.
    pub fn new(x: V, v: V, t: f64) -> Self {
        State {
            x,
            v,
            t,
            accel: None,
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
    /// Order of accuracy.
    pub order: u32,
    /// One line.
    pub description: String,
}

/// A time integrator for second-order motion, written once as its step.
///
/// Implement this for your own integrator (generically over [`Vector`] and
/// [`Force`]) and every analysis in [`crate::analysis`] applies to it.
pub trait Integrator: Sync {
    /// Name, family and properties.
    fn info(&self) -> MethodInfo;

    /// The state after starting from `(x₀, v₀)` at `t₀` with step `dt`.
    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        let _ = (force, dt);
        State::new(x0, v0, t0)
    }

    /// Advances `state` by one step of length `dt`.
    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError>;

    /// The synchronous `(x_n, v_n)` of a state.
    fn observe<V: Vector, F: Force<V>>(&self, force: &F, state: &State<V>, dt: f64) -> (V, V) {
        let _ = (force, dt);
        (state.x.clone(), state.v.clone())
    }
}

/// The built-in methods.
#[derive(Clone, Copy, Debug, PartialEq)]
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
}

/// Runs `$body` with `$m` bound to the family value behind a [`Method`].
macro_rules! with_method {
    ($method:expr, $m:ident => $body:expr) => {
        match $method {
            Method::ForwardEuler => {
                let $m = &FORWARD_EULER;
                $body
            }
            Method::BackwardEuler => {
                let $m = &BackwardEuler;
                $body
            }
            Method::Trapezoidal => {
                let $m = &Trapezoidal;
                $body
            }
            Method::Rk3 => {
                let $m = &RK3;
                $body
            }
            Method::Rk4 => {
                let $m = &RK4;
                $body
            }
            Method::SymplecticEuler => {
                let $m = &SymplecticEuler;
                $body
            }
            Method::Leapfrog => {
                let $m = &Leapfrog;
                $body
            }
            Method::Newmark(n) => {
                let $m = n;
                $body
            }
        }
    };
}

impl Integrator for Method {
    fn info(&self) -> MethodInfo {
        with_method!(self, m => m.info())
    }
    #[inline]
    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, dt: f64) -> State<V> {
        with_method!(self, m => m.start(force, x0, v0, t0, dt))
    }
    #[inline]
    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        state: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError> {
        with_method!(self, m => m.step(force, state, dt))
    }
    #[inline]
    fn observe<V: Vector, F: Force<V>>(&self, force: &F, state: &State<V>, dt: f64) -> (V, V) {
        with_method!(self, m => m.observe(force, state, dt))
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

    /// Every built-in method, in the order `steplab methods` lists them.
    pub fn builtin() -> Vec<Method> {
        let mut all = vec![
            Method::ForwardEuler,
            Method::BackwardEuler,
            Method::Trapezoidal,
            Method::Rk3,
            Method::Rk4,
            Method::SymplecticEuler,
            Method::Leapfrog,
        ];
        all.extend(NEWMARK_MEMBERS.iter().map(|(_, beta, gamma, _)| {
            Method::Newmark(Newmark {
                beta: *beta,
                gamma: *gamma,
            })
        }));
        all
    }

    /// The spec name (`rk4`, `central-difference`, `newmark:beta=0.3,gamma=0.6`).
    pub fn name(&self) -> String {
        self.info().name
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

fn known_names() -> String {
    let mut names: Vec<String> = Method::builtin().iter().map(Method::name).collect();
    names.push("newmark:beta=B,gamma=G".into());
    names.join(", ")
}

/// Parses a parameter value: a decimal number or a fraction `p/q`.
fn parse_value(key: &str, text: &str) -> Result<f64, SpecError> {
    let bad = || {
        SpecError(format!(
            "parameter '{key}' has value '{text}', which is not a number (write e.g. 0.25 or 1/4)"
        ))
    };
    let value = match text.split_once('/') {
        Some((p, q)) => {
            let p: f64 = p.trim().parse().map_err(|_| bad())?;
            let q: f64 = q.trim().parse().map_err(|_| bad())?;
            p / q
        }
        None => text.trim().parse().map_err(|_| bad())?,
    };
    if !value.is_finite() || value < 0.0 {
        return Err(SpecError(format!(
            "parameter '{key}' must be a finite number ≥ 0, got '{text}'"
        )));
    }
    Ok(value)
}

impl FromStr for Method {
    type Err = SpecError;

    /// `name` or `newmark:beta=B,gamma=G` (values may be fractions such as `1/12`).
    fn from_str(spec: &str) -> Result<Self, SpecError> {
        let spec = spec.trim();
        let (name, params) = match spec.split_once(':') {
            Some((name, params)) => (name.trim(), Some(params)),
            None => (spec, None),
        };
        if name == "newmark" {
            let params = params.ok_or_else(|| {
                SpecError("method 'newmark' needs parameters: newmark:beta=B,gamma=G".into())
            })?;
            let (mut beta, mut gamma) = (None, None);
            for pair in params.split(',') {
                let (key, value) = pair.split_once('=').ok_or_else(|| {
                    SpecError(format!(
                        "malformed parameter '{}' in '{spec}': write key=value, e.g. newmark:beta=0.25,gamma=0.5",
                        pair.trim()
                    ))
                })?;
                let key = key.trim();
                let slot = match key {
                    "beta" => &mut beta,
                    "gamma" => &mut gamma,
                    _ => {
                        return Err(SpecError(format!(
                            "unknown parameter '{key}' for newmark: known parameters are beta, gamma"
                        )));
                    }
                };
                if slot.is_some() {
                    return Err(SpecError(format!(
                        "parameter '{key}' given twice in '{spec}'"
                    )));
                }
                *slot = Some(parse_value(key, value)?);
            }
            return match (beta, gamma) {
                (Some(_), Some(0.0)) => Err(SpecError(format!(
                    "parameter 'gamma' must be > 0 in '{spec}' (γ = 0 has no velocity coupling; every γ < 1/2 is unstable anyway)"
                ))),
                (Some(beta), Some(gamma)) => Ok(Method::Newmark(Newmark { beta, gamma })),
                (None, _) => Err(SpecError(format!("missing parameter 'beta' in '{spec}'"))),
                (_, None) => Err(SpecError(format!("missing parameter 'gamma' in '{spec}'"))),
            };
        }
        let method = Method::builtin()
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| {
                SpecError(format!(
                    "unknown method '{name}': known methods are {}",
                    known_names()
                ))
            })?;
        if params.is_some() {
            return Err(SpecError(format!(
                "method '{name}' takes no parameters (only newmark:beta=B,gamma=G does)"
            )));
        }
        Ok(method)
    }
}
