//! Splitting (partitioned, composition) methods: a step is `s` pairs of a
//! drift and a kick,
//!
//! ```text
//! for i = 1…s:   x ← x + a_i·Δt·v;   v ← v + b_i·Δt·a(x, v, t_i)
//! ```
//!
//! with `Σa_i = Σb_i = 1`. Symplectic Euler is `a = [0, 1]`, `b = [1, 0]`;
//! velocity Verlet `a = [0, 1]`, `b = [1/2, 1/2]`; position Verlet
//! `a = [1/2, 1/2]`, `b = [1, 0]`; Forest–Ruth and Yoshida's triple jump are
//! fourth-order compositions of the same two moves.
//!
//! With a velocity-dependent force a kick is made explicit by the common rule:
//! `a` is evaluated with the velocity at the start of the kick. Each drift
//! advances the time the next kick sees (`t_i = t + Σ_{j≤i} a_j·Δt`).
//!
//! The order of a splitting is its order on velocity-free forces `x'' = a(x)`,
//! the separable problem these methods are designed for: the Nyström-tree
//! conditions of [`super::trees::splitting_order`]. With a velocity-dependent
//! force the kicks above are explicit Euler steps in `v` and the order can drop
//! to 1 (velocity Verlet on `a = −D·v` is first order); no order is claimed
//! for that case.
//!
//! A kick that ends the step leaves `a(x₊)` behind for the next step's first
//! kick when the force does not depend on velocity and the step starts with a
//! kick (first-same-as-last): velocity Verlet then costs one evaluation per step.

use super::{Integrator, MethodInfo, Solve, State, StepResult};
use crate::math;
use crate::model::{Force, Vector};

/// A splitting method by its drift and kick coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct Splitting {
    /// Spec name.
    pub name: String,
    /// One line.
    pub description: String,
    /// Order of accuracy on `x'' = a(x)`, where known.
    pub order: Option<u32>,
    /// Drift coefficients `a_i`.
    pub drift: Vec<f64>,
    /// Kick coefficients `b_i`.
    pub kick: Vec<f64>,
}

/// Why a list of drift and kick coefficients is not a splitting method.
pub fn validate(drift: &[f64], kick: &[f64]) -> Result<(), String> {
    if drift.is_empty() {
        return Err("key 'drift': the list is empty (give e.g. drift = [0, 1])".into());
    }
    if drift.len() != kick.len() {
        return Err(format!(
            "keys 'drift' and 'kick' have {} and {} coefficients: give one drift and one kick per stage",
            drift.len(),
            kick.len()
        ));
    }
    for (key, list) in [("drift", drift), ("kick", kick)] {
        if let Some(i) = list.iter().position(|c| !c.is_finite()) {
            return Err(format!("key '{key}': coefficient {} is not finite", i + 1));
        }
        let sum: f64 = list.iter().sum();
        if (sum - 1.0).abs() > 1e-12 {
            return Err(format!(
                "key '{key}': the coefficients sum to {sum}, not 1 (to 1e-12): the method would not be consistent"
            ));
        }
    }
    Ok(())
}

impl Splitting {
    fn named(name: &str, description: &str, order: u32, drift: Vec<f64>, kick: Vec<f64>) -> Self {
        Splitting {
            name: name.into(),
            description: description.into(),
            order: Some(order),
            drift,
            kick,
        }
    }

    /// Velocity Verlet, kick–drift–kick on synchronous `(x, v)`.
    pub fn velocity_verlet() -> Self {
        Self::named(
            "velocity-verlet",
            "kick Δt/2, drift Δt, kick Δt/2 on synchronous (x, v); one evaluation per step",
            2,
            vec![0.0, 1.0],
            vec![0.5, 0.5],
        )
    }

    /// Position Verlet, drift–kick–drift.
    pub fn position_verlet() -> Self {
        Self::named(
            "position-verlet",
            "drift Δt/2, kick Δt, drift Δt/2",
            2,
            vec![0.5, 0.5],
            vec![1.0, 0.0],
        )
    }

    /// The adjoint of symplectic Euler: drift first, then kick at the new position.
    pub fn symplectic_euler_b() -> Self {
        Self::named(
            "symplectic-euler-b",
            "x₊ = x + Δt·v; v₊ = v + Δt·a(x₊, v): the adjoint of symplectic Euler",
            1,
            vec![1.0, 0.0],
            vec![0.0, 1.0],
        )
    }

    /// Forest–Ruth (1990) in position form: θ = 1/(2 − 2^{1/3}), three evaluations.
    pub fn forest_ruth() -> Self {
        let theta = 1.0 / (2.0 - math::cbrt(2f64));
        Self::named(
            "forest-ruth",
            "Forest–Ruth fourth-order composition, position form (three evaluations)",
            4,
            vec![
                0.5 * theta,
                0.5 * (1.0 - theta),
                0.5 * (1.0 - theta),
                0.5 * theta,
            ],
            vec![theta, 1.0 - 2.0 * theta, theta, 0.0],
        )
    }

    /// Yoshida's (1990) triple jump: velocity Verlet steps of `w₁Δt, w₀Δt, w₁Δt`
    /// with `w₁ = 1/(2 − 2^{1/3})`, `w₀ = 1 − 2w₁`.
    pub fn yoshida4() -> Self {
        let w1 = 1.0 / (2.0 - math::cbrt(2f64));
        let w0 = 1.0 - 2.0 * w1;
        Self::named(
            "yoshida4",
            "Yoshida's triple jump of three velocity-Verlet steps, fourth order",
            4,
            vec![0.0, w1, w0, w1],
            vec![0.5 * w1, 0.5 * (w1 + w0), 0.5 * (w0 + w1), 0.5 * w1],
        )
    }
}

/// The splitting of a composition of velocity-Verlet steps of `w_k·Δt`:
/// each step kicks `w_k/2`, drifts `w_k`, kicks `w_k/2`, and the half kicks
/// of neighbouring steps merge.
fn verlet_composition(weights: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let drift = std::iter::once(0.0)
        .chain(weights.iter().copied())
        .collect();
    let mut kick = vec![0.5 * weights[0]];
    kick.extend(weights.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    kick.push(0.5 * weights[weights.len() - 1]);
    (drift, kick)
}

impl Splitting {
    /// Yoshida's (1990) sixth-order composition, solution A of his Table 1:
    /// seven velocity-Verlet steps of `w₃, w₂, w₁, w₀, w₁, w₂, w₃` with
    /// `w₁ = −1.17767998417887`, `w₂ = 0.235573213359357`,
    /// `w₃ = 0.784513610477560` (his digits) and `w₀ = 1 − 2(w₁ + w₂ + w₃)`.
    pub fn yoshida6() -> Self {
        let (w1, w2, w3) = (-1.17767998417887, 0.235573213359357, 0.784513610477560);
        let w0 = 1.0 - 2.0 * (w1 + w2 + w3);
        let (drift, kick) = verlet_composition(&[w3, w2, w1, w0, w1, w2, w3]);
        Self::named(
            "yoshida6",
            "Yoshida's sixth-order composition of seven velocity-Verlet steps (solution A)",
            6,
            drift,
            kick,
        )
    }

    /// The position-extended Forest–Ruth-like method PEFRL of Omelyan,
    /// Mryglod and Folk (2002, Comput. Phys. Commun. 146, eq. 20): drifts
    /// `ξ, χ, 1 − 2(χ + ξ), χ, ξ` and kicks `(1 − 2λ)/2, λ, λ, (1 − 2λ)/2`
    /// with `ξ = 0.1786178958448091`, `λ = −0.2123418310626054`,
    /// `χ = −0.06626458266981849`: fourth order with an error constant
    /// far below Forest–Ruth's, four evaluations.
    // The paper's digits as published, one more than an f64 holds.
    #[allow(clippy::excessive_precision)]
    pub fn pefrl() -> Self {
        let (xi, lambda, chi) = (
            0.1786178958448091,
            -0.2123418310626054,
            -0.06626458266981849,
        );
        let outer_kick = 0.5 * (1.0 - 2.0 * lambda);
        Self::named(
            "pefrl",
            "Omelyan–Mryglod–Folk position-extended Forest–Ruth-like, fourth order (four evaluations)",
            4,
            vec![xi, chi, 1.0 - 2.0 * (chi + xi), chi, xi],
            vec![outer_kick, lambda, lambda, outer_kick, 0.0],
        )
    }

    /// Blanes and Moan's (2002, J. Comput. Appl. Math. 142, Table 3)
    /// SRKN₆ᵇ: kick `b₁`, drift `a₁`, kick `b₂`, drift `a₂`, kick `b₃`,
    /// drift `a₃`, kick `b₄` and back, with `a₁ = 0.245298957184271`,
    /// `a₂ = 0.604872665711080`, `a₃ = 1/2 − a₁ − a₂`,
    /// `b₁ = 0.0829844064174052`, `b₂ = 0.396309801498368`,
    /// `b₃ = −0.0390563049223486`, `b₄ = 1 − 2(b₁ + b₂ + b₃)`. The subscript
    /// counts stages: it is fourth order (its Nyström trees say so), in six
    /// evaluations (the last kick's force is the next step's first), with
    /// an error constant far below the other fourth-order splittings'.
    pub fn blanes_moan_srkn6b() -> Self {
        let (a1, a2) = (0.245298957184271, 0.604872665711080);
        let a3 = 0.5 - (a1 + a2);
        let (b1, b2, b3) = (0.0829844064174052, 0.396309801498368, -0.0390563049223486);
        let b4 = 1.0 - 2.0 * (b1 + b2 + b3);
        Self::named(
            "blanes-moan-srkn6b",
            "Blanes–Moan SRKN6b, six-stage fourth-order symmetric splitting for x'' = a(x) (six evaluations)",
            4,
            vec![0.0, a1, a2, a3, a3, a2, a1],
            vec![b1, b2, b3, b4, b3, b2, b1],
        )
    }
}

impl Integrator for Splitting {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: self.name.clone(),
            family: "splitting",
            solve: Solve::Explicit,
            symplectic: true,
            order: self.order,
            description: self.description.clone(),
        }
    }

    #[inline(always)]
    fn step<V: Vector, F: Force<V>>(&self, force: &F, state: &mut State<V>, dt: f64) -> StepResult {
        let mut cached = state.accel.take();
        let mut last = None;
        let mut t = state.t;
        for (&a, &b) in self.drift.iter().zip(&self.kick) {
            if a != 0.0 {
                state.x.axpy(a * dt, &state.v);
                t += a * dt;
                cached = None;
            }
            last = None;
            if b != 0.0 {
                let acc = match cached.take() {
                    Some(acc) => acc,
                    None => force.accel(&state.x, &state.v, t),
                };
                state.v.axpy(b * dt, &acc);
                last = Some(acc);
            }
        }
        state.accel = last.filter(|_| force.is_velocity_free());
        state.t += dt;
        Ok(())
    }
}
