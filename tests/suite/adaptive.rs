//! Embedded pairs and adaptive steps, against the theory: the orders of both
//! solutions, the published stability polynomials, the error estimate as the
//! local error of the embedded solution, first-same-as-last costs, tolerance
//! proportionality, and a controller held at the stability limit.

use num_complex::Complex64;
use steplab::analysis::{Limit, LimitOptions};
use steplab::method::{ErrorEstimate, Integrator, Method};
use steplab::model::LinearForce;
use steplab::scene::{
    AdaptiveOptions, BuiltinScene, Orbit, Oscillator, StepRecord, estimate_norm, run, run_adaptive,
};

use crate::common::{root, taylor};
use crate::support::{assert_bad_input, steplab};

fn m(spec: &str) -> Method {
    spec.parse().unwrap()
}

const RK4_EMBEDDED: &str = concat!(
    "rk:",
    env!("CARGO_MANIFEST_DIR"),
    "/examples/methods/rk4-embedded.toml"
);

/// Dormand–Prince 5(4)'s stability polynomial (its fifth-order solution, seven
/// stages): the Taylor polynomial of degree 5 and `z⁶/600` (Hairer–Nørsett–Wanner I, §IV.2).
pub(crate) fn dopri5_r(z: Complex64) -> Complex64 {
    taylor(z, 5) + z.powu(6) / 600.0
}

#[test]
fn dopri5_and_bs3_converge_at_orders_5_and_3_with_fixed_steps() {
    let scene = BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0));
    for (spec, order) in [("dopri5", 5.0), ("bs3", 3.0), (RK4_EMBEDDED, 4.0)] {
        let c = scene.convergence(&m(spec));
        let observed = c.order.unwrap();
        assert!(
            (observed - order).abs() < 0.1,
            "{spec}: observed order {observed}, expected {order}"
        );
    }
}

#[test]
fn the_stability_polynomials_from_the_steps_are_the_published_ones() {
    let opts = LimitOptions::default();
    let finite = |l: Limit| match l {
        Limit::Finite(x) => x,
        other => panic!("{other:?}"),
    };
    // Dormand–Prince: |R(iy)| = 1 first at y ≈ 0.997, R(−x) = −1 at x ≈ 3.307.
    let l = steplab::limits(&m("dopri5"), &opts);
    // |R(iy)| leaves 1 slowly (slope 5e-4): the limit is where ρ passes
    // 1 + tol, the documented meaning of stable, 2e-9 beyond |R| = 1.
    let tol = steplab::analysis::DEFAULT_TOLERANCE;
    let imag = root(
        |y| dopri5_r(Complex64::new(0.0, y)).norm() - 1.0 - tol,
        0.5,
        1.5,
    );
    // R(−x) > 0 along the whole real interval, which ends where R(−x) = +1.
    let real = root(|x| dopri5_r(Complex64::new(-x, 0.0)).norm() - 1.0, 3.0, 3.5);
    assert!((finite(l.omega_stable) - imag).abs() < 1e-9 * imag);
    assert!((finite(l.delta_stable) - real).abs() < 1e-9 * real);
    // R(−δ) > 0 on the whole real interval: monotone wherever stable.
    assert!((finite(l.delta_monotone) - real).abs() < 1e-9 * real);
    // Bogacki–Shampine advances with its third-order solution (b₄ = 0):
    // R = 1 + z + z²/2 + z³/6, stable on the imaginary axis to √3.
    let l = steplab::limits(&m("bs3"), &opts);
    let real = root(
        |x| taylor(Complex64::new(-x, 0.0), 3).norm() - 1.0,
        2.0,
        3.0,
    );
    assert!((finite(l.omega_stable) - 3f64.sqrt()).abs() < 1e-9);
    assert!((finite(l.delta_stable) - real).abs() < 1e-9 * real);
    // RK4 with an embedded pair steps as RK4: 2√2.
    let l = steplab::limits(&m(RK4_EMBEDDED), &opts);
    assert!((finite(l.omega_stable) - 8f64.sqrt()).abs() < 1e-9);
}

/// One step of `h` on `x'' = −x` from (1, 1): the step's `(x₊, v₊)`, its error
/// estimate, and the exact `(cos h + sin h, cos h − sin h)`.
fn one_step(method: &Method, h: f64) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let force = LinearForce::spring(1.0, 0.0);
    let mut state = method.start(&force, 1.0, 1.0, 0.0, h);
    let Some(ErrorEstimate::Embedded(ex, ev)) =
        method.step_with_error(&force, &mut state, h).unwrap()
    else {
        panic!("{} has an embedded estimate", method.name())
    };
    let (s, c) = h.sin_cos();
    ([state.x, state.v], [ex, ev], [c + s, c - s])
}

#[test]
fn the_error_estimate_is_the_local_error_of_the_embedded_solution() {
    for (spec, lower) in [("dopri5", 4), ("bs3", 2), (RK4_EMBEDDED, 3)] {
        let method = m(spec);
        assert_eq!(method.embedded_order(), Some(lower), "{spec}");
        let size = |h: f64| {
            let (_, e, _) = one_step(&method, h);
            e[0].hypot(e[1])
        };
        // The estimate is O(h^{q+1}), q the embedded order.
        let slope = (size(0.04) / size(0.02)).log2();
        assert!(
            (slope - f64::from(lower + 1)).abs() < 0.1,
            "{spec}: estimate shrinks as h^{slope}, expected h^{}",
            lower + 1
        );
        // q̂₊ = q₊ − e against the exact step: e is its local error (to the
        // higher-order solution's own error, one order of h smaller).
        let h = 0.01;
        let (q, e, exact) = one_step(&method, h);
        for i in 0..2 {
            let embedded_error = (q[i] - e[i]) - exact[i];
            assert!(
                (e[i] + embedded_error).abs() < 0.05 * e[i].abs(),
                "{spec}: component {i}: estimate {} but the embedded solution is off by {embedded_error}",
                e[i]
            );
        }
    }
}

#[test]
fn first_same_as_last_pairs_cost_one_evaluation_less_per_step() {
    let orbit = Orbit::default();
    // The first step evaluates every stage; each later one reuses the last stage.
    for (spec, per_step) in [
        ("dopri5", 6),
        ("dop853", 12),
        ("bs3", 3),
        (RK4_EMBEDDED, 4),
        ("rk4", 4),
    ] {
        let r = run(&orbit, &m(spec), 0.01, 100);
        let first = if spec == "rk4" { 0 } else { 1 };
        assert_eq!(r.force_evaluations, 100 * per_step + first, "{spec}");
    }
}

#[test]
fn dop853_is_the_published_tableau_with_its_last_stage_reused() {
    use crate::trees::tableaux::{DOP853_A, DOP853_B, DOP853_B3, DOP853_C, DOP853_E5};
    let Method::Tableau(d) = m("dop853") else {
        panic!("dop853 is a tableau")
    };
    // Twelve stages and a thirteenth at the new point whose row is b.
    assert_eq!((d.a.len(), d.b.len(), d.c.len()), (13, 13, 13));
    let close = |ours: &[f64], theirs: &[f64], what: &str| {
        assert_eq!(ours.len(), theirs.len() + 1);
        for (j, (x, y)) in ours.iter().zip(theirs).enumerate() {
            assert!(
                (x - y).abs() <= 1e-15 * y.abs().max(1.0),
                "{what}[{j}]: {x} against {y}"
            );
        }
        assert_eq!(ours[12], 0.0, "{what}[12]");
    };
    for (i, row) in DOP853_A.iter().enumerate() {
        close(&d.a[i], row, &format!("a[{i}]"));
    }
    close(&d.a[12], &DOP853_B, "a[12]");
    close(&d.b, &DOP853_B, "b");
    for (j, (x, y)) in d.c.iter().zip(DOP853_C).enumerate() {
        assert!((x - y).abs() <= 1e-15, "c[{j}]: {x} against {y}");
    }
    assert_eq!(d.c[12], 1.0);
    let b5: Vec<f64> = DOP853_B.iter().zip(DOP853_E5).map(|(b, e)| b - e).collect();
    close(d.b_embedded.as_ref().unwrap(), &b5, "b_embedded");
    close(d.b_stretch.as_ref().unwrap(), &DOP853_B3, "b_stretch");
}

#[test]
fn dop853s_stretched_estimate_shrinks_as_its_eighth_order_error() {
    let method = m("dop853");
    // ‖e₅‖²/‖e₃‖ is O(h^(2·6 − 4)) = O(h⁸): the order the controller is told.
    assert_eq!(method.embedded_order(), Some(7));
    let force = LinearForce::spring(1.0, 0.0);
    let parts = |h: f64| {
        let mut state = method.start(&force, 1.0, 1.0, 0.0, h);
        let Some(ErrorEstimate::Stretched { high, low }) =
            method.step_with_error(&force, &mut state, h).unwrap()
        else {
            panic!("dop853 stretches its estimate")
        };
        let before = (&1.0, &1.0);
        let after = (&state.x, &state.v);
        let estimate = ErrorEstimate::Stretched { high, low };
        (
            high.0.hypot(high.1),
            low.0.hypot(low.1),
            estimate_norm(&estimate, before, after, 1.0, 0.0),
        )
    };
    let (big, small) = (parts(0.2), parts(0.1));
    for (what, ratio, slope) in [
        ("e₅", big.0 / small.0, 6.0),
        ("e₃", big.1 / small.1, 4.0),
        ("err", big.2 / small.2, 8.0),
    ] {
        let observed = ratio.log2();
        assert!(
            (observed - slope).abs() < 0.15,
            "{what} shrinks as h^{observed}, not h^{slope}"
        );
    }
    // The combination by its definition: err = err₅²/√(err₅² + 0.01·err₃²)
    // in the rms norm of the two components (here scaled by |q| alone).
    let estimate = ErrorEstimate::Stretched {
        high: (3.0, 4.0),
        low: (0.0, 0.0),
    };
    let got = estimate_norm(&estimate, (&1.0, &1.0), (&1.0, &1.0), 1.0, 0.0);
    assert!((got - 12.5f64.sqrt()).abs() < 1e-15 * got, "{got}");
    let estimate = ErrorEstimate::Stretched {
        high: (0.0, 0.0),
        low: (0.0, 0.0),
    };
    assert_eq!(
        estimate_norm(&estimate, (&1.0, &1.0), (&1.0, &1.0), 1.0, 0.0),
        0.0
    );
    let estimate = ErrorEstimate::Stretched {
        high: (1e-3, 1e-3),
        low: (1.0, 1.0),
    };
    // err₅ = 1e-3, err₃ = 1: 1e-6/√(1e-6 + 0.01).
    let expected = 1e-6 / (1e-6f64 + 0.01).sqrt();
    let got = estimate_norm(&estimate, (&1.0, &1.0), (&1.0, &1.0), 1.0, 0.0);
    assert!(
        (got - expected).abs() < 1e-15 * expected,
        "{got} against {expected}"
    );
}

fn orbit_run(method: &str, e: f64, rtol: f64) -> (steplab::scene::Run, Vec<StepRecord>) {
    let orbit = Orbit::new(e);
    let options = AdaptiveOptions::new(rtol, rtol * 1e-3, 10.0 * std::f64::consts::TAU);
    run_adaptive(&orbit, &m(method), &options).unwrap()
}

#[test]
fn the_error_falls_with_the_tolerance_over_eight_decades() {
    for (spec, decades) in [("dopri5", 3..=11), ("bs3", 3..=9)] {
        let mut last = (f64::INFINITY, 0);
        for k in decades {
            let (r, _) = orbit_run(spec, 0.6, 10f64.powi(-k));
            let error = r.final_position_error.unwrap();
            assert!(
                error < last.0 && r.force_evaluations > last.1,
                "{spec} at rtol 1e-{k}: error {error:e} after {:e}, {} evaluations after {}",
                last.0,
                r.force_evaluations,
                last.1
            );
            last = (error, r.force_evaluations);
        }
    }
}

#[test]
fn rejected_steps_are_counted_and_every_attempt_costs_the_stages_it_evaluates() {
    // e = 0.9: the perihelion passage is fast, the controller overshoots into it.
    let (r, history) = orbit_run("dopri5", 0.9, 1e-6);
    let t_end = 10.0 * std::f64::consts::TAU;
    assert!(r.rejected_steps > 0, "no step was rejected");
    assert_eq!(history.len(), r.accepted_steps + r.rejected_steps);
    assert_eq!(
        history.iter().filter(|s| !s.accepted).count(),
        r.rejected_steps
    );
    assert!(history.iter().all(|s| s.accepted == (s.error <= 1.0)));
    // Two evaluations for the starting step (f₀ is then the first stage), six
    // per attempt after that (the seventh is the next attempt's first).
    assert_eq!(
        r.force_evaluations,
        2 + 6 * (r.accepted_steps + r.rejected_steps) as u64
    );
    // The accepted steps tile [0, t_end], and the run ends there exactly.
    assert_eq!(r.t, t_end);
    let covered: f64 = history.iter().filter(|s| s.accepted).map(|s| s.dt).sum();
    assert!((covered - t_end).abs() < 1e-9);
    let mut t = 0.0;
    for s in history.iter().filter(|s| s.accepted) {
        assert!((s.t - t).abs() <= 1e-12 * t_end);
        t = s.t + s.dt;
    }
}

#[test]
fn a_stiff_damper_holds_each_explicit_pair_at_its_stability_limit() {
    // K = 1, D = 1000: the fast eigenvalue is −D(1 − 1e-6), the slow one −1e-3.
    // Once the fast transient has decayed, accuracy would allow steps of
    // seconds; stability allows Δt·D up to R's real interval.
    let d = 1000.0;
    let scene = Oscillator::new(1.0, d);
    // |R(−x)| = 1: R = −1 for the third-order polynomial, R = +1 for the others.
    let rk3_real = root(
        |x| taylor(Complex64::new(-x, 0.0), 3).norm() - 1.0,
        2.0,
        3.0,
    );
    let rk4_real = root(
        |x| taylor(Complex64::new(-x, 0.0), 4).norm() - 1.0,
        2.5,
        3.0,
    );
    let dp5_real = root(|x| dopri5_r(Complex64::new(-x, 0.0)).norm() - 1.0, 3.0, 3.5);
    for (spec, limit) in [
        ("dopri5", dp5_real),
        ("bs3", rk3_real),
        (RK4_EMBEDDED, rk4_real),
    ] {
        let options = AdaptiveOptions::new(1e-6, 1e-9, 2.0);
        let (r, history) = run_adaptive(&scene, &m(spec), &options).unwrap();
        let mut settled: Vec<f64> = history
            .iter()
            .filter(|s| s.accepted && s.t > 0.1 && s.t + s.dt < 2.0)
            .map(|s| s.dt * d)
            .collect();
        settled.sort_by(f64::total_cmp);
        let median = settled[settled.len() / 2];
        assert!(
            (median / limit - 1.0).abs() < 0.01,
            "{spec}: median accepted Δt·D = {median}, the stability limit is {limit}"
        );
        assert!(r.max_position_error.unwrap() < 1e-8, "{spec}");
    }
}

#[test]
fn bad_tolerances_and_impossible_runs_are_refused_with_exit_2() {
    let base = ["simulate", "--scene", "orbit", "-m", "dopri5", "--adaptive"];
    for (extra, mentions) in [
        (&["--rtol", "0"][..], "100ε"),
        (&["--rtol", "-1e-6"][..], "100ε"),
        (&["--rtol", "NaN"][..], "not"),
        (&["--rtol", "1e-20"][..], "100ε"),
        (&["--atol", "-1"][..], "negative"),
        (&["--atol", "nan"][..], "not"),
        (&["--max-steps", "10"][..], "--max-steps"),
        // The orbit's perihelion needs steps of about 0.01 at rtol 1e-6.
        (&["--min-dt", "0.05"][..], "--min-dt"),
        (&["--min-dt", "0.5", "--max-dt", "0.1"][..], "min ≤ max"),
        (&["--t-end", "0"][..], "> 0"),
        (&["--steps", "10"][..], "cannot be used with"),
    ] {
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        assert_bad_input(&args, mentions);
    }
    for (args, mentions) in [
        (
            &["simulate", "--scene", "orbit", "-m", "rk4", "--adaptive"][..],
            "no embedded error estimate",
        ),
        (
            &[
                "simulate",
                "--scene",
                "fireworks",
                "-m",
                "dopri5",
                "--adaptive",
            ][..],
            "--adaptive",
        ),
        (
            &[
                "simulate",
                "--scene",
                "orbit",
                "-m",
                "dopri5",
                "--steps-out",
                "x.csv",
            ][..],
            "--adaptive",
        ),
    ] {
        assert_bad_input(args, mentions);
    }
}

#[test]
fn simulate_reports_the_step_control_and_writes_the_history() {
    let path = crate::support::temp_file("steps.csv", "");
    std::fs::remove_file(&path).unwrap();
    let o = steplab(&[
        "simulate",
        "--scene",
        "orbit",
        "-m",
        "bs3",
        "--adaptive",
        "--rtol",
        "1e-5",
        "--format",
        "json",
        "--steps-out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let accepted = v["accepted_steps"].as_u64().unwrap();
    let rejected = v["rejected_steps"].as_u64().unwrap();
    assert!(v["dt"].is_null());
    assert_eq!(v["step_control"]["rtol"].as_f64(), Some(1e-5));
    assert_eq!(v["step_control"]["atol"].as_f64(), Some(1e-8));
    let controller = v["step_control"]["controller"].as_str().unwrap();
    assert!(
        controller.starts_with("PI") && controller.contains("k = 3"),
        "{controller}"
    );
    // Two for the starting step, three per attempt (first-same-as-last).
    assert_eq!(
        v["force_evaluations"].as_u64().unwrap(),
        2 + 3 * (accepted + rejected)
    );
    let csv = std::fs::read_to_string(&path).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("step,t,dt,error,accepted"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len() as u64, accepted + rejected);
    let span: f64 = rows
        .iter()
        .filter(|r| r[4] == "true")
        .map(|r| r[2].parse::<f64>().unwrap())
        .sum();
    assert!((span - std::f64::consts::TAU).abs() < 1e-9, "{span}");
}

const TEN_ORBITS: &str = "62.83185307179586";

fn peer_file() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/data/peers/orbit.csv").to_string()
}

#[test]
fn work_precision_puts_fixed_and_adaptive_runs_and_the_peers_on_one_chart() {
    let svg = crate::support::temp_file("wp.svg", "");
    let peers = peer_file();
    let o = steplab(&[
        "work-precision",
        "--scene",
        "orbit",
        "-m",
        "rk4",
        "--adaptive",
        "dopri5",
        "--rtol",
        "1e-4:1e-6",
        "--t-end",
        TEN_ORBITS,
        "--repeats",
        "3",
        "--peer",
        &peers,
        "--svg",
        svg.to_str().unwrap(),
        "--force",
        "--format",
        "json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let points = v.as_array().unwrap();
    assert_eq!(points.len(), 12 + 3);
    for p in &points[..12] {
        assert_eq!(p["method"], "rk4");
        assert!(p["dt"].as_f64().unwrap() > 0.0 && p["rtol"].is_null());
        assert_eq!(p["rejected_steps"], 0);
    }
    // The tolerances are the decades themselves, not 10^x rounded.
    let rtols: Vec<f64> = points[12..]
        .iter()
        .map(|p| p["rtol"].as_f64().unwrap())
        .collect();
    assert_eq!(rtols, [1e-4, 1e-5, 1e-6]);
    for p in &points[12..] {
        assert!(p["dt"].is_null());
        assert_eq!(
            p["atol"].as_f64().unwrap(),
            p["rtol"].as_f64().unwrap() * 1e-3
        );
        let (lo, med, hi) = (
            p["wall_seconds_min"].as_f64().unwrap(),
            p["wall_seconds"].as_f64().unwrap(),
            p["wall_seconds_max"].as_f64().unwrap(),
        );
        assert!(0.0 < lo && lo <= med && med <= hi);
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    for label in [
        "scipy RK45 †",
        "ode_solvers Dopri5 †",
        "dopri5 (adaptive)",
        "rk4 (fixed Δt)",
        "force evaluations",
        "final position error",
    ] {
        assert!(text.contains(label), "{label} missing from the chart");
    }
    // The other axes.
    let o = steplab(&[
        "work-precision",
        "--scene",
        "oscillator",
        "--adaptive",
        "bs3",
        "--rtol",
        "1e-3:1e-5",
        "--repeats",
        "1",
        "--error",
        "energy",
        "--cost",
        "seconds",
        "--svg",
        svg.to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("wall time (s, median)") && text.contains("largest relative energy error")
    );
}

#[test]
fn work_precision_refuses_peers_that_ran_something_else() {
    let peers = peer_file();
    let bad = crate::support::temp_file(
        "bad-peers.csv",
        "solver,method,scene,eccentricity,t_end,rtol,atol,force_evaluations,wall_seconds,final_position_error,machine,date\n\
         scipy,RK45,orbit,0.6,62.8,1e-3,1e-6,many,0.1,1e-3,here,today\n",
    );
    let base = [
        "work-precision",
        "--scene",
        "orbit",
        "--adaptive",
        "dopri5",
        "--repeats",
        "1",
    ];
    for (extra, mentions) in [
        (vec!["--peer", peers.as_str()], "--t-end 62.83185307179586"),
        (
            vec![
                "--peer",
                peers.as_str(),
                "--t-end",
                TEN_ORBITS,
                "--error",
                "max",
            ],
            "--error final",
        ),
        (
            vec![
                "--peer",
                peers.as_str(),
                "--t-end",
                TEN_ORBITS,
                "--eccentricity",
                "0.3",
            ],
            "--eccentricity 0.6",
        ),
        (
            vec!["--peer", bad.to_str().unwrap()],
            "line 2: force_evaluations",
        ),
        (vec!["--peer", "no/such/file.csv"], "cannot read"),
        (vec!["--rtol", "1e-3:1e-40"], "100ε"),
        (vec!["--rtol", "1e-3"], "A:B"),
    ] {
        let args: Vec<&str> = base.iter().copied().chain(extra.iter().copied()).collect();
        assert_bad_input(&args, mentions);
    }
    assert_bad_input(
        &["work-precision", "--scene", "orbit", "--adaptive", "rk4"],
        "no embedded error estimate",
    );
}

#[test]
fn peer_files_are_checked_and_costs_interpolated_on_the_log_log_curve() {
    use steplab::scene::{cost_at_error, parse_peers};
    let header = "solver,method,scene,eccentricity,t_end,rtol,atol,force_evaluations,wall_seconds,final_position_error,machine,date";
    let row = |scene: &str, evals: &str| {
        format!("scipy,RK45,{scene},0.6,6.28,1e-3,1e-6,{evals},0.5,1e-4,box,2026-12-13")
    };
    let ok = format!(
        "{header}\n{}\n{}\n",
        row("orbit", "100"),
        row("orbit", "200")
    );
    let set = parse_peers(&ok).unwrap();
    assert_eq!(
        (set.points.len(), set.series()),
        (2, vec!["scipy RK45".to_string()])
    );
    for (text, mentions) in [
        (format!("{}\n", row("orbit", "1")), "header"),
        (format!("{header}\n"), "no rows"),
        (
            format!(
                "{header}\n{}\n{}\n",
                row("orbit", "1"),
                row("oscillator", "1")
            ),
            "line 3",
        ),
        (
            format!("{header}\n{}\n", row("orbit", "-5")),
            "line 2: force_evaluations",
        ),
    ] {
        let e = parse_peers(&text).unwrap_err();
        assert!(e.contains(mentions), "{e}");
    }
    // On cost = 10·error^(−1/4) the log–log interpolation is exact between any two points.
    let curve: Vec<(f64, f64)> = [1e-2, 1e-4, 1e-6, 1e-8]
        .iter()
        .map(|&e: &f64| (10.0 * e.powf(-0.25), e))
        .collect();
    let c = cost_at_error(&curve, 3e-5).unwrap();
    assert!((c / (10.0 * 3e-5f64.powf(-0.25)) - 1.0).abs() < 1e-12);
    assert_eq!(cost_at_error(&curve, 1e-9), None);
    assert_eq!(cost_at_error(&curve, 1.0), None);
}

#[test]
fn adaptive_options_refuse_what_cannot_be_run() {
    let good = AdaptiveOptions::new(1e-6, 1e-9, 1.0);
    assert!(good.validated().is_ok());
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let cases: Vec<(&str, AdaptiveOptions)> = vec![
        ("rtol NaN", AdaptiveOptions { rtol: nan, ..good }),
        ("rtol ∞", AdaptiveOptions { rtol: inf, ..good }),
        (
            "rtol below 100ε",
            AdaptiveOptions {
                rtol: 1e-15,
                ..good
            },
        ),
        ("atol NaN", AdaptiveOptions { atol: nan, ..good }),
        ("atol ∞", AdaptiveOptions { atol: inf, ..good }),
        (
            "atol < 0",
            AdaptiveOptions {
                atol: -1e-9,
                ..good
            },
        ),
        ("t_end 0", AdaptiveOptions { t_end: 0.0, ..good }),
        ("t_end ∞", AdaptiveOptions { t_end: inf, ..good }),
        (
            "first step 0",
            AdaptiveOptions {
                first_dt: Some(0.0),
                ..good
            },
        ),
        (
            "max step ∞",
            AdaptiveOptions {
                max_dt: Some(inf),
                ..good
            },
        ),
        (
            "min step NaN",
            AdaptiveOptions {
                min_dt: Some(nan),
                ..good
            },
        ),
        (
            "min above max",
            AdaptiveOptions {
                min_dt: Some(0.2),
                max_dt: Some(0.1),
                ..good
            },
        ),
        (
            "no steps",
            AdaptiveOptions {
                max_steps: 0,
                ..good
            },
        ),
    ];
    for (what, o) in cases {
        assert!(
            matches!(
                o.validated(),
                Err(steplab::scene::AdaptiveError::Invalid(_))
            ),
            "{what} accepted"
        );
    }
    // The edges that are allowed: rtol exactly 100ε, atol 0, min = max.
    for o in [
        AdaptiveOptions {
            rtol: steplab::scene::MIN_RTOL,
            ..good
        },
        AdaptiveOptions { atol: 0.0, ..good },
        AdaptiveOptions {
            min_dt: Some(0.1),
            max_dt: Some(0.1),
            ..good
        },
    ] {
        assert!(o.validated().is_ok(), "{o:?}");
    }
}

#[test]
fn the_pi_controller_follows_its_formula() {
    use steplab::scene::PiController;
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
    // Dormand–Prince: lower order 4, k = 5, gains 0.7/5 and 0.4/5.
    let mut c = PiController::new(4);
    let (ok, next) = c.judge(0.1, 1.0 / 32.0);
    assert!(ok && close(next, 0.1 * 0.9 * 2f64.powf(0.7)), "{next}");
    // err_prev = 1/32 now: (1/32)^(0.4/5) = 2^(−0.4).
    let (ok, next) = c.judge(0.1, 1.0);
    assert!(ok && close(next, 0.1 * 0.9 * 2f64.powf(-0.4)), "{next}");
    // Rejected: 0.9·32^(−1/5) = 0.45.
    let (ok, next) = c.judge(0.1, 32.0);
    assert!(!ok && close(next, 0.045), "{next}");
    // After a rejection the step may not grow, however small the error.
    let (ok, next) = c.judge(0.1, 1e-12);
    assert!(ok && next == 0.1, "{next}");
    // err_prev is floored at 1e-4 (here 1e-12 was accepted).
    let (ok, next) = c.judge(0.1, 1.0);
    assert!(ok && close(next, 0.1 * 0.9 * 1e-4f64.powf(0.08)), "{next}");
    // The clamps: at most ×5, at least ×0.2; NaN (a failed step) shrinks the most.
    let mut fresh = PiController::new(4);
    assert_eq!(fresh.judge(0.1, 0.0), (true, 0.5));
    assert_eq!(fresh.judge(0.1, 1e6), (false, 0.1 * 0.2));
    assert_eq!(fresh.judge(0.1, f64::NAN), (false, 0.1 * 0.2));
    // The boundary: err = 1 is accepted, just above it is not.
    let mut edge = PiController::new(2);
    assert!(edge.judge(0.1, 1.0).0);
    assert!(!edge.judge(0.1, 1.0 + 1e-15).0);
    // The pure controller of Hairer's dop853 (k = 8): 0.9·err^(−1/8), no
    // memory of err_prev.
    let mut i = PiController::integral(7);
    let (ok, next) = i.judge(0.1, 2f64.powi(-16));
    assert!(ok && close(next, 0.1 * 0.9 * 4.0), "{next}");
    let (ok, next) = i.judge(0.1, 2f64.powi(-8));
    assert!(ok && close(next, 0.1 * 0.9 * 2.0), "{next}");
    let (ok, next) = i.judge(0.1, 256.0);
    assert!(!ok && close(next, 0.1 * 0.45), "{next}");
}

#[test]
fn the_controller_follows_the_estimate() {
    for (spec, says) in [
        (
            "dop853",
            "I (Hairer's dop853): dt·clamp(0.9·err^(-1/8), 0.2, 5), k = 8",
        ),
        (
            "dopri5",
            "PI (Gustafsson): dt·clamp(0.9·err^(-0.7/5)·err_prev^(0.4/5), 0.2, 5), k = 5",
        ),
    ] {
        let (run, _) = orbit_run(spec, 0.6, 1e-6);
        assert_eq!(run.step_control.unwrap().controller, says, "{spec}");
    }
}

#[test]
fn the_error_norm_is_the_mixed_rms_of_its_definition() {
    use steplab::scene::error_norm;
    // e = (1e-6 | 2e-6), q = (1 | 1), q₊ = (3 | −1): scales atol + rtol·max(|q|, |q₊|) = 4e-6, 2e-6.
    let err = error_norm((&1e-6, &2e-6), (&1.0, &1.0), (&3.0, &-1.0), 1e-6, 1e-6);
    let expected = ((0.25f64.powi(2) + 1.0) / 2.0).sqrt();
    assert!((err / expected - 1.0).abs() < 1e-14, "{err} vs {expected}");
}

/// Hairer's starting step by hand: `h₀ = 0.01·d₀/d₁` (or 1e-6 when either is
/// below 1e-5), one Euler step, `h₁ = (0.01/max(d₁, d₂))^(1/k)`, `min(100·h₀, h₁)`.
#[test]
fn the_starting_step_is_hairers_estimate() {
    let first = |scene: &BuiltinScene, t_end: f64| {
        let options = AdaptiveOptions::new(1e-6, 1e-9, t_end);
        let (r, history) = scene.run_adaptive(&m("dopri5"), &options).unwrap();
        assert_eq!(history[0].dt, r.step_control.as_ref().unwrap().first_dt);
        history[0].dt
    };
    // x'' = −x from (1, 1): every scale is 1e-9 + 1e-6, d₀ = d₁ = d₂ = 1/scale, h₀ = 0.01.
    let scale: f64 = 1e-9 + 1e-6;
    let h1 = (0.01 * scale).powf(0.2);
    let h = first(&BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0)), 10.0);
    assert!((h / h1.min(1.0) - 1.0).abs() < 1e-12, "{h} vs {h1}");
    // K = 100 from (1, 1): f₀ = (1, −100), d₁ = √((1 + 10⁴)/2)/scale, h₀ = 0.01/√((1 + 10⁴)/2);
    // the Euler step changes f by (−100·h₀, −100·h₀), so d₂ = 100/scale > d₁ decides h₁.
    let h0 = 0.01 / ((1.0 + 1e4) / 2.0f64).sqrt();
    let h1 = (0.01 * scale / 100.0).powf(0.2);
    assert!(h1 < 100.0 * h0);
    let h = first(&BuiltinScene::Oscillator(Oscillator::new(100.0, 0.0)), 1.0);
    assert!((h / h1 - 1.0).abs() < 1e-9, "{h} vs {h1}");
    // From rest at the origin under gravity: d₀ = 0, so h₀ = 1e-6 and h = 100·h₀.
    let rest = steplab::scene::Projectile {
        v0: [0.0, 0.0],
        ..Default::default()
    };
    let h = first(&BuiltinScene::Projectile(rest), 1.0);
    let d: f64 = 9.81 / 2.0 / 1e-9;
    assert!((0.01 / d).powf(0.2) > 1e-4);
    assert!((h / 1e-4 - 1.0).abs() < 1e-12, "{h}");
}

#[test]
fn step_limits_hold_on_both_sides() {
    let orbit = Orbit::default();
    let t_end = std::f64::consts::TAU;
    let base = AdaptiveOptions::new(1e-6, 1e-9, t_end);
    let (r, _) = run_adaptive(&orbit, &m("dopri5"), &base).unwrap();
    let attempts = r.accepted_steps + r.rejected_steps;
    // Exactly as many attempts as the run needs: done; one fewer: an error.
    let exact = AdaptiveOptions {
        max_steps: attempts,
        ..base
    };
    assert!(run_adaptive(&orbit, &m("dopri5"), &exact).is_ok());
    let short = AdaptiveOptions {
        max_steps: attempts - 1,
        ..base
    };
    assert!(matches!(
        run_adaptive(&orbit, &m("dopri5"), &short),
        Err(steplab::scene::AdaptiveError::TooManySteps { .. })
    ));
    // A minimum step the controller needs to go below, at the first perihelion passage: an error there.
    let floor = AdaptiveOptions {
        min_dt: Some(0.05),
        ..base
    };
    match run_adaptive(&orbit, &m("dopri5"), &floor) {
        Err(steplab::scene::AdaptiveError::StepTooSmall { t, dt, min_dt }) => {
            assert!(t < 0.05 && dt < 0.05 && min_dt == 0.05, "{t} {dt}");
        }
        other => panic!("{other:?}"),
    }
    // The last step, cut to end at t_end, may be shorter than the minimum.
    let thrown = BuiltinScene::Projectile(steplab::scene::Projectile::default());
    let cut = AdaptiveOptions {
        min_dt: Some(0.3),
        max_dt: Some(0.3),
        ..AdaptiveOptions::new(1e-6, 1e-9, 1.0)
    };
    let (_, history) = thrown.run_adaptive(&m("dopri5"), &cut).unwrap();
    let dts: Vec<f64> = history
        .iter()
        .filter(|s| s.accepted)
        .map(|s| s.dt)
        .collect();
    assert_eq!(dts.len(), 4, "{dts:?}");
    assert!(
        dts[..3].iter().all(|h| *h == 0.3) && (dts[3] - 0.1).abs() < 1e-12,
        "{dts:?}"
    );
}
