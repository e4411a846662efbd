//! Dispersion and dissipation on `x'' = −ω²x` against closed forms derived
//! here from each method's amplification factor, on both sides of each
//! claim: the order is the one the series gives (not one more or less), the
//! constant its leading coefficient, the periodicity interval where it ends.

use steplab::analysis::{Dispersion, LimitOptions, dispersion, limits, spectrum};
use steplab::method::Method;
use steplab::{Integrator, Limit};

use crate::support::steplab;

fn of(spec: &str) -> Dispersion {
    dispersion(&spec.parse::<Method>().unwrap()).unwrap()
}

/// Relative agreement of a constant with its closed form.
fn close(measured: Option<f64>, exact: f64, rel: f64) -> bool {
    measured.is_some_and(|m| (m - exact).abs() <= rel * exact.abs())
}

/// `(spec, q, c_φ, r, c_ρ, H_p)`: each derived from the method's `R(iH)` or
/// `(tr G, det G)` in the comments below.
type Closed = (&'static str, u32, f64, Option<u32>, Option<f64>, Limit);

#[rustfmt::skip]
fn closed_forms() -> Vec<Closed> {
    vec![
        // R = 1 + iH: θ = atan H = H − H³/3, ρ = √(1 + H²) = 1 + H²/2.
        ("forward-euler", 2, 1.0 / 3.0, Some(1), Some(-0.5), Limit::Finite(0.0)),
        // R = 1/(1 − iH): θ = atan H, ρ = 1/√(1 + H²) = 1 − H²/2.
        ("backward-euler", 2, 1.0 / 3.0, Some(1), Some(0.5), Limit::Finite(0.0)),
        // R = (1 + iH/2)/(1 − iH/2): θ = 2 atan(H/2) = H − H³/12, ρ = 1.
        ("trapezoidal", 2, 1.0 / 12.0, None, None, Limit::Unbounded),
        // |R|² = 1 − H⁴/12 + H⁶/36; tan θ = H(1 − H²/6)/(1 − H²/2): θ = H + H⁵/30.
        ("rk3", 4, -1.0 / 30.0, Some(3), Some(1.0 / 24.0), Limit::Finite(0.0)),
        // R = e^{iH} − (iH)⁵/120 − …: φ = H⁵/120, 1 − ρ = H⁶/144.
        ("rk4", 4, 1.0 / 120.0, Some(5), Some(1.0 / 144.0), Limit::Finite(0.0)),
        // R = (1 + z/2 + z²/12)/(1 − z/2 + z²/12): tan(θ/2) = (H/2)/(1 − H²/12), θ = H − H⁵/720.
        ("gauss-legendre-2", 4, 1.0 / 720.0, None, None, Limit::Unbounded),
        // cos θ = 1 − H²/2, det 1: θ = 2 asin(H/2) = H + H³/24; periodic to H = 2.
        ("leapfrog", 2, -1.0 / 24.0, None, None, Limit::Finite(2.0)),
        ("stormer-verlet", 2, -1.0 / 24.0, None, None, Limit::Finite(2.0)),
        // R = Σ_{k≤5} z^k/k! + z⁶/600 = e^z + z⁶/3600 − z⁷/5040 + …:
        // ρ = 1 − H⁶/3600, θ = H + H⁷(1/5040 + 1/3600) = H + H⁷/2100.
        ("dopri5", 6, -1.0 / 2100.0, Some(5), Some(1.0 / 3600.0), Limit::Finite(0.0)),
    ]
}

#[test]
fn orders_and_constants_are_the_closed_forms() {
    for (spec, q, c_phi, r, c_rho, periodic) in closed_forms() {
        let d = of(spec);
        assert_eq!(d.dispersion_order, Some(q), "{spec}: {d:?}");
        assert!(close(d.dispersion_constant, c_phi, 1e-7), "{spec}: {d:?}");
        assert_eq!(d.dissipation_order, r, "{spec}: {d:?}");
        match c_rho {
            Some(c) => assert!(close(d.dissipation_constant, c, 1e-7), "{spec}: {d:?}"),
            None => assert_eq!(d.dissipation_constant, None, "{spec}"),
        }
        match (periodic, d.periodicity_interval) {
            (Limit::Finite(e), Limit::Finite(m)) => {
                assert!(
                    (m - e).abs() <= 1e-9 * e.max(1.0),
                    "{spec}: {m} against {e}"
                )
            }
            (e, m) => assert_eq!(e, m, "{spec}"),
        }
    }
}

#[test]
fn newmark_with_gamma_one_half_lags_by_beta_over_two_less_one_over_24() {
    // γ = 1/2: det G = 1 and cos θ = (1 − (1/2 − β)H²)/(1 + βH²)
    // = 1 − H²/2 + βH⁴/2 − β²H⁶/2 + …, against cos H = 1 − H²/2 + H⁴/24 − H⁶/720:
    // φ = (β/2 − 1/24)H³; at β = 1/12 that vanishes and φ = −H⁵/480.
    // Periodic while cos θ ≥ −1: H² ≤ 4/(1 − 4β) for β < 1/4, every H beyond.
    for beta in [0.0, 0.05, 1.0 / 6.0, 0.25, 0.3] {
        let d = of(&format!("newmark:beta={beta},gamma=0.5"));
        assert_eq!(d.dispersion_order, Some(2), "β = {beta}: {d:?}");
        assert!(
            close(d.dispersion_constant, beta / 2.0 - 1.0 / 24.0, 1e-7),
            "β = {beta}: {d:?}"
        );
        assert_eq!(d.dissipation_order, None, "β = {beta}");
        let end = (beta < 0.25).then(|| (4.0 / (1.0 - 4.0 * beta)).sqrt());
        assert_eq!(
            d.periodicity_interval.value().is_some(),
            end.is_some(),
            "β = {beta}"
        );
        if let (Some(e), Some(m)) = (end, d.periodicity_interval.value()) {
            assert!((m - e).abs() < 1e-9 * e, "β = {beta}: {m} against {e}");
        }
    }
    let fg = of("fox-goodwin");
    assert_eq!(fg.dispersion_order, Some(4), "{fg:?}");
    assert!(close(fg.dispersion_constant, -1.0 / 480.0, 1e-6), "{fg:?}");
}

#[test]
fn a_dissipative_member_beside_the_undamped_one_has_a_dissipation_order() {
    // γ > 1/2 damps at first order: det G = 1 − (γ − 1/2)H² + …, so
    // 1 − ρ = (γ − 1/2)H²/2 and the periodicity interval is empty.
    for gamma in [0.55, 0.6] {
        let d = of(&format!("newmark:beta=0.3025,gamma={gamma}"));
        assert_eq!(d.dissipation_order, Some(1), "γ = {gamma}: {d:?}");
        assert!(
            close(d.dissipation_constant, (gamma - 0.5) / 2.0, 1e-6),
            "γ = {gamma}: {d:?}"
        );
        assert_eq!(d.periodicity_interval, Limit::Finite(0.0), "γ = {gamma}");
    }
}

#[test]
fn every_builtin_is_even_in_phase_and_odd_in_damping() {
    // G depends on K = H² only, so θ/H and ρ are series in H²: the phase lag
    // has odd powers (even dispersion order), 1 − ρ even powers (odd order).
    for m in Method::builtin() {
        let d = dispersion(&m).unwrap();
        let q = d.dispersion_order.unwrap_or_else(|| panic!("{m}: {d:?}"));
        assert_eq!(q % 2, 0, "{m}: {d:?}");
        if let Some(r) = d.dissipation_order {
            assert_eq!(r % 2, 1, "{m}: {d:?}");
        }
    }
}

#[test]
fn symplectic_builtins_do_not_dissipate_and_are_periodic_to_their_limit() {
    for m in Method::builtin()
        .into_iter()
        .filter(|m| m.info().symplectic)
    {
        let d = dispersion(&m).unwrap();
        assert_eq!(d.dissipation_order, None, "{m}: {d:?}");
        let stable = limits(&m, &LimitOptions::default()).omega_stable;
        match (stable.value(), d.periodicity_interval.value()) {
            (Some(s), Some(p)) => assert!((s - p).abs() <= 1e-9 * s, "{m}: {s} against {p}"),
            (s, p) => assert_eq!(s, p, "{m}"),
        }
    }
}

/// `r_k = bᵀA^{k−1}𝟙` of DOP853's stability polynomial `R(z) = 1 + Σ r_k zᵏ`,
/// from the suite's own transcription of the published tableau.
fn dop853_r(k: usize) -> f64 {
    use crate::trees::tableaux::{DOP853_A, DOP853_B};
    // A^{k−1}𝟙 by k − 1 products.
    let mut y = [1.0f64; 12];
    for _ in 1..k {
        let mut next = [0.0; 12];
        for (i, row) in DOP853_A.iter().enumerate() {
            next[i] = row.iter().zip(&y).map(|(a, y)| a * y).sum();
        }
        y = next;
    }
    DOP853_B.iter().zip(&y).map(|(b, y)| b * y).sum()
}

#[test]
fn dop853s_oscillation_limit_is_where_its_polynomial_leaves_the_unit_circle() {
    // On a = −Kx an explicit tableau's G has the eigenvalues R(±iΩ): the
    // limit is the first y > 0 with |R(iy)| = 1, R of degree 12.
    let modulus = |y: f64| {
        let (mut re, mut im, mut power) = (1.0, 0.0, num_complex::Complex64::new(1.0, 0.0));
        for k in 1..=12 {
            power *= num_complex::Complex64::new(0.0, y);
            re += dop853_r(k) * power.re;
            im += dop853_r(k) * power.im;
        }
        re.hypot(im)
    };
    // Inside the circle from 0.5 (below that 1 − |R| is round-off) to the limit.
    assert!((1..=11).all(|i| modulus(0.5 * f64::from(i)) < 1.0));
    let (mut lo, mut hi) = (5.5, 6.5);
    assert!(modulus(lo) < 1.0 && modulus(hi) > 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if modulus(mid) < 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let m: Method = "dop853".parse().unwrap();
    let found = limits(&m, &LimitOptions::default())
        .omega_stable
        .value()
        .unwrap();
    assert!((found - lo).abs() < 1e-9 * lo, "{found} against {lo}");
}

#[test]
fn dop853s_constants_are_its_stability_polynomials_coefficients() {
    // An explicit tableau of order 8 has R(z) = Σ_{k≤8} zᵏ/k! + Σ_{k>8} r_k zᵏ,
    // r_k = bᵀA^{k−1}𝟙. With ε_k = r_k − 1/k!, R(z)e^{−z} = 1 + ε₉z⁹ +
    // (ε₁₀ − ε₉)z¹⁰ + …; at z = iH, z⁹ = iH⁹ turns the phase and z¹⁰ = −H¹⁰
    // the modulus: φ = −ε₉H⁹ and 1 − ρ = (ε₁₀ − ε₉)H¹⁰. The r_k come from
    // the suite's own transcription of the published tableau.
    let r = dop853_r;
    let factorial = |k: usize| (1..=k).map(|j| j as f64).product::<f64>();
    for k in 1..=8 {
        assert!(
            (r(k) * factorial(k) - 1.0).abs() < 1e-12,
            "r_{k} = {}",
            r(k)
        );
    }
    let e9 = r(9) - 1.0 / factorial(9);
    let e10 = r(10) - 1.0 / factorial(10);
    let d = of("dop853");
    assert_eq!(
        (d.dispersion_order, d.dissipation_order),
        (Some(8), Some(9))
    );
    // A phase of 6e-8·H⁹ rises above the round-off floor (10⁴·16ε) only
    // from H ≈ 0.44, a dissipation of 2e-8·H¹⁰ from H ≈ 0.53: extrapolated
    // from there to 0.9, the constants are read to 1e-4 and 3e-2, not to
    // CONSTANT_TOLERANCE (1e-6) as the lower orders' are (the analysis docs).
    assert!(
        !close(d.dispersion_constant, -e9, 1e-6),
        "read better than stated: tighten"
    );
    assert!(
        close(d.dispersion_constant, -e9, 1e-4),
        "{d:?} against {}",
        -e9
    );
    assert!(
        close(d.dissipation_constant, e10 - e9, 3e-2),
        "{d:?} against {}",
        e10 - e9
    );
}

#[test]
fn the_constant_predicts_the_phase_at_a_small_step() {
    // Read back through `spectrum`'s period error (θ = H/(1 + e)): at
    // H = 0.05 the leading term carries the phase lag to within 2 %, where
    // that lag is above the round-off of θ (10⁴·ε·H); dop853's 6e-8·H⁹ is
    // not, and its constant is held to its closed form above.
    let h = 0.05;
    let mut unreadable = Vec::new();
    for m in Method::builtin() {
        let d = dispersion(&m).unwrap();
        let (q, c) = (d.dispersion_order.unwrap(), d.dispersion_constant.unwrap());
        let theta = h / (1.0 + spectrum(&m, h, 0.0).unwrap().period_error.unwrap());
        let predicted = c * h.powi(q as i32 + 1);
        if predicted.abs() < 1e4 * f64::EPSILON * h {
            unreadable.push(m.name());
            continue;
        }
        assert!(
            ((h - theta) - predicted).abs() <= 0.02 * predicted.abs(),
            "{m}: φ = {} against {predicted}",
            h - theta
        );
    }
    assert_eq!(unreadable, ["dop853"]);
}

#[test]
fn methods_json_carries_the_orders() {
    let o = steplab(&["methods", "--format", "json"]);
    assert!(o.status.success());
    let listed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let by_name = |name: &str| {
        listed
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("{name} not listed"))
            .clone()
    };
    for (spec, q, _, r, _, _) in closed_forms() {
        let m = by_name(spec);
        assert_eq!(m["dispersion_order"], q, "{spec}");
        assert_eq!(m["dissipation_order"], serde_json::json!(r), "{spec}");
        assert!(m["dispersion_constant"].is_f64(), "{spec}");
    }
    // The leapfrog is periodic to Ω = 2; the trapezoidal rule's interval is
    // unbounded (null), RK4 has none (0).
    assert!(
        (by_name("leapfrog")["periodicity_interval"]
            .as_f64()
            .unwrap()
            - 2.0)
            .abs()
            < 1e-9
    );
    assert!(by_name("trapezoidal")["periodicity_interval"].is_null());
    assert_eq!(by_name("rk4")["periodicity_interval"], 0.0);
}

#[test]
fn check_asserts_dispersion_and_dissipation() {
    let spec = crate::support::temp_file(
        "dispersion-check.toml",
        r#"
[[expect]]
method = "rk4"
dispersion_order = 4
dispersion_constant = 0.008333333333333333
dissipation_order = 5
dissipation_constant = 0.006944444444444444
periodicity_interval = 0
[[expect]]
method = "leapfrog"
dissipation_order = "none"
periodicity_interval = 2
"#,
    );
    let o = steplab(&["check", spec.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    for wrong in [
        "dispersion_order = 2",
        "dispersion_order = 6",
        "dissipation_order = \"none\"",
        "dissipation_order = 3",
        "dispersion_constant = 0.00834",
        "periodicity_interval = 2.8284271247",
    ] {
        let spec = crate::support::temp_file(
            "dispersion-wrong.toml",
            &format!("[[expect]]\nmethod = \"rk4\"\n{wrong}\n"),
        );
        let o = steplab(&["check", spec.to_str().unwrap()]);
        assert_eq!(
            o.status.code(),
            Some(1),
            "{wrong}: {}",
            String::from_utf8_lossy(&o.stdout)
        );
    }
    for (bad, says) in [
        ("dispersion_order = 4.5", "whole number"),
        ("dispersion_order = 0", "whole number"),
        ("dissipation_order = \"never\"", "\"none\""),
        ("dissipation_constant = 0", "other than 0"),
    ] {
        let spec = crate::support::temp_file(
            "dispersion-bad.toml",
            &format!("[[expect]]\nmethod = \"rk4\"\n{bad}\n"),
        );
        let o = steplab(&["check", spec.to_str().unwrap()]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bad}: {e}");
        assert!(e.contains(says), "{bad}: {e}");
    }
}

#[test]
fn a_damping_too_small_to_read_is_not_called_none() {
    // RKN8(6) damps (ρ − 1 ≈ −1e-13 at H = 0.3, −1e-10 at 0.6, so its
    // periodicity interval is 0) by less than round-off resolves where the
    // slope settles: its dissipation order is unknown, not "none".
    let d = dispersion(
        &"rkn:examples/methods/dprkn8.toml"
            .parse::<Method>()
            .unwrap(),
    )
    .unwrap();
    assert_eq!(d.periodicity_interval, Limit::Finite(0.0), "{d:?}");
    assert!(d.dissipates_unknown(), "{d:?}");
    assert!(!of("leapfrog").dissipates_unknown() && !of("rk4").dissipates_unknown());
    let spec = crate::support::temp_file(
        "unreadable.toml",
        "[[expect]]\nmethod = \"rkn:examples/methods/dprkn8.toml\"\ndissipation_order = \"none\"\n",
    );
    let o = steplab(&["check", spec.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}
