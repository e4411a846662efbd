//! The interior of the (Ω, δ) plane against closed forms: each method's
//! characteristic polynomial λ² − τλ + d, derived by hand from its textbook
//! definition (not from the step code), decides the class at every point of a
//! grid — stable iff |d| ≤ 1 and |τ| ≤ 1 + d (Jury), monotone iff moreover the
//! roots are real (τ² ≥ 4d) and non-negative (τ ≥ 0, d ≥ 0) — and gives the
//! period error √(Ω² − δ²/4)/θ − 1 and damping ratio −ln ρ/θ of a complex pair
//! λ = ρe^{±iθ}. Points within 1e-9 of a boundary are skipped; both sides of
//! every boundary are required to occur.

use crate::common;

use num_complex::Complex64;
use steplab::analysis::{Class, spectrum};
use steplab::method::Method;

/// (τ, d) of G(Ω, δ) for a = −Ω²x − δv, Δt = 1.
type Polynomial = fn(f64, f64) -> (f64, f64);

/// Forward Euler: G = I + A, A = [[0, 1], [−Ω², −δ]].
fn forward_euler(w: f64, d: f64) -> (f64, f64) {
    (2.0 - d, 1.0 - d + w * w)
}

/// Symplectic Euler (either order): G = [[1 − Ω², 1 − δ], [−Ω², 1 − δ]] or
/// [[1, 1], [−Ω², 1 − Ω² − δ]]; both have τ = 2 − Ω² − δ, d = 1 − δ, so the
/// stable region is the parabola Ω² + 2δ < 4 and monotone needs δ ≤ 1.
fn symplectic_euler(w: f64, d: f64) -> (f64, f64) {
    (2.0 - w * w - d, 1.0 - d)
}

/// Backward Euler: G = (I − A)⁻¹, det(I − A) = 1 + δ + Ω².
fn backward_euler(w: f64, d: f64) -> (f64, f64) {
    let p = 1.0 + d + w * w;
    ((2.0 + d) / p, 1.0 / p)
}

/// Trapezoidal rule (and Newmark β = 1/4, γ = 1/2): G = (I − A/2)⁻¹(I + A/2);
/// with μ₁μ₂ = Ω², μ₁ + μ₂ = −δ: τ = (2 − Ω²/2)/P, d = (1 − δ/2 + Ω²/4)/P,
/// P = 1 + δ/2 + Ω²/4.
fn trapezoidal(w: f64, d: f64) -> (f64, f64) {
    let p = 1.0 + 0.5 * d + 0.25 * w * w;
    ((2.0 - 0.5 * w * w) / p, (1.0 - 0.5 * d + 0.25 * w * w) / p)
}

/// An explicit s-stage, order-s Runge–Kutta method: the eigenvalues of G are
/// R(μ) = Σ_{k≤s} μᵏ/k! at the roots μ of μ² + δμ + Ω² = 0.
fn runge_kutta(s: u32, w: f64, d: f64) -> (f64, f64) {
    let disc = Complex64::new(0.25 * d * d - w * w, 0.0).sqrt();
    let (m1, m2) = (-0.5 * d + disc, -0.5 * d - disc);
    let (r1, r2) = (common::taylor(m1, s), common::taylor(m2, s));
    ((r1 + r2).re, (r1 * r2).re)
}

fn rk3(w: f64, d: f64) -> (f64, f64) {
    runge_kutta(3, w, d)
}

fn rk4(w: f64, d: f64) -> (f64, f64) {
    runge_kutta(4, w, d)
}

const METHODS: [(&str, Polynomial); 7] = [
    ("forward-euler", forward_euler),
    ("symplectic-euler", symplectic_euler),
    ("symplectic-euler-b", symplectic_euler),
    ("backward-euler", backward_euler),
    ("trapezoidal", trapezoidal),
    ("rk3", rk3),
    ("rk4", rk4),
];

/// The exact class from (τ, d), or `None` within `margin` of a boundary.
fn exact_class((tau, det): (f64, f64), margin: f64) -> Option<Class> {
    let disc = tau * tau - 4.0 * det;
    let deciding = [det.abs() - 1.0, tau.abs() - (1.0 + det), disc, tau, det];
    if deciding.iter().any(|q| q.abs() < margin) {
        return None;
    }
    let stable = det.abs() < 1.0 && tau.abs() < 1.0 + det;
    Some(if !stable {
        Class::Unstable
    } else if disc > 0.0 && tau > 0.0 && det > 0.0 {
        Class::StableMonotone
    } else {
        Class::StableOscillating
    })
}

/// Grid over (0, 4]² off the axes (Ω = 0 is the deflated case, tested apart).
fn grid() -> impl Iterator<Item = (f64, f64)> {
    let n = 97;
    (1..=n).flat_map(move |i| {
        (0..=n).map(move |j| (4.0 * i as f64 / n as f64, 4.0 * j as f64 / n as f64))
    })
}

#[test]
fn interior_classes_match_the_closed_form_polynomials() {
    for (name, poly) in METHODS {
        let method: Method = name.parse().unwrap();
        let mut seen = std::collections::BTreeSet::new();
        for (w, d) in grid() {
            let Some(want) = exact_class(poly(w, d), 1e-9) else {
                continue;
            };
            let got = spectrum(&method, w, d).unwrap().class;
            assert_eq!(
                got,
                want,
                "{name} at Ω = {w}, δ = {d}: τ, d = {:?}",
                poly(w, d)
            );
            seen.insert(want);
        }
        // Every method here has stable-oscillating points in (0, 4]², and all but
        // the unconditionally stable ones unstable points; monotone points need δ
        // large enough, which the grid reaches.
        assert!(seen.contains(&Class::StableOscillating), "{name}: {seen:?}");
        assert!(seen.contains(&Class::StableMonotone), "{name}: {seen:?}");
        if !["backward-euler", "trapezoidal"].contains(&name) {
            assert!(seen.contains(&Class::Unstable), "{name}: {seen:?}");
        }
    }
}

#[test]
fn symplectic_euler_parabola_and_monotone_band_off_the_axes() {
    // Ω² + 2δ = 4: just inside stable, just outside unstable, at several δ.
    let se: Method = "symplectic-euler".parse().unwrap();
    for d in [0.1_f64, 0.5, 1.0, 1.5, 1.9] {
        let w = (4.0 - 2.0 * d).sqrt();
        assert_ne!(
            spectrum(&se, w * (1.0 - 1e-7), d).unwrap().class,
            Class::Unstable
        );
        assert_eq!(
            spectrum(&se, w * (1.0 + 1e-7), d).unwrap().class,
            Class::Unstable
        );
    }
    // Monotone needs d = 1 − δ ≥ 0: just above δ = 1 no point is monotone, and
    // below it the monotone band τ² ≥ 4d, τ ≥ 0 is reached at small Ω.
    // Ω = δ = 1: τ = d = 0, G is nilpotent (both roots 0, the motion stops in
    // two steps): monotone, although round-off may put the roots at ±ε.
    assert_eq!(
        spectrum(&se, 1.0, 1.0).unwrap().class,
        Class::StableMonotone
    );
    for w in [0.01, 0.05, 0.1] {
        // At δ = 1 exactly the roots are 0 and 1 − Ω²: real and non-negative,
        // so monotone, although round-off may put the 0 at ±ε.
        let c = spectrum(&se, w, 1.0).unwrap().class;
        assert_eq!(c, Class::StableMonotone, "Ω = {w}, δ = 1: a root at 0");
        let c = spectrum(&se, w, 1.0 + 1e-6).unwrap().class;
        assert_eq!(c, Class::StableOscillating, "Ω = {w}, δ just above 1");
        let c = spectrum(&se, w, 1.0 - 1e-3).unwrap().class;
        assert_eq!(c, Class::StableMonotone, "Ω = {w}, δ just below 1");
    }
}

#[test]
fn period_error_and_damping_with_damping_match_the_closed_forms() {
    for (name, poly) in METHODS {
        let method: Method = name.parse().unwrap();
        let mut checked = 0;
        for (w, d) in grid() {
            let (tau, det) = poly(w, d);
            let disc = 4.0 * det - tau * tau;
            // Complex pair, clearly away from the real axis, and an oscillating exact motion.
            if disc < 1e-6 || det <= 0.0 || w * w - 0.25 * d * d < 1e-6 || d == 0.0 {
                continue;
            }
            let theta = disc.sqrt().atan2(tau);
            let period = (w * w - 0.25 * d * d).sqrt() / theta - 1.0;
            let damping = -(det.sqrt()).ln() / theta;
            let s = spectrum(&method, w, d).unwrap();
            let (p, z) = (s.period_error.unwrap(), s.damping_ratio.unwrap());
            let scale = |x: f64| 1e-9 * x.abs().max(1e-3);
            assert!(
                (p - period).abs() <= scale(period),
                "{name} ({w}, {d}): period {p} vs {period}"
            );
            assert!(
                (z - damping).abs() <= scale(damping),
                "{name} ({w}, {d}): damping {z} vs {damping}"
            );
            checked += 1;
        }
        assert!(
            checked > 100,
            "{name}: only {checked} points with a complex pair"
        );
    }
}
