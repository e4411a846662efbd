//! On the critical line δ = 2Ω the exact motion is critically damped: `A` has
//! the double eigenvalue −Ω (Δt = 1). Methods whose G is a rational function
//! of A — Runge–Kutta, backward Euler, the trapezoidal rule — then have the
//! double real eigenvalue R(−Ω); round-off must not turn it into a complex
//! pair (|Im λ| ≈ 1e-9, damping ratios of 1e7). Checked point by point
//! against the stability functions, and `eig` against `sweep` on the line.

use steplab::analysis::internals::classify_point;
use steplab::analysis::{BuiltinSweep, Class, Grid, Interval, spectrum};
use steplab::method::Method;

type Stability = fn(f64) -> f64;

fn methods() -> [(&'static str, Stability); 6] {
    [
        ("forward-euler", |z| 1.0 + z),
        ("backward-euler", |z| 1.0 / (1.0 - z)),
        ("trapezoidal", |z| (1.0 + z / 2.0) / (1.0 - z / 2.0)),
        ("newmark-average-acceleration", |z| {
            (1.0 + z / 2.0) / (1.0 - z / 2.0)
        }),
        ("rk3", |z| 1.0 + z + z * z / 2.0 + z * z * z / 6.0),
        ("rk4", |z| {
            1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0
        }),
    ]
}

fn exact_class(lambda: f64) -> Class {
    if lambda.abs() > 1.0 {
        Class::Unstable
    } else if lambda >= 0.0 {
        Class::StableMonotone
    } else {
        Class::StableOscillating
    }
}

#[test]
fn the_double_root_on_the_critical_line_stays_real() {
    for (name, r) in methods() {
        let m: Method = name.parse().unwrap();
        let mut seen = std::collections::BTreeSet::new();
        for k in 0..400 {
            // Ω in (0, 4), avoiding the points where R(−Ω) is exactly 0, ±1.
            let omega = 0.0007 + 0.00999 * k as f64;
            let delta = 2.0 * omega;
            let lambda = r(-omega);
            if (lambda.abs() - 1.0).abs() < 1e-6 || lambda.abs() < 1e-6 {
                continue;
            }
            let s = spectrum(&m, omega, delta).unwrap();
            assert_eq!(
                s.class,
                exact_class(lambda),
                "{name} at Ω = {omega}: λ = {lambda}, {:?}",
                s.eigenvalues
            );
            assert!(
                s.eigenvalues.iter().all(|l| l.im == 0.0),
                "{name} at Ω = {omega}: {:?}",
                s.eigenvalues
            );
            assert_eq!(
                s.damping_ratio, None,
                "{name} at Ω = {omega}: a real pair has no damping ratio"
            );
            for l in &s.eigenvalues {
                assert!(
                    (l.re - lambda).abs() < 1e-7 * lambda.abs().max(1.0),
                    "{name} at Ω = {omega}: {} vs {lambda}",
                    l.re
                );
            }
            seen.insert(s.class);
        }
        // Backward Euler is monotone all along the line (λ = 1/(1 + Ω)); the others cross classes.
        assert!(
            seen.len() >= 2 || name == "backward-euler",
            "{name}: {seen:?}"
        );
    }
}

#[test]
fn eig_and_sweep_agree_on_the_critical_line() {
    let n = 301;
    let grid = Grid {
        omega: Interval { lo: 0.0, hi: 2.0 },
        delta: Interval { lo: 0.0, hi: 4.0 },
        resolution: n,
    };
    for spec in [
        "trapezoidal",
        "rk4",
        "symplectic-euler",
        "fox-goodwin",
        "bathe",
    ] {
        let m: Method = spec.parse().unwrap();
        let points = BuiltinSweep {
            grid: &grid,
            tol: 1e-12,
            row_done: &|| {},
        }
        .points(&m);
        for i in 1..n {
            let p = points[i * n + i]; // row δ_i, column Ω_i: δ = 2Ω exactly
            assert_eq!(p.delta, 2.0 * p.omega);
            let s = spectrum(&m, p.omega, p.delta).unwrap();
            assert_eq!(p.class, Ok(s.class), "{spec} at Ω = {}", p.omega);
            assert_eq!(p.class, classify_point(&m, p.omega, p.delta, 1e-12).class);
        }
    }
}

/// Every point of a grid through both kernels of `sweep` (counts only, and
/// points) against `eig`'s class, for one method of each kind of state and
/// solve; the resolution is a multiple of no lane count, and the diagonal
/// `(Ω_i, δ_i)` is the critical line δ = 2Ω.
#[test]
fn both_sweep_kernels_give_eig_s_class_at_every_point() {
    let grid = Grid {
        omega: Interval { lo: 0.0, hi: 4.0 },
        delta: Interval { lo: 0.0, hi: 8.0 },
        resolution: 203,
    };
    // Rows walked two chunks at a time: also rows with no Ω = 0 and an odd
    // or even number of chunks of 8 lanes (37: 5, 41: 6), each with a remainder.
    kernels_agree_with_eig(&grid, true);
    for n in [37, 41] {
        let grid = Grid {
            omega: Interval { lo: 0.5, hi: 3.5 },
            delta: Interval { lo: 0.0, hi: 8.0 },
            resolution: n,
        };
        kernels_agree_with_eig(&grid, false);
    }
}

/// Both kernels give `eig`'s class at every point of `grid`; with `every_class`,
/// each method meets as many classes as the theory puts on the plane.
fn kernels_agree_with_eig(grid: &Grid, every_class: bool) {
    let n = grid.resolution;
    // With how many classes each method meets on the grid: the decision is
    // tested across a boundary wherever the theory puts one there (the
    // α family's spurious root is negative: oscillating everywhere it is stable).
    for (spec, classes) in [
        ("symplectic-euler", 3),
        ("forward-euler", 3),
        ("rk4", 3),
        ("backward-euler", 2),
        ("trapezoidal", 2),
        ("central-difference", 3),
        ("generalized-alpha:rho=0.8", 1),
        ("wilson-theta:theta=1.4", 2),
        // θ = 1 is linear acceleration on (x, v, a): unstable past Ω = 2√3.
        ("wilson-theta:theta=1", 3),
        ("bdf2", 2),
        ("stormer-verlet", 3),
    ] {
        let m: Method = spec.parse().unwrap();
        let sweep = BuiltinSweep {
            grid,
            tol: 1e-12,
            row_done: &|| {},
        };
        let points = sweep.points(&m);
        let mut counts = [0u64; 3];
        for (k, p) in points.iter().enumerate() {
            let (i, j) = (k % n, k / n);
            assert_eq!(
                (p.omega, p.delta),
                (grid.omega.point(i, n), grid.delta.point(j, n))
            );
            let class = spectrum(&m, p.omega, p.delta).unwrap().class;
            assert_eq!(
                p.class,
                Ok(class),
                "{spec} at Ω = {}, δ = {}",
                p.omega,
                p.delta
            );
            counts[class as usize] += 1;
        }
        let c = sweep.counts(&m);
        assert_eq!(
            [c.unstable, c.stable_oscillating, c.stable_monotone],
            counts,
            "{spec}: the counting kernel disagrees with eig"
        );
        if every_class {
            assert_eq!(
                counts.iter().filter(|c| **c > 0).count(),
                classes,
                "{spec}: {counts:?}"
            );
        }
    }
}

/// The 3×3 class from the characteristic polynomial (Jury's conditions,
/// the discriminant, Descartes' rule) against the class from the QR iteration's
/// eigenvalues — two independent algorithms — wherever the polynomial
/// claims to decide, for the 3×3 families over the plane from Ω = 1e-6 to
/// 1e8; and it must decide almost everywhere, or the sweep would not be fast.
#[test]
fn the_cubic_decision_agrees_with_the_eigenvalues() {
    use crate::common::{class_by_eigenvalues, class_of_decision};
    use steplab::analysis::amplification_matrix;
    use steplab::analysis::internals::Decision3;
    // Logarithmic in Ω (the extremes, where roots cluster), then the
    // default sweep's plane (0, 4]², where it must decide.
    let log: Vec<f64> = (0..=56)
        .map(|k| 10f64.powf(-6.0 + k as f64 / 4.0))
        .collect();
    let linear: Vec<f64> = (1..=40).map(|k| k as f64 * 0.1).collect();
    let deltas: Vec<f64> = (0..=40).map(|k| k as f64 * 0.1).collect();
    for spec in [
        "generalized-alpha:rho=0.8",
        "generalized-alpha:rho=0",
        "hht-alpha:alpha=-0.3",
        "wbz-alpha:alpha=-0.1",
        "wilson-theta:theta=1.4",
        "wilson-theta:theta=1.2",
    ] {
        let m: Method = spec.parse().unwrap();
        let (mut decided, mut total) = (0, 0);
        for (omega, linear_part) in log
            .iter()
            .map(|w| (w, false))
            .chain(linear.iter().map(|w| (w, true)))
        {
            let omega = *omega;
            for &delta in &deltas {
                let g = amplification_matrix(&m, omega, delta).unwrap();
                let rows: [[f64; 3]; 3] = std::array::from_fn(|i| [g[i][0], g[i][1], g[i][2]]);
                let d = Decision3::new(&rows, 1e-12);
                total += usize::from(linear_part);
                if !d.decided {
                    continue;
                }
                decided += usize::from(linear_part);
                let expected = class_by_eigenvalues(&g, 1e-12);
                let class = class_of_decision(d.stable, d.real_non_negative);
                assert_eq!(class, expected, "{spec} at Ω = {omega}, δ = {delta}");
            }
        }
        assert!(
            decided * 10 > total * 9,
            "{spec}: decided {decided} of {total} on (0, 4]²"
        );
    }
}

#[test]
fn the_deflated_quadratics_round_off_bounds_are_positive_and_small() {
    // At K = 0 a carried acceleration's G has the root 1; the deflated
    // quadratic λ² + q₁λ + q₀ carries bounds on the round-off of q₀ and q₁.
    // A bound on an error is never negative (a negative one would trust a
    // coefficient closer to a boundary than its round-off allows), and for
    // entries of order one it is a few ε.
    use steplab::analysis::amplification_matrix;
    use steplab::analysis::internals::deflated_quadratic;
    for spec in [
        "generalized-alpha:rho=0.8",
        "hht-alpha:alpha=-0.1",
        "wbz-alpha:alpha=-0.1",
        "wilson-theta:theta=1.4",
    ] {
        let m: Method = spec.parse().unwrap();
        for delta in [0.5, 2.0, 30.0] {
            let g = amplification_matrix(&m, 0.0, delta).unwrap();
            let (q, e) = deflated_quadratic(&g).unwrap();
            let scale = g.max_abs().max(1.0);
            for i in 0..2 {
                assert!(
                    e[i] > 0.0 && e[i] < 1e3 * f64::EPSILON * scale * scale * scale,
                    "{spec} at δ = {delta}: q = {q:?}, bound {:?}",
                    e
                );
            }
        }
    }
}

/// BDF2 about the critical line δ = 2Ω. The oscillator's eigenvalues in
/// units of Δt are μ = (−δ ± √(δ² − 4Ω²))/2, and BDF2 maps each to the roots
/// of (3/2 − μ)ζ² − 2ζ + 1/2 = 0, ζ = (2 ± √(1 + 2μ))/(3 − 2μ). On the line
/// μ = −Ω is double, a complex pair with |ζ|² = 1/(3 + 2Ω) for Ω > 1/2
/// taken twice: `G` is defective, a case the QR iteration must converge on.
/// On both sides, δ = 2Ω(1 ± 1/100), the four roots are simple. G's entries
/// grow like Ω, and so does the relative round-off of ρ.
#[test]
fn bdf2_about_the_critical_line_has_the_closed_form_spectral_radius() {
    use num_complex::Complex64;
    use steplab::analysis::amplification_matrix;
    let bdf2: steplab::method::Method = "bdf2".parse().unwrap();
    let closed_form = |omega: f64, delta: f64| {
        let root = Complex64::new(delta * delta - 4.0 * omega * omega, 0.0).sqrt();
        [-1.0, 1.0]
            .iter()
            .flat_map(|&a| {
                let mu = (-delta + a * root) / 2.0;
                let w = (1.0 + 2.0 * mu).sqrt();
                [(2.0 + w) / (3.0 - 2.0 * mu), (2.0 - w) / (3.0 - 2.0 * mu)]
            })
            .fold(0.0_f64, |r, z| r.max(z.norm()))
    };
    for k in 0..=100 {
        let omega = 10f64.powf(k as f64 / 20.0);
        let on_line = 1.0 / (3.0 + 2.0 * omega).sqrt();
        assert!((closed_form(omega, 2.0 * omega) / on_line - 1.0).abs() < 1e-12);
        for side in [0.99, 1.0, 1.01] {
            let delta = 2.0 * omega * side;
            let rho = amplification_matrix(&bdf2, omega, delta)
                .unwrap()
                .spectral_radius();
            let expected = closed_form(omega, delta);
            let tol = 64.0 * f64::EPSILON * (1.0 + omega);
            assert!(
                (rho / expected - 1.0).abs() <= tol,
                "Ω = {omega}, δ = {delta}: ρ = {rho}, closed form {expected}"
            );
        }
    }
}
