//! What a method steps: vectors of positions and velocities, and force models
//! `a(x, v, t)` with the Jacobians an implicit step needs.
//!
//! Methods are written once, generically over [`Vector`] and [`Force`], so the
//! same step code runs on a scalar spring (the analysis: one degree of freedom,
//! `f64`), on a 2D orbit or on a chain of coupled particles ([`DVector`]).

use std::fmt;
use std::ops::{Add, Mul, Sub};

use crate::linalg::Matrix;

/// A position or velocity: the minimum of linear algebra a step needs.
///
/// Implemented for `f64` (one degree of freedom: the test equations the
/// analysis sweeps) and [`DVector`] (any number of degrees of freedom).
///
/// # Arithmetic
///
/// Every `Vector` has `+`, `−` and `· f64` on owned values (`Add`, `Sub`
/// and `Mul<f64>` are supertraits), so a step reads as its formula:
///
/// ```
/// use steplab::model::{DVector, Vector};
///
/// /// One drift–kick of semi-implicit Euler, for any vector type.
/// fn kick_drift<V: Vector>(x: &V, v: &V, a: &V, dt: f64) -> (V, V) {
///     let v1 = v.clone() + a.clone() * dt;
///     let x1 = x.clone() + v1.clone() * dt;
///     (x1, v1)
/// }
///
/// // v₁ = 0.5 − 2·0.25 = 0, x₁ = 1 + 0·0.25 = 1.
/// assert_eq!(kick_drift(&1.0, &0.5, &-2.0, 0.25), (1.0, 0.0));
/// let (x, v) = kick_drift(
///     &DVector(vec![1.0, 2.0]),
///     &DVector(vec![0.0, 1.0]),
///     &DVector(vec![4.0, -4.0]),
///     0.5,
/// );
/// assert_eq!((x.0, v.0), (vec![2.0, 1.5], vec![2.0, -1.0]));
/// // The same combination in one pass, without the clones: `plus`.
/// let y = 1.0f64.plus(&[(0.5, &2.0), (-1.0, &3.0)]);
/// assert_eq!(y, 1.0 + 0.5 * 2.0 - 3.0);
/// ```
///
/// The operators take their operands by value, and that is as far as a
/// trait over `f64` and arrays can go: a bound on `&Self` (`&V + &V`) or
/// on `f64` (`dt * v`) is not implied by a trait's where clause, so every
/// generic function would have to repeat it. Generic code therefore writes
/// `v.clone() * dt`; where the clones matter (a [`DVector`] allocates for
/// each), [`plus`](Vector::plus) and [`axpy`](Vector::axpy) compute the
/// same linear combination in one pass, and the built-in methods use them.
/// Concrete [`DVector`]s also add by reference (`&a + &b`).
pub trait Vector:
    Clone + Send + Sync + fmt::Debug + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self>
{
    /// The zero vector of the same dimension.
    fn zeros_like(&self) -> Self;
    /// `self ← self + a·x`.
    fn axpy(&mut self, a: f64, x: &Self);
    /// Largest absolute component, `‖self‖∞`.
    fn norm_inf(&self) -> f64;
    /// Number of components.
    fn dim(&self) -> usize;
    /// Component `i`.
    fn component(&self, i: usize) -> f64;
    /// Sets component `i`.
    fn set_component(&mut self, i: usize, value: f64);
    /// `self + Σ cᵢ·tᵢ`: the linear combinations every step is made of.
    #[inline]
    fn plus(&self, terms: &[(f64, &Self)]) -> Self {
        let mut out = self.clone();
        for (c, t) in terms {
            out.axpy(*c, t);
        }
        out
    }
    /// `c·self`.
    #[inline]
    fn scaled(&self, c: f64) -> Self {
        self.zeros_like().plus(&[(c, self)])
    }
    /// True when every component is finite.
    fn is_finite(&self) -> bool {
        (0..self.dim()).all(|i| self.component(i).is_finite())
    }
}

impl Vector for f64 {
    #[inline]
    fn zeros_like(&self) -> Self {
        0.0
    }
    #[inline]
    fn axpy(&mut self, a: f64, x: &Self) {
        *self += a * x;
    }
    #[inline]
    fn norm_inf(&self) -> f64 {
        self.abs()
    }
    #[inline]
    fn dim(&self) -> usize {
        1
    }
    #[inline]
    fn component(&self, _i: usize) -> f64 {
        *self
    }
    #[inline]
    fn set_component(&mut self, _i: usize, value: f64) {
        *self = value;
    }
}

/// A vector of any dimension (several particles, several space dimensions).
#[derive(Clone, Debug, PartialEq)]
pub struct DVector(pub Vec<f64>);

impl DVector {
    /// The zero vector of dimension `n`.
    pub fn zeros(n: usize) -> Self {
        DVector(vec![0.0; n])
    }
}

/// Elementwise; both operands must have the same dimension (panics otherwise).
impl Add for DVector {
    type Output = DVector;
    fn add(mut self, rhs: DVector) -> DVector {
        self += &rhs;
        self
    }
}

/// Elementwise; both operands must have the same dimension (panics otherwise).
impl Sub for DVector {
    type Output = DVector;
    fn sub(mut self, rhs: DVector) -> DVector {
        self -= &rhs;
        self
    }
}

impl Mul<f64> for DVector {
    type Output = DVector;
    fn mul(mut self, c: f64) -> DVector {
        self.0.iter_mut().for_each(|s| *s *= c);
        self
    }
}

impl std::ops::AddAssign<&DVector> for DVector {
    fn add_assign(&mut self, rhs: &DVector) {
        assert_eq!(
            self.0.len(),
            rhs.0.len(),
            "DVector + DVector of other dimension"
        );
        self.0.iter_mut().zip(&rhs.0).for_each(|(s, r)| *s += r);
    }
}

impl std::ops::SubAssign<&DVector> for DVector {
    fn sub_assign(&mut self, rhs: &DVector) {
        assert_eq!(
            self.0.len(),
            rhs.0.len(),
            "DVector − DVector of other dimension"
        );
        self.0.iter_mut().zip(&rhs.0).for_each(|(s, r)| *s -= r);
    }
}

impl Add for &DVector {
    type Output = DVector;
    fn add(self, rhs: &DVector) -> DVector {
        self.clone() + rhs.clone()
    }
}

impl Sub for &DVector {
    type Output = DVector;
    fn sub(self, rhs: &DVector) -> DVector {
        self.clone() - rhs.clone()
    }
}

impl Mul<f64> for &DVector {
    type Output = DVector;
    fn mul(self, c: f64) -> DVector {
        self.clone() * c
    }
}

impl Vector for DVector {
    fn zeros_like(&self) -> Self {
        DVector::zeros(self.0.len())
    }
    #[inline]
    fn axpy(&mut self, a: f64, x: &Self) {
        debug_assert_eq!(self.0.len(), x.0.len());
        for (s, xi) in self.0.iter_mut().zip(&x.0) {
            *s += a * xi;
        }
    }
    fn norm_inf(&self) -> f64 {
        self.0.iter().fold(0.0, |m, c| m.max(c.abs()))
    }
    fn dim(&self) -> usize {
        self.0.len()
    }
    fn component(&self, i: usize) -> f64 {
        self.0[i]
    }
    fn set_component(&mut self, i: usize, value: f64) {
        self.0[i] = value;
    }
}

/// Why a step could not be taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepError {
    /// The implicit system `I − cx·∂a/∂x − cv·∂a/∂v` is singular at this step.
    Singular,
    /// Newton's method did not converge in the allowed iterations.
    NoConvergence {
        /// Iterations taken.
        iterations: usize,
    },
    /// The force gives no Jacobian matrices ([`Force::jacobians`]), which a
    /// fully implicit stage system needs.
    NoJacobian,
    /// The step produced a non-finite state (overflow) from a finite one.
    Overflow,
    /// The method is written for `x'' = a(x)` only (a special-form
    /// Runge–Kutta–Nyström method) and the force depends on velocity.
    VelocityDependent,
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::Singular => write!(f, "the implicit step's Newton matrix is singular"),
            StepError::NoConvergence { iterations } => {
                write!(
                    f,
                    "Newton's method did not converge in {iterations} iterations"
                )
            }
            StepError::NoJacobian => write!(
                f,
                "the force model gives no Jacobian matrices, which a fully implicit tableau needs"
            ),
            StepError::Overflow => write!(f, "the step overflows (a state entry is not finite)"),
            StepError::VelocityDependent => write!(
                f,
                "the method is a special-form RKN method for x'' = a(x) and the force depends on velocity (give its file an 'a' matrix for the stage velocities)"
            ),
        }
    }
}

impl StepError {
    /// A short name for tables and CSV: `singular`, `no-convergence`,
    /// `no-jacobian`, `overflow` or `velocity-dependent`.
    ///
    /// ```
    /// use steplab::model::StepError;
    ///
    /// assert_eq!(StepError::Singular.kind(), "singular");
    /// ```
    pub fn kind(&self) -> &'static str {
        match self {
            StepError::Singular => "singular",
            StepError::NoConvergence { .. } => "no-convergence",
            StepError::NoJacobian => "no-jacobian",
            StepError::Overflow => "overflow",
            StepError::VelocityDependent => "velocity-dependent",
        }
    }
}

impl std::error::Error for StepError {}

/// A force model `a(x, v, t)`, per unit mass.
pub trait Force<V> {
    /// The acceleration `a(x, v, t)`.
    fn accel(&self, x: &V, v: &V, t: f64) -> V;

    /// Solves `(I − cx·∂a/∂x − cv·∂a/∂v)·y = r`, Jacobians taken at `(x, v, t)`.
    ///
    /// This is the only linear algebra an implicit step needs: every implicit
    /// method here is Newton's method on an unknown `u` with
    /// `x₊ = x̂ + cx·u`, `v₊ = v̂ + cv·u`.
    fn solve_linearised(
        &self,
        x: &V,
        v: &V,
        t: f64,
        cx: f64,
        cv: f64,
        r: &V,
    ) -> Result<V, StepError>;

    /// `∂a/∂x` and `∂a/∂v` at `(x, v, t)` as dense `n × n` matrices: what a
    /// fully implicit Runge–Kutta method needs to couple its stages. `None`
    /// (the default) makes such methods refuse the force.
    fn jacobians(&self, x: &V, v: &V, t: f64) -> Option<(Matrix, Matrix)> {
        let _ = (x, v, t);
        None
    }

    /// The diagonals of `∂a/∂x` and `∂a/∂v` for a force whose components are
    /// independent (both Jacobians diagonal): the same numbers as
    /// [`jacobians`](Self::jacobians)' diagonals, without building matrices
    /// (a sweep's lanes step millions of times). `None` (the default):
    /// [`jacobians`](Self::jacobians) is asked instead.
    fn diagonal_jacobians(&self, x: &V, v: &V, t: f64) -> Option<(V, V)> {
        let _ = (x, v, t);
        None
    }

    /// True when `a` is affine in `(x, v)`: one Newton iteration is then exact.
    fn is_linear(&self) -> bool {
        false
    }

    /// True when `a` does not depend on `v`: Newmark with β = 0 is then explicit.
    fn is_velocity_free(&self) -> bool {
        false
    }
}

/// The linear test force of the notes on one degree of freedom: `a = a₀ − K·x − D·v`.
///
/// With `a₀ = 0` and Δt = 1 it gives the amplification matrix at `Ω = √K`,
/// `δ = D`; with `K = D = 0` it is the constant-acceleration test equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearForce {
    /// Constant part of the acceleration, `a₀`.
    pub a0: f64,
    /// Stiffness per unit mass, `K = −∂a/∂x`.
    pub k: f64,
    /// Damping per unit mass, `D = −∂a/∂v`.
    pub d: f64,
}

impl LinearForce {
    /// `a = −K·x − D·v`.
    pub fn spring(k: f64, d: f64) -> Self {
        LinearForce { a0: 0.0, k, d }
    }
    /// `a = a₀`, constant (gravity).
    pub fn constant(a0: f64) -> Self {
        LinearForce { a0, k: 0.0, d: 0.0 }
    }
}

impl Force<f64> for LinearForce {
    #[inline]
    fn accel(&self, x: &f64, v: &f64, _t: f64) -> f64 {
        self.a0 - self.k * x - self.d * v
    }
    #[inline]
    fn solve_linearised(
        &self,
        _x: &f64,
        _v: &f64,
        _t: f64,
        cx: f64,
        cv: f64,
        r: &f64,
    ) -> Result<f64, StepError> {
        let m = 1.0 + cx * self.k + cv * self.d;
        if m == 0.0 || !m.is_finite() {
            return Err(StepError::Singular);
        }
        Ok(r / m)
    }
    fn jacobians(&self, _x: &f64, _v: &f64, _t: f64) -> Option<(Matrix, Matrix)> {
        Some((
            Matrix::from_fn(1, 1, |_, _| -self.k),
            Matrix::from_fn(1, 1, |_, _| -self.d),
        ))
    }
    fn diagonal_jacobians(&self, _x: &f64, _v: &f64, _t: f64) -> Option<(f64, f64)> {
        Some((-self.k, -self.d))
    }
    fn is_linear(&self) -> bool {
        true
    }
    fn is_velocity_free(&self) -> bool {
        self.d == 0.0
    }
}

/// The same linear force applied to every component of a [`DVector`]
/// (independent, identical oscillators).
impl Force<DVector> for LinearForce {
    fn accel(&self, x: &DVector, v: &DVector, t: f64) -> DVector {
        DVector(
            x.0.iter()
                .zip(&v.0)
                .map(|(x, v)| self.accel(x, v, t))
                .collect(),
        )
    }
    fn solve_linearised(
        &self,
        x: &DVector,
        v: &DVector,
        t: f64,
        cx: f64,
        cv: f64,
        r: &DVector,
    ) -> Result<DVector, StepError> {
        let mut out = r.clone();
        for (i, ri) in r.0.iter().enumerate() {
            out.0[i] = self.solve_linearised(&x.0[i], &v.0[i], t, cx, cv, ri)?;
        }
        Ok(out)
    }
    fn jacobians(&self, x: &DVector, _v: &DVector, _t: f64) -> Option<(Matrix, Matrix)> {
        let n = x.0.len();
        let diagonal = |c: f64| Matrix::from_fn(n, n, |i, j| if i == j { -c } else { 0.0 });
        Some((diagonal(self.k), diagonal(self.d)))
    }
    fn is_linear(&self) -> bool {
        true
    }
    fn is_velocity_free(&self) -> bool {
        self.d == 0.0
    }
}

/// `N` copies of `value`. One function for every array of stages: an
/// `array::from_fn` closure written in a generic step is a type of its own in
/// every instance of that step, and each compiles its own copy of the array
/// machinery.
#[inline(always)]
pub(crate) fn filled<V: Clone, const N: usize>(value: &V) -> [V; N] {
    std::array::from_fn(|_| value.clone())
}

/// Counts the force evaluations and linear solves a method makes.
///
/// Cost is measured from the step code, not declared beside it. `F` may be a
/// trait object (`Counted<dyn Force<V>>`): the scenes step through one, so a
/// method's step is compiled once per kind of state, not once per force.
///
/// ```
/// use steplab::model::{Counted, Force, LinearForce};
///
/// let spring = LinearForce::spring(4.0, 0.0);
/// let counted = Counted::new(&spring as &dyn Force<f64>);
/// assert_eq!(counted.accel(&0.5, &0.0, 0.0), -2.0);
/// assert_eq!(counted.evaluations(), 1);
/// ```
#[derive(Debug)]
pub struct Counted<'a, F: ?Sized> {
    inner: &'a F,
    evaluations: std::cell::Cell<u64>,
    solves: std::cell::Cell<u64>,
}

impl<'a, F: ?Sized> Counted<'a, F> {
    /// Wraps `inner` with zeroed counters.
    pub fn new(inner: &'a F) -> Self {
        Counted {
            inner,
            evaluations: 0.into(),
            solves: 0.into(),
        }
    }
    /// Force evaluations so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations.get()
    }
    /// Linear solves so far.
    pub fn solves(&self) -> u64 {
        self.solves.get()
    }
}

/// `force` behind a trait object, counted: the one force type that the
/// crate's own runs of each kind of state share, so that every method's step
/// is compiled once per kind of state (`f64`, the plane's vector,
/// [`DVector`]) rather than once more for each force. One virtual call per
/// evaluation is small beside the evaluation itself.
pub(crate) fn shared_force<'a, V>(
    force: &'a (dyn Force<V> + 'a),
) -> Counted<'a, dyn Force<V> + 'a> {
    Counted::new(force)
}

impl<V, F: Force<V> + ?Sized> Force<V> for Counted<'_, F> {
    fn accel(&self, x: &V, v: &V, t: f64) -> V {
        self.evaluations.set(self.evaluations.get() + 1);
        self.inner.accel(x, v, t)
    }
    fn solve_linearised(
        &self,
        x: &V,
        v: &V,
        t: f64,
        cx: f64,
        cv: f64,
        r: &V,
    ) -> Result<V, StepError> {
        self.solves.set(self.solves.get() + 1);
        self.inner.solve_linearised(x, v, t, cx, cv, r)
    }
    /// Counted as a linear solve: a fully implicit step factors its Newton
    /// matrix once per Jacobian.
    fn jacobians(&self, x: &V, v: &V, t: f64) -> Option<(Matrix, Matrix)> {
        self.solves.set(self.solves.get() + 1);
        self.inner.jacobians(x, v, t)
    }
    fn is_linear(&self) -> bool {
        self.inner.is_linear()
    }
    fn is_velocity_free(&self) -> bool {
        self.inner.is_velocity_free()
    }
}

/// `Vector` and its operators for a newtype over `[f64; N]`, elementwise:
/// the plane vector and the lane vector share every line of it. Call as
/// `array_vector!([generics] Type, Constructor, N)`.
macro_rules! array_vector {
    ([$($g:tt)*] $ty:ty, $ctor:ident, $n:expr) => {
        impl<$($g)*> std::ops::Add for $ty {
            type Output = $ty;
            #[inline]
            fn add(self, rhs: $ty) -> $ty {
                $ctor(std::array::from_fn(|l| self.0[l] + rhs.0[l]))
            }
        }

        impl<$($g)*> std::ops::Sub for $ty {
            type Output = $ty;
            #[inline]
            fn sub(self, rhs: $ty) -> $ty {
                $ctor(std::array::from_fn(|l| self.0[l] - rhs.0[l]))
            }
        }

        impl<$($g)*> std::ops::Mul<f64> for $ty {
            type Output = $ty;
            #[inline]
            fn mul(self, c: f64) -> $ty {
                $ctor(self.0.map(|s| s * c))
            }
        }

        impl<$($g)*> $crate::model::Vector for $ty {
            #[inline]
            fn zeros_like(&self) -> Self {
                $ctor([0.0; $n])
            }
            #[inline]
            fn axpy(&mut self, a: f64, x: &Self) {
                for (s, xi) in self.0.iter_mut().zip(&x.0) {
                    *s += a * xi;
                }
            }
            #[inline]
            fn norm_inf(&self) -> f64 {
                self.0.iter().fold(0.0, |m, c| m.max(c.abs()))
            }
            /// `&`, not `all`'s early exit: lane compares and one mask, no branch per lane.
            #[inline]
            fn is_finite(&self) -> bool {
                self.0.iter().fold(true, |all, c| all & c.is_finite())
            }
            #[inline]
            fn dim(&self) -> usize {
                $n
            }
            #[inline]
            fn component(&self, i: usize) -> f64 {
                self.0[i]
            }
            #[inline]
            fn set_component(&mut self, i: usize, value: f64) {
                self.0[i] = value;
            }
        }
    };
}
pub(crate) use array_vector;
