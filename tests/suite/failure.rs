//! Where methods fail, on real motion: the step code itself (start, cached
//! accelerations, observe) run for many steps just inside and just outside
//! each predicted limit.

use steplab::analysis::{Limit, LimitOptions, amplification_matrix, limits};
use steplab::method::{Integrator, Method};
use steplab::model::LinearForce;

/// Energy-like size of the observed state: (v² + K·x²)/2, or v²/2 when K = 0.
fn run(method: &Method, k: f64, d: f64, dt: f64, steps: usize) -> Vec<(f64, f64)> {
    let force = LinearForce::spring(k, d);
    let mut s = method.start(&force, 1.0, 1.0, 0.0, dt);
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        method.step(&force, &mut s, dt).unwrap();
        out.push(method.observe(&force, &s, dt));
    }
    out
}

fn energy(k: f64, (x, v): (f64, f64)) -> f64 {
    0.5 * (v * v + k * x * x)
}

fn window_max(e: &[f64]) -> f64 {
    e.iter().copied().fold(0.0, f64::max)
}

/// Steps for ρⁿ to grow by about e^{60}, within [400, 200 000].
fn steps_for(rho: f64) -> usize {
    ((60.0 / rho.ln()).ceil() as usize).clamp(400, 200_000)
}

fn assert_bounded(name: &str, e: &[f64]) {
    let n = e.len();
    let first = window_max(&e[..n / 10]);
    let last = window_max(&e[n - n / 10..]);
    assert!(e.iter().all(|x| x.is_finite()), "{name}: not finite");
    assert!(
        last <= 1.05 * first,
        "{name}: energy grows inside the limit ({first} → {last})"
    );
}

/// The measured growth rate of the energy over the second half equals ρ(G)²ⁿ.
fn assert_grows_as_predicted(name: &str, e: &[f64], rho: f64) {
    let n = e.len();
    let w = 64.min(n / 8);
    let (a, b) = (n / 2, n - w);
    let rate = (window_max(&e[b..b + w]) / window_max(&e[a..a + w])).ln() / (2.0 * (b - a) as f64);
    assert!(rho > 1.0, "{name}: outside the limit ρ must exceed 1");
    assert!(
        (rate / rho.ln() - 1.0).abs() < 0.02,
        "{name}: energy grows as e^(2·{rate}·n), theory ρ = {rho} gives e^(2·{}·n)",
        rho.ln()
    );
}

fn rho_at(method: &Method, omega: f64, delta: f64) -> f64 {
    amplification_matrix(method, omega, delta)
        .unwrap()
        .spectral_radius()
}

#[test]
fn oscillator_just_inside_stays_bounded_and_just_outside_grows_as_rho_n() {
    let k = 4.0; // √K = 2, so Δt = Ω/2.
    let mut tested = 0;
    for method in Method::builtin() {
        let Limit::Finite(limit) = limits(&method, &LimitOptions::default()).omega_stable else {
            continue;
        };
        if limit == 0.0 {
            continue;
        }
        let name = method.name();
        let inside = run(&method, k, 0.0, 0.995 * limit / 2.0, 100_000);
        assert_bounded(
            &format!("{name} at 0.995·Ω_crit"),
            &inside.iter().map(|s| energy(k, *s)).collect::<Vec<_>>(),
        );
        let rho = rho_at(&method, 1.005 * limit, 0.0);
        let outside = run(&method, k, 0.0, 1.005 * limit / 2.0, steps_for(rho));
        assert_grows_as_predicted(
            &format!("{name} at 1.005·Ω_crit"),
            &outside.iter().map(|s| energy(k, *s)).collect::<Vec<_>>(),
            rho,
        );
        tested += 1;
    }
    assert_eq!(
        tested, 22,
        "rk3, rk4, symplectic-euler, leapfrog, central-difference, linear-acceleration, fox-goodwin, \
         numerov, stormer-cowell4, velocity-verlet, position-verlet, symplectic-euler-b, stormer-verlet, forest-ruth, yoshida4, \
         yoshida6, pefrl, blanes-moan-srkn6b, nystrom4, dopri5, dop853, bs3"
    );
}

#[test]
fn forward_euler_grows_at_every_step_size() {
    // ρ = √(1 + Ω²): unconditionally unstable, even at Ω = 0.01.
    let fe: Method = "forward-euler".parse().unwrap();
    for omega in [0.01f64, 0.1, 1.0] {
        let rho = (1.0 + omega * omega).sqrt();
        let e: Vec<f64> = run(&fe, 1.0, 0.0, omega, steps_for(rho))
            .iter()
            .map(|s| energy(1.0, *s))
            .collect();
        assert_grows_as_predicted(&format!("forward-euler at Ω = {omega}"), &e, rho);
    }
}

#[test]
fn damping_just_inside_decays_and_just_outside_grows() {
    let d = 2.0; // Δt = δ/2.
    let mut tested = 0;
    for method in Method::builtin() {
        let l = limits(&method, &LimitOptions::default());
        let name = method.name();
        if let Limit::Finite(limit) = l.delta_stable {
            let kinetic = |s: &(f64, f64)| 0.5 * s.1 * s.1;
            let inside: Vec<f64> = run(&method, 0.0, d, 0.995 * limit / 2.0, 20_000)
                .iter()
                .map(kinetic)
                .collect();
            assert_bounded(&format!("{name} at 0.995·δ_stable"), &inside);
            let rho = rho_at(&method, 0.0, 1.005 * limit);
            let outside: Vec<f64> = run(&method, 0.0, d, 1.005 * limit / 2.0, steps_for(rho))
                .iter()
                .map(kinetic)
                .collect();
            assert_grows_as_predicted(&format!("{name} at 1.005·δ_stable"), &outside, rho);
            tested += 1;
        }
        // The sign argument holds for one decaying mode; a carried state mixes several.
        if let (Limit::Finite(limit), 2) = (l.delta_monotone, method.state_size())
            && limit > 0.0
        {
            // Monotone: the velocity decays without changing sign.
            let v_in: Vec<f64> = run(&method, 0.0, d, 0.995 * limit / 2.0, 40)
                .iter()
                .map(|s| s.1)
                .collect();
            assert!(
                v_in.iter().all(|v| *v >= 0.0) && v_in[0] > 0.0,
                "{name}: velocity changes sign inside δ_monotone"
            );
            assert!(
                v_in.windows(2).all(|w| w[1] <= w[0]),
                "{name}: not monotone inside δ_monotone"
            );
            let v_out: Vec<f64> = run(&method, 0.0, d, 1.005 * limit / 2.0, 40)
                .iter()
                .map(|s| s.1)
                .collect();
            // Beyond: the velocity flips sign (r < 0) or grows (r > 1, RK4, whose R(−δ) > 0 everywhere).
            let flips = v_out.iter().any(|v| *v < 0.0);
            let grows = v_out.windows(2).any(|w| w[1].abs() > w[0].abs());
            assert!(
                flips || grows,
                "{name}: velocity still decays monotonically beyond δ_monotone"
            );
        }
    }
    assert_eq!(
        tested, 21,
        "forward-euler, rk3, rk4, symplectic-euler, leapfrog, numerov, stormer-cowell4, velocity-verlet, position-verlet, \
         symplectic-euler-b, stormer-verlet, forest-ruth, yoshida4, yoshida6, pefrl, \
         blanes-moan-srkn6b, nystrom4, dopri5, dop853, bs3"
    );
}

/// A coupled two-stage tableau whose Newton matrix is exactly singular:
/// with `A = [[1/2, 1/2], [1/2, 1/2]]` (`A² = A`, eigenvalues 0 and 1) each
/// component's matrix is `I + (Δt·D + Δt²·K)·A`, singular where
/// `Δt·D + Δt²·K = −1`. There the step is an error (`Singular`) from every
/// start, also from rest and from `x = 1`, where the solve is 0/0 (NaN, which
/// a norm built with `max` passes over), not from `v = 1` only (±∞); just
/// beside it, at −1/2, `I − A/2` is regular and the step succeeds.
#[test]
fn a_singular_coupled_newton_system_is_an_error_not_a_nan_state() {
    use steplab::method::{State, Structure, Tableau};
    use steplab::model::{DVector, Force, StepError};
    let tableau = Tableau {
        name: "singular".into(),
        description: "A = [[1/2, 1/2], [1/2, 1/2]]".into(),
        order: None,
        a: vec![vec![0.5, 0.5], vec![0.5, 0.5]],
        b: vec![0.5, 0.5],
        c: vec![1.0, 1.0],
        b_embedded: None,
        b_stretch: None,
    };
    assert_eq!(tableau.structure(), Structure::FullyImplicit);
    for (x, v) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)] {
        let mut state = State::new(x, v, 0.0);
        let singular = tableau.step(&LinearForce::spring(0.0, -1.0), &mut state, 1.0);
        assert_eq!(singular, Err(StepError::Singular), "from ({x}, {v})");
        let mut state = State::new(x, v, 0.0);
        tableau
            .step(&LinearForce::spring(0.0, -0.5), &mut state, 1.0)
            .expect("I − A/2 is regular");
        assert!(
            state.x.is_finite() && state.v.is_finite(),
            "from ({x}, {v})"
        );
    }
    // The same on eight independent components solved as one block (as a
    // sweep's lanes are): one singular component among regular ones fails
    // the step, as the scalar step does.
    struct Dampers(Vec<f64>);
    impl Force<DVector> for Dampers {
        fn accel(&self, _x: &DVector, v: &DVector, _t: f64) -> DVector {
            DVector(self.0.iter().zip(&v.0).map(|(d, v)| 0.0 - d * v).collect())
        }
        fn solve_linearised(
            &self,
            _x: &DVector,
            _v: &DVector,
            _t: f64,
            _cx: f64,
            cv: f64,
            r: &DVector,
        ) -> Result<DVector, StepError> {
            Ok(DVector(
                self.0
                    .iter()
                    .zip(&r.0)
                    .map(|(d, r)| r / (1.0 + cv * d))
                    .collect(),
            ))
        }
        fn diagonal_jacobians(
            &self,
            x: &DVector,
            _v: &DVector,
            _t: f64,
        ) -> Option<(DVector, DVector)> {
            Some((
                DVector::zeros(x.0.len()),
                DVector(self.0.iter().map(|d| -d).collect()),
            ))
        }
        fn is_linear(&self) -> bool {
            true
        }
    }
    let dampers = Dampers((0..8).map(|l| if l == 3 { -1.0 } else { -0.5 }).collect());
    let mut state = State::new(DVector::zeros(8), DVector::zeros(8), 0.0);
    let singular = tableau.step(&dampers, &mut state, 1.0);
    assert_eq!(singular, Err(StepError::Singular), "component 3 of 8");
}
