//! What steplab guarantees at large Ω = Δt·√K (README, "Precision at large Ω"):
//! ρ to 1e-12 relative and det G to 1e-12 of max(|det G|, ρ²) from Ω = 1e-3 to 1e8 for the implicit rules
//! and the stable Newmark members; the dominant root of conditionally stable
//! and explicit ones likewise. References are the textbook characteristic
//! polynomials λ² − A₁λ + A₂, written here in forms without cancellation.

use crate::common::{newmark_rho, rho_quadratic, spectral_radius_at, symplectic_rho};
use steplab::analysis::amplification_matrix;
use steplab::method::Method;

const OMEGAS: [f64; 9] = [1e-3, 0.1, 0.5, 2.0, 10.0, 1e2, 1e4, 1e6, 1e8];

fn m(spec: &str) -> Method {
    spec.parse().unwrap()
}

fn close(got: f64, want: f64, tol: f64) -> bool {
    (got - want).abs() <= tol * want.abs().max(f64::MIN_POSITIVE)
}

/// det G of undamped Newmark: A₂ = (1 + (β − γ + 1/2)Ω²)/(1 + βΩ²).
fn newmark_det(beta: f64, gamma: f64, omega: f64) -> f64 {
    let w2 = omega * omega;
    (1.0 + (beta - gamma + 0.5) * w2) / (1.0 + beta * w2)
}

/// ρ∞ of Newmark: the largest root of βλ² + (1/2 + γ − 2β)λ + (1/2 − γ + β) = 0,
/// the limit of its characteristic polynomial as Ω → ∞.
fn newmark_rho_infinity(beta: f64, gamma: f64) -> f64 {
    rho_quadratic(
        -(0.5 + gamma - 2.0 * beta) / beta,
        (0.5 - gamma + beta) / beta,
    )
}

#[test]
fn newmark_members_keep_rho_and_det_to_round_off_up_to_1e8() {
    // (β, γ): stable members with complex roots at large Ω, damped ones, and
    // conditionally stable ones far past their limit (real roots there).
    for (beta, gamma) in [
        (0.25, 0.5),
        (0.3025, 0.5),
        (0.35, 0.55),
        (0.5, 0.6),
        (1.0 / 6.0, 0.5),
        (1.0 / 12.0, 0.5),
        (0.4, 0.9),
        (0.2, 0.6),
    ] {
        let method = m(&format!("newmark:beta={beta},gamma={gamma}"));
        for omega in OMEGAS {
            let g = amplification_matrix(&method, omega, 0.0).unwrap();
            let (rho, det) = (
                spectral_radius_at(&method, omega, 0.0),
                newmark_det(beta, gamma, omega),
            );
            let want = newmark_rho(beta, gamma, omega);
            assert!(
                close(rho, want, 1e-12),
                "β = {beta}, γ = {gamma}, Ω = {omega}: ρ = {rho}, textbook {want}"
            );
            // det = λ₁λ₂ comes from entries' products of size ρ²: relative
            // to ρ² when one root is far smaller than the other.
            assert!(
                (g.det() - det).abs() <= 1e-12 * det.abs().max(want * want),
                "β = {beta}, γ = {gamma}, Ω = {omega}: det = {}, textbook {det}",
                g.det()
            );
        }
    }
}

#[test]
fn newmark_rho_infinity_is_the_limit_polynomials_root() {
    // Before the step solved for a shifted velocity, ρ∞ of β = 0.3025, γ = 1/2
    // came out 0.907 (exact 1) and of γ = 0.6 0.826 (exact 9/11).
    for (beta, gamma, exact) in [
        (0.3025, 0.5, 1.0),
        (0.3025, 0.6, 9.0 / 11.0),
        (0.25, 0.5, 1.0),
        (0.5, 0.6, newmark_rho_infinity(0.5, 0.6)),
        (0.36, 0.7, newmark_rho_infinity(0.36, 0.7)),
    ] {
        let method = m(&format!("newmark:beta={beta},gamma={gamma}"));
        let rho = steplab::analysis::rho_infinity(&method);
        // (0.3025, 0.6) is a double root at Ω → ∞: √ε there.
        assert!(
            close(rho, exact, 1e-7),
            "β = {beta}, γ = {gamma}: ρ∞ = {rho}, exact {exact}"
        );
        assert!(close(newmark_rho_infinity(beta, gamma), exact, 1e-7));
    }
}

#[test]
fn implicit_rules_keep_rho_and_det_up_to_1e8() {
    for omega in OMEGAS {
        let w2 = omega * omega;
        // Backward Euler: G = [[1, 1], [−Ω², 1]]/(1 + Ω²), det = 1/(1 + Ω²), ρ = 1/√(1 + Ω²).
        let be = m("backward-euler");
        let g = amplification_matrix(&be, omega, 0.0).unwrap();
        assert!(close(g.det(), 1.0 / (1.0 + w2), 1e-12), "BE det at {omega}");
        let rho = spectral_radius_at(&be, omega, 0.0);
        assert!(
            close(rho, 1.0 / (1.0 + w2).sqrt(), 1e-12),
            "BE ρ at {omega}"
        );
        // Its tiny entry G₀₀ = 1/(1 + Ω²) is accurate only to ε absolute (x₊ = x + Δt·v₊
        // cancels): what the README says, and no better.
        let g00 = g.rows()[0][0];
        assert!((g00 - 1.0 / (1.0 + w2)).abs() <= 4.0 * f64::EPSILON);
        // Trapezoidal: det = 1 and ρ = 1 for every Ω.
        let tr = m("trapezoidal");
        let g = amplification_matrix(&tr, omega, 0.0).unwrap();
        assert!(close(g.det(), 1.0, 1e-12), "trapezoidal det at {omega}");
        assert!(close(spectral_radius_at(&tr, omega, 0.0), 1.0, 1e-12));
    }
}

#[test]
fn explicit_methods_dominant_root_is_accurate_far_past_their_limit() {
    // Central difference / symplectic Euler: λ² − (2 − Ω²)λ + 1; the dominant root
    // is computed to round-off even where det (1) is lost in entries of size Ω⁴.
    for spec in ["central-difference", "symplectic-euler", "leapfrog"] {
        for omega in [3.0, 1e2, 1e4, 1e6, 1e8] {
            let rho = spectral_radius_at(&m(spec), omega, 0.0);
            let want = symplectic_rho(omega);
            assert!(
                close(rho, want, 1e-12),
                "{spec} at {omega}: {rho} vs {want}"
            );
        }
    }
}

#[test]
fn every_method_gives_a_finite_spectrum_at_the_corners_of_the_accepted_plane() {
    // Ω and δ up to SCALED_MAX = 1e8 are accepted by every command, so every
    // method must step there without overflow (an explicit s-stage step forms Ω^s).
    let mut methods = Method::builtin();
    for file in ["rk4", "ralston3", "dormand-prince-5", "gauss-legendre-2"] {
        methods.push(m(&format!(
            "rk:{}/examples/methods/{file}.toml",
            env!("CARGO_MANIFEST_DIR")
        )));
    }
    let top = steplab::analysis::internals::SCALED_MAX;
    for method in &methods {
        for (omega, delta) in [(top, 0.0), (0.0, top), (top, top), (1e-8, 1e-8)] {
            let s = steplab::analysis::spectrum(method, omega, delta)
                .unwrap_or_else(|e| panic!("{method} at ({omega}, {delta}): {e}"));
            assert!(
                s.spectral_radius.is_finite(),
                "{method} at ({omega}, {delta}): ρ = {}",
                s.spectral_radius
            );
        }
    }
}

#[test]
fn an_overflowing_step_is_an_error_not_a_nan_matrix() {
    // Past the accepted range the library says so instead of returning NaN.
    let g = amplification_matrix(&m("rk4"), 1e200, 0.0);
    assert_eq!(g.err(), Some(steplab::model::StepError::Overflow));
}
