//! The plane pendulum `θ'' = −ω₀²·sin θ` (`ω₀² = g/L`), one degree of freedom,
//! with its exact motion through Jacobi elliptic functions for every start:
//! swinging (libration), going over the top (rotation), and on the separatrix
//! between them.

use crate::math;
use std::f64::consts::{PI, TAU};

use crate::linalg::Matrix;

use super::Scene;
use super::elliptic::Modulus;
use crate::model::{Force, StepError};

/// `a = −ω₀²·sin θ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PendulumForce {
    /// `ω₀² = g/L`, the stiffness of small swings.
    pub omega0_squared: f64,
}

impl Force<f64> for PendulumForce {
    #[inline]
    fn accel(&self, x: &f64, _v: &f64, _t: f64) -> f64 {
        -self.omega0_squared * math::sin(*x)
    }
    /// `∂a/∂θ = −ω₀²·cos θ`, `∂a/∂θ' = 0`: `(1 + cx·ω₀²·cos θ)·y = r`, singular
    /// where `cx·ω₀²·cos θ = −1` (possible past `|θ| = π/2`).
    #[inline]
    fn solve_linearised(
        &self,
        x: &f64,
        _v: &f64,
        _t: f64,
        cx: f64,
        _cv: f64,
        r: &f64,
    ) -> Result<f64, StepError> {
        let m = 1.0 + cx * self.omega0_squared * math::cos(*x);
        if m == 0.0 || !m.is_finite() {
            return Err(StepError::Singular);
        }
        Ok(r / m)
    }
    fn jacobians(&self, x: &f64, v: &f64, t: f64) -> Option<(Matrix, Matrix)> {
        let (ax, av) = self.diagonal_jacobians(x, v, t)?;
        Some((
            Matrix::from_fn(1, 1, |_, _| ax),
            Matrix::from_fn(1, 1, |_, _| av),
        ))
    }
    fn diagonal_jacobians(&self, x: &f64, _v: &f64, _t: f64) -> Option<(f64, f64)> {
        Some((-self.omega0_squared * math::cos(*x), 0.0))
    }
    fn is_velocity_free(&self) -> bool {
        true
    }
}

/// Which motion a start gives, by its energy against the separatrix's `2ω₀²`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// `E < 2ω₀²`: it swings between `±θ_max`, periodically.
    Libration,
    /// `E > 2ω₀²`: it goes over the top, θ growing (or falling) without bound.
    Rotation,
    /// `E = 2ω₀²`: it creeps towards the upright position and reaches it only as `t → ∞`.
    Separatrix,
}

/// The exact motion's constants, worked out once from the start.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Motion {
    /// `u = ω₀t + u₀`, modulus `k`.
    Libration { modulus: Modulus, u0: f64 },
    /// `v = kω₀t + v₀`, modulus `1/k`, `σ = sign θ'₀`.
    Rotation {
        modulus: Modulus,
        v0: f64,
        sigma: f64,
    },
    /// `ψ = ψ₀ + σω₀t`.
    Separatrix { psi0: f64, sigma: f64 },
}

/// The pendulum `θ'' = −ω₀²·sin θ` from `(θ₀, θ'₀)`, energy
/// `E = ½θ'² + ω₀²(1 − cos θ) = ½θ'² + 2ω₀²·sin²(θ/2)`.
///
/// With `r = θ'₀/(2ω₀)` and `θ₀` taken into `[−π, π]` (whole turns added back),
/// the energy's modulus is `k² = E/(2ω₀²) = sin²(θ₀/2) + r²`, and `1 − k²`
/// is computed as `(cos(θ₀/2) − |r|)(cos(θ₀/2) + |r|)`, without cancelling.
/// Half the angle, `φ = θ/2`, obeys `φ'² = ω₀²(k² − sin²φ)`, whence
/// (DLMF §22.19(i); D. F. Lawden, "Elliptic Functions and Applications",
/// Springer 1989, on the simple pendulum):
///
/// - **libration**, `k < 1`: `sin(θ/2) = k·sn(u, k)`, `cos(θ/2) = dn(u, k)`,
///   so `θ = 2·atan2(k·sn u, dn u)`, `θ' = 2kω₀·cn u`, `u = ω₀t + u₀`; the
///   phase from `sn u₀ = sin(θ₀/2)/k`, `cn u₀ = θ'₀/(2kω₀)`:
///   `u₀ = F(φ₀, k)`, `φ₀ = am u₀ ∈ [−π, π]` (the sign of θ'₀ picks the branch
///   beyond `|φ₀| = π/2`). Period `T = 4K(k)/ω₀`; θ_max = 2·asin k.
/// - **rotation**, `k > 1`: `θ = 2σ·am(v, 1/k)`, `θ' = 2σkω₀·dn(v, 1/k)`,
///   `v = kω₀t + v₀`, `v₀ = σ·F(θ₀/2, 1/k)`, `σ = sign θ'₀`; one turn
///   (θ advancing 2π) takes `T = 2K(1/k)/(kω₀)`.
/// - **separatrix**, `k = 1`: `θ = 2·gd ψ = 2·atan(sinh ψ)`,
///   `θ' = 2σω₀·sech ψ`, `ψ = atanh(sin(θ₀/2)) + σω₀t`: no period.
///
/// Each satisfies the equation of motion: for libration
/// `θ'' = −2kω₀²·sn u·dn u = −2ω₀²·sin(θ/2)·cos(θ/2) = −ω₀²·sin θ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Pendulum {
    force: PendulumForce,
    theta0: f64,
    rate0: f64,
    omega0: f64,
    /// `k = √(E/(2ω₀²))`.
    k: f64,
    /// The whole turns between `θ₀` and its angle in `[−π, π]`, as an angle.
    turns: f64,
    /// Boxed: its AGM tables would make the pendulum the largest built-in scene by far.
    motion: Box<Motion>,
}

impl Pendulum {
    /// The pendulum with `ω₀² = g/L > 0` from `(θ₀, θ'₀)`: any finite start but
    /// rest at the bottom, whose energy 0 leaves a relative energy error undefined.
    pub fn new(omega0_squared: f64, theta0: f64, rate0: f64) -> Result<Self, String> {
        if !(omega0_squared > 0.0 && omega0_squared.is_finite()) {
            return Err(format!(
                "g/L = {omega0_squared}: the pendulum needs a positive, finite g/L"
            ));
        }
        if !theta0.is_finite() || !rate0.is_finite() {
            return Err(format!(
                "θ₀ = {theta0}, θ'₀ = {rate0}: the pendulum needs a finite start"
            ));
        }
        let omega0 = omega0_squared.sqrt();
        let (reduced, turns) = if theta0.abs() <= PI {
            (theta0, 0.0)
        } else {
            let n = (theta0 / TAU).round();
            (theta0 - n * TAU, n * TAU)
        };
        // |reduced/2| ≤ π/2: c ≥ 0.
        let (s, c) = math::sin_cos(0.5 * reduced);
        let r = rate0 / (2.0 * omega0);
        let k = math::hypot(r, s);
        let energy = 2.0 * omega0_squared * k * k;
        if !energy.is_finite() {
            return Err(format!(
                "θ'₀ = {rate0}, g/L = {omega0_squared}: the pendulum's energy ½θ'₀² + 2(g/L)·sin²(θ₀/2) overflows; give a smaller θ'₀ or g/L"
            ));
        }
        if energy < f64::MIN_POSITIVE {
            return Err(format!(
                "θ₀ = {theta0}, θ'₀ = {rate0}: the pendulum at rest at the bottom does not move, and its energy 0 leaves the relative energy error undefined; give θ₀ ≠ 0 or θ'₀ ≠ 0"
            ));
        }
        // 1 − k² = cos²(θ₀/2) − r².
        let gap = (c - r.abs()) * (c + r.abs());
        let sigma = if r < 0.0 { -1.0 } else { 1.0 };
        let motion = if gap > 0.0 {
            let modulus = Modulus::new(k, gap.sqrt());
            Motion::Libration {
                modulus,
                u0: modulus.incomplete_first_kind(s / k, r / k),
            }
        } else if gap < 0.0 {
            // Modulus 1/k, complement √(1 − 1/k²) = √(r² − cos²(θ₀/2))/k.
            let modulus = Modulus::new(1.0 / k, (-gap).sqrt() / k);
            Motion::Rotation {
                modulus,
                v0: sigma * modulus.incomplete_first_kind(s, c),
                sigma,
            }
        } else {
            Motion::Separatrix {
                psi0: s.atanh(),
                sigma,
            }
        };
        Ok(Pendulum {
            force: PendulumForce { omega0_squared },
            theta0,
            rate0,
            omega0,
            k,
            turns,
            motion: Box::new(motion),
        })
    }

    /// `ω₀² = g/L`.
    pub fn omega0_squared(&self) -> f64 {
        self.force.omega0_squared
    }

    /// `θ₀`.
    pub fn theta0(&self) -> f64 {
        self.theta0
    }

    /// `θ'₀`.
    pub fn rate0(&self) -> f64 {
        self.rate0
    }

    /// `k = √(E/(2ω₀²))`: below 1 it swings, above 1 it goes over the top.
    pub fn energy_modulus(&self) -> f64 {
        self.k
    }

    /// Libration, rotation or the separatrix.
    pub fn regime(&self) -> Regime {
        match *self.motion {
            Motion::Libration { .. } => Regime::Libration,
            Motion::Rotation { .. } => Regime::Rotation,
            Motion::Separatrix { .. } => Regime::Separatrix,
        }
    }

    /// The period: `4K(k)/ω₀` swinging, `2K(1/k)/(kω₀)` for one turn over
    /// the top; `None` on the separatrix.
    pub fn period(&self) -> Option<f64> {
        match &*self.motion {
            Motion::Libration { modulus, .. } => {
                Some(4.0 * modulus.complete_first_kind() / self.omega0)
            }
            Motion::Rotation { modulus, .. } => {
                Some(2.0 * modulus.complete_first_kind() / (self.k * self.omega0))
            }
            Motion::Separatrix { .. } => None,
        }
    }

    /// `ω₀`: the time scale of a swing, and of its linearised stiffness at most `ω₀²`.
    pub(crate) fn omega0(&self) -> f64 {
        self.omega0
    }
}

/// `g/L = 1`, from `θ₀ = 1` at rest: the command line's default.
impl Default for Pendulum {
    fn default() -> Self {
        Pendulum::new(1.0, 1.0, 0.0).expect("a valid start")
    }
}

impl Scene for Pendulum {
    type V = f64;
    type F = PendulumForce;
    fn force(&self) -> &PendulumForce {
        &self.force
    }
    fn initial(&self) -> (f64, f64) {
        (self.theta0, self.rate0)
    }
    /// The closed forms of [`Pendulum`].
    fn exact(&self, t: f64) -> Option<(f64, f64)> {
        let (w, k) = (self.omega0, self.k);
        let (theta, rate) = match *self.motion {
            Motion::Libration { ref modulus, u0 } => {
                let j = modulus.jacobi(w * t + u0);
                (2.0 * math::atan2(k * j.sn, j.dn), 2.0 * k * w * j.cn)
            }
            Motion::Rotation {
                ref modulus,
                v0,
                sigma,
            } => {
                let j = modulus.jacobi(k * w * t + v0);
                (2.0 * sigma * j.am, 2.0 * sigma * k * w * j.dn)
            }
            Motion::Separatrix { psi0, sigma } => {
                let psi = sigma.mul_add(w * t, psi0);
                (
                    2.0 * math::atan(math::sinh(psi)),
                    2.0 * sigma * w / math::cosh(psi),
                )
            }
        };
        Some((self.turns + theta, rate))
    }
    /// `½θ'² + 2ω₀²·sin²(θ/2)` (`= ½θ'² + ω₀²(1 − cos θ)`, without its cancellation at small θ).
    fn energy(&self, x: &f64, v: &f64) -> Option<f64> {
        let s = math::sin(0.5 * x);
        Some(0.5 * v * v + 2.0 * self.force.omega0_squared * s * s)
    }
}
