//! Dispersion and dissipation on `x'' = −ω²x`, the quantities every paper on
//! oscillatory integrators reports (van der Houwen and Sommeijer 1987).
//!
//! With `H = Ω = Δt·ω` and the principal pair `ρe^{±iθ}` of `G(H, 0)`, the
//! **phase lag** is `φ(H) = H − θ(H)` and the **dissipation** `1 − ρ(H)`. A
//! method has dispersion order `q` when `φ = c_φ·H^{q+1} + O(H^{q+2})` and
//! dissipation order `r` when `1 − ρ = c_ρ·H^{r+1} + O(H^{r+2})`; `c_φ` and
//! `c_ρ` are the leading constants. RK4: `φ = H⁵/120`, `1 − ρ = H⁶/144`, so
//! orders 4 and 5. A method whose principal pair stays on the unit circle
//! (every symplectic method below its limit) has no dissipation order.
//!
//! The **periodicity interval** `(0, H_p)` is where the principal pair is a
//! complex pair on the unit circle and no root is outside it, to the
//! tolerance: `H_p` is a [`Limit`] searched like the stability limits, so a
//! dissipative method's apparent interval below `H ≈ (tol/c_ρ)^{1/(r+1)}`
//! is recognised as an artefact of the tolerance and reported as 0.
//!
//! **How the orders are read.** φ and 1 − ρ are sampled on a geometric
//! ladder `H_k = H_TOP·2^{−k/4}` down to where their round-off (a few ε,
//! see [`ROUND_OFF_FLOOR`]) reaches [`SIGNAL_TO_ROUND_OFF`]⁻¹ of the value. The
//! order is the integer that the local slopes `d ln φ / d ln H` settle on
//! at the smallest usable `H` (within [`SLOPE_AGREEMENT`] over the last
//! [`AGREEING_SLOPES`] pairs, one sign throughout); the constant is
//! `φ/H^{q+1}`, a series in `H²` (`G` depends on `K = H²` only), extrapolated
//! to `H = 0` by a polynomial in `H²` through usable samples a factor 2
//! apart (Neville), on the nodes where the extrapolation is steadiest. A quantity that never rises above its
//! round-off floor, or whose slopes do not settle on an integer, has no order
//! (`None`); the tests compare both with the closed forms of forward Euler,
//! the leapfrog, the trapezoidal rule, RK4 and Nyström's fourth-order method.
//!
//! **Where the constants stop being exact.** Up to order 6 the constants
//! agree with the closed forms to 1e-6 (most to 1e-7). An eighth-order method's
//! lag rises above the round-off floor only from H ≈ 0.5 (dop853's
//! `6.4e-8·H⁹` from 0.44, its dissipation `2.3e-8·H¹⁰` from 0.53), so its
//! constants are extrapolated from a few samples in `[0.44, 0.9]`: dop853's
//! phase constant is read to 1e-4 and its dissipation constant to 3e-2; the
//! orders are still exact.

use serde::Serialize;

use super::eigen::eigenvalues_of;
use super::limits::{Limit, LimitOptions, limit_of};
use super::linearise::amplification_matrix;
use super::spectrum::{complex_pair, principal_pair};
use crate::math;
use crate::method::Integrator;
use crate::model::StepError;

/// Largest `H` sampled: large enough that a seventh-power phase lag stands
/// well above round-off; the constant's extrapolation decides which samples
/// are close enough to `H = 0` to use.
const H_TOP: f64 = 0.9;
/// Ratio between successive samples.
const LADDER_RATIO: f64 = 0.840_896_415_253_714_5; // 2^{−1/4}
/// Smallest `H` sampled.
const H_BOTTOM: f64 = 1e-3;
/// Round-off in `θ` and `ρ` is taken as `ROUND_OFF_FLOOR·ε`: ρ near 1 is
/// known to its spacing ε at best, and an eigenvalue of `G` (entries of
/// order 1) carries an absolute error of a few ε, with room here for the
/// round-off of a many-stage step.
const ROUND_OFF_FLOOR: f64 = 16.0;
/// A sample is used when it is at least this many times its round-off.
const SIGNAL_TO_ROUND_OFF: f64 = 1e4;
/// Local slopes agree with an integer order to this.
const SLOPE_AGREEMENT: f64 = 0.1;
/// Consecutive local slopes that must agree.
const AGREEING_SLOPES: usize = 3;
/// Most nodes the constant is extrapolated from; nodes a factor 2 apart in
/// `H²` keep the extrapolation to 0 from amplifying their round-off much.
const EXTRAPOLATION_POINTS: usize = 7;
/// Stride between the extrapolation's samples on the ladder.
const EXTRAPOLATION_STRIDE: usize = 2;

/// Dispersion and dissipation of one method (module docs for the definitions).
///
/// Classical RK4 lags by `H⁵/120` and damps by `H⁶/144`:
///
/// ```
/// use steplab::analysis::dispersion;
/// use steplab::method::Method;
///
/// let rk4: Method = "rk4".parse().unwrap();
/// let d = dispersion(&rk4).unwrap();
/// assert_eq!((d.dispersion_order, d.dissipation_order), (Some(4), Some(5)));
/// assert!((d.dispersion_constant.unwrap() - 1.0 / 120.0).abs() < 1e-7);
/// assert!((d.dissipation_constant.unwrap() - 1.0 / 144.0).abs() < 1e-7);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Dispersion {
    /// `q` in `φ(H) = H − θ(H) = c·H^{q+1} + …`.
    pub dispersion_order: Option<u32>,
    /// `c` in the same (positive: the numerical oscillation lags).
    pub dispersion_constant: Option<f64>,
    /// `r` in `1 − ρ(H) = c·H^{r+1} + …`; `None` where `ρ = 1` at every
    /// stable `H` (a positive periodicity interval) or where no order can
    /// be read above round-off (a periodicity interval of 0):
    /// [`Dispersion::dissipates_unknown`] tells the two apart.
    pub dissipation_order: Option<u32>,
    /// `c` in the same (positive: the method damps).
    pub dissipation_constant: Option<f64>,
    /// `H_p`: the principal pair is a complex pair on the unit circle and no
    /// root is outside it for every `0 < H < H_p` (0: none).
    pub periodicity_interval: Limit,
}

impl Dispersion {
    /// The method damps (no periodicity interval) but its dissipation order
    /// cannot be read: `1 − ρ` stays below round-off where its slope settles.
    pub fn dissipates_unknown(&self) -> bool {
        self.dissipation_order.is_none() && self.periodicity_interval == Limit::Finite(0.0)
    }
}

/// The principal pair's `(ρ, θ)` at `H` on `a = −ω²x`, `None` where it is real.
fn principal_polar<M: Integrator + ?Sized>(
    method: &M,
    h: f64,
) -> Result<Option<(f64, f64)>, StepError> {
    let g = amplification_matrix(method, h, 0.0)?;
    let (principal, _) = principal_pair(&eigenvalues_of(&g), h, 0.0);
    Ok(complex_pair(&principal))
}

/// Whether `H` is inside the periodicity interval at tolerance `tol`.
fn periodic<M: Integrator + ?Sized>(method: &M, h: f64, tol: f64) -> bool {
    let Ok(g) = amplification_matrix(method, h, 0.0) else {
        return false;
    };
    let all = eigenvalues_of(&g);
    let (principal, spurious) = principal_pair(&all, h, 0.0);
    principal.iter().all(|l| (math::norm(l) - 1.0).abs() <= tol)
        && spurious.iter().all(|l| math::norm(l) <= 1.0 + tol)
}

/// The order `p` and constant `c` of `e(H) = c·H^p + …` from samples
/// `(H, e(H))`, largest `H` first (module docs).
fn leading_term(samples: &[(f64, f64)]) -> Option<(u32, f64)> {
    let floor = SIGNAL_TO_ROUND_OFF * ROUND_OFF_FLOOR * f64::EPSILON;
    let usable: Vec<(f64, f64)> = samples
        .iter()
        .copied()
        .take_while(|&(_, e)| e.abs() >= floor)
        .collect();
    let window = usable.get(usable.len().checked_sub(AGREEING_SLOPES + 1)?..)?;
    if window.iter().any(|s| s.1.signum() != window[0].1.signum()) {
        return None;
    }
    let slopes: Vec<f64> = window
        .windows(2)
        .map(|w| math::ln(w[0].1 / w[1].1) / math::ln(w[0].0 / w[1].0))
        .collect();
    let power = slopes[slopes.len() - 1].round();
    if power < 1.0 || slopes.iter().any(|s| (s - power).abs() > SLOPE_AGREEMENT) {
        return None;
    }
    let reduced: Vec<(f64, f64)> = usable
        .iter()
        .map(|&(h, e)| (h * h, e / math::powf(h, power)))
        .collect();
    Some((power as u32, extrapolated_constant(&reduced)))
}

/// `c(0)` from samples `(u = H², c(u))`, largest `u` first, where `c` is
/// a series in `u`: Neville's extrapolation through nodes a factor 2 apart
/// in `u` ([`EXTRAPOLATION_STRIDE`]), on the set of nodes whose
/// extrapolation changes least when its largest node is dropped. Large nodes
/// carry truncation (the series' radius can be near `u = 1`), small ones
/// round-off; that change estimates both.
fn extrapolated_constant(reduced: &[(f64, f64)]) -> f64 {
    let mut best = (f64::INFINITY, reduced[reduced.len() - 1].1);
    for start in 0..reduced.len() {
        let picked: Vec<(f64, f64)> = reduced[start..]
            .iter()
            .copied()
            .step_by(EXTRAPOLATION_STRIDE)
            .collect();
        for count in 3..=picked.len().min(EXTRAPOLATION_POINTS) {
            let (u, c): (Vec<f64>, Vec<f64>) = picked[..count].iter().copied().unzip();
            let full = extrapolate_to_zero(&u, &c);
            let change = (full - extrapolate_to_zero(&u[1..], &c[1..])).abs();
            if change < best.0 {
                best = (change, full);
            }
        }
    }
    best.1
}

/// The value at 0 of the polynomial through `(nodes[i], values[i])` (Neville).
fn extrapolate_to_zero(nodes: &[f64], values: &[f64]) -> f64 {
    let mut p = values.to_vec();
    for level in 1..nodes.len() {
        for i in 0..nodes.len() - level {
            let (hi, hj) = (nodes[i], nodes[i + level]);
            p[i] = (hj * p[i] - hi * p[i + 1]) / (hj - hi);
        }
    }
    p[0]
}

/// Dispersion and dissipation orders and constants, and the periodicity
/// interval, of `method` at the default tolerance ([`Dispersion`]).
///
/// An error where the step fails at a sampled `H`.
pub fn dispersion<M: Integrator + ?Sized>(method: &M) -> Result<Dispersion, StepError> {
    let mut lag = Vec::new();
    let mut damping = Vec::new();
    let mut h = H_TOP;
    while h >= H_BOTTOM {
        if let Some((rho, theta)) = principal_polar(method, h)? {
            lag.push((h, h - theta));
            damping.push((h, 1.0 - rho));
        }
        h *= LADDER_RATIO;
    }
    let periodicity_interval =
        limit_of(|h, tol| periodic(method, h, tol), &LimitOptions::default());
    let (dispersion_order, dispersion_constant) = split(leading_term(&lag));
    let (dissipation_order, dissipation_constant) = if periodicity_interval == Limit::Finite(0.0) {
        split(leading_term(&damping))
    } else {
        (None, None)
    };
    Ok(Dispersion {
        dispersion_order,
        dispersion_constant,
        dissipation_order,
        dissipation_constant,
        periodicity_interval,
    })
}

/// `H^p` has order `p − 1`.
fn split(term: Option<(u32, f64)>) -> (Option<u32>, Option<f64>) {
    match term {
        Some((power, c)) => (Some(power - 1), Some(c)),
        None => (None, None),
    }
}
