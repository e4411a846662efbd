//! N particles joined by springs between fixed ends, optional damping.

use crate::linalg::{Lu, Matrix};
use crate::math;

use super::Scene;
use crate::model::{DVector, Force, StepError, shared_force};

/// `a_i = k·(x_{i−1} − 2x_i + x_{i+1}) − d·v_i`, with `x₀ = x_{N+1} = 0` (unit masses).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainForce {
    /// Spring stiffness.
    pub k: f64,
    /// Damping per particle.
    pub d: f64,
}

impl ChainForce {
    /// The highest mode's angular frequency, `ω_max = 2√k·sin(Nπ/(2(N+1)))`.
    pub fn highest_mode(&self, n: usize) -> f64 {
        2.0 * self.k.sqrt() * math::sin(n as f64 * std::f64::consts::PI / (2.0 * (n as f64 + 1.0)))
    }
}

impl Force<DVector> for ChainForce {
    fn accel(&self, x: &DVector, v: &DVector, _t: f64) -> DVector {
        let n = x.0.len();
        let at = |i: isize| {
            if i < 0 || i as usize >= n {
                0.0
            } else {
                x.0[i as usize]
            }
        };
        DVector(
            (0..n)
                .map(|i| {
                    let i = i as isize;
                    self.k * (at(i - 1) - 2.0 * at(i) + at(i + 1)) - self.d * v.0[i as usize]
                })
                .collect(),
        )
    }
    /// `((1 + cv·d)·I − cx·k·T)·y = r` with `T` the tridiagonal (1, −2, 1):
    /// diagonal `b = 1 + cv·d + 2cx·k`, off-diagonals `c = −cx·k`. When the
    /// matrix is strictly diagonally dominant (`|b| > 2|c|`, every implicit
    /// method here with `cx, cv ≥ 0`) the Thomas algorithm solves it in O(N)
    /// without pivoting, stably; otherwise a dense LU with partial pivoting.
    fn solve_linearised(
        &self,
        _x: &DVector,
        _v: &DVector,
        _t: f64,
        cx: f64,
        cv: f64,
        r: &DVector,
    ) -> Result<DVector, StepError> {
        let n = r.0.len();
        let (b, c) = (1.0 + cv * self.d + 2.0 * cx * self.k, -cx * self.k);
        let y = if b.abs() > 2.0 * c.abs() {
            tridiagonal_solve(b, c, &r.0)
        } else {
            let m = Matrix::from_fn(n, n, |i, j| match i.abs_diff(j) {
                0 => b,
                1 => c,
                _ => 0.0,
            });
            let mut y = r.0.clone();
            Lu::new(m).solve_in_place(&mut y);
            y
        };
        if y.iter().all(|c| c.is_finite()) {
            Ok(DVector(y))
        } else {
            Err(StepError::Singular)
        }
    }
    fn jacobians(&self, x: &DVector, _v: &DVector, _t: f64) -> Option<(Matrix, Matrix)> {
        let n = x.0.len();
        Some((
            Matrix::from_fn(n, n, |i, j| match i.abs_diff(j) {
                0 => -2.0 * self.k,
                1 => self.k,
                _ => 0.0,
            }),
            Matrix::from_fn(n, n, |i, j| if i == j { -self.d } else { 0.0 }),
        ))
    }
    fn is_linear(&self) -> bool {
        true
    }
    fn is_velocity_free(&self) -> bool {
        self.d == 0.0
    }
}

/// Solves the symmetric tridiagonal Toeplitz system with diagonal `b` and
/// off-diagonals `c` for right-hand side `r` (Thomas algorithm: forward
/// elimination, back substitution).
fn tridiagonal_solve(b: f64, c: f64, r: &[f64]) -> Vec<f64> {
    let n = r.len();
    let mut y = r.to_vec();
    let mut upper = vec![0.0; n];
    let mut pivot = b;
    for i in 0..n {
        if i > 0 {
            pivot = b - c * upper[i - 1];
            y[i] -= c * y[i - 1];
        }
        upper[i] = c / pivot;
        y[i] /= pivot;
    }
    for i in (0..n.saturating_sub(1)).rev() {
        y[i] -= upper[i] * y[i + 1];
    }
    y
}

/// A chain of `n` particles, started in its lowest mode's shape plus a kick of
/// the highest (so that both ends of the spectrum are excited).
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Particles.
    pub n: usize,
    /// The force.
    pub force: ChainForce,
}

impl Chain {
    /// `n` particles, stiffness `k`, damping `d`.
    pub fn new(n: usize, k: f64, d: f64) -> Self {
        Chain {
            n,
            force: ChainForce { k, d },
        }
    }
}

impl Scene for Chain {
    type V = DVector;
    type F = ChainForce;
    fn force(&self) -> &ChainForce {
        &self.force
    }
    fn initial(&self) -> (DVector, DVector) {
        let n = self.n as f64;
        let mode =
            |m: f64, i: usize| math::sin(m * (i as f64 + 1.0) * std::f64::consts::PI / (n + 1.0));
        (
            DVector(
                (0..self.n)
                    .map(|i| mode(1.0, i) + 0.01 * mode(n, i))
                    .collect(),
            ),
            DVector::zeros(self.n),
        )
    }
    /// `Σ v²/2 + k/2·Σ (x_{i+1} − x_i)²` over the springs, ends fixed.
    fn energy(&self, x: &DVector, v: &DVector) -> Option<f64> {
        let n = self.n;
        let at = |i: usize| if i == 0 || i > n { 0.0 } else { x.0[i - 1] };
        let springs: f64 = (0..=n)
            .map(|i| crate::math::powi(at(i + 1) - at(i), 2))
            .sum();
        Some(0.5 * v.0.iter().map(|v| v * v).sum::<f64>() + 0.5 * self.force.k * springs)
    }
}

/// The largest Δt with `ρ(G) ≤ 1 + tol` for the whole chain, from the
/// `2N × 2N` amplification matrix of the method's step (eigenvalues by
/// [`linalg`](crate::linalg)'s QR iteration).
/// Theory: the single-oscillator limit at the highest mode, `Ω_stable / ω_max`.
pub fn step_limit<M: crate::method::Integrator>(
    method: &M,
    chain: &Chain,
    options: &crate::analysis::LimitOptions,
) -> crate::analysis::Limit {
    use crate::analysis::internals::limit_of;
    use crate::analysis::{amplification_matrix_n, spectral_radius};
    use crate::linalg::eigenvalues;
    let zero = DVector::zeros(chain.n);
    limit_of(
        |dt, tol| {
            amplification_matrix_n(method, &shared_force(&chain.force), &zero, dt)
                .ok()
                .and_then(|g| eigenvalues(&g).ok())
                .is_some_and(|e| spectral_radius(&e) <= 1.0 + tol)
        },
        options,
    )
}
