//! Numerov and the explicit Störmer–Cowell method against their closed
//! forms on `x'' = −ω²x`: the characteristic polynomial
//! `P(ζ) = ζᵏ − 2ζᵏ⁻¹ + ζᵏ⁻² + H²·Σ_j β_j ζᵏ⁻ʲ` (with H = Ω), its companion
//! matrix, the root at −1 that ends the interval, and the order on an orbit.

use num_complex::Complex64;
use steplab::analysis::{LimitOptions, amplification_matrix, dispersion, limits};
use steplab::check::nonlinear_order;
use steplab::method::Method;
use steplab::{Integrator, Limit};

fn m(spec: &str) -> Method {
    spec.parse().unwrap()
}

/// The largest root modulus of `Σ c_i ζ^(n−i)` (`c[0]` leading), by
/// Durand–Kerner: independent of the analysis' eigenvalue solvers.
fn largest_root(c: &[f64]) -> f64 {
    let n = c.len() - 1;
    let p = |z: Complex64| {
        c.iter()
            .fold(Complex64::new(0.0, 0.0), |acc, &ci| acc * z + ci)
    };
    let mut roots: Vec<Complex64> = (0..n)
        .map(|k| Complex64::from_polar(0.9, 0.4 + k as f64 * std::f64::consts::TAU / n as f64))
        .collect();
    for _ in 0..500 {
        for i in 0..n {
            let mut denominator = Complex64::new(c[0], 0.0);
            for j in 0..n {
                if i != j {
                    denominator *= roots[i] - roots[j];
                }
            }
            let step = p(roots[i]) / denominator;
            roots[i] -= step;
        }
    }
    roots.iter().map(|r| r.norm()).fold(0.0, f64::max)
}

/// Numerov: (1 + H²/12)ζ² − 2(1 − 5H²/12)ζ + (1 + H²/12).
fn numerov_polynomial(h: f64) -> Vec<f64> {
    let u = h * h / 12.0;
    vec![1.0 + u, -2.0 * (1.0 - 5.0 * u), 1.0 + u]
}

/// Störmer–Cowell 4: ζ⁴ − 2ζ³ + ζ² + H²/12·(14ζ³ − 5ζ² + 4ζ − 1).
fn cowell4_polynomial(h: f64) -> Vec<f64> {
    let u = h * h / 12.0;
    vec![1.0, -2.0 + 14.0 * u, 1.0 - 5.0 * u, 4.0 * u, -u]
}

#[test]
fn g_is_the_companion_matrix_of_the_characteristic_polynomial() {
    for (spec, poly) in [
        ("numerov", numerov_polynomial as fn(f64) -> Vec<f64>),
        ("stormer-cowell4", cowell4_polynomial),
    ] {
        for h in [0.3, 1.0, 1.7] {
            let g = amplification_matrix(&m(spec), h, 0.0).unwrap();
            let c = poly(h);
            let k = c.len() - 1;
            for j in 0..k {
                let expected = -c[j + 1] / c[0];
                assert!(
                    (g[0][j] - expected).abs() < 1e-13,
                    "{spec} at {h}: g[0][{j}] = {} against {expected}",
                    g[0][j]
                );
            }
            for i in 1..k {
                for j in 0..k {
                    assert_eq!(
                        g[i][j],
                        if j + 1 == i { 1.0 } else { 0.0 },
                        "{spec}: the shift row {i}"
                    );
                }
            }
        }
    }
}

#[test]
fn both_are_zero_stable_with_the_double_root_at_one() {
    // At H = 0 both reduce to ζᵏ⁻²(ζ − 1)²: roots 1, 1 and zeros; ρ = 1.
    for spec in ["numerov", "stormer-cowell4"] {
        let s = steplab::spectrum(&m(spec), 0.0, 0.0).unwrap();
        assert!(
            (s.spectral_radius - 1.0).abs() < 1e-12,
            "{spec}: {}",
            s.spectral_radius
        );
        let ones = s
            .eigenvalues
            .iter()
            .filter(|l| (l.re - 1.0).abs() < 1e-6 && l.im.abs() < 1e-6)
            .count();
        assert_eq!(ones, 2, "{spec}: {:?}", s.eigenvalues);
    }
}

#[test]
fn numerov_is_periodic_for_h_squared_below_six_and_unstable_above() {
    // cos θ = (1 − 5H²/12)/(1 + H²/12) reaches −1 at H² = 6 (P(−1) = 4 − 2H²/3).
    let end = 6f64.sqrt();
    let numerov = m("numerov");
    let d = dispersion(&numerov).unwrap();
    let p = d.periodicity_interval.value().unwrap();
    assert!((p - end).abs() < 1e-9 * end, "{p}");
    assert_eq!(d.dissipation_order, None);
    let l = limits(&numerov, &LimitOptions::default()).omega_stable;
    assert!((l.value().unwrap() - end).abs() < 1e-9 * end, "{l:?}");
    for (h, inside) in [(0.999 * end, true), (1.001 * end, false)] {
        let rho = largest_root(&numerov_polynomial(h));
        assert_eq!(rho <= 1.0 + 1e-9, inside, "H = {h}: |ζ| = {rho}");
        let s = steplab::spectrum(&numerov, h, 0.0).unwrap();
        assert!(
            (s.spectral_radius - rho).abs() < 1e-9,
            "H = {h}: {} against {rho}",
            s.spectral_radius
        );
    }
    // On linear problems Numerov is Fox–Goodwin: φ = −H⁵/480.
    assert_eq!(d.dispersion_order, Some(4));
    let c = d.dispersion_constant.unwrap();
    assert!((c + 1.0 / 480.0).abs() < 1e-6 / 480.0, "{c}");
}

#[test]
fn stormer_cowell4_is_stable_to_the_root_at_minus_one() {
    // P(−1) = 4 − 2H²: the interval ends at H = √2, and it dissipates
    // inside (its principal pair is not on the circle).
    let end = 2f64.sqrt();
    let sc = m("stormer-cowell4");
    let l = limits(&sc, &LimitOptions::default()).omega_stable;
    assert!((l.value().unwrap() - end).abs() < 1e-9 * end, "{l:?}");
    for (h, inside) in [(0.999 * end, true), (1.001 * end, false)] {
        let rho = largest_root(&cowell4_polynomial(h));
        assert_eq!(rho <= 1.0 + 1e-12, inside, "H = {h}: |ζ| = {rho}");
    }
    let d = dispersion(&sc).unwrap();
    assert_eq!(
        (d.dispersion_order, d.dissipation_order),
        (Some(4), Some(5)),
        "{d:?}"
    );
    assert_eq!(d.periodicity_interval, Limit::Finite(0.0));
}

#[test]
fn both_show_their_fourth_order_on_the_orbit() {
    for spec in ["numerov", "stormer-cowell4"] {
        let method = m(spec);
        let p = nonlinear_order(&method).unwrap();
        assert!((p - 4.0).abs() < 0.1, "{spec}: {p}");
        assert_eq!(method.info().order, Some(4));
    }
}
