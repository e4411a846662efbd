//! Stability and monotone limits against closed forms (seed notes and the
//! stability polynomials), and both sides of every boundary.

use crate::common;

use approx::relative_eq;

use crate::common::{root, taylor};
use num_complex::Complex64;
use steplab::analysis::internals::limit_of;
use steplab::analysis::{Class, Limit, LimitOptions, amplification_matrix, classify, limits};
use steplab::method::{Method, Newmark};

/// Stable at `(Ω, δ)` as the limit search decides it ([`classify`]); a
/// failed step is unstable.
fn is_stable(method: &Method, omega: f64, delta: f64, tol: f64) -> bool {
    amplification_matrix(method, omega, delta)
        .is_ok_and(|g| classify(&g, omega, tol) != Class::Unstable)
}

/// Stable and monotone at `(Ω, δ)`, as the limit search decides it.
fn is_monotone(method: &Method, omega: f64, delta: f64, tol: f64) -> bool {
    amplification_matrix(method, omega, delta)
        .is_ok_and(|g| classify(&g, omega, tol) == Class::StableMonotone)
}

fn m(spec: &str) -> Method {
    spec.parse().unwrap()
}

fn value(l: Limit) -> f64 {
    l.value().expect("finite limit")
}

/// Bisection to 1e-12 relative plus the shift by the round-off tolerance,
/// tol/|slope| of the crossing root; the slowest crossing here is Newmark
/// γ = 1/2's (1 − δ/2)/(1 + δ/2) through 0 at δ = 2, slope −1/4.
fn assert_limit(l: Limit, expected: f64, what: &str) {
    let v = value(l);
    let shift = 4.0 * steplab::analysis::DEFAULT_TOLERANCE;
    assert!(
        (v - expected).abs() <= 1e-12 * expected.max(1.0) + shift,
        "{what}: measured {v}, theory {expected}"
    );
}

fn rho(method: &Method, omega: f64, delta: f64) -> f64 {
    amplification_matrix(method, omega, delta)
        .unwrap()
        .spectral_radius()
}

/// RK3's stability polynomial on the real axis: 1 + z + z²/2 + z³/6.
fn r3(z: f64) -> f64 {
    taylor(Complex64::new(z, 0.0), 3).re
}

fn r4(z: f64) -> f64 {
    taylor(Complex64::new(z, 0.0), 4).re
}

#[test]
fn forward_euler_is_unconditionally_unstable_on_oscillation() {
    let l = limits(&m("forward-euler"), &LimitOptions::default());
    assert_eq!(
        l.omega_stable,
        Limit::Finite(0.0),
        "must be exactly 0, not a round-off artefact"
    );
    // ρ = |1 + iΩ| = √(1 + Ω²) > 1 for every Ω > 0.
    for omega in [1e-4, 0.1, 1.0, 10.0, 1e8] {
        let r = rho(&m("forward-euler"), omega, 0.0);
        assert!(
            relative_eq!(r, (1.0 + omega * omega).sqrt(), max_relative = 1e-12),
            "Ω={omega}: ρ={r}"
        );
        assert!(r > 1.0);
    }
}

/// Heun (explicit trapezoidal): R(z) = 1 + z + z²/2. On oscillation
/// ρ = |R(iΩ)| = √(1 + Ω⁴/4) > 1; on the damper R(−δ) = 1 − δ + δ²/2 is
/// positive for every δ and at most 1 exactly for δ ≤ 2.
#[test]
fn heun_is_unstable_on_oscillation_and_monotone_to_delta_two() {
    let heun = m("heun");
    let l = limits(&heun, &LimitOptions::default());
    assert_eq!(l.omega_stable, Limit::Finite(0.0));
    assert_limit(l.delta_stable, 2.0, "heun δ stable");
    assert_limit(l.delta_monotone, 2.0, "heun δ monotone");
    for omega in [1e-3, 0.5, 2.0, 100.0, 1e6] {
        let r = rho(&heun, omega, 0.0);
        let theory = (1.0 + omega.powi(4) / 4.0).sqrt();
        assert!(
            relative_eq!(r, theory, max_relative = 1e-12),
            "Ω={omega}: ρ={r}"
        );
    }
    let tol = steplab::analysis::DEFAULT_TOLERANCE;
    for (delta, monotone) in [(2.0 * (1.0 - 1e-6), true), (2.0 * (1.0 + 1e-6), false)] {
        assert_eq!(is_monotone(&heun, 0.0, delta, tol), monotone, "δ={delta}");
        assert_eq!(is_stable(&heun, 0.0, delta, tol), monotone, "δ={delta}");
    }
}

#[test]
fn backward_euler_is_stable_and_damps() {
    let be = m("backward-euler");
    let l = limits(&be, &LimitOptions::default());
    assert_eq!(l.omega_stable, Limit::Unbounded);
    assert_eq!(l.delta_stable, Limit::Unbounded);
    assert_eq!(l.delta_monotone, Limit::Unbounded, "BE is always monotone");
    // ρ = 1/|1 − iΩ| = 1/√(1 + Ω²) < 1.
    for omega in [1e-3, 0.5, 2.0, 100.0, 1e8] {
        let r = rho(&be, omega, 0.0);
        assert!(
            relative_eq!(r, 1.0 / (1.0 + omega * omega).sqrt(), max_relative = 1e-10),
            "Ω={omega}: ρ={r}"
        );
        assert!(r < 1.0);
    }
}

#[test]
fn trapezoidal_is_stable_without_damping() {
    let tr = m("trapezoidal");
    let l = limits(&tr, &LimitOptions::default());
    assert_eq!(l.omega_stable, Limit::Unbounded);
    assert_eq!(l.delta_stable, Limit::Unbounded);
    // r(δ) = (1 − δ/2)/(1 + δ/2) ≥ 0 ⟺ δ ≤ 2.
    assert_limit(l.delta_monotone, 2.0, "trapezoidal delta_monotone");
    for omega in [1e-8, 0.3, 1.0, 7.0, 1e3, 1e8] {
        let r = rho(&tr, omega, 0.0);
        assert!(
            (r - 1.0).abs() <= 4.0 * f64::EPSILON,
            "Ω={omega}: ρ={r} must be 1"
        );
    }
}

#[test]
fn oscillation_limits_match_closed_forms() {
    let cases = [
        ("rk3", 3f64.sqrt()),
        ("rk4", 2.0 * 2f64.sqrt()),
        ("symplectic-euler", 2.0),
        ("leapfrog", 2.0),
        ("central-difference", 2.0),
        ("fox-goodwin", 6f64.sqrt()),
        ("linear-acceleration", 2.0 * 3f64.sqrt()),
    ];
    for (spec, theory) in cases {
        let l = limits(&m(spec), &LimitOptions::default());
        assert_limit(l.omega_stable, theory, spec);
    }
}

#[test]
fn newmark_unconditionally_stable_in_the_wedge() {
    // 2β ≥ γ ≥ 1/2.
    for (beta, gamma) in [
        (0.25, 0.5),
        (0.3, 0.6),
        (0.5, 0.5),
        (0.5, 0.8),
        (0.36, 0.7),
        (0.3025, 0.6),
    ] {
        let n = Method::Newmark(Newmark { beta, gamma });
        assert_eq!(
            limits(&n, &LimitOptions::default()).omega_stable,
            Limit::Unbounded,
            "β={beta}, γ={gamma}"
        );
        for omega in [0.5, 5.0, 1e3, 1e8] {
            assert!(
                is_stable(&n, omega, 0.0, 1e-12),
                "β={beta}, γ={gamma}, Ω={omega}"
            );
        }
    }
}

#[test]
fn newmark_critical_omega_is_one_over_sqrt_gamma_half_minus_beta() {
    // γ = 1/2 (and γ > 1/2 undamped, the same closed form), 2β < γ.
    for (beta, gamma) in [
        (0.0, 0.5),
        (0.05, 0.5),
        (1.0 / 12.0, 0.5),
        (0.1, 0.5),
        (1.0 / 6.0, 0.5),
        (0.2, 0.5),
        (0.24, 0.5),
        (0.1, 0.6),
        (0.2, 0.7),
    ] {
        let n = Method::Newmark(Newmark { beta, gamma });
        let theory = 1.0 / (gamma / 2.0 - beta).sqrt();
        assert_limit(
            limits(&n, &LimitOptions::default()).omega_stable,
            theory,
            &format!("β={beta}, γ={gamma}"),
        );
        assert_eq!(
            Newmark { beta, gamma }.omega_crit_closed_form(),
            Some(theory)
        );
    }
}

#[test]
fn newmark_with_gamma_below_half_is_unstable_for_every_step() {
    // A₂ = det G = 1 + (1/2 − γ)Ω²/(1 + βΩ²) > 1: negative algorithmic damping.
    for (beta, gamma) in [(0.25, 0.4), (0.0, 0.3), (0.5, 0.45)] {
        let n = Method::Newmark(Newmark { beta, gamma });
        assert_eq!(
            limits(&n, &LimitOptions::default()).omega_stable,
            Limit::Finite(0.0),
            "β={beta}, γ={gamma}"
        );
    }
}

#[test]
fn damping_limits_match_closed_forms() {
    // Forward and symplectic Euler (and leapfrog): r = 1 − δ.
    for spec in ["forward-euler", "symplectic-euler", "leapfrog"] {
        let l = limits(&m(spec), &LimitOptions::default());
        assert_limit(l.delta_monotone, 1.0, spec);
        assert_limit(l.delta_stable, 2.0, spec);
    }
    // RK3: R(−δ) = −1 for stability, R(−δ) = 0 for monotone decay.
    let rk3 = limits(&m("rk3"), &LimitOptions::default());
    let rk3_stable = -root(|z| r3(z) + 1.0, -3.0, -2.0);
    let rk3_monotone = -root(r3, -2.0, -1.0);
    assert!((rk3_stable - 2.512745326618).abs() < 1e-11);
    assert_limit(rk3.delta_stable, rk3_stable, "rk3 delta_stable");
    assert_limit(
        rk3.delta_monotone,
        rk3_monotone,
        "rk3 delta_monotone (real root of 1 + z + z²/2 + z³/6)",
    );
    // RK4: R(−δ) = 1 bounds the real interval; R > 0 on the whole real axis,
    // so monotone decay lasts exactly as long as stability.
    let rk4 = limits(&m("rk4"), &LimitOptions::default());
    let rk4_stable = -root(|z| r4(z) - 1.0, -3.0, -2.0);
    assert!((rk4_stable - 2.785293563405).abs() < 1e-11);
    assert!((-40..=0).all(|i| r4(i as f64 / 10.0) > 0.0));
    assert_limit(rk4.delta_stable, rk4_stable, "rk4 delta_stable");
    assert_limit(rk4.delta_monotone, rk4_stable, "rk4 delta_monotone");
    // Newmark γ = 1/2 on a = −Dv: r = (1 − δ/2)/(1 + δ/2).
    for spec in [
        "newmark-average-acceleration",
        "central-difference",
        "fox-goodwin",
        "linear-acceleration",
    ] {
        let l = limits(&m(spec), &LimitOptions::default());
        assert_eq!(l.delta_stable, Limit::Unbounded, "{spec}");
        assert_limit(l.delta_monotone, 2.0, spec);
    }
}

#[test]
fn both_sides_of_every_finite_limit() {
    let tol = 1e-12;
    for method in Method::builtin() {
        let l = limits(&method, &LimitOptions::default());
        let name = method.name();
        if let Limit::Finite(w) = l.omega_stable
            && w > 0.0
        {
            assert!(
                is_stable(&method, w * (1.0 - 1e-6), 0.0, tol),
                "{name}: stable just inside Ω={w}"
            );
            assert!(
                !is_stable(&method, w * (1.0 + 1e-6), 0.0, tol),
                "{name}: unstable just outside Ω={w}"
            );
            assert!(
                is_stable(&method, 1e-8, 0.0, tol),
                "{name}: stable at Ω = 1e-8"
            );
            assert!(
                !is_stable(&method, 1e8, 0.0, tol),
                "{name}: unstable at Ω = 1e8"
            );
        }
        if let Limit::Finite(d) = l.delta_stable {
            assert!(
                is_stable(&method, 0.0, d * (1.0 - 1e-6), tol),
                "{name}: stable inside δ={d}"
            );
            assert!(
                !is_stable(&method, 0.0, d * (1.0 + 1e-6), tol),
                "{name}: unstable outside δ={d}"
            );
        }
        if let Limit::Finite(0.0) = l.delta_monotone {
            // A spurious root that starts negative: no monotone δ at all.
            assert!(
                !is_monotone(&method, 0.0, 1e-6, tol),
                "{name}: δ_monotone = 0"
            );
        } else if let Limit::Finite(d) = l.delta_monotone {
            assert!(
                is_monotone(&method, 0.0, d * (1.0 - 1e-6), tol),
                "{name}: monotone inside δ={d}"
            );
            assert!(
                !is_monotone(&method, 0.0, d * (1.0 + 1e-6), tol),
                "{name}: not monotone outside δ={d}"
            );
        }
    }
}

#[test]
fn at_the_limit_rho_is_one() {
    // On the boundary itself |λ| = 1; for the defective double root −1 of
    // symplectic Euler at Ω = 2 the computed root is off by O(√ε).
    for (spec, omega, slack) in [
        ("rk3", 3f64.sqrt(), 1e-12),
        ("rk4", 2.0 * 2f64.sqrt(), 1e-12),
        ("symplectic-euler", 2.0, 1e-7),
        ("fox-goodwin", 6f64.sqrt(), 1e-7),
    ] {
        let r = rho(&m(spec), omega, 0.0);
        assert!((r - 1.0).abs() <= slack, "{spec} at its limit: ρ = {r}");
    }
}

#[test]
fn rho_far_outside_matches_the_stability_polynomials() {
    // Ω = 1e8: explicit methods blow up exactly as their polynomials say.
    let omega = 1e8;
    let z = Complex64::new(0.0, omega);
    assert!(relative_eq!(
        rho(&m("rk4"), omega, 0.0),
        taylor(z, 4).norm(),
        max_relative = 1e-12
    ));
    assert!(relative_eq!(
        rho(&m("rk3"), omega, 0.0),
        taylor(z, 3).norm(),
        max_relative = 1e-12
    ));
    assert!(relative_eq!(
        rho(&m("symplectic-euler"), omega, 0.0),
        common::symplectic_rho(omega),
        max_relative = 1e-12
    ));
    assert!(relative_eq!(
        rho(&m("leapfrog"), omega, 0.0),
        common::symplectic_rho(omega),
        max_relative = 1e-12
    ));
}

#[test]
fn tolerance_artefacts_become_zero_and_real_limits_stay() {
    let opts = LimitOptions::default();
    // ρ − 1 = Ω²/2 (forward-Euler-like): unstable for every Ω, looks stable below √tol.
    assert_eq!(
        limit_of(|w, tol| w * w / 2.0 <= tol, &opts),
        Limit::Finite(0.0)
    );
    // ρ − 1 = Ω⁴: the same, flatter.
    assert_eq!(
        limit_of(|w, tol| w.powi(4) <= tol, &opts),
        Limit::Finite(0.0)
    );
    // A real crossing at 1.234 with slope 1.
    let l = limit_of(|w, tol| w - 1.234 <= tol, &opts);
    assert!((value(l) - 1.234).abs() < 1e-11);
    // Nothing fails up to max.
    assert_eq!(limit_of(|_, _| true, &opts), Limit::Unbounded);
    // Past --max 100 only decades are probed: a failure from 150 on is found
    // at the probe 1000 and searched out; an unstable band between two
    // probes (150 to 160) is not seen.
    let beyond = limit_of(|w, _| w < 150.0, &opts);
    assert!((value(beyond) - 150.0).abs() < 1e-9, "{beyond:?}");
    assert_eq!(
        limit_of(|w, _| !(150.0..160.0).contains(&w), &opts),
        Limit::Unbounded,
        "a band between probes"
    );
    // RK4's 2√2 lies past a scan to 1 and is found from the probe at 10.
    let small = LimitOptions { max: 1.0, ..opts };
    let w = value(limits(&m("rk4"), &small).omega_stable);
    assert!((w - 8f64.sqrt()).abs() < 1e-9, "{w}");
}

#[test]
fn det_g_is_the_product_of_the_eigenvalues_for_every_state_size() {
    // det G by its Laplace expansion (3×3, 4×4) against the product of the
    // eigenvalues the spectrum finds: two computations that share nothing.
    let mut sizes = std::collections::BTreeSet::new();
    for m in steplab::method::Method::builtin() {
        for (omega, delta) in [(0.3, 0.0), (0.7, 0.2), (1.9, 1.1)] {
            let Ok(g) = steplab::analysis::amplification_matrix(&m, omega, delta) else {
                continue;
            };
            let s = steplab::spectrum(&m, omega, delta).unwrap();
            let product = s
                .eigenvalues
                .iter()
                .fold(num_complex::Complex64::new(1.0, 0.0), |p, l| {
                    p * num_complex::Complex64::new(l.re, l.im)
                });
            let det = g.det();
            assert!(
                (det - product.re).abs() <= 1e-10 * det.abs().max(1.0) && product.im.abs() < 1e-10,
                "{m} at ({omega}, {delta}): det {det} against Πλ = {product}"
            );
            sizes.insert(s.eigenvalues.len());
        }
    }
    assert_eq!(sizes.into_iter().collect::<Vec<_>>(), [2, 3, 4]);
}

#[test]
fn newmark_is_unconditionally_stable_exactly_where_2_beta_reaches_gamma() {
    // 2β ≥ γ ≥ 1/2 (Hughes, The Finite Element Method, §9.1): on both sides
    // of each edge, against the Ω limit searched from the step.

    let opts = LimitOptions::default();
    for (beta, gamma, holds) in [
        (0.25, 0.5, true),
        (0.3, 0.6, true),
        (0.2999, 0.6, false),
        (0.3, 0.5999, true),
        (0.26, 0.4999, false),
        (0.2, 0.5, false),
    ] {
        let n = Newmark { beta, gamma };
        assert_eq!(n.unconditionally_stable(), holds, "β = {beta}, γ = {gamma}");
        let unbounded =
            steplab::limits(&Method::Newmark(n), &opts).omega_stable == Limit::Unbounded;
        assert_eq!(
            unbounded, holds,
            "β = {beta}, γ = {gamma}: the searched limit"
        );
    }
}
