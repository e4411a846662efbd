//! On the critical line δ = 2Ω the exact motion is critically damped: `A` has
//! the double eigenvalue −Ω (Δt = 1). Methods whose G is a rational function
//! of A — Runge–Kutta, backward Euler, the trapezoidal rule — then have the
//! double real eigenvalue R(−Ω); round-off must not turn it into a complex
//! pair (|Im λ| ≈ 1e-9, damping ratios of 1e7). Checked point by point
//! against the stability functions, and `eig` against `sweep` on the line.

use steplab::analysis::{BuiltinSweep, Class, Grid, Interval, classify_point, spectrum};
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
            assert_eq!(p.class, s.class, "{spec} at Ω = {}", p.omega);
            assert_eq!(p.class, classify_point(&m, p.omega, p.delta, 1e-12).class);
        }
    }
}
