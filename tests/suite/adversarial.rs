//! Never wrong with exit 0: inputs that once hung, answered wrongly or
//! destroyed a file get a one-line error (exit 2) or the honest answer.

use crate::support::steplab;

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The JSON a successful run prints.
fn json(args: &[&str]) -> serde_json::Value {
    let o = steplab(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Refused with exit 2, on one line that contains `needle`.
fn refused(args: &[&str], needle: &str) {
    let o = steplab(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
    assert!(e.contains(needle), "{args:?}: {e}");
}

#[cfg(unix)]
#[test]
fn endless_inputs_are_read_to_a_cap() {
    // /dev/zero never ends: each read stops at 16 MiB.
    refused(
        &["eig", "-m", "rk:/dev/zero", "--omega", "1"],
        "larger than 16 MiB",
    );
    refused(
        &["eig", "-m", "partitioned:/dev/zero", "--omega", "1"],
        "larger than 16 MiB",
    );
    refused(&["check", "/dev/zero"], "larger than 16 MiB");
}

#[test]
fn a_span_is_whole_steps_between_one_and_the_cap() {
    let base = [
        "simulate",
        "--scene",
        "oscillator",
        "-m",
        "rk4",
        "--dt",
        "0.1",
    ];
    fn with<'a>(base: &[&'a str], t: &'a str) -> Vec<&'a str> {
        let mut a = base.to_vec();
        a.extend(["--t-end", t]);
        a
    }
    refused(&with(&base, "1e-300"), "--t-end");
    refused(&with(&base, "0.04"), "shorter than half a step");
    refused(&with(&base, "1e9"), "above the cap of 1e8");
    // Half a step and more rounds to one step: 0.06 / 0.1 → 1.
    let o = steplab(&with(&base, "0.06"));
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_state_that_is_no_longer_a_number_has_no_error_of_zero() {
    let v = json(&[
        "simulate",
        "--scene",
        "oscillator",
        "-m",
        "rk4",
        "--dt",
        "1e300",
        "--steps",
        "3",
        "--format",
        "json",
    ]);
    assert_eq!(v["diverged"], true);
    for key in ["max_position_error", "final_position_error"] {
        // NaN, written as null: never 0 for a state that overflowed.
        assert!(v[key].is_null(), "{key} = {}", v[key]);
    }
}

#[test]
fn a_family_grid_has_a_cap_that_names_points() {
    refused(
        &[
            "family", "newmark", "--beta", "0:0.5", "--gamma", "0.5:1", "-p", "1001",
        ],
        "--points",
    );
    // 3 × 3 members.
    let o = steplab(&[
        "family", "newmark", "--beta", "0:0.5", "--gamma", "0.5:1", "-p", "3", "--format", "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 1 + 9);
}

#[test]
fn a_partial_report_leaves_the_index_alone() {
    let dir = std::env::temp_dir().join(format!("steplab-only-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("README.md"), "# steplab report\n\nthe whole index").unwrap();
    let out = dir.to_str().unwrap();
    let o = steplab(&["report", "--only", "region", "--out", out]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("README.md")).unwrap(),
        "# steplab report\n\nthe whole index"
    );
    assert!(dir.join("first-order-stability.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_report_goes_only_into_a_new_empty_or_report_folder() {
    let dir = std::env::temp_dir().join(format!("steplab-other-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let out = dir.to_str().unwrap();
    refused(&["report", "--only", "region", "--out", out], "no report");
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    assert_eq!(names.len(), 1, "nothing written beside notes.txt");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_method_given_twice_is_refused_before_any_file_is_written() {
    refused(
        &["report", "-m", "rk4", "-m", "rk4", "--out", "never"],
        "give each method once",
    );
    assert!(!std::path::Path::new("never").exists());
}

#[test]
fn counts_and_bounds_say_the_range_they_check() {
    refused(&["sweep", "-m", "rk4", "-r", "0"], "≥ 1");
    refused(&["sweep", "-m", "rk4", "-r", "-1"], "≥ 1");
    let o = steplab(&["sweep", "-m", "rk4", "-r", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Ω just above 1e8 is written with the digits that show it is above.
    refused(
        &["advise", "--k", "1.0000001e16", "--dt", "1"],
        "100000004.9",
    );
}

/// A damped oscillator with D = 10⁴ (δ = 0.1 at the largest step): RK4's
/// error per step is about δ⁵/120 ≈ 10⁻⁷ of a fast mode that dies within a
/// few steps, so every run of 6·10⁵ to 10⁷ steps ends at the round-off of
/// that many steps (≥ 6·10⁵ × 2.2·10⁻¹⁶ ≈ 1.4·10⁻¹⁰), and errors there do
/// not fall with Δt: no order can be read off them. With D = 0.5 the same
/// ladder measures fourth order.
#[test]
fn no_order_is_fitted_through_errors_at_round_off() {
    let order = |d: &str| {
        let v = json(&[
            "converge", "--scene", "damped", "--d", d, "-m", "rk4", "--format", "json",
        ]);
        v[0].clone()
    };
    let stiff = order("1e4");
    assert!(stiff["order"].is_null(), "{stiff}");
    assert_eq!(stiff["diverged"], 0, "{stiff}");
    assert!(stiff["round_off"].as_u64().unwrap() >= 3, "{stiff}");
    let text = steplab(&["converge", "--scene", "damped", "--d", "1e4", "-m", "rk4"]);
    assert!(
        String::from_utf8_lossy(&text.stdout).contains("round-off"),
        "{}",
        String::from_utf8_lossy(&text.stdout)
    );
    let mild = order("0.5");
    assert_eq!(mild["round_off"], 0, "{mild}");
    assert!(
        (mild["order"].as_f64().unwrap() - 4.0).abs() < 0.1,
        "{mild}"
    );
}

#[test]
fn no_order_is_fitted_through_runs_that_lost_the_motion() {
    // e = 0.999999: the orbit's pericentre passage at these steps throws
    // every run off the ellipse (errors ≥ the orbit's size).
    let v = json(&[
        "converge",
        "--scene",
        "orbit",
        "--eccentricity",
        "0.999999",
        "-m",
        "rk4",
        "--format",
        "json",
    ]);
    assert!(v[0]["order"].is_null(), "{}", v[0]);
    assert_eq!(v[0]["diverged"], 5);
    // The other side: on the oscillator every run converges and RK4 is fourth order.
    let v = json(&[
        "converge",
        "--scene",
        "oscillator",
        "-m",
        "rk4",
        "--format",
        "json",
    ]);
    assert_eq!(v[0]["diverged"], 0);
    assert!(
        (v[0]["order"].as_f64().unwrap() - 4.0).abs() < 0.1,
        "{}",
        v[0]
    );
}

/// At Ω = 0 (a = −Dv) a point whose spectral radius is 2 or more is
/// unstable, however large G's entries grow: the rigid-body root is 1, so
/// a radius ≥ 2 is another root's, and the deflated root decides. And the
/// closed forms on both sides of RK4's and forward Euler's real-axis limits:
/// RK4's velocity root R(−δ) = 1 − δ + δ²/2 − δ³/6 + δ⁴/24 is positive for
/// every δ and passes 1 at δ ≈ 2.7853; forward Euler's 1 − δ passes −1 at 2.
#[test]
fn at_omega_zero_a_root_of_any_size_decides_the_class() {
    use steplab::analysis::{Class, DEFAULT_TOLERANCE, amplification_matrix, classify};
    use steplab::linalg::eigenvalues;
    use steplab::method::{CATALOGUE, Method};
    let tol = DEFAULT_TOLERANCE;
    let class = |m: &Method, delta: f64| {
        let g = amplification_matrix(m, 0.0, delta).unwrap();
        let rho = eigenvalues(&g.to_matrix())
            .unwrap()
            .iter()
            .fold(0.0_f64, |r, l| r.max(l.norm()));
        (classify(&g, 0.0, tol), rho)
    };
    let mut checked = 0;
    for entry in CATALOGUE {
        let m: Method = entry.name.parse().unwrap();
        for k in 0..=32 {
            let delta = 10f64.powf(k as f64 / 4.0);
            let Ok(g) = amplification_matrix(&m, 0.0, delta) else {
                continue;
            };
            if !g.max_abs().is_finite() {
                continue;
            }
            let (c, rho) = class(&m, delta);
            if rho >= 2.0 && rho.is_finite() {
                assert_eq!(
                    c,
                    Class::Unstable,
                    "{} at δ = {delta}: ρ = {rho}",
                    entry.name
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 50, "only {checked} points with ρ ≥ 2");
    let rk4 = Method::Rk4;
    for delta in [1e-3, 1.0, 2.78] {
        assert_eq!(
            class(&rk4, delta).0,
            Class::StableMonotone,
            "rk4 δ = {delta}"
        );
    }
    for delta in [2.79, 10.0, 1000.0, 1e8] {
        assert_eq!(class(&rk4, delta).0, Class::Unstable, "rk4 δ = {delta}");
    }
    let fe = Method::ForwardEuler;
    assert_eq!(class(&fe, 0.999).0, Class::StableMonotone);
    assert_eq!(class(&fe, 1.999).0, Class::StableOscillating);
    for delta in [2.001, 1e3, 5e7, 1e12] {
        assert_eq!(
            class(&fe, delta).0,
            Class::Unstable,
            "forward Euler δ = {delta}"
        );
    }
}

/// HHT-α with α = 0 is the trapezoidal rule carrying its acceleration: on
/// a = −Dv its velocity root is (1 − δ/2)/(1 + δ/2), non-negative exactly
/// for δ ≤ 2, and the carried root is 0 — a double root at 0 at δ = 2, where
/// roots computed from the polynomial err by √ε. The limit is 2 to 1e-12,
/// and the class on both sides is decided beyond round-off.
#[test]
fn hht_with_alpha_zero_decays_monotonically_up_to_two_exactly() {
    use steplab::analysis::{
        Class, DEFAULT_TOLERANCE, LimitOptions, amplification_matrix, classify, limits,
    };
    use steplab::method::Method;
    let hht: Method = "hht-alpha:alpha=0".parse().unwrap();
    let l = limits(&hht, &LimitOptions::default());
    let d = l.delta_monotone.value().unwrap();
    assert!((d - 2.0).abs() < 1e-12, "delta_monotone {d}");
    for (delta, class) in [
        (2.0 - 1e-9, Class::StableMonotone),
        (2.0 + 1e-9, Class::StableOscillating),
        (2.0 + 1e-6, Class::StableOscillating),
    ] {
        let g = amplification_matrix(&hht, 0.0, delta).unwrap();
        assert_eq!(classify(&g, 0.0, DEFAULT_TOLERANCE), class, "δ = {delta}");
    }
}

/// A looser tolerance only widens what counts as stable, so a real limit
/// never falls as the tolerance grows: RK4's 2√2 (≈ 2.8284271) and
/// symplectic Euler's 2 hold from 1e-12 to 1e-3, each within the tolerance's
/// own reach of the exact value. Forward Euler on the oscillator
/// (ρ² = 1 + Ω²) is unstable for every Δt at every tolerance: its apparent
/// boundary √(2·tol) is an artefact.
#[test]
fn a_real_limit_stays_put_and_grows_with_the_tolerance() {
    use steplab::analysis::{Limit, LimitOptions, limits};
    use steplab::method::Method;
    let at = |m: &Method, tol: f64| {
        let o = LimitOptions {
            tolerance: tol,
            ..LimitOptions::default()
        };
        limits(m, &o).omega_stable
    };
    for (m, exact) in [(Method::Rk4, 8f64.sqrt()), (Method::SymplecticEuler, 2.0)] {
        let mut previous = 0.0;
        for tol in [1e-12, 1e-9, 1e-6, 1e-4, 1e-3] {
            let Limit::Finite(l) = at(&m, tol) else {
                panic!("{} unbounded at tol {tol}", m.name())
            };
            assert!(l >= previous, "{} at tol {tol}: {l} < {previous}", m.name());
            assert!(l >= exact * (1.0 - 1e-9), "{} at tol {tol}: {l}", m.name());
            assert!(
                l <= exact * (1.0 + 10.0 * tol.sqrt()),
                "{} at tol {tol}: {l}",
                m.name()
            );
            previous = l;
        }
    }
    for tol in [1e-12, 1e-9, 1e-6, 1e-4, 1e-3] {
        assert_eq!(
            at(&Method::ForwardEuler, tol),
            Limit::Finite(0.0),
            "tol {tol}"
        );
    }
}

/// Newmark with γ = 1/2 and β < 1/4 is stable exactly for Ω < 1/√(γ/2 − β)
/// (ρ∞ > 1 beyond): 10 for β = 0.24, 100 for β = 0.2499, 1000 for
/// β = 0.249999. A limit past the scan's end (`--max 100`) is searched out,
/// never reported as unbounded; the average-acceleration rule (β = 1/4)
/// stays unbounded.
#[test]
fn a_limit_past_the_scan_is_found_not_called_unbounded() {
    use steplab::analysis::{Limit, LimitOptions, limits};
    use steplab::method::Method;
    let omega = |beta: f64| {
        let m: Method = format!("newmark:beta={beta},gamma=0.5").parse().unwrap();
        limits(&m, &LimitOptions::default()).omega_stable
    };
    for beta in [0.24, 0.2499, 0.249999] {
        let exact = 1.0 / (0.25f64 - beta).sqrt();
        let Limit::Finite(w) = omega(beta) else {
            panic!("β = {beta}: unbounded")
        };
        assert!(
            (w - exact).abs() < 1e-6 * exact,
            "β = {beta}: {w}, exact {exact}"
        );
    }
    assert_eq!(omega(0.25), Limit::Unbounded);
}

/// One implicit stage a = [[−1]], b = [1] (c = −1): on y' = λy its stage is
/// k = λ(y − Δt·k), singular where 1 + Δt·λ = 0, which at Ω = 0 (the root
/// λ = −D besides the rigid one) is δ = 1 exactly. That point has no class:
/// `sweep` gives its status, counts it as failed and gives ρ and det none;
/// `advise` says why. Either side (δ = 0 and δ = 2, where
/// R(−δ) = (1 − 2δ)/(1 − δ) is 1 and 3) keeps its class.
#[test]
fn a_singular_stage_system_is_a_failed_point_not_a_class() {
    let file = crate::support::temp_file(
        "singular-stage.toml",
        "name = \"singular-stage\"\nc = [-1.0]\na = [[-1.0]]\nb = [1.0]\norder = 1\n",
    );
    let method = format!("rk:{}", file.display());
    let sweep = |format: &str| {
        let o = steplab(&[
            "sweep", "-m", &method, "--omega", "0:0", "--delta", "0:2", "-r", "3", "--format",
            format,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        String::from_utf8(o.stdout).unwrap()
    };
    let csv = sweep("csv");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("method,omega,delta,status,class,spectral_radius,det")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 9);
    for row in &rows[..3] {
        assert_eq!(*row, "singular-stage,0,0,ok,stable-monotone,1,1");
    }
    for row in &rows[3..6] {
        assert_eq!(*row, "singular-stage,0,1,singular,,NaN,NaN");
    }
    for row in &rows[6..] {
        assert_eq!(*row, "singular-stage,0,2,ok,unstable,3,3");
    }
    let v: serde_json::Value = serde_json::from_str(&sweep("json")).unwrap();
    let counts = &v[0]["counts"];
    assert_eq!(
        (
            &counts["unstable"],
            &counts["stable_monotone"],
            &counts["failed"]
        ),
        (&3.into(), &3.into(), &3.into())
    );
    let failed = &v[0]["points"][3];
    assert_eq!(failed["status"], "singular");
    assert!(failed["class"].is_null() && failed["spectral_radius"].is_null());
    assert_eq!(v[0]["points"][0]["status"], "ok");
    let summary = sweep("summary");
    assert!(
        summary.lines().next().unwrap().ends_with("failed"),
        "{summary}"
    );

    let v = json(&[
        "advise", "--k", "0", "--d", "1", "--dt", "1", "-m", &method, "--format", "json",
    ]);
    let verdict = &v["verdicts"][0];
    assert_eq!(verdict["status"], "singular", "{verdict}");
    assert!(verdict["class"].is_null(), "{verdict}");
    // One stage: one evaluation and one solve per step, wherever measured.
    assert_eq!(
        (&verdict["force_evaluations"], &verdict["linear_solves"]),
        (&1.into(), &1.into())
    );
    let v = json(&[
        "advise", "--k", "0", "--d", "2", "--dt", "1", "-m", &method, "--format", "json",
    ]);
    assert_eq!(v["verdicts"][0]["status"], "ok");
    assert_eq!(v["verdicts"][0]["class"], "unstable");
}

/// Generalized-α (ρ∞ = 0.8) carries an acceleration whose root is
/// −ρ∞/(1 + ρ∞) ≈ −0.44 at Ω → 0: negative, so the class is oscillating
/// whatever the principal pair does. At Δt = 1e-300 on K = 1 that pair is
/// the double root 1 (a turn of 1e-300 rad is no pair in double
/// precision), so its motion does not oscillate like the exact one; at
/// Δt = 0.1 the pair is complex and it does.
#[test]
fn like_the_exact_motion_is_judged_on_the_principal_pair() {
    let verdict = |dt: &str| {
        let v = json(&[
            "advise",
            "--k",
            "1",
            "--dt",
            dt,
            "-m",
            "generalized-alpha:rho=0.8",
            "--format",
            "json",
        ]);
        v["verdicts"][0].clone()
    };
    let tiny = verdict("1e-300");
    assert_eq!(tiny["class"], "stable-oscillating", "{tiny}");
    assert_eq!(tiny["qualitatively_right"], false, "{tiny}");
    let usual = verdict("0.1");
    assert_eq!(usual["qualitatively_right"], true, "{usual}");
    // The table says why no method is right, and that a smaller Δt is no cure.
    let o = steplab(&["advise", "--k", "1", "--dt", "1e-300"]);
    let text = String::from_utf8_lossy(&o.stdout);
    let last = text.lines().last().unwrap();
    assert!(
        last.starts_with("no method shows the oscillation") && last.contains("a larger --dt"),
        "{last}"
    );
}

/// Two explicit stages with a₂₁ = a huge, b = (1/2, 1/2): at Ω = 1, δ = 0
/// (Z = [[0, 1], [−1, 0]], Z² = −I) one step is I + Z + (a/2)·Z², so
/// G = (1 − a/2)·I + Z with eigenvalues (1 − a/2) ± i. Past a ≈ 1e154 the
/// squares in the 2×2 eigenvalue formula overflow; both eigenvalues still
/// come out within round-off of 1 − a/2 (the ±i is below the last digit).
#[test]
fn eigenvalues_of_huge_matrices_stay_finite_and_right() {
    for a in [1e200, 1e308] {
        let file = crate::support::temp_file(
            "huge-stage.toml",
            &format!(
                "name = \"huge\"\nc = [0.0, {a:e}]\na = [[0.0, 0.0], [{a:e}, 0.0]]\nb = [0.5, 0.5]\norder = 1\n"
            ),
        );
        let method = format!("rk:{}", file.display());
        let v = json(&["eig", "-m", &method, "--omega", "1", "--format", "json"]);
        let exact = 1.0 - a / 2.0;
        for l in v["eigenvalues"].as_array().unwrap() {
            let (re, im) = (l["re"].as_f64().unwrap(), l["im"].as_f64().unwrap());
            assert!(
                (re - exact).abs() <= 4e-16 * exact.abs() && im.abs() <= 1.0,
                "a = {a:e}: {l}"
            );
        }
        let rho = v["spectral_radius"].as_f64().unwrap();
        assert!(
            (rho + exact).abs() <= 4e-16 * exact.abs(),
            "a = {a:e}: ρ = {rho}"
        );
        assert_eq!(v["class"], "unstable");
    }
}

/// A number in a message reads as a number: 1e308 is `1e308`, not the 309
/// digits of its plain decimal.
#[test]
fn huge_numbers_in_messages_are_short() {
    let file = crate::support::temp_file(
        "row-sum.toml",
        "name = \"x\"\nc = [0.0, 1.0]\na = [[0.0, 0.0], [1e308, 0.0]]\nb = [0.5, 0.5]\n",
    );
    let o = steplab(&["eig", "-m", &format!("rk:{}", file.display())]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("sums to 1e308 ") && e.len() < 400, "{e}");
}

/// A study's work is capped and the message names the flag that raises
/// it: `--d 1e8` makes the damped scene's steps 1e-9 and below, about
/// 2·10¹¹ steps per method over its period.
#[test]
fn studies_of_stiff_scenes_stop_at_a_step_cap() {
    for command in ["converge", "work-precision"] {
        refused(
            &[command, "--scene", "damped", "--d", "1e8", "-m", "rk4"],
            "above --max-steps 100000000",
        );
    }
    refused(
        &[
            "plot",
            "convergence",
            "--scene",
            "damped",
            "--d",
            "1e8",
            "-m",
            "rk4",
            "--out",
            "-",
        ],
        "--max-steps",
    );
    // The cap counts the runs' steps: 63 + 126 + 251 + 503 + 1005 = 1948
    // for the oscillator's five runs over 2π from Δt = 0.1.
    let capped = |cap: &str| {
        let args = [
            "converge",
            "--scene",
            "oscillator",
            "-m",
            "rk4",
            "--max-steps",
            cap,
        ];
        steplab(&args)
    };
    let (under, at) = (capped("1947"), capped("1948"));
    assert_eq!(under.status.code(), Some(2));
    assert!(
        stderr(&under).contains("1.948e3 fixed steps"),
        "{}",
        stderr(&under)
    );
    assert!(at.status.success(), "{}", stderr(&at));
    refused(
        &[
            "work-precision",
            "--scene",
            "oscillator",
            "--repeats",
            "1e3",
        ],
        "not a whole number from 1 to 1000",
    );
    refused(
        &[
            "simulate",
            "--scene",
            "oscillator",
            "-m",
            "rk4",
            "--t-end",
            "1e-300",
        ],
        "--t-end 1e-300 is shorter than half a step of --dt 0.1",
    );
}
