//! The families beyond the notes, against the literature and against
//! independent derivations: G assembled from each method's defining linear
//! equations (not from the step code), closed forms for ρ∞, stability
//! thresholds and stability polynomials, and observed orders.

use crate::common::{mat_mul, root, solve_dense, spectral_radius_at};
use num_complex::Complex64;
use steplab::analysis::{
    BuiltinSweep, Grid, Interval, Limit, LimitOptions, amplification_matrix, limits, rho_infinity,
    spectrum, sweep,
};
use steplab::method::{Alpha, Integrator, Method};
use steplab::scene::{BuiltinScene, Oscillator};

fn m(spec: &str) -> Method {
    spec.parse().unwrap()
}

fn assert_close_matrix(spec: &str, got: &[Vec<f64>], want: &[Vec<f64>], tol: f64) {
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        for (j, (a, b)) in g.iter().zip(w).enumerate() {
            assert!(
                (a - b).abs() <= tol * b.abs().max(1.0),
                "{spec}: G[{i}][{j}] = {a}, textbook {b}"
            );
        }
    }
}

/// The α family's G from Chung and Hulbert's equations on `a = −Ω²x − δv`
/// (Δt = 1), solved as the linear system in `(x₊, v₊, a₊)`:
/// x₊ − β a₊ = x + v + (1/2 − β) a,  v₊ − γ a₊ = v + (1 − γ) a,
/// (1 − α_m) a₊ + (1 − α_f)(Ω² x₊ + δ v₊) = −α_m a − α_f (Ω² x + δ v).
fn alpha_textbook(alpha: &Alpha, w: f64, d: f64) -> Vec<Vec<f64>> {
    let Alpha {
        alpha_m: am,
        alpha_f: af,
        beta: b,
        gamma: g,
        ..
    } = *alpha;
    let k = w * w;
    let l = vec![
        vec![1.0, 0.0, -b],
        vec![0.0, 1.0, -g],
        vec![(1.0 - af) * k, (1.0 - af) * d, 1.0 - am],
    ];
    let r = vec![
        vec![1.0, 1.0, 0.5 - b],
        vec![0.0, 1.0, 1.0 - g],
        vec![-af * k, -af * d, -am],
    ];
    solve_dense(&l, &r)
}

#[test]
fn alpha_family_g_equals_the_textbook_equations() {
    for spec in [
        "generalized-alpha:rho=0",
        "generalized-alpha:rho=0.5",
        "generalized-alpha:rho=0.8",
        "generalized-alpha:rho=1",
        "hht-alpha:alpha=-1/3",
        "hht-alpha:alpha=-0.1",
        "wbz-alpha:alpha=-0.3",
    ] {
        let Method::Alpha(alpha) = m(spec) else {
            panic!("{spec} is an α method")
        };
        for (w, d) in [(0.3, 0.0), (1.0, 0.2), (4.0, 1.5), (30.0, 0.0)] {
            let g = amplification_matrix(&m(spec), w, d).unwrap();
            assert_eq!(g.size(), 3, "{spec}: state (x, v, a)");
            assert_close_matrix(spec, &g.rows(), &alpha_textbook(&alpha, w, d), 1e-12);
        }
    }
}

#[test]
fn generalized_alpha_reaches_rho_infinity_and_is_second_order_and_unconditionally_stable() {
    for r in [0.0, 0.5, 0.8, 1.0] {
        let method = m(&format!("generalized-alpha:rho={r}"));
        // Chung–Hulbert: the three roots meet at −ρ∞ as Ω → ∞.
        assert!(
            (rho_infinity(&method) - r).abs() < 1e-10,
            "ρ∞ = {r}: got {}",
            rho_infinity(&method)
        );
        // ρ approaches ρ∞ from above, slowly (like Ω^(−2/3)).
        let at_1e4 = spectral_radius_at(&method, 1e4, 0.0);
        assert!(
            at_1e4 >= r - 1e-9 && at_1e4 - r < 0.05,
            "ρ∞ = {r}: ρ(1e4) = {at_1e4}"
        );
        for k in 0..=80 {
            let w = 10f64.powf(-4.0 + 0.15 * k as f64);
            let rho = spectral_radius_at(&method, w, 0.0);
            assert!(rho <= 1.0 + 1e-12, "ρ∞ = {r}: ρ({w}) = {rho}");
        }
        let l = limits(&method, &LimitOptions::default());
        assert_eq!(l.omega_stable, Limit::Unbounded, "ρ∞ = {r}");
        assert_eq!(l.delta_stable, Limit::Unbounded, "ρ∞ = {r}");
    }
}

#[test]
fn hht_and_wbz_rho_infinity_is_one_plus_a_over_one_minus_a() {
    for a in [-1.0 / 3.0, -0.25, -0.1, -0.05] {
        let expected = (1.0 + a) / (1.0 - a);
        for family in ["hht-alpha", "wbz-alpha"] {
            let method = m(&format!("{family}:alpha={a}"));
            let got = rho_infinity(&method);
            assert!(
                (got - expected).abs() < 1e-10,
                "{family} α = {a}: ρ∞ = {got}, theory {expected}"
            );
        }
    }
}

#[test]
fn the_spurious_root_at_rest_is_minus_alpha_m_over_one_minus_alpha_m() {
    // At K = 0, δ = 0 the balance reads (1 − α_m)·a₊ + α_m·a = 0.
    for spec in [
        "generalized-alpha:rho=0.8",
        "generalized-alpha:rho=0.2",
        "wbz-alpha:alpha=-0.2",
    ] {
        let Method::Alpha(alpha) = m(spec) else {
            unreachable!()
        };
        let s = spectrum(&m(spec), 0.0, 0.0).unwrap();
        let expected = -alpha.alpha_m / (1.0 - alpha.alpha_m);
        assert_eq!(s.spurious.len(), 1, "{spec}");
        assert!(
            (s.spurious[0].re - expected).abs() < 1e-14,
            "{spec}: {:?}",
            s.spurious
        );
    }
    // So δ_monotone is 0 exactly when α_m > 0, i.e. ρ∞ > 1/2: both sides.
    let monotone = |r: f64| {
        limits(
            &m(&format!("generalized-alpha:rho={r}")),
            &LimitOptions::default(),
        )
        .delta_monotone
    };
    assert_eq!(monotone(0.6), Limit::Finite(0.0));
    assert!(matches!(monotone(0.4), Limit::Finite(d) if d > 0.5));
}

#[test]
fn wilson_theta_is_unconditionally_stable_from_one_plus_root_three_over_two() {
    // Wilson θ: unconditionally stable for θ ≥ (1 + √3)/2 ≈ 1.366 (Bathe & Wilson 1973).
    let threshold = (1.0 + 3f64.sqrt()) / 2.0;
    let below = m(&format!("wilson-theta:theta={}", threshold - 0.005));
    let above = m(&format!("wilson-theta:theta={}", threshold + 0.005));
    assert!(
        rho_infinity(&below) > 1.0 + 1e-6,
        "θ below the threshold: ρ∞ = {}",
        rho_infinity(&below)
    );
    assert!(
        rho_infinity(&above) <= 1.0,
        "θ above: ρ∞ = {}",
        rho_infinity(&above)
    );
    // θ = 1 is Newmark's linear acceleration method: Ω < 2√3.
    let l = limits(&m("wilson-theta:theta=1"), &LimitOptions::default());
    let w = l.omega_stable.value().unwrap();
    assert!((w - 2.0 * 3f64.sqrt()).abs() < 1e-9 * w, "{w}");
}

#[test]
fn bathe_g_equals_its_two_sub_steps_and_annihilates_stiff_modes() {
    // Trapezoidal half step then the three-point backward formula, assembled
    // as linear systems in (x, v) with Δt = 1, on a = −Ω²x − δv.
    for (w, d) in [(0.5, 0.0), (2.0, 0.3), (10.0, 1.0)] {
        let k = w * w;
        let h = 0.25; // Δt/4: the trapezoidal rule over Δt/2
        let half = solve_dense(
            &[vec![1.0, -h], vec![h * k, 1.0 + h * d]],
            &[vec![1.0, h], vec![-h * k, 1.0 - h * d]],
        );
        // 3x₊ = v₊ + 4x_½ − x and 3v₊ = a₊ + 4v_½ − v with a₊ = −k x₊ − d v₊.
        let l = vec![vec![3.0, -1.0], vec![k, 3.0 + d]];
        let mut r = vec![vec![0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                r[i][j] = 4.0 * half[i][j] - if i == j { 1.0 } else { 0.0 };
            }
        }
        let g = solve_dense(&l, &r);
        let got = amplification_matrix(&m("bathe"), w, d).unwrap().rows();
        assert_close_matrix("bathe", &got, &g, 1e-12);
    }
    assert!(rho_infinity(&m("bathe")) < 1e-8);
    assert_eq!(
        limits(&m("bathe"), &LimitOptions::default()).omega_stable,
        Limit::Unbounded
    );
}

#[test]
fn bdf2_g_is_the_two_step_formula_and_its_monotone_limit_is_one_half() {
    // 3/2 q₊ − 2q + 1/2 q₋ = A q₊ on q = (x, v), state (x, v, x₋, v₋).
    let (w, d) = (0.7, 0.4);
    let l = vec![vec![1.5, -1.0], vec![w * w, 1.5 + d]];
    let now = solve_dense(&l, &[vec![2.0, 0.0], vec![0.0, 2.0]]);
    let back = solve_dense(&l, &[vec![-0.5, 0.0], vec![0.0, -0.5]]);
    let want = vec![
        vec![now[0][0], now[0][1], back[0][0], back[0][1]],
        vec![now[1][0], now[1][1], back[1][0], back[1][1]],
        vec![1.0, 0.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0, 0.0],
    ];
    let got = amplification_matrix(&m("bdf2"), w, d).unwrap().rows();
    assert_close_matrix("bdf2", &got, &want, 1e-13);
    // At K = 0 the velocity's roots solve (3/2 + δ)ζ² − 2ζ + 1/2 = 0: real while 1 − 2δ ≥ 0.
    let l = limits(&m("bdf2"), &LimitOptions::default());
    assert!((l.delta_monotone.value().unwrap() - 0.5).abs() < 1e-9);
    assert_eq!(l.omega_stable, Limit::Unbounded);
    assert!(rho_infinity(&m("bdf2")) < 1e-8, "BDF2 is L-stable");
}

#[test]
fn velocity_verlet_equals_central_difference_without_damping_only() {
    for w in [0.1, 1.0, 1.9, 2.5] {
        let vv = amplification_matrix(&m("velocity-verlet"), w, 0.0).unwrap();
        let cd = amplification_matrix(&m("central-difference"), w, 0.0).unwrap();
        assert!(vv.max_difference(&cd) <= 1e-15 * vv.max_abs(), "Ω = {w}");
    }
    // With damping: velocity Verlet kicks with the old velocity, central difference is implicit in v₊.
    let vv = amplification_matrix(&m("velocity-verlet"), 1.0, 0.5).unwrap();
    let cd = amplification_matrix(&m("central-difference"), 1.0, 0.5).unwrap();
    assert!(vv.max_difference(&cd) > 1e-3);
    // Pure damping, closed form: velocity Verlet multiplies v by (1 − δ/2)² ≥ 0, stable to δ = 4.
    let l = limits(&m("velocity-verlet"), &LimitOptions::default());
    assert!((l.delta_stable.value().unwrap() - 4.0).abs() < 1e-9);
    assert!((l.delta_monotone.value().unwrap() - 4.0).abs() < 1e-9);
    // Position Verlet and the adjoint symplectic Euler: v ← (1 − δ)v.
    for spec in ["position-verlet", "symplectic-euler-b"] {
        let l = limits(&m(spec), &LimitOptions::default());
        assert!(
            (l.delta_stable.value().unwrap() - 2.0).abs() < 1e-9,
            "{spec}"
        );
        assert!(
            (l.delta_monotone.value().unwrap() - 1.0).abs() < 1e-9,
            "{spec}"
        );
    }
}

#[test]
fn stormer_two_step_limit_equals_leapfrogs_and_its_g_is_the_recurrence() {
    let l = limits(&m("stormer-verlet"), &LimitOptions::default());
    let w = l.omega_stable.value().unwrap();
    assert!((w - 2.0).abs() < 1e-11, "{w}");
    // x₊ = (2 − Ω²)x − x₋ on (x_n, x_{n−1}).
    let g = amplification_matrix(&m("stormer-verlet"), 1.3, 0.0).unwrap();
    assert_close_matrix(
        "stormer",
        &g.rows(),
        &[vec![2.0 - 1.69, -1.0], vec![1.0, 0.0]],
        1e-15,
    );
}

#[test]
fn gauss_methods_keep_modulus_one_up_to_omega_1e8() {
    for spec in ["implicit-midpoint", "gauss-legendre-2"] {
        for k in 0..=60 {
            let w = 10f64.powf(-3.0 + 11.0 * k as f64 / 60.0);
            let s = spectrum(&m(spec), w, 0.0).unwrap();
            for l in &s.eigenvalues {
                let modulus = Complex64::new(l.re, l.im).norm();
                assert!(
                    (modulus - 1.0).abs() < 1e-13,
                    "{spec} at Ω = {w}: |λ| = {modulus}"
                );
            }
        }
    }
}

#[test]
fn gauss_legendre_2_is_the_4_4_pade_approximant() {
    // R(z) = (1 + z/2 + z²/12)/(1 − z/2 + z²/12): its eigenvalues at z = ±iΩ.
    for w in [0.3, 1.0, 3.0] {
        let z = Complex64::new(0.0, w);
        let pade = (1.0 + z / 2.0 + z * z / 12.0) / (1.0 - z / 2.0 + z * z / 12.0);
        let s = spectrum(&m("gauss-legendre-2"), w, 0.0).unwrap();
        let l = Complex64::new(s.eigenvalues[0].re, s.eigenvalues[0].im);
        assert!((l - pade).norm() < 1e-13, "Ω = {w}: {l} vs {pade}");
    }
}

/// Three-stage Gauss–Legendre from a file (the coupled solve's general
/// small path: three stages per component on the stack): its stability
/// function is the (3,3) Padé approximant of `e^z`, so `G`'s eigenvalues are
/// `R(z)` at the eigenvalues `z = −δ/2 ± i√(Ω² − δ²/4)` of `A` (Δt = 1) —
/// undamped and damped, in the sweep's lanes as in `eig`.
#[test]
fn gauss_legendre_3_from_a_file_is_the_6_6_pade_approximant() {
    let r = 15f64.sqrt();
    let file = crate::support::temp_file(
        "gauss-legendre-3.toml",
        &format!(
            "name = \"gauss-legendre-3\"\norder = 6\n\
             a = [[{:?}, {:?}, {:?}], [{:?}, {:?}, {:?}], [{:?}, {:?}, {:?}]]\n\
             b = [\"5/18\", \"4/9\", \"5/18\"]\nc = [{:?}, 0.5, {:?}]\n",
            5.0 / 36.0,
            2.0 / 9.0 - r / 15.0,
            5.0 / 36.0 - r / 30.0,
            5.0 / 36.0 + r / 24.0,
            2.0 / 9.0,
            5.0 / 36.0 - r / 24.0,
            5.0 / 36.0 + r / 30.0,
            2.0 / 9.0 + r / 15.0,
            5.0 / 36.0,
            0.5 - r / 10.0,
            0.5 + r / 10.0,
        ),
    );
    let gl3 = m(&format!("rk:{}", file.display()));
    let pade = |z: Complex64| {
        let p = |z: Complex64| 1.0 + z / 2.0 + z * z / 10.0 + z * z * z / 120.0;
        p(z) / p(-z)
    };
    let points = [
        (0.3, 0.0),
        (1.0, 0.0),
        (3.0, 0.0),
        (30.0, 0.0),
        (2.0, 1.0),
        (5.0, 3.0),
    ];
    assert_stability_function("gauss-legendre-3", &gl3, &points, &pade, 1e-12);
}

/// At each underdamped `(Ω, δ)`: `G`'s two eigenvalues are `R(z)` and
/// `R(z̄)` (in either order, to `tol`) at the eigenvalues
/// `z = −δ/2 ± i√(Ω² − δ²/4)` of `A` (Δt = 1), and both sweep kernels
/// (points, and counts on a row of 8 lanes from that Ω) give `eig`'s classes.
fn assert_stability_function(
    name: &str,
    method: &Method,
    points: &[(f64, f64)],
    r: &dyn Fn(Complex64) -> Complex64,
    tol: f64,
) {
    for &(w, d) in points {
        let s = spectrum(method, w, d).unwrap();
        let z = Complex64::new(-d / 2.0, (w * w - d * d / 4.0).sqrt());
        let want = r(z);
        for l in &s.eigenvalues[..2] {
            let l = Complex64::new(l.re, l.im);
            let error = (l - want).norm().min((l - want.conj()).norm());
            assert!(error < tol, "{name} at Ω = {w}, δ = {d}: {l} vs {want}");
        }
        let grid = Grid {
            omega: Interval { lo: w, hi: w + 7.0 },
            delta: Interval { lo: d, hi: d },
            resolution: 8,
        };
        let mut counts = [0u64; 3];
        for p in sweep(method, &grid, 1e-12) {
            let class = spectrum(method, p.omega, d).unwrap().class;
            assert_eq!(p.class, Ok(class), "{name} at Ω = {}, δ = {d}", p.omega);
            counts[class as usize] += 1;
        }
        // Through the built-in dispatch: generic over `Method`, the count
        // kernels would be compiled again here with every method inside.
        let c = BuiltinSweep {
            grid: &grid,
            tol: 1e-12,
            row_done: &|| {},
        }
        .counts(method);
        assert_eq!(
            [c.unstable, c.stable_oscillating, c.stable_monotone],
            counts,
            "{name} at δ = {d}"
        );
    }
}

/// Tableau files of one and two sequential stages (the step's fixed-count
/// paths) against their stability functions `R(z)` at the eigenvalues
/// `z = −δ/2 ± i√(Ω² − δ²/4)` of `A` (Δt = 1): forward Euler `1 + z`,
/// Heun `1 + z + z²/2`, backward Euler `1/(1 − z)`, and the two-stage SDIRK
/// with `γ = 1 − 1/√2`, `(1 + (1 − 2γ)z)/(1 − γz)²`; and the sweep's
/// kernels give `eig`'s classes on a row of lanes.
#[test]
fn sequential_tableaux_of_one_and_two_stages_have_their_stability_functions() {
    let gamma = 1.0 - 0.5f64.sqrt();
    type Stability = Box<dyn Fn(Complex64) -> Complex64>;
    let cases: [(&str, String, Stability); 4] = [
        (
            "forward-euler-file",
            "a = [[0]]\nb = [1]\nc = [0]\n".into(),
            Box::new(|z| 1.0 + z),
        ),
        (
            "heun-file",
            "a = [[0, 0], [1, 0]]\nb = [0.5, 0.5]\nc = [0, 1]\n".into(),
            Box::new(|z| 1.0 + z + z * z / 2.0),
        ),
        (
            "backward-euler-file",
            "a = [[1]]\nb = [1]\nc = [1]\n".into(),
            Box::new(|z| 1.0 / (1.0 - z)),
        ),
        (
            "sdirk2-file",
            format!(
                "a = [[{gamma:?}, 0], [{:?}, {gamma:?}]]\nb = [{:?}, {gamma:?}]\nc = [{gamma:?}, 1]\n",
                1.0 - gamma,
                1.0 - gamma
            ),
            Box::new(move |z| {
                (1.0 + (1.0 - 2.0 * gamma) * z) / ((1.0 - gamma * z) * (1.0 - gamma * z))
            }),
        ),
    ];
    for (name, text, stability) in cases {
        let file = crate::support::temp_file(
            &format!("{name}.toml"),
            &format!("name = \"{name}\"\n{text}"),
        );
        let method = m(&format!("rk:{}", file.display()));
        let points = [(0.3, 0.0), (1.0, 0.0), (1.9, 0.5), (3.0, 1.0)];
        assert_stability_function(name, &method, &points, &*stability, 1e-13);
    }
}

/// `2×2` matrices of one drift and one kick on `x'' = −Ω²x` (Δt = 1).
fn splitting_matrix(drift: &[f64], kick: &[f64], w: f64) -> Vec<Vec<f64>> {
    let mut g = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
    for (a, b) in drift.iter().zip(kick) {
        g = mat_mul(&[vec![1.0, *a], vec![0.0, 1.0]], &g);
        g = mat_mul(&[vec![1.0, 0.0], vec![-b * w * w, 1.0]], &g);
    }
    g
}

#[test]
fn fourth_order_compositions_have_their_matrix_products_limit() {
    let theta = 1.0 / (2.0 - 2f64.cbrt());
    let fr_drift = [
        theta / 2.0,
        (1.0 - theta) / 2.0,
        (1.0 - theta) / 2.0,
        theta / 2.0,
    ];
    let fr_kick = [theta, 1.0 - 2.0 * theta, theta, 0.0];
    // |tr G| = 2 is where the pair leaves the unit circle: the first crossing.
    let half_trace = |w: f64| {
        let g = splitting_matrix(&fr_drift, &fr_kick, w);
        (g[0][0] + g[1][1]).abs() / 2.0 - 1.0
    };
    let expected = root(half_trace, 1.0, 1.6);
    for spec in [
        "forest-ruth",
        "yoshida4",
        "partitioned:examples/methods/forest-ruth.toml",
    ] {
        let w = limits(&m(spec), &LimitOptions::default())
            .omega_stable
            .value()
            .unwrap();
        assert!((w - expected).abs() < 1e-10, "{spec}: {w} vs {expected}");
    }
    let g = amplification_matrix(&m("forest-ruth"), 0.9, 0.0)
        .unwrap()
        .rows();
    assert_close_matrix(
        "forest-ruth",
        &g,
        &splitting_matrix(&fr_drift, &fr_kick, 0.9),
        1e-14,
    );
}

/// One move of a splitting on `x'' = −Ω²x` (Δt = 1): a drift `x += a·v`
/// or a kick `v −= b·Ω²·x`.
enum Move {
    Drift(f64),
    Kick(f64),
}

/// `G` of a sequence of moves, the first applied first.
fn moves_matrix(moves: &[Move], w: f64) -> Vec<Vec<f64>> {
    moves
        .iter()
        .fold(vec![vec![1.0, 0.0], vec![0.0, 1.0]], |g, m| {
            let step = match *m {
                Move::Drift(a) => vec![vec![1.0, a], vec![0.0, 1.0]],
                Move::Kick(b) => vec![vec![1.0, 0.0], vec![-b * w * w, 1.0]],
            };
            mat_mul(&step, &g)
        })
}

/// The three higher-order splittings as their papers write them: Yoshida's
/// (1990) seven leapfrogs of solution A, PEFRL's (Omelyan, Mryglod and
/// Folk 2002, eq. 20) nine moves, Blanes and Moan's (2002, Table 3) SRKN6b
/// of thirteen. The built-in step is that product, and its Ω limit is the
/// first Ω where |tr G| = 2 (det G = 1: the pair leaves the unit circle).
#[test]
#[allow(clippy::excessive_precision)] // the papers' digits as published
fn higher_order_splittings_are_their_papers_products() {
    use Move::{Drift, Kick};
    let (w1, w2, w3) = (-1.17767998417887, 0.235573213359357, 0.784513610477560);
    let w0 = 1.0 - 2.0 * (w1 + w2 + w3);
    let yoshida6: Vec<Move> = [w3, w2, w1, w0, w1, w2, w3]
        .iter()
        .flat_map(|&w| [Kick(w / 2.0), Drift(w), Kick(w / 2.0)])
        .collect();
    let (xi, lambda, chi) = (
        0.1786178958448091,
        -0.2123418310626054,
        -0.06626458266981849,
    );
    let pefrl = vec![
        Drift(xi),
        Kick((1.0 - 2.0 * lambda) / 2.0),
        Drift(chi),
        Kick(lambda),
        Drift(1.0 - 2.0 * (chi + xi)),
        Kick(lambda),
        Drift(chi),
        Kick((1.0 - 2.0 * lambda) / 2.0),
        Drift(xi),
    ];
    let (a1, a2) = (0.245298957184271, 0.604872665711080);
    let a3 = 0.5 - (a1 + a2);
    let (b1, b2, b3) = (0.0829844064174052, 0.396309801498368, -0.0390563049223486);
    let b4 = 1.0 - 2.0 * (b1 + b2 + b3);
    let srkn6b = vec![
        Kick(b1),
        Drift(a1),
        Kick(b2),
        Drift(a2),
        Kick(b3),
        Drift(a3),
        Kick(b4),
        Drift(a3),
        Kick(b3),
        Drift(a2),
        Kick(b2),
        Drift(a1),
        Kick(b1),
    ];
    for (spec, moves) in [
        ("yoshida6", yoshida6),
        ("pefrl", pefrl),
        ("blanes-moan-srkn6b", srkn6b),
    ] {
        for w in [0.3, 0.9, 2.0] {
            let g = amplification_matrix(&m(spec), w, 0.0).unwrap().rows();
            assert_close_matrix(spec, &g, &moves_matrix(&moves, w), 1e-13);
        }
        let half_trace = |w: f64| {
            let g = moves_matrix(&moves, w);
            (g[0][0] + g[1][1]).abs() / 2.0 - 1.0
        };
        let first = (1..)
            .map(|k| k as f64 * 0.01)
            .find(|&w| half_trace(w) > 0.0)
            .unwrap();
        let expected = root(half_trace, first - 0.01, first);
        let found = limits(&m(spec), &LimitOptions::default())
            .omega_stable
            .value()
            .unwrap();
        assert!(
            (found - expected).abs() < 1e-9 * expected,
            "{spec}: {found} vs {expected}"
        );
    }
}

#[test]
fn tableau_files_reproduce_the_built_in_methods() {
    for (file, builtin) in [
        ("rk:examples/methods/rk4.toml", "rk4"),
        (
            "rk:examples/methods/gauss-legendre-2.toml",
            "gauss-legendre-2",
        ),
        (
            "partitioned:examples/methods/forest-ruth.toml",
            "forest-ruth",
        ),
    ] {
        for (w, d) in [(0.5, 0.0), (1.7, 0.3), (2.5, 2.0)] {
            let a = amplification_matrix(&m(file), w, d).unwrap();
            let b = amplification_matrix(&m(builtin), w, d).unwrap();
            assert!(
                a.max_difference(&b) <= 1e-14 * b.max_abs().max(1.0),
                "{file} at ({w}, {d})"
            );
        }
    }
}

#[test]
fn dormand_prince_5_limit_is_where_its_stability_polynomial_leaves_the_circle() {
    // Hairer–Nørsett–Wanner: R(z) = Σ_{k≤5} z^k/k! + z⁶/600.
    let r = |y: f64| {
        let z = Complex64::new(0.0, y);
        let mut sum = Complex64::new(0.0, 0.0);
        let mut term = Complex64::new(1.0, 0.0);
        for k in 0..=5 {
            if k > 0 {
                term = term * z / k as f64;
            }
            sum += term;
        }
        // Stable means ρ ≤ 1 + tol (tol = 1e-12): the limit is that level's crossing.
        (sum + z.powu(6) / 600.0).norm() - 1.0 - 1e-12
    };
    let expected = root(r, 0.9, 1.1);
    let w = limits(
        &m("rk:examples/methods/dormand-prince-5.toml"),
        &LimitOptions::default(),
    )
    .omega_stable
    .value()
    .unwrap();
    assert!((w - expected).abs() < 1e-10 * expected, "{w} vs {expected}");
}

#[test]
fn observed_orders_of_the_new_methods_equal_the_theory() {
    let scene = BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0));
    for (spec, order) in [
        ("generalized-alpha:rho=0.8", 2.0),
        ("hht-alpha:alpha=-0.1", 2.0),
        ("wbz-alpha:alpha=-0.1", 2.0),
        ("wilson-theta:theta=1.4", 2.0),
        ("bathe", 2.0),
        ("implicit-midpoint", 2.0),
        ("gauss-legendre-2", 4.0),
        ("bdf2", 2.0),
        ("velocity-verlet", 2.0),
        ("position-verlet", 2.0),
        ("symplectic-euler-b", 1.0),
        ("stormer-verlet", 2.0),
        ("forest-ruth", 4.0),
        ("yoshida4", 4.0),
        ("rk:examples/methods/ralston3.toml", 3.0),
        ("rk:examples/methods/dormand-prince-5.toml", 5.0),
    ] {
        let c = scene.convergence(&m(spec));
        let observed = c.order.unwrap();
        assert!(
            (observed - order).abs() < 0.1,
            "{spec}: observed {observed}, theory {order}"
        );
    }
}

#[test]
fn file_methods_declare_what_their_conditions_give() {
    for (file, order) in [
        ("rk:examples/methods/rk4.toml", 4),
        ("rk:examples/methods/ralston3.toml", 3),
        ("rk:examples/methods/dormand-prince-5.toml", 5),
        ("rk:examples/methods/gauss-legendre-2.toml", 4),
    ] {
        let Method::Tableau(t) = m(file) else {
            panic!("{file}")
        };
        assert_eq!(t.order_from_conditions(), order, "{file}");
        assert_eq!(m(file).info().order, Some(order));
    }
    let Method::Tableau(gl) = m("gauss-legendre-2") else {
        unreachable!()
    };
    assert!(gl.is_symplectic());
    let Method::Tableau(rk4) = m("rk:examples/methods/rk4.toml") else {
        unreachable!()
    };
    assert!(!rk4.is_symplectic());
}
