//! The classes decided from the characteristic polynomial (Jury's
//! conditions, the discriminant, Descartes' rule) against matrices whose
//! eigenvalues are known by construction: companion matrices of polynomials
//! with chosen dyadic roots (their coefficients are exact in `f64`), on both
//! sides of every boundary — `|λ| = 1`, `λ = 0`, `Im λ = 0` — and, for BDF2's
//! 4×4 `G`, against the QR iteration's eigenvalues over the plane.

use num_complex::Complex64;
use steplab::analysis::internals::{Decision3, Decision4};
use steplab::analysis::{Amplification, Class, amplification_matrix, classify};

use crate::common::{class_by_eigenvalues, class_of_decision};

/// The whole classification away from Ω = 0 (the polynomial, the
/// eigenvalues where it declines).
fn class_of_matrix(g: &Amplification, omega: f64, tol: f64) -> Class {
    classify(g, omega, tol)
}
use steplab::method::Method;

/// `2⁻²⁰ ≈ 9.5e-7`: beyond the decisions' round-off bounds, far inside
/// nothing else.
const NEAR: f64 = 1.0 / 1048576.0;
/// `2⁻¹⁰`: an imaginary part the discriminant resolves (see [`quartics`]).
const OFF_AXIS: f64 = 1.0 / 1024.0;

/// The monic polynomial with these roots, highest power first, then its
/// companion matrix (first row `−c_{n−1} … −c_0`, ones below the diagonal).
fn companion(roots: &[Complex64]) -> Amplification {
    let mut c = vec![Complex64::new(1.0, 0.0)];
    for r in roots {
        let mut next = vec![Complex64::new(0.0, 0.0); c.len() + 1];
        for (k, ck) in c.iter().enumerate() {
            next[k] += ck;
            next[k + 1] -= ck * r;
        }
        c = next;
    }
    let n = roots.len();
    for ck in &c {
        assert_eq!(ck.im, 0.0, "roots must come in conjugate pairs");
    }
    let rows: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| match i {
                    0 => -c[j + 1].re,
                    _ => f64::from(u8::from(i == j + 1)),
                })
                .collect()
        })
        .collect();
    let rows: Vec<&[f64]> = rows.iter().map(Vec::as_slice).collect();
    Amplification::from_rows(&rows)
}

/// The class the rule gives these roots: unstable past `1 + tol`, monotone
/// when every root is within `tol` of `[0, ∞)` on the real axis.
fn rule(roots: &[Complex64], tol: f64) -> Class {
    let stable = roots.iter().all(|r| r.norm() <= 1.0 + tol);
    let monotone = roots.iter().all(|r| r.im.abs() <= tol && r.re >= -tol);
    class_of_decision(stable, monotone)
}

fn re(x: f64) -> Complex64 {
    Complex64::new(x, 0.0)
}

fn pair(x: f64, y: f64) -> [Complex64; 2] {
    [Complex64::new(x, y), Complex64::new(x, -y)]
}

/// The polynomial's own decision (`None` where it declines) for 3×3 and 4×4.
fn decide(g: &Amplification, tol: f64) -> Option<Class> {
    let (stable, monotone, decided) = match g.size() {
        3 => {
            let d = Decision3::new(&std::array::from_fn(|i| [g[i][0], g[i][1], g[i][2]]), tol);
            (d.stable, d.real_non_negative, d.decided)
        }
        4 => {
            let d = Decision4::new(
                &std::array::from_fn(|i| [g[i][0], g[i][1], g[i][2], g[i][3]]),
                tol,
            );
            (d.stable, d.real_non_negative, d.decided)
        }
        n => panic!("no polynomial decision for {n}×{n}"),
    };
    decided.then(|| class_of_decision(stable, monotone))
}

/// Quartics on both sides of each boundary, a root `NEAR` from it.
fn quartics() -> Vec<(&'static str, Vec<Complex64>)> {
    let mut cases = vec![
        (
            "four real in (0, 1)",
            vec![re(0.5), re(0.25), re(0.75), re(0.125)],
        ),
        (
            "a real root 1 − 2⁻²⁰",
            vec![re(1.0 - NEAR), re(0.5), re(0.25), re(0.75)],
        ),
        (
            "a real root 1 + 2⁻²⁰",
            vec![re(1.0 + NEAR), re(0.5), re(0.25), re(0.75)],
        ),
        (
            "a real root −1 + 2⁻²⁰",
            vec![re(-1.0 + NEAR), re(0.5), re(0.25), re(0.75)],
        ),
        (
            "a real root −1 − 2⁻²⁰",
            vec![re(-1.0 - NEAR), re(0.5), re(0.25), re(0.75)],
        ),
        (
            "a real root 2⁻²⁰",
            vec![re(NEAR), re(0.5), re(0.25), re(0.75)],
        ),
        (
            "a real root −2⁻²⁰",
            vec![re(-NEAR), re(0.5), re(0.25), re(0.75)],
        ),
        (
            "a real root −1/2",
            vec![re(-0.5), re(0.5), re(0.25), re(0.75)],
        ),
        ("roots of 3", vec![re(3.0), re(0.5), re(-2.0), re(0.75)]),
    ];
    // |0.6 ± 0.8i| = 1 exactly; scaled by 1 ∓ 2⁻²⁰ inside and outside.
    for (name, s) in [
        ("a pair of modulus 1 − 2⁻²⁰", 1.0 - NEAR),
        ("a pair of modulus 1 + 2⁻²⁰", 1.0 + NEAR),
    ] {
        let [p, q] = pair(0.6 * s, 0.8 * s);
        cases.push((name, vec![p, q, re(0.5), re(0.25)]));
    }
    // Off the axis the discriminant is a product of six squared root gaps,
    // so a pair must be further off to be decided: 2⁻¹⁰ ≈ 1e-3.
    let [p, q] = pair(0.5, OFF_AXIS);
    cases.push(("a pair 2⁻¹⁰ off the axis", vec![p, q, re(0.25), re(0.75)]));
    let [p, q] = pair(0.5, 0.25);
    let [r, s] = pair(-0.25, 0.5);
    cases.push(("two complex pairs", vec![p, q, r, s]));
    // Two pairs make Δ > 0 (of order Im⁴): P or D₀ must tell them from four real roots.
    let [p, q] = pair(0.5, 1.0 / 64.0);
    let [r, s] = pair(0.25, 1.0 / 64.0);
    cases.push(("two pairs 2⁻⁶ off the axis", vec![p, q, r, s]));
    cases
}

#[test]
fn the_quartic_decision_gives_the_rule_s_class_on_both_sides_of_each_boundary() {
    for (name, roots) in quartics() {
        let g = companion(&roots);
        let expected = rule(&roots, 1e-12);
        assert_eq!(decide(&g, 1e-12), Some(expected), "{name}: {:?}", roots);
        // The whole pipeline (the QR iteration where the polynomial declines) too.
        assert_eq!(class_of_matrix(&g, 1.0, 1e-12), expected, "{name}");
    }
    // The classes the cases were built to have: both sides of each boundary.
    let classes: Vec<Class> = quartics().iter().map(|(_, r)| rule(r, 1e-12)).collect();
    for class in [
        Class::Unstable,
        Class::StableOscillating,
        Class::StableMonotone,
    ] {
        assert!(classes.contains(&class));
    }
}

/// A double root (the critical line's) is within round-off of the boundary
/// of the real roots (`Δ = 0`): the polynomial must decline, not guess. On
/// `|λ| = 1` and at `λ = 0` it may decide (the rule's `tol` is then the
/// margin), but only the rule's class; the pipeline gives that class always.
#[test]
fn the_quartic_decision_declines_at_a_double_root_and_never_contradicts_the_rule() {
    let double = [re(0.5), re(0.5), re(0.25), re(0.75)];
    assert_eq!(decide(&companion(&double), 1e-12), None);
    for (name, roots) in [
        ("a double root", double.to_vec()),
        ("a root 1", vec![re(1.0), re(0.5), re(0.25), re(0.75)]),
        ("a root −1", vec![re(-1.0), re(0.5), re(0.25), re(0.75)]),
        ("a root 0", vec![re(0.0), re(0.5), re(0.25), re(0.75)]),
    ] {
        let g = companion(&roots);
        let expected = rule(&roots, 1e-12);
        let decided = decide(&g, 1e-12);
        assert!(decided.is_none() || decided == Some(expected), "{name}");
        assert_eq!(class_of_matrix(&g, 1.0, 1e-12), expected, "{name}");
    }
}

/// A pair within TOL of the real axis counts as real: with `--tolerance
/// 1e-3` a pair 2⁻¹⁰ ≈ 9.8e-4 off the axis is monotone, and the polynomial
/// (whose discriminant is then of order tol², not of round-off) must not
/// call it complex — for the cubic as for the quartic.
#[test]
fn a_pair_within_a_large_tolerance_of_the_axis_is_real_for_cubic_and_quartic() {
    let [p, q] = pair(0.5, OFF_AXIS);
    for roots in [vec![p, q, re(0.25)], vec![p, q, re(0.25), re(0.75)]] {
        let g = companion(&roots);
        assert_eq!(rule(&roots, 1e-3), Class::StableMonotone);
        assert_eq!(class_of_matrix(&g, 1.0, 1e-3), Class::StableMonotone);
        assert_ne!(decide(&g, 1e-3), Some(Class::StableOscillating));
        // At the default tolerance the same pair is complex, and decided so.
        assert_eq!(decide(&g, 1e-12), Some(Class::StableOscillating));
    }
}

/// BDF2's `G` on `(x, v, x₋, v₋)`: wherever the quartic decides, the QR iteration's
/// eigenvalues (an independent algorithm) give the same class, from Ω = 1e-6
/// to 1e8; and it decides almost everywhere on (0, 4]², or the sweep would
/// not be fast.
#[test]
fn the_quartic_decision_agrees_with_the_eigenvalues_for_bdf2() {
    let log: Vec<f64> = (0..=56)
        .map(|k| 10f64.powf(-6.0 + k as f64 / 4.0))
        .collect();
    let linear: Vec<f64> = (1..=40).map(|k| k as f64 * 0.1).collect();
    let deltas: Vec<f64> = (0..=40).map(|k| k as f64 * 0.1).collect();
    let m: Method = "bdf2".parse().unwrap();
    let (mut decided, mut total) = (0, 0);
    let mut seen = std::collections::BTreeSet::new();
    for (omega, in_plane) in log
        .iter()
        .map(|w| (*w, false))
        .chain(linear.iter().map(|w| (*w, true)))
    {
        for &delta in &deltas {
            let g = amplification_matrix(&m, omega, delta).unwrap();
            total += usize::from(in_plane);
            let Some(class) = decide(&g, 1e-12) else {
                continue;
            };
            decided += usize::from(in_plane);
            seen.insert(class);
            let expected = class_by_eigenvalues(&g, 1e-12);
            assert_eq!(class, expected, "bdf2 at Ω = {omega}, δ = {delta}");
        }
    }
    assert!(
        decided * 10 > total * 9,
        "bdf2: decided {decided} of {total} on (0, 4]²"
    );
    // BDF2 is A-stable: both stable classes, never unstable.
    let want = [Class::StableOscillating, Class::StableMonotone];
    assert_eq!(seen.into_iter().collect::<Vec<_>>(), want);
}

#[test]
fn at_omega_zero_a_complex_pair_near_the_origin_oscillates() {
    // At Ω = 0 the class comes from det(λI − G)/(λ − 1) = λ² + q₁λ + q₀ by
    // Descartes' rule once its discriminant q₁² − 4q₀ says the roots are
    // real. A pair of small modulus and positive real part (q₁ < 0 < q₀ < ¼,
    // as the α methods have just past δ_monotone) has q₁ ≤ 0 ≤ q₀ like a real
    // pair: only the discriminant tells them apart. Both sides, dyadic roots.
    let tol = 1e-9;
    let cases: [(&str, Vec<Complex64>, Class); 4] = [
        (
            "real pair 1/8, 1/16",
            vec![re(1.0), re(0.125), re(0.0625)],
            Class::StableMonotone,
        ),
        (
            "pair 1/8 ± i/16",
            [vec![re(1.0)], pair(0.125, 0.0625).to_vec()].concat(),
            Class::StableOscillating,
        ),
        (
            "pair 1/8 ± i·2⁻²⁰, within no tolerance of the axis",
            [vec![re(1.0)], pair(0.125, NEAR).to_vec()].concat(),
            Class::StableOscillating,
        ),
        (
            "double root 1/8",
            vec![re(1.0), re(0.125), re(0.125)],
            Class::StableMonotone,
        ),
    ];
    for (what, roots, expected) in cases {
        let g = companion(&roots);
        assert_eq!(rule(&roots, tol), expected, "{what}: the rule");
        assert_eq!(classify(&g, 0.0, tol), expected, "{what}");
    }
}
