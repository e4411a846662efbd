//! The α family of structural dynamics: generalized-α (Chung–Hulbert 1993)
//! and its two special cases, HHT-α (Hilber–Hughes–Taylor 1977) and WBZ-α
//! (Wood–Bossak–Zienkiewicz 1980).
//!
//! They carry the algorithmic acceleration `a_n` (not equal to `a(x_n, v_n)`),
//! so the state is `(x, v, a)` and `G` is 3×3. One step is Newmark's update
//!
//! ```text
//! x₊ = x + Δt·v + Δt²·[(1/2 − β)·a + β·a₊]
//! v₊ = v + Δt·[(1 − γ)·a + γ·a₊]
//! ```
//!
//! with the balance weighted between the old and the new values, in
//! Chung and Hulbert's convention (the weights α_m, α_f sit on the *old* values):
//!
//! ```text
//! (1 − α_m)·a₊ + α_m·a = (1 − α_f)·f(x₊, v₊, t₊) + α_f·f(x, v, t)
//! ```
//!
//! where `f` is the force per unit mass. On a linear force this is the same as
//! evaluating `f` at the weighted state `x_{n+1−α_f}`; on a nonlinear one the
//! forces are weighted (as HHT wrote it). With `α_m = α_f = 0` the step is Newmark's.
//!
//! Solved, as [`super::Newmark`] is, for the unknown `v₊` (no cancellation of
//! `Ω²`-sized terms): `a₊` is eliminated through the velocity update,
//! `x₊ = x + Δt(1 − β/γ)·v + Δt²(γ/2 − β)/γ·a + (βΔt/γ)·v₊` and
//!
//! ```text
//! v₊ = v + Δt(1 − γ)·a + γΔt/(1 − α_m)·[α_f·f + (1 − α_f)·f(x₊, v₊) − α_m·a]
//! ```
//!
//! then `a₊ = (v₊ − v − Δt(1 − γ)·a)/(γΔt)`, from the velocity update:
//! the balance `a₊ = [(1 − α_f)·f₊ + α_f·f − α_m·a]/(1 − α_m)` is the same in
//! exact arithmetic but subtracts forces of size Ω²·x that cancel as Ω → ∞.

use super::catalogue::member_name;
use super::newmark::solve_for_velocity;
use super::{Component, Integrator, MethodInfo, Solve, State, StepResult, XVA};
use crate::model::{Force, Vector};

/// Which member of the family, and by which parameter it was named.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaKind {
    /// `generalized-alpha:rho=R`, R = ρ∞ ∈ [0, 1].
    Generalized {
        /// Spectral radius at infinity.
        rho_infinity: f64,
    },
    /// `hht-alpha:alpha=A`, A ∈ [−1/3, 0].
    Hht {
        /// HHT's α (≤ 0).
        alpha: f64,
    },
    /// `wbz-alpha:alpha=A`, A ∈ [−1/3, 0].
    Wbz {
        /// Bossak's α_B (≤ 0).
        alpha: f64,
    },
}

/// A member of the α family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alpha {
    /// How it was named.
    pub kind: AlphaKind,
    /// Weight of the old acceleration in the balance.
    pub alpha_m: f64,
    /// Weight of the old force in the balance.
    pub alpha_f: f64,
    /// Newmark β.
    pub beta: f64,
    /// Newmark γ.
    pub gamma: f64,
}

impl Alpha {
    /// Generalized-α with spectral radius at infinity `ρ∞ ∈ [0, 1]`:
    /// `α_m = (2ρ∞ − 1)/(ρ∞ + 1)`, `α_f = ρ∞/(ρ∞ + 1)`,
    /// `γ = 1/2 − α_m + α_f`, `β = (1 − α_m + α_f)²/4`.
    pub fn generalized(rho_infinity: f64) -> Self {
        let r = rho_infinity;
        let alpha_m = (2.0 * r - 1.0) / (r + 1.0);
        let alpha_f = r / (r + 1.0);
        Self::with_weights(AlphaKind::Generalized { rho_infinity }, alpha_m, alpha_f)
    }

    /// HHT-α, `A ∈ [−1/3, 0]`: the force weighted `1 + A` at `n+1` and `−A` at `n`
    /// (`α_m = 0`, `α_f = −A`), `γ = 1/2 − A`, `β = (1 − A)²/4`; `ρ∞ = (1 + A)/(1 − A)`.
    pub fn hht(alpha: f64) -> Self {
        Self::with_weights(AlphaKind::Hht { alpha }, 0.0, -alpha)
    }

    /// WBZ-α, `A ∈ [−1/3, 0]`: the acceleration weighted (`α_m = A`, `α_f = 0`),
    /// `γ = 1/2 − A`, `β = (1 − A)²/4`; `ρ∞ = (1 + A)/(1 − A)`.
    pub fn wbz(alpha: f64) -> Self {
        Self::with_weights(AlphaKind::Wbz { alpha }, alpha, 0.0)
    }

    /// Second order and unconditionally stable with the optimal Newmark parameters
    /// `γ = 1/2 − α_m + α_f`, `β = (1 − α_m + α_f)²/4` (Chung–Hulbert eq. 17, 25).
    fn with_weights(kind: AlphaKind, alpha_m: f64, alpha_f: f64) -> Self {
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * crate::math::powi(1.0 - alpha_m + alpha_f, 2);
        Alpha {
            kind,
            alpha_m,
            alpha_f,
            beta,
            gamma,
        }
    }

    /// The spectral radius at infinity this member is designed for.
    pub fn rho_infinity(&self) -> f64 {
        match self.kind {
            AlphaKind::Generalized { rho_infinity } => rho_infinity,
            AlphaKind::Hht { alpha } | AlphaKind::Wbz { alpha } => (1.0 + alpha) / (1.0 - alpha),
        }
    }
}

impl Integrator for Alpha {
    const LAYOUT: Option<&'static [Component]> = Some(XVA);

    fn info(&self) -> MethodInfo {
        let (name, what) = match self.kind {
            AlphaKind::Generalized { rho_infinity } => (
                member_name("generalized-alpha", &[rho_infinity]),
                "Chung–Hulbert generalized-α",
            ),
            AlphaKind::Hht { alpha } => {
                (member_name("hht-alpha", &[alpha]), "Hilber–Hughes–Taylor α")
            }
            AlphaKind::Wbz { alpha } => (
                member_name("wbz-alpha", &[alpha]),
                "Wood–Bossak–Zienkiewicz α",
            ),
        };
        MethodInfo {
            name,
            family: "alpha",
            solve: Solve::Implicit,
            symplectic: false,
            order: Some(2),
            description: format!(
                "{what} (α_m={:.4}, α_f={:.4}, β={:.4}, γ={:.4}): carries a_n, ρ∞={:.4}",
                self.alpha_m,
                self.alpha_f,
                self.beta,
                self.gamma,
                self.rho_infinity()
            ),
        }
    }

    /// `a₀ = f(x₀, v₀, t₀)`: the algorithmic acceleration starts consistent.
    fn start<V: Vector, F: Force<V>>(&self, force: &F, x0: V, v0: V, t0: f64, _: f64) -> State<V> {
        State::with_consistent_acceleration(force, x0, v0, t0)
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let f = state.accel_now(force);
        let a = state.carried[0].clone();
        let Alpha {
            alpha_m,
            alpha_f,
            beta,
            gamma,
            ..
        } = *self;
        let w = gamma * dt / (1.0 - alpha_m);
        let b = state
            .v
            .plus(&[(dt * (1.0 - gamma) - w * alpha_m, &a), (w * alpha_f, &f)]);
        let end = solve_for_velocity(
            force,
            state,
            &a,
            (beta, gamma),
            dt,
            (&b, w * (1.0 - alpha_f)),
        )?;
        // From the velocity update, in quantities of the size of the result;
        // the balance would subtract forces of size Ω²·x that cancel.
        let r = 1.0 / (gamma * dt);
        state.carried[0] = end
            .v
            .plus(&[(-1.0, &state.v), (-dt * (1.0 - gamma), &a)])
            .scaled(r);
        state.set(end.x, end.v, Some(end.a), dt);
        Ok(())
    }
}
