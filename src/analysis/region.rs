//! The classical stability region of a first-order method, from its step.
//!
//! A method that treats `q = (x, v)` as a general first-order system
//! `q' = f(q)` (Runge–Kutta, BDF) maps `q' = Aq` by a function of `A`:
//! `G = R(ΔtA)` (for a multistep method, a companion matrix whose blocks are
//! functions of `A`). On `y' = λy` the same method multiplies `y` by `R(z)`,
//! `z = Δt·λ`. With `a = −Kx − Dv` the eigenvalues of `A` are the roots of
//! `λ² + Dλ + K = 0`, so choosing `K = |z|²`, `D = −2 Re z` makes them `z`
//! and `z̄`; `G`'s eigenvalues are then `R(z)` and `R(z̄) = conj R(z)` (every
//! root of a multistep method's characteristic equation, for each), and
//!
//! ```text
//! |R(z)| = ρ(G(Ω = |z|, δ = −2 Re z)).
//! ```
//!
//! A second-order form (Newmark, symplectic Euler, the α family) does not
//! map `q' = Aq` by a function of `A`: it has no scalar `R(z)`, and its
//! (Ω, δ) map is the analogue of a region. [`is_first_order`] tells the two
//! apart by whether `G` commutes with `A`.

use super::linearise::amplification_matrix;
use super::spectrum::spectral_radius_at;
use crate::math;
use crate::method::Integrator;

/// True when the method's step on `q' = Aq` is a function of `A`: `G`
/// commutes with `I ⊗ A` (one copy of `A` per `(x, v)` pair of its state)
/// at three points of the plane, to round-off. Runge–Kutta methods, the
/// implicit rules and BDF2 are; splittings, Newmark with β ≠ γ/2 and the
/// methods that carry an acceleration are not.
///
/// ```text
/// use steplab::analysis::is_first_order;
/// use steplab::method::Method;
///
/// let rk4: Method = "rk4".parse().unwrap();
/// let se: Method = "symplectic-euler".parse().unwrap();
/// assert!(is_first_order(&rk4) && !is_first_order(&se));
/// ```
pub fn is_first_order<M: Integrator + ?Sized>(method: &M) -> bool {
    let m = method.layout().len();
    if !m.is_multiple_of(2) {
        return false;
    }
    [(0.37, 0.21), (1.3, 2.9), (0.8, 0.05)]
        .iter()
        .all(|&(omega, delta)| {
            let Ok(g) = amplification_matrix(method, omega, delta) else {
                return false;
            };
            // Â = I ⊗ A with A = [[0, 1], [−Ω², −δ]].
            let a = |i: usize, j: usize| -> f64 {
                if i / 2 != j / 2 {
                    return 0.0;
                }
                match (i % 2, j % 2) {
                    (0, 1) => 1.0,
                    (1, 0) => -omega * omega,
                    (1, 1) => -delta,
                    _ => 0.0,
                }
            };
            let mut difference: f64 = 0.0;
            for i in 0..m {
                for j in 0..m {
                    let ga: f64 = (0..m).map(|k| g[i][k] * a(k, j)).sum();
                    let ag: f64 = (0..m).map(|k| a(i, k) * g[k][j]).sum();
                    difference = difference.max((ga - ag).abs());
                }
            }
            let scale = 1.0 + g.max_abs() * (1.0 + omega * omega + delta);
            difference <= 1e-12 * scale
        })
}

/// `|R(z)|` at `z = re + i·im`: `ρ(G(|z|, −2 re))` (see the module notes),
/// for a method with [`is_first_order`]; `None` where the step fails.
///
/// ```text
/// use steplab::analysis::stability_modulus;
/// use steplab::method::Method;
///
/// // Forward Euler: R(z) = 1 + z.
/// let fe: Method = "forward-euler".parse().unwrap();
/// let r = stability_modulus(&fe, -0.5, 0.5).unwrap();
/// assert!((r - 0.5f64.hypot(0.5)).abs() < 1e-15);
/// ```
pub fn stability_modulus<M: Integrator + ?Sized>(method: &M, re: f64, im: f64) -> Option<f64> {
    let rho = spectral_radius_at(method, math::hypot(re, im), -2.0 * re);
    rho.is_finite().then_some(rho)
}
