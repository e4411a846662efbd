//! The seed's other claims: exactness under constant acceleration, area
//! preservation, Newmark(1/4, 1/2) = trapezoidal, period error and damping in
//! closed form, measured cost, and the n-dimensional path through the QR iteration.

use crate::common;

use approx::relative_eq;

use num_complex::Complex64;
use steplab::analysis::internals::{exact_propagator, step_error};
use steplab::analysis::{
    Amplification, amplification_matrix, amplification_matrix_n, cost_per_step, spectrum,
};
use steplab::linalg::eigenvalues;
use steplab::method::{Integrator, Method, Newmark};
use steplab::model::{DVector, LinearForce};

fn m(spec: &str) -> Method {
    spec.parse().unwrap()
}

/// Runs `n` steps of `dt` under constant acceleration `a` from (x0, v0); returns the observed (x, v).
fn fall(method: &Method, a: f64, x0: f64, v0: f64, dt: f64, n: usize) -> (f64, f64) {
    let force = LinearForce::constant(a);
    let mut s = method.start(&force, x0, v0, 0.0, dt);
    for _ in 0..n {
        method.step(&force, &mut s, dt).unwrap();
    }
    method.observe(&force, &s, dt)
}

#[test]
fn constant_acceleration_exact_position_for_second_order_methods() {
    let (a, x0, v0, dt, n) = (-9.81, 2.0, 3.0, 0.01, 1000);
    let t = dt * n as f64;
    let x_exact = x0 + v0 * t + 0.5 * a * t * t;
    let v_exact = v0 + a * t;
    for spec in [
        "trapezoidal",
        "rk3",
        "rk4",
        "leapfrog",
        "newmark-average-acceleration",
        "central-difference",
    ] {
        let (x, v) = fall(&m(spec), a, x0, v0, dt, n);
        // Round-off only: 1000 steps of O(ε) each on values of size ~40.
        assert!(
            (x - x_exact).abs() < 1e-10,
            "{spec}: x = {x}, exact {x_exact}"
        );
        assert!(
            (v - v_exact).abs() < 1e-10,
            "{spec}: v = {v}, exact {v_exact}"
        );
    }
}

#[test]
fn constant_acceleration_first_order_errors_are_exactly_a_dt_t_over_2() {
    let (a, x0, v0, dt, n) = (-9.81, 2.0, 3.0, 0.01, 1000);
    let t = dt * n as f64;
    let x_exact = x0 + v0 * t + 0.5 * a * t * t;
    let v_exact = v0 + a * t;
    // Symplectic Euler: velocity right, position off by +a·Δt·t/2
    // (x_n = x₀ + Δt·Σ v_k with v_k = v₀ + k·Δt·a). Backward Euler shares it;
    // forward Euler lags by the same amount the other way.
    for (spec, sign) in [
        ("symplectic-euler", 1.0),
        ("backward-euler", 1.0),
        ("forward-euler", -1.0),
    ] {
        let (x, v) = fall(&m(spec), a, x0, v0, dt, n);
        assert!(
            (v - v_exact).abs() < 1e-10,
            "{spec}: velocity must be exact"
        );
        let offset = sign * a * dt * t / 2.0;
        assert!(
            (x - x_exact - offset).abs() < 1e-10,
            "{spec}: x − exact = {}, theory {offset}",
            x - x_exact
        );
    }
    // The error is first order: halving Δt halves it.
    let (x_half, _) = fall(&m("symplectic-euler"), a, x0, v0, dt / 2.0, 2 * n);
    assert!(((x_half - x_exact) / (a * dt * t / 4.0) - 1.0).abs() < 1e-8);
}

#[test]
fn newmark_quarter_half_is_the_trapezoidal_rule() {
    let naa = Method::Newmark(Newmark {
        beta: 0.25,
        gamma: 0.5,
    });
    let other = Method::Newmark(Newmark {
        beta: 0.3,
        gamma: 0.5,
    });
    for (omega, delta) in [
        (0.1, 0.0),
        (1.0, 0.0),
        (1.0, 0.5),
        (3.0, 2.0),
        (0.0, 1.5),
        (50.0, 0.1),
    ] {
        let g = amplification_matrix(&naa, omega, delta)
            .unwrap()
            .mat2()
            .unwrap();
        let t = amplification_matrix(&m("trapezoidal"), omega, delta)
            .unwrap()
            .mat2()
            .unwrap();
        let o = amplification_matrix(&other, omega, delta)
            .unwrap()
            .mat2()
            .unwrap();
        let mut differs = false;
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    (g[i][j] - t[i][j]).abs() < 1e-14,
                    "Ω={omega} δ={delta}: {g:?} vs {t:?}"
                );
                differs |= (o[i][j] - t[i][j]).abs() > 1e-6;
            }
        }
        assert!(
            differs || omega == 0.0,
            "β = 0.3 must differ from the trapezoidal rule"
        );
    }
}

#[test]
fn symplectic_methods_preserve_area() {
    for spec in ["symplectic-euler", "leapfrog", "central-difference"] {
        for omega in [1e-8, 1e-3, 0.5, 1.0, 1.9, 2.0, 3.0, 100.0, 1e8] {
            let g = amplification_matrix(&m(spec), omega, 0.0)
                .unwrap()
                .mat2()
                .unwrap();
            // Round-off in det scales with the products formed.
            let scale = (g[0][0] * g[1][1]).abs() + (g[0][1] * g[1][0]).abs();
            assert!(
                (det2(&g) - 1.0).abs() <= 4.0 * f64::EPSILON * scale.max(1.0),
                "{spec} Ω={omega}: det {}",
                det2(&g)
            );
        }
    }
    // With damping symplectic Euler contracts area by exactly 1 − δ per step.
    for delta in [0.1, 0.5, 1.5] {
        let g = amplification_matrix(&m("symplectic-euler"), 0.7, delta)
            .unwrap()
            .mat2()
            .unwrap();
        assert!((det2(&g) - (1.0 - delta)).abs() < 1e-15);
    }
}

#[test]
fn non_symplectic_area_factors_in_closed_form() {
    for omega in [0.1, 1.0, 10.0] {
        let w2 = omega * omega;
        let det = |s: &str| {
            det2(
                &amplification_matrix(&m(s), omega, 0.0)
                    .unwrap()
                    .mat2()
                    .unwrap(),
            )
        };
        // FE: det(I + A) = 1 + Ω² (area grows); BE: 1/(1 + Ω²) (shrinks); trapezoidal: 1.
        assert!(relative_eq!(
            det("forward-euler"),
            1.0 + w2,
            max_relative = 1e-14
        ));
        assert!(relative_eq!(
            det("backward-euler"),
            1.0 / (1.0 + w2),
            max_relative = 1e-13
        ));
        assert!((det("trapezoidal") - 1.0).abs() < 1e-14);
        // Liouville: the exact flow contracts by e^{−δ}.
        let e = exact_propagator(omega, 0.3);
        assert!(relative_eq!(
            det2(&e),
            (-0.3f64).exp(),
            max_relative = 1e-13
        ));
    }
}

#[test]
fn period_error_and_damping_ratio_in_closed_form() {
    for omega in [0.25, 1.0, 1.5] {
        // Trapezoidal: λ = (1 + iΩ/2)/(1 − iΩ/2), θ = 2·atan(Ω/2), no damping.
        let s = spectrum(&m("trapezoidal"), omega, 0.0).unwrap();
        let theta = 2.0 * (omega / 2.0).atan();
        assert!(relative_eq!(
            s.period_error.unwrap(),
            omega / theta - 1.0,
            max_relative = 1e-10
        ));
        assert!(s.damping_ratio.unwrap().abs() < 1e-14);
        // Backward Euler: λ = 1/(1 ∓ iΩ), θ = atan Ω, ρ = 1/√(1 + Ω²).
        let s = spectrum(&m("backward-euler"), omega, 0.0).unwrap();
        let theta = omega.atan();
        assert!(relative_eq!(
            s.period_error.unwrap(),
            omega / theta - 1.0,
            max_relative = 1e-10
        ));
        assert!(relative_eq!(
            s.damping_ratio.unwrap(),
            (1.0 + omega * omega).ln() / 2.0 / theta,
            max_relative = 1e-10
        ));
        // Symplectic Euler: cos θ = 1 − Ω²/2, ρ = 1: the period is too short.
        let s = spectrum(&m("symplectic-euler"), omega, 0.0).unwrap();
        let theta = (1.0 - omega * omega / 2.0).acos();
        assert!(relative_eq!(
            s.period_error.unwrap(),
            omega / theta - 1.0,
            max_relative = 1e-10
        ));
        assert!(s.period_error.unwrap() < 0.0);
        assert!(s.damping_ratio.unwrap().abs() < 1e-14);
        // RK4: λ = R(iΩ).
        let s = spectrum(&m("rk4"), omega, 0.0).unwrap();
        let r = common::taylor(Complex64::new(0.0, omega), 4);
        assert!(relative_eq!(
            s.period_error.unwrap(),
            omega / r.arg() - 1.0,
            max_relative = 1e-10
        ));
        assert!(relative_eq!(
            s.damping_ratio.unwrap(),
            -r.norm().ln() / r.arg(),
            max_relative = 1e-10
        ));
    }
}

#[test]
fn consistent_methods_converge_to_the_exact_propagator() {
    // One-step error |S⁻¹(G − e^{AΔt})S| = O(Ω^{p+1}): the local order of each method.
    for (spec, order) in [
        ("forward-euler", 1),
        ("rk3", 3),
        ("rk4", 4),
        ("trapezoidal", 2),
        ("leapfrog", 1),
    ] {
        let err = |omega: f64| {
            step_error(
                &amplification_matrix(&m(spec), omega, 0.0)
                    .unwrap()
                    .mat2()
                    .unwrap(),
                omega,
                0.0,
            )
        };
        let slope = (err(0.02) / err(0.01)).log2();
        // Leapfrog's G acts on the staggered v_{n−1/2}: against e^{AΔt} on (x, v) it is first order.
        assert!(
            (slope - (order + 1) as f64).abs() < 0.1,
            "{spec}: slope {slope}"
        );
    }
}

#[test]
fn costs_are_measured_from_the_step() {
    let cases = [
        ("forward-euler", 0.0, (1, 0)),
        ("rk3", 0.0, (3, 0)),
        ("rk4", 0.0, (4, 0)),
        ("symplectic-euler", 0.0, (1, 0)),
        ("leapfrog", 0.0, (1, 0)),
        // Explicit for a velocity-free force, one solve with damping.
        ("central-difference", 0.0, (1, 0)),
        ("central-difference", 0.5, (1, 1)),
        // Linear force: one direct solve and one evaluation, at the start of
        // the solve; the force at the result follows from the equation
        // (a₊ = (u − b)/s) and is reused by the next step.
        ("backward-euler", 0.5, (1, 1)),
        ("trapezoidal", 0.5, (1, 1)),
        ("fox-goodwin", 0.0, (1, 1)),
    ];
    for (spec, delta, expected) in cases {
        assert_eq!(
            cost_per_step(&m(spec), 0.5, delta),
            expected,
            "{spec} at δ = {delta}"
        );
    }
}

#[test]
fn coupled_path_through_the_qr_iteration_agrees_with_the_scalar_closed_form() {
    // Three identical, independent oscillators: G is 6×6 with each 2×2
    // eigenvalue three times.
    let force = LinearForce::spring(1.3 * 1.3, 0.4);
    for spec in ["rk4", "trapezoidal", "leapfrog", "fox-goodwin"] {
        let g6 = amplification_matrix_n(&m(spec), &force, &DVector::zeros(3), 1.0).unwrap();
        let mut big = eigenvalues(&g6).unwrap();
        let small = amplification_matrix(&m(spec), 1.3, 0.4)
            .unwrap()
            .eigenvalues();
        big.sort_by(|a, b| a.im.total_cmp(&b.im));
        for (k, l) in big.iter().enumerate() {
            let expected = if k < 3 { small[1] } else { small[0] };
            assert!((l - expected).norm() < 1e-12, "{spec}: {l} vs {expected}");
        }
    }
}

#[test]
fn closed_form_eigenvalues_match_the_qr_iteration() {
    let mats = [
        [[1.0, 2.0], [3.0, 4.0]],
        [[0.5, -1.0], [1.0, 0.5]],
        [[1e8, 1.0], [0.0, 1e-8]],
        [[-1.0, 0.0], [0.0, -1.0]],
    ];
    for g in mats {
        let fm = steplab::linalg::Matrix::from_fn(2, 2, |i, j| g[i][j]);
        let mut f = eigenvalues(&fm).unwrap();
        let mut c = Amplification::from_rows(&[&g[0], &g[1]]).eigenvalues();
        let key = |a: &Complex64, b: &Complex64| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im));
        f.sort_by(key);
        c.sort_by(key);
        for (a, b) in f.iter().zip(&c) {
            assert!(
                (a - b).norm() <= 1e-12 * a.norm().max(1.0),
                "{g:?}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn sweeps_in_lanes_equal_point_by_point_analysis() {
    use steplab::analysis::internals::classify_point;
    use steplab::analysis::{BuiltinSweep, Grid, Interval, sweep};
    // 9 points per row: one full chunk of eight lanes and a remainder of one.
    let grid = Grid {
        omega: Interval { lo: 0.0, hi: 3.5 },
        delta: Interval { lo: 0.0, hi: 3.0 },
        resolution: 9,
    };
    for method in Method::builtin() {
        let lanes = BuiltinSweep {
            grid: &grid,
            tol: 1e-12,
            row_done: &|| {},
        }
        .points(&method);
        assert_eq!(lanes, sweep(&method, &grid, 1e-12));
        for p in &lanes {
            let q = classify_point(&method, p.omega, p.delta, 1e-12);
            assert_eq!(p.class, q.class, "{method} at ({}, {})", p.omega, p.delta);
            assert_eq!(
                p.spectral_radius.to_bits(),
                q.spectral_radius.to_bits(),
                "{method} at ({}, {})",
                p.omega,
                p.delta
            );
            assert_eq!(p.det.to_bits(), q.det.to_bits());
        }
    }
}

#[test]
fn symplectic_euler_conserves_the_closed_form_quadratic() {
    // G = [[1 − Ω², 1], [−Ω², 1]] keeps Q = Ω²x² − Ω²xv + v² (GᵀQG = Q by hand):
    // the modified energy whose level sets bound its energy error.
    let se = m("symplectic-euler");
    for omega in [0.1, 0.5, 1.0, 1.9] {
        let g = amplification_matrix(&se, omega, 0.0)
            .unwrap()
            .mat2()
            .unwrap();
        let q = steplab::analysis::internals::invariant_quadratic(&g).expect("det 1, complex pair");
        let w2 = omega * omega;
        assert!(
            (q[0][1] / q[0][0] + 0.5).abs() < 1e-12 && (q[1][0] / q[0][0] + 0.5).abs() < 1e-12,
            "Ω = {omega}: {q:?}"
        );
        assert!(
            (q[1][1] / q[0][0] - 1.0 / w2).abs() < 1e-12 / w2,
            "Ω = {omega}: {q:?}"
        );
    }
    // None where the step damps or amplifies (det ≠ 1).
    for spec in ["backward-euler", "forward-euler", "rk4"] {
        let g = amplification_matrix(&m(spec), 0.5, 0.0)
            .unwrap()
            .mat2()
            .unwrap();
        assert!(
            steplab::analysis::internals::invariant_quadratic(&g).is_none(),
            "{spec}"
        );
    }
}

#[test]
fn velocity_decay_of_a_larger_state_is_its_closed_form_root() {
    // HHT with α = 0 is Newmark average acceleration with a carried
    // acceleration (3×3 G): on a = −Dv the velocity decays by (1 − δ/2)/(1 + δ/2)
    // per step, beside the rigid-body 1 and the redundant root 0.
    let hht = m("hht-alpha:alpha=0");
    for delta in [0.1, 0.5, 1.0, 3.0, 10.0] {
        let r = steplab::analysis::internals::velocity_decay(&hht, delta);
        let want = (1.0 - 0.5 * delta) / (1.0 + 0.5 * delta);
        assert!((r - want).abs() < 1e-12, "δ = {delta}: {r} vs {want}");
    }
    // BDF2 (4×4 G): (3/2 + δ)λ² − 2λ + 1/2 = 0 for the velocity; its principal
    // root (2 + √(4 − 2a))/(2a), a = 3/2 + δ, real part 1/a once complex (δ > 1/2),
    // beside x's history root 1/3.
    let bdf2 = m("bdf2");
    for delta in [0.1_f64, 0.3, 1.0, 5.0] {
        let a = 1.5 + delta;
        let disc = 4.0 - 2.0 * a;
        let want = if disc >= 0.0 {
            (2.0 + disc.sqrt()) / (2.0 * a)
        } else {
            1.0 / a
        };
        let r = steplab::analysis::internals::velocity_decay(&bdf2, delta);
        assert!((r - want).abs() < 1e-12, "BDF2 δ = {delta}: {r} vs {want}");
    }
}

#[test]
fn exact_eigenvalues_and_the_principal_pair_follow_the_closed_forms() {
    use steplab::analysis::internals::{exact_eigenvalues, principal_pair};
    // e^{−δ/2 ± i√(Ω² − δ²/4)} for an underdamped point, e^{−δ/2 ± √(δ²/4 − Ω²)} overdamped.
    let [a, b] = exact_eigenvalues(0.8, 0.6);
    let (re, im) = (
        (-0.3f64).exp() * 0.55f64.sqrt().cos(),
        (-0.3f64).exp() * 0.55f64.sqrt().sin(),
    );
    assert!((a.re - re).abs() < 1e-15 && (a.im - im).abs() < 1e-15 && (b.im + im).abs() < 1e-15);
    let [a, b] = exact_eigenvalues(0.3, 1.0);
    let r = (0.25f64 - 0.09).sqrt();
    assert!((a.re - (-0.5 + r).exp()).abs() < 1e-15 || (b.re - (-0.5 + r).exp()).abs() < 1e-15);
    // Generalized-α, ρ∞ = 0.5, at Ω = 0.1: the principal pair is the complex
    // pair near e^{±0.1i}; the spurious root is the real one near −ρ∞·(…).
    let ga = m("generalized-alpha:rho=0.5");
    let s = spectrum(&ga, 0.1, 0.0).unwrap();
    let all: Vec<Complex64> = s
        .eigenvalues
        .iter()
        .map(|l| Complex64::new(l.re, l.im))
        .collect();
    assert_eq!(all.len(), 3);
    // Any order in, the same split out.
    for rotation in 0..all.len() {
        let mut shuffled = all.clone();
        shuffled.rotate_left(rotation);
        let (principal, spurious) = principal_pair(&shuffled, 0.1, 0.0);
        assert_eq!(principal.len(), 2);
        assert_eq!(spurious.len(), 1);
        for l in &principal {
            assert!(
                (l.im.abs() - 0.1).abs() < 1e-3 && (l.norm() - 1.0).abs() < 1e-3,
                "{l}"
            );
        }
        assert!(
            spurious[0].im == 0.0 && spurious[0].re < 0.0,
            "{}",
            spurious[0]
        );
    }
}

#[test]
fn on_the_critical_line_a_complex_numerical_pair_has_no_period_error() {
    // δ = 2Ω: the exact motion is critically damped and has no period, so the
    // period error is undefined even where the method's pair is complex
    // (Wilson-θ 1.4 at Ω = 0.5, δ = 1); its damping ratio is still given.
    let s = spectrum(&m("wilson-theta:theta=1.4"), 0.5, 1.0).unwrap();
    assert!(s.damping_ratio.is_some());
    assert_eq!(s.period_error, None);
}

#[test]
fn deciding_eigenvalues_leave_out_one_rigid_body_root_at_k_0() {
    use steplab::analysis::internals::{deciding_eigenvalues, deflated_eigenvalues};
    // Trapezoidal on a = −Dv: roots 1 (rigid) and (1 − δ/2)/(1 + δ/2).
    let g = amplification_matrix(&m("trapezoidal"), 0.0, 1.0).unwrap();
    let roots = deciding_eigenvalues(&g, 0.0);
    assert_eq!(roots.len(), 1);
    assert!((roots[0].re - 1.0 / 3.0).abs() < 1e-15);
    // HHT α = 0 (x, v, a): the velocity root and the redundant 0 remain.
    let g = amplification_matrix(&m("hht-alpha:alpha=0"), 0.0, 1.0).unwrap();
    let mut roots: Vec<f64> = deflated_eigenvalues(&g).iter().map(|l| l.re).collect();
    roots.sort_by(f64::total_cmp);
    assert_eq!(roots.len(), 2);
    assert!(
        roots[0].abs() < 1e-12 && (roots[1] - 1.0 / 3.0).abs() < 1e-12,
        "{roots:?}"
    );
    // Away from K = 0 nothing is left out.
    assert_eq!(deciding_eigenvalues(&g, 0.5).len(), 3);
}

#[test]
fn energy_error_bounds_of_symplectic_euler_are_the_closed_form_extremes() {
    // Q = Ω²x² − Ω²xv + v² is conserved; E = (Ω²x² + v²)/2. On the ellipse
    // through q₀ = (1, 0) (Q = Ω², E₀ = Ω²/2), E/E₀ ranges over the generalised
    // eigenvalues μ of E w.r.t. Q (det(E − μQ) = 0 ⇒ 1/2 − μ = ±μΩ/2, so
    // μ = 1/(2(1 ± Ω/2))) times Q₀/E₀ = 2: E/E₀ − 1 = 1/(1 ± Ω/2) − 1.
    let omega: f64 = 0.5;
    let w2 = omega * omega;
    let q = [[w2, -0.5 * w2], [-0.5 * w2, 1.0]];
    let e = [[0.5 * w2, 0.0], [0.0, 0.5]];
    let (lo, hi) = steplab::analysis::internals::energy_error_bounds(&q, &e, [1.0, 0.0]);
    let (want_lo, want_hi) = (
        1.0 / (1.0 + omega / 2.0) - 1.0,
        1.0 / (1.0 - omega / 2.0) - 1.0,
    );
    assert!((lo - want_lo).abs() < 1e-14, "{lo} vs {want_lo}");
    assert!((hi - want_hi).abs() < 1e-14, "{hi} vs {want_hi}");
}

/// `det` of a 2×2 matrix.
fn det2(m: &[[f64; 2]; 2]) -> f64 {
    m[0][0] * m[1][1] - m[0][1] * m[1][0]
}
