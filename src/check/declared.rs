//! What a method declares of itself, measured on nonlinear problems: its
//! order on an orbit, and whether its step preserves area on a pendulum.
//! A linear test problem cannot tell: the order conditions of a nonlinear
//! force are more than those of `a = −Kx`, and every step is linear there.

use std::f64::consts::TAU;

use crate::method::{Integrator, State};
use crate::model::shared_force;
use crate::scene::{Orbit, PendulumForce, log_slope, run};

/// How far below the declared order the order observed on the orbit may be.
pub const NONLINEAR_ORDER_TOLERANCE: f64 = 0.2;

/// The largest `|det J − 1|` of an area-preserving step, measured by
/// central differences (their error is about 1e-10 at the states used);
/// a method that is not symplectic misses it by 1e-5 or more there.
pub const SYMPLECTIC_DEFECT: f64 = 1e-7;

/// Errors in this band are fitted: below it round-off, above it the
/// method is not yet in its asymptotic range.
const BAND: (f64, f64) = (1e-9, 1e-2);

/// The order of `method` observed on the Kepler orbit of eccentricity 0.3
/// over one period: the least-squares slope of the largest position error
/// against Δt over the three finest of the step sizes 2π/(16·2ᵏ) whose
/// errors lie in `[1e-9, 1e-2]` one after another and still fall (the
/// finest are the most nearly asymptotic; past the smallest error
/// round-off grows); `None` when fewer than three do.
///
/// ```
/// use steplab::check::nonlinear_order;
/// use steplab::method::Method;
///
/// let rk4: Method = "rk4".parse().unwrap();
/// assert!((nonlinear_order(&rk4).unwrap() - 4.0).abs() < 0.2);
/// ```
pub fn nonlinear_order<M: Integrator>(method: &M) -> Option<f64> {
    let orbit = Orbit::new(0.3);
    let mut points: Vec<(f64, f64)> = Vec::new();
    for k in 0..=16 {
        let steps = 16usize << k;
        let dt = TAU / steps as f64;
        let r = run(&orbit, method, dt, steps);
        let error = r
            .max_position_error
            .filter(|e| e.is_finite() && !r.diverged && r.step_error.is_none())
            .unwrap_or(f64::INFINITY);
        points.push((dt, error));
        if error < BAND.0 {
            break;
        }
    }
    // Where the errors stop falling, round-off has taken over (a two-step
    // form like Störmer's gathers it like N²): the fit ends before that.
    let lowest = (0..points.len()).min_by(|&i, &j| points[i].1.total_cmp(&points[j].1))?;
    let points = if lowest + 1 < points.len() {
        &points[..lowest]
    } else {
        &points[..]
    };
    // The last run of step sizes inside the band.
    let inside = |p: &(f64, f64)| (BAND.0..=BAND.1).contains(&p.1);
    let end = points.iter().rposition(inside)? + 1;
    let start = points[..end]
        .iter()
        .rposition(|p| !inside(p))
        .map_or(0, |i| i + 1);
    let run = &points[start..end];
    (run.len() >= 3).then(|| log_slope(&run[run.len() - 3..]))
}

/// `a = −sin x`: the pendulum, nonlinear and velocity-free.
const SINE: PendulumForce = PendulumForce {
    omega0_squared: 1.0,
};

/// The largest `|det J − 1|` of the Jacobian `J` of one step on the
/// method's own two-component state, on the pendulum `x'' = −sin x`, at
/// three states and two steps (Δt = 0.5, 1), by central differences
/// (h = 1e-5). For one degree of freedom a step is symplectic exactly when
/// it preserves area, `det J = 1`. NaN for a state of more than two components.
///
/// ```
/// use steplab::check::{SYMPLECTIC_DEFECT, symplectic_defect};
/// use steplab::method::Method;
///
/// let se: Method = "symplectic-euler".parse().unwrap();
/// let rk4: Method = "rk4".parse().unwrap();
/// assert!(symplectic_defect(&se) < SYMPLECTIC_DEFECT);
/// assert!(symplectic_defect(&rk4) > 100.0 * SYMPLECTIC_DEFECT);
/// ```
pub fn symplectic_defect<M: Integrator + ?Sized>(method: &M) -> f64 {
    let layout = method.layout();
    if layout.len() != 2 {
        return f64::NAN;
    }
    let (a, b) = (layout[0].slot, layout[1].slot);
    let step = |q: [f64; 2], dt: f64| -> Option<[f64; 2]> {
        let mut s = State::new(0.0, 0.0, 0.0);
        *s.slot_mut(a) = q[0];
        *s.slot_mut(b) = q[1];
        method.step(&shared_force(&SINE), &mut s, dt).ok()?;
        Some([*s.slot(a), *s.slot(b)])
    };
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    for q in [[0.3, 0.2], [1.0, -0.5], [2.5, 0.7]] {
        for dt in [0.5, 1.0] {
            let column = |j: usize| -> Option<[f64; 2]> {
                let (mut plus, mut minus) = (q, q);
                plus[j] += h;
                minus[j] -= h;
                let (p, m) = (step(plus, dt)?, step(minus, dt)?);
                Some([(p[0] - m[0]) / (2.0 * h), (p[1] - m[1]) / (2.0 * h)])
            };
            let (Some(c0), Some(c1)) = (column(0), column(1)) else {
                return f64::INFINITY;
            };
            worst = worst.max((c0[0] * c1[1] - c1[0] * c0[1] - 1.0).abs());
        }
    }
    worst
}
