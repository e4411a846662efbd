//! Constant gravity in 2D: the notes' first test equation.

use crate::linalg::Matrix;

use super::Scene;
use super::Vec2;
use crate::model::{Force, StepError};

/// Uniform gravity with linear air drag, `a = g − c·v` (`c = 0`: a projectile in vacuum).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GravityDrag {
    /// Gravity.
    pub g: [f64; 2],
    /// Drag coefficient per unit mass.
    pub c: f64,
}

impl Force<Vec2> for GravityDrag {
    #[inline]
    fn accel(&self, _x: &Vec2, v: &Vec2, _t: f64) -> Vec2 {
        Vec2([self.g[0] - self.c * v.0[0], self.g[1] - self.c * v.0[1]])
    }
    /// `∂a/∂x = 0`, `∂a/∂v = −c·I`: a division.
    #[inline]
    fn solve_linearised(
        &self,
        _x: &Vec2,
        _v: &Vec2,
        _t: f64,
        _cx: f64,
        cv: f64,
        r: &Vec2,
    ) -> Result<Vec2, StepError> {
        let m = 1.0 + cv * self.c;
        Ok(Vec2([r.0[0] / m, r.0[1] / m]))
    }
    fn jacobians(&self, _x: &Vec2, _v: &Vec2, _t: f64) -> Option<(Matrix, Matrix)> {
        Some((
            Matrix::zeros(2, 2),
            Matrix::from_fn(2, 2, |i, j| if i == j { -self.c } else { 0.0 }),
        ))
    }
    fn is_linear(&self) -> bool {
        true
    }
    fn is_velocity_free(&self) -> bool {
        self.c == 0.0
    }
}

/// A projectile thrown from the origin under gravity `(0, −g)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projectile {
    /// Gravity, acting downwards.
    pub force: GravityDrag,
    /// Launch velocity.
    pub v0: [f64; 2],
}

impl Default for Projectile {
    fn default() -> Self {
        Projectile {
            force: GravityDrag {
                g: [0.0, -9.81],
                c: 0.0,
            },
            v0: [3.0, 10.0],
        }
    }
}

impl Scene for Projectile {
    type V = Vec2;
    type F = GravityDrag;
    fn force(&self) -> &GravityDrag {
        &self.force
    }
    fn initial(&self) -> (Vec2, Vec2) {
        (Vec2([0.0; 2]), Vec2(self.v0))
    }
    /// `x = v₀t + gt²/2`, `v = v₀ + gt`.
    fn exact(&self, t: f64) -> Option<(Vec2, Vec2)> {
        let g = self.force.g;
        Some((
            Vec2(std::array::from_fn(|i| self.v0[i] * t + 0.5 * g[i] * t * t)),
            Vec2(std::array::from_fn(|i| self.v0[i] + g[i] * t)),
        ))
    }
    /// Kinetic plus potential energy `|v|²/2 − g·x`.
    fn energy(&self, x: &Vec2, v: &Vec2) -> Option<f64> {
        let g = self.force.g;
        Some(0.5 * (v.0[0] * v.0[0] + v.0[1] * v.0[1]) - (g[0] * x.0[0] + g[1] * x.0[1]))
    }
}
