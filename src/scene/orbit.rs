//! The notes' example: a planet around a fixed sun at the origin, full
//! inverse-square gravity, in 2D. Exact solution through Kepler's equation.

use crate::linalg::Matrix;
use crate::math;

use super::Scene;
use super::Vec2;
use crate::model::{Force, StepError};

/// `a = −x/|x|³` (GM = 1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KeplerForce;

impl Force<Vec2> for KeplerForce {
    fn accel(&self, x: &Vec2, _v: &Vec2, _t: f64) -> Vec2 {
        let r2 = x.0[0] * x.0[0] + x.0[1] * x.0[1];
        let s = -1.0 / (r2 * r2.sqrt());
        Vec2([s * x.0[0], s * x.0[1]])
    }
    /// `∂a/∂x = −(I·r² − 3·x·xᵀ)/r⁵`, `∂a/∂v = 0`: a 2×2 solve in closed form.
    fn solve_linearised(
        &self,
        x: &Vec2,
        _v: &Vec2,
        _t: f64,
        cx: f64,
        _cv: f64,
        r: &Vec2,
    ) -> Result<Vec2, StepError> {
        let [px, py] = x.0;
        let r2 = px * px + py * py;
        let r5 = r2 * r2 * r2.sqrt();
        let j = [
            [-(r2 - 3.0 * px * px) / r5, 3.0 * px * py / r5],
            [3.0 * px * py / r5, -(r2 - 3.0 * py * py) / r5],
        ];
        let m = [
            [1.0 - cx * j[0][0], -cx * j[0][1]],
            [-cx * j[1][0], 1.0 - cx * j[1][1]],
        ];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if det == 0.0 || !det.is_finite() {
            return Err(StepError::Singular);
        }
        Ok(Vec2([
            (m[1][1] * r.0[0] - m[0][1] * r.0[1]) / det,
            (m[0][0] * r.0[1] - m[1][0] * r.0[0]) / det,
        ]))
    }
    fn jacobians(&self, x: &Vec2, _v: &Vec2, _t: f64) -> Option<(Matrix, Matrix)> {
        let [px, py] = x.0;
        let r2 = px * px + py * py;
        let r5 = r2 * r2 * r2.sqrt();
        let p = [px, py];
        Some((
            Matrix::from_fn(2, 2, |i, j| {
                (3.0 * p[i] * p[j] - if i == j { r2 } else { 0.0 }) / r5
            }),
            Matrix::zeros(2, 2),
        ))
    }
    fn is_velocity_free(&self) -> bool {
        true
    }
}

/// A Kepler orbit of eccentricity `e`, started at perihelion `(1 − e, 0)` with
/// velocity `(0, √((1 + e)/(1 − e)))`: semi-major axis 1, energy −1/2, period 2π.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Eccentricity, `0 ≤ e < 1`.
    pub eccentricity: f64,
    /// The force.
    pub force: KeplerForce,
}

impl Orbit {
    /// An orbit of eccentricity `e`.
    pub fn new(eccentricity: f64) -> Self {
        Orbit {
            eccentricity,
            force: KeplerForce,
        }
    }

    /// The eccentric anomaly `E` with `E − e·sin E = M` (Newton, from `E = M`
    /// or `π` for large `e`), to machine precision.
    pub fn eccentric_anomaly(&self, mean_anomaly: f64) -> f64 {
        let e = self.eccentricity;
        let m = mean_anomaly.rem_euclid(std::f64::consts::TAU);
        let mut big_e = if e > 0.8 { std::f64::consts::PI } else { m };
        for _ in 0..50 {
            let step = (big_e - e * math::sin(big_e) - m) / (1.0 - e * math::cos(big_e));
            big_e -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        big_e
    }
}

impl Default for Orbit {
    fn default() -> Self {
        Orbit::new(0.6)
    }
}

impl Scene for Orbit {
    type V = Vec2;
    type F = KeplerForce;
    fn force(&self) -> &KeplerForce {
        &self.force
    }
    fn initial(&self) -> (Vec2, Vec2) {
        let e = self.eccentricity;
        (
            Vec2([1.0 - e, 0.0]),
            Vec2([0.0, ((1.0 + e) / (1.0 - e)).sqrt()]),
        )
    }
    /// With mean motion 1 (a = 1): `x = (cos E − e, √(1 − e²)·sin E)`,
    /// `v = Ė·(−sin E, √(1 − e²)·cos E)` with `Ė = 1/(1 − e·cos E)`.
    fn exact(&self, t: f64) -> Option<(Vec2, Vec2)> {
        let e = self.eccentricity;
        let big_e = self.eccentric_anomaly(t);
        let (s, c) = math::sin_cos(big_e);
        let b = (1.0 - e * e).sqrt();
        let rate = 1.0 / (1.0 - e * c);
        Some((Vec2([c - e, b * s]), Vec2([-rate * s, rate * b * c])))
    }
    /// `H = |v|²/2 − 1/|x|`.
    fn energy(&self, x: &Vec2, v: &Vec2) -> Option<f64> {
        let r = math::hypot(x.0[0], x.0[1]);
        Some(0.5 * (v.0[0] * v.0[0] + v.0[1] * v.0[1]) - 1.0 / r)
    }
    /// `L = x·v_y − y·v_x`.
    fn angular_momentum(&self, x: &Vec2, v: &Vec2) -> Option<f64> {
        Some(x.0[0] * v.0[1] - x.0[1] * v.0[0])
    }
    /// `2π·a^(3/2)/√(GM) = 2π` (Kepler's third law, `a = GM = 1`).
    fn period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU)
    }
}
