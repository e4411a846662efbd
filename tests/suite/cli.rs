//! The command line: limits as the theory gives them, `check` exit codes, bad
//! input (one line on stderr, exit 2, no panic), deterministic output.

use crate::support::{assert_bad_input, steplab, steplab_stdout_with, temp_file};
use std::process::Output;

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// Each `(file name, spec text, expected words)`: `check` refuses it as bad input.
fn assert_specs_refused(cases: &[(&str, &str, &str)]) {
    for (name, text, mentions) in cases {
        let p = temp_file(name, text);
        assert_bad_input(&["check", p.to_str().unwrap()], mentions);
    }
}

#[test]
fn limits_json_gives_every_method_as_the_theory_does() {
    let o = steplab(&["limits", "--format", "json"]);
    assert!(o.status.success());
    let rows: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let inf = f64::INFINITY;
    let r3 = 2.512745326618329; // 2 + z + z²/2 + z³/6 = 0
    let r3m = 1.5960716379833215; // 1 + z + z²/2 + z³/6 = 0
    let r4 = 2.785293563405282; // 24 + 12z + 4z² + z³ = 0
    let theory: [(&str, f64, f64, f64); 11] = [
        ("forward-euler", 0.0, 2.0, 1.0),
        ("backward-euler", inf, inf, inf),
        ("trapezoidal", inf, inf, 2.0),
        ("rk3", 3f64.sqrt(), r3, r3m),
        ("rk4", 2.0 * 2f64.sqrt(), r4, r4),
        ("symplectic-euler", 2.0, 2.0, 1.0),
        ("leapfrog", 2.0, 2.0, 1.0),
        ("newmark-average-acceleration", inf, inf, 2.0),
        ("central-difference", 2.0, inf, 2.0),
        ("linear-acceleration", 2.0 * 3f64.sqrt(), inf, 2.0),
        ("fox-goodwin", 6f64.sqrt(), inf, 2.0),
    ];
    let rows = rows.as_array().unwrap();
    // The notes' methods come first; the other families are checked in tests/suite/families.rs.
    assert!(rows.len() > theory.len());
    for (row, (name, w, ds, dm)) in rows.iter().zip(theory) {
        assert_eq!(row["method"], name);
        for (key, t) in [
            ("omega_stable", w),
            ("delta_stable", ds),
            ("delta_monotone", dm),
        ] {
            let v = &row[key];
            if t.is_infinite() {
                assert!(
                    v.is_null(),
                    "{name} {key}: expected null (unbounded), got {v}"
                );
            } else {
                let v = v.as_f64().unwrap_or_else(|| panic!("{name} {key}: {v}"));
                // Bisection to 1e-12 relative, plus the shift by the round-off
                // tolerance, tol/|slope| of the crossing root: the slowest here is
                // Newmark γ = 1/2's (1 − δ/2)/(1 + δ/2) at δ = 2, slope −1/4.
                let shift = 4.0 * steplab::analysis::DEFAULT_TOLERANCE;
                assert!(
                    (v - t).abs() <= 1e-12 * t.max(1.0) + shift,
                    "{name} {key}: {v} vs theory {t}"
                );
            }
        }
    }
}

#[test]
fn check_passes_on_the_seed_and_fails_naming_a_wrong_value() {
    let seed = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/seed-limits.toml");
    let o = steplab(&["check", seed]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    let wrong = temp_file(
        "wrong.toml",
        "[[expect]]\nmethod = \"rk4\"\nomega_stable = 2.9\n[[expect]]\nmethod = \"symplectic-euler\"\nomega_stable = 2.0\n",
    );
    let o = steplab(&["check", wrong.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    let fail = out
        .lines()
        .find(|l| l.contains("FAIL") && l.starts_with("rk4"))
        .expect("a FAIL row for rk4");
    assert!(
        fail.contains("omega_stable") && fail.contains("2.9") && fail.contains("2.8284271247"),
        "{fail}"
    );
    assert!(
        out.lines()
            .any(|l| l.starts_with("symplectic-euler") && l.trim_end().ends_with("ok"))
    );
    // Unbounded expected but finite measured, and a wrong property, fail too.
    let wrong = temp_file(
        "wrong2.toml",
        "[[expect]]\nmethod = \"rk3\"\nomega_stable = \"unbounded\"\n[[expect]]\nmethod = \"rk4\"\narea_preserving = true\n",
    );
    let o = steplab(&["check", wrong.to_str().unwrap(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["failed"], 2);
}

#[test]
fn spec_file_errors_name_file_line_and_key() {
    let cases = [
        (
            "syntax.toml",
            "[[expect]]\nmethod = \"rk4\nomega_stable = 2\n",
            "syntax.toml:2",
        ),
        (
            "key.toml",
            "[[expect]]\nmethod = \"rk4\"\nomega_stabel = 2\n",
            "omega_stabel",
        ),
        (
            "method.toml",
            "tolerance = 1e-9\n[[expect]]\nmethod = \"rk5\"\nomega_stable = 2\n",
            "method.toml:3",
        ),
        (
            "value.toml",
            "[[expect]]\nmethod = \"rk4\"\nomega_stable = \"infinite\"\n",
            "value.toml:3",
        ),
        (
            "negative.toml",
            "[[expect]]\nmethod = \"rk4\"\nomega_stable = -1\n",
            "omega_stable",
        ),
        (
            "tol.toml",
            "tolerance = 0\n[[expect]]\nmethod = \"rk4\"\nomega_stable = 2\n",
            "tolerance",
        ),
        ("empty.toml", "tolerance = 1e-9\n", "no expectations"),
        (
            "max.toml",
            "max = 1e308\n[[expect]]\nmethod = \"rk4\"\nomega_stable = 2\n",
            "max.toml:1",
        ),
        (
            "point.toml",
            "[[expect]]\nmethod = \"rk4\"\nspectral_radius = { omega = 1e154, delta = 0, value = 1 }\n",
            "1e8",
        ),
        (
            "nothing.toml",
            "[[expect]]\nmethod = \"rk4\"\n",
            "checks nothing",
        ),
    ];
    assert_specs_refused(&cases);
    assert_bad_input(
        &["check", "/nonexistent/spec.toml"],
        "/nonexistent/spec.toml",
    );
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["eig", "--method", "rk5", "--omega", "1"],
            "unknown method 'rk5'",
        ),
        (
            &[
                "eig",
                "--method",
                "newmark:beta=0.25,delta=1",
                "--omega",
                "1",
            ],
            "its parameters are beta, gamma",
        ),
        (
            &["eig", "--method", "rk", "--omega", "1"],
            "needs a file: rk:FILE.toml",
        ),
        (
            &["eig", "--method", "partitioned", "--omega", "1"],
            "needs a file: partitioned:FILE.toml",
        ),
        (
            &[
                "eig",
                "--method",
                "newmark:beta=0.25,gamma=0.5,alpha=1",
                "--omega",
                "1",
            ],
            "alpha",
        ),
        (
            &[
                "eig",
                "--method",
                "newmark:beta=x,gamma=0.5",
                "--omega",
                "1",
            ],
            "beta",
        ),
        (
            &["eig", "--method", "newmark:beta0.25", "--omega", "1"],
            "key=value",
        ),
        (
            &["eig", "--method", "rk4:beta=1", "--omega", "1"],
            "takes no parameters",
        ),
        (&["eig", "--method", "rk4", "--omega", "-1"], "negative"),
        (&["eig", "--method", "rk4", "--omega", "nan"], "finite"),
        (&["eig", "--method", "rk4", "--omega", "inf"], "finite"),
        (
            &["eig", "--method", "rk4", "--omega", "1", "--delta", "-0.1"],
            "negative",
        ),
        (&["eig", "--method", "rk4"], "--omega"),
        (&["advise", "--k", "-1", "--dt", "0.1"], "negative"),
        (
            &["advise", "--k", "1", "--d", "NaN", "--dt", "0.1"],
            "finite",
        ),
        (&["advise", "--k", "1", "--dt", "0"], "> 0"),
        (&["advise", "--k", "1", "--dt", "-0.1"], "> 0"),
        (&["advise", "--k", "1", "--dt", "inf"], "finite"),
        (
            &["sweep", "-m", "rk4", "--resolution", "0"],
            "whole number ≥ 1",
        ),
        (
            &[
                "sweep",
                "-m",
                "rk4",
                "--resolution",
                "1000000",
                "--format",
                "json",
            ],
            "memory",
        ),
        // CSV streams, so only the time bounds it.
        (
            &[
                "sweep",
                "-m",
                "rk4",
                "--resolution",
                "1000000",
                "--format",
                "csv",
            ],
            "more than a sweep classifies in minutes",
        ),
        (
            &[
                "sweep",
                "-m",
                "rk4",
                "--resolution",
                "99999999999999999999999",
            ],
            "resolution",
        ),
        (&["sweep", "-m", "rk4", "--omega", "3:1"], "reversed"),
        (&["sweep", "-m", "rk4", "--omega", "3"], "A:B"),
        (&["limits", "--max", "0"], "> 0"),
        (&["limits", "--tolerance", "-1"], "> 0"),
        (&["nosuchcommand"], "nosuchcommand"),
    ];
    for (args, mentions) in cases {
        assert_bad_input(args, mentions);
    }
}

#[test]
fn eig_json_has_the_documented_keys() {
    let o = steplab(&[
        "eig",
        "--method",
        "symplectic-euler",
        "--omega",
        "1",
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "method",
        "omega",
        "delta",
        "matrix",
        "eigenvalues",
        "spectral_radius",
        "det",
        "period_error",
        "damping_ratio",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // Symplectic Euler at Ω = 1: G = [[0, 1], [−1, 1]], λ = e^{±iπ/3}.
    assert_eq!(v["matrix"], serde_json::json!([[0.0, 1.0], [-1.0, 1.0]]));
    let theta = std::f64::consts::PI / 3.0;
    assert!((v["period_error"].as_f64().unwrap() - (1.0 / theta - 1.0)).abs() < 1e-12);
    assert!((v["det"].as_f64().unwrap() - 1.0).abs() < 1e-15);
}

#[test]
fn sweep_classifies_the_plane() {
    let o = steplab(&[
        "sweep",
        "-m",
        "forward-euler",
        "-m",
        "backward-euler",
        "--omega",
        "0:4",
        "--delta",
        "0:4",
        "-r",
        "41",
    ]);
    assert!(o.status.success());
    let out = stdout(&o);
    let be = out
        .lines()
        .find(|l| l.starts_with("backward-euler"))
        .unwrap();
    let cells: Vec<u64> = be
        .split_whitespace()
        .skip(1)
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(cells[0], 41 * 41);
    assert_eq!(
        cells[1], 0,
        "backward Euler is stable on the whole quadrant"
    );
    assert_eq!(cells[1] + cells[2] + cells[3], cells[0]);
    // CSV: forward Euler on a = −Dv (Ω = 0) at δ = 0.5 decays monotonically (r = 0.5),
    // at δ = 1.5 it oscillates (r = −0.5), at δ = 3 it is unstable (r = −2).
    let o = steplab(&[
        "sweep",
        "-m",
        "forward-euler",
        "--omega",
        "0:0",
        "--delta",
        "0:3",
        "-r",
        "7",
        "--format",
        "csv",
    ]);
    let csv = stdout(&o);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "method,omega,delta,status,class,spectral_radius,det"
    );
    assert_eq!(lines.len(), 1 + 49);
    let class_at = |delta: &str| {
        lines
            .iter()
            .find(|l| l.split(',').nth(2) == Some(delta))
            .unwrap()
            .split(',')
            .nth(4)
            .unwrap()
            .to_string()
    };
    assert_eq!(class_at("0.5"), "stable-monotone");
    assert_eq!(class_at("1.5"), "stable-oscillating");
    assert_eq!(class_at("3"), "unstable");
}

#[test]
fn advise_recommends_a_stable_method_that_behaves_like_the_exact_motion() {
    // Stiff spring at a 60 Hz frame: Ω = 0.0167·√(1e6) ≈ 16.7, beyond every explicit limit.
    let o = steplab(&[
        "advise",
        "--k",
        "1e6",
        "--dt",
        "0.0166666",
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let first = &v["verdicts"][0];
    assert_eq!(first["stable"], true);
    assert_eq!(first["solve"], "implicit");
    let names: Vec<&str> = v["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["method"].as_str().unwrap())
        .collect();
    let rk4 = names.iter().position(|n| *n == "rk4").unwrap();
    assert!(v["verdicts"][rk4]["stable"] == false);
    // Heavy damping (δ = 3 ≥ 2Ω): the exact motion does not oscillate; the first
    // recommendation must not either.
    let o = steplab(&[
        "advise", "--k", "1", "--d", "30", "--dt", "0.1", "--format", "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["exact_oscillates"], false);
    assert_eq!(v["verdicts"][0]["class"], "stable-monotone");
}

#[test]
fn output_is_deterministic() {
    for args in [
        &["limits", "--format", "json"][..],
        &["methods", "--format", "csv"][..],
        &["sweep", "-m", "rk4", "-r", "30", "--format", "csv"][..],
        &["advise", "--k", "10", "--d", "0.1", "--dt", "0.05"][..],
    ] {
        assert_eq!(steplab(args).stdout, steplab(args).stdout, "{args:?}");
    }
}

#[test]
fn methods_lists_every_builtin_name() {
    let out = stdout(&steplab(&["methods", "--format", "json"]));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "forward-euler",
            "backward-euler",
            "trapezoidal",
            "rk3",
            "rk4",
            "symplectic-euler",
            "leapfrog",
            "newmark-average-acceleration",
            "central-difference",
            "linear-acceleration",
            "fox-goodwin",
            "generalized-alpha:rho=0.8",
            "hht-alpha:alpha=-0.1",
            "wbz-alpha:alpha=-0.1",
            "wilson-theta:theta=1.4",
            "bathe",
            "implicit-midpoint",
            "gauss-legendre-2",
            "bdf2",
            "numerov",
            "stormer-cowell4",
            "velocity-verlet",
            "position-verlet",
            "symplectic-euler-b",
            "stormer-verlet",
            "forest-ruth",
            "yoshida4",
            "yoshida6",
            "pefrl",
            "blanes-moan-srkn6b",
            "nystrom4",
            "dopri5",
            "dop853",
            "bs3",
            "heun",
        ]
    );
    // Every listed name parses back to the method.
    for name in &names {
        let o = steplab(&["eig", "-m", name, "--omega", "0.5"]);
        assert!(o.status.success(), "{name}");
    }
    for sub in [
        "methods", "eig", "limits", "sweep", "check", "advise", "report", "family",
    ] {
        let o = steplab(&[sub, "--help"]);
        assert!(
            o.status.success() && stdout(&o).contains("Usage"),
            "{sub} --help"
        );
    }
}

#[test]
fn report_writes_into_out_and_refuses_unwritable_folders() {
    let dir = std::env::temp_dir().join(format!("steplab-cli-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("r");
    let o = steplab(&[
        "report",
        "--out",
        out.to_str().unwrap(),
        "--resolution",
        "20",
        "-m",
        "rk4",
        "-m",
        "symplectic-euler",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        o.stderr.is_empty(),
        "no progress bar when stderr is not a terminal: {}",
        stderr(&o)
    );
    assert!(stdout(&o).starts_with("wrote "));
    assert!(out.join("README.md").exists() && out.join("stability-rk4.svg").exists());
    assert!(
        !out.join("stability-forward-euler.svg").exists(),
        "only the chosen methods"
    );
    // A folder that cannot be created: its parent is a regular file.
    let blocker = temp_file("blocker", "not a folder");
    let bad = blocker.join("reports");
    assert_bad_input(
        &[
            "report",
            "--out",
            bad.to_str().unwrap(),
            "--resolution",
            "20",
            "-m",
            "rk4",
        ],
        "--out",
    );
    assert_bad_input(&["report", "--resolution", "1"], "resolution");
    assert_bad_input(&["report", "--omega-max", "0"], "> 0");
}

#[test]
fn simulate_converge_and_work_precision_from_the_command_line() {
    let o = steplab(&[
        "simulate", "--scene", "damped", "--k", "4", "--d", "1", "-m", "rk4", "--dt", "0.01",
        "--steps", "300", "--format", "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "final",
        "max_energy_error",
        "final_energy_error",
        "diverged",
        "force_evaluations",
        "wall_seconds",
    ] {
        assert!(v.get(key).is_some(), "simulate JSON lacks {key}");
    }
    assert_eq!(
        v["force_evaluations"],
        4 * 300,
        "RK4: four evaluations per step"
    );
    // Global RK4 error ≈ t·ω⁵Δt⁴/120 ≈ 8e-9 here (ω ≈ 2, t = 3).
    assert!(v["max_position_error"].as_f64().unwrap() < 1e-8);
    // Forward Euler on the oscillator diverges (energy past 10⁶ × start) and stops there.
    let o = steplab(&[
        "simulate",
        "--scene",
        "oscillator",
        "-m",
        "forward-euler",
        "--dt",
        "0.5",
        "--steps",
        "100000",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["diverged"], true);
    assert!(v["steps_taken"].as_u64().unwrap() < 100_000);
    // Fireworks runs, deterministically in everything but time, and in the
    // instruction set its lanes run with.
    let fw = |simd: &str| {
        let out = steplab_stdout_with(
            &[
                "simulate",
                "--scene",
                "fireworks",
                "-m",
                "symplectic-euler",
                "--steps",
                "600",
                "--format",
                "json",
            ],
            "2",
            simd,
        );
        let mut v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        v["wall_seconds"] = serde_json::Value::Null;
        v
    };
    let first = fw("on");
    assert!(first["particle_steps"].as_u64().unwrap() > 0);
    assert_eq!(first, fw("on"));
    assert_eq!(first, fw("off"), "fireworks differs with STEPLAB_SIMD=off");
    // converge: JSON [{method, order}].
    let o = steplab(&[
        "converge",
        "--scene",
        "oscillator",
        "-m",
        "rk4",
        "-m",
        "leapfrog",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v[0]["method"], "rk4");
    assert!((v[0]["order"].as_f64().unwrap() - 4.0).abs() < 0.2);
    assert!((v[1]["order"].as_f64().unwrap() - 2.0).abs() < 0.2);
    // work-precision: points with cost and error, and an SVG when asked.
    let svg = std::env::temp_dir().join(format!("steplab-wp-{}.svg", std::process::id()));
    let o = steplab(&[
        "work-precision",
        "--scene",
        "orbit",
        "-m",
        "rk4",
        "--repeats",
        "1",
        "--format",
        "csv",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    assert!(
        csv.starts_with(
            "method,dt,rtol,steps,rejected,final_position_error,max_position_error,max_energy_error,force_evaluations"
        )
    );
    assert_eq!(csv.lines().count(), 1 + 12);
    roxmltree::Document::parse(&std::fs::read_to_string(&svg).unwrap()).unwrap();
    // Bad input.
    assert_bad_input(&["simulate", "--scene", "planet", "-m", "rk4"], "planet");
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "orbit",
            "--eccentricity",
            "1",
            "-m",
            "rk4",
        ],
        "below 1",
    );
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "oscillator",
            "--d",
            "0.5",
            "-m",
            "rk4",
        ],
        "damped",
    );
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "chain",
            "--particles",
            "0",
            "-m",
            "rk4",
        ],
        "particles",
    );
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "oscillator",
            "-m",
            "rk4",
            "--dt",
            "0",
        ],
        "> 0",
    );
    assert_bad_input(
        &["converge", "--scene", "fireworks"],
        "[possible values: projectile, oscillator, damped, orbit, pendulum]",
    );
    assert_bad_input(
        &["work-precision", "--scene", "chain"],
        "[possible values: projectile, oscillator, damped, orbit, pendulum]",
    );
}

#[test]
fn negative_counts_and_unoffered_formats_say_what_is_valid() {
    assert_bad_input(&["sweep", "-m", "rk4", "-r", "-5"], "whole number ≥ 1");
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "oscillator",
            "-m",
            "rk4",
            "--steps",
            "-1",
        ],
        "steps",
    );
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "fireworks",
            "-m",
            "rk4",
            "--seed",
            "-1",
        ],
        "whole number ≥ 0",
    );
    assert_bad_input(
        &["check", "examples/seed-limits.toml", "--format", "xml"],
        "markdown",
    );
    let o = steplab(&["advise", "--k", "0", "--dt", "0.1"]);
    assert!(stdout(&o).contains("does not move"), "{}", stdout(&o));
}

#[test]
fn report_refuses_a_file_as_target_and_simulate_says_where_it_starts() {
    let file = temp_file("not-a-folder", "x");
    assert_bad_input(
        &["report", "--out", file.to_str().unwrap()],
        "exists and is not a folder",
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    let o = steplab(&[
        "simulate", "--scene", "orbit", "-m", "rk4", "--format", "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Perihelion of the e = 0.6 orbit with GM = 1, a = 1: (1 − e, 0), speed √((1 + e)/(1 − e)) = 2.
    assert_eq!(v["initial"]["x"], serde_json::json!([0.4, 0.0]));
    assert!((v["initial"]["v"][1].as_f64().unwrap() - 2.0).abs() < 1e-15);
    assert!(v["error_norm"].as_str().unwrap().contains("max"));
}

#[test]
fn spec_shape_errors_name_the_key_the_form_and_the_line() {
    let cases = [
        (
            "t.toml",
            "tolerance = \"tight\"\n[[expect]]\nmethod = \"rk4\"\nomega_stable = 2\n",
            "t.toml:1: key 'tolerance' must be a number",
        ),
        (
            "l.toml",
            "[[expect]]\nmethod = \"rk4\"\nomega_stable = 2\n[[expect]]\nmethod = \"bathe\"\nomega_stable = true\n",
            "l.toml:6: key 'omega_stable': expected a number ≥ 0 or \"unbounded\"",
        ),
        (
            "a.toml",
            "[expect]\nmethod = \"rk4\"\nomega_stable = 2\n",
            "write each as [[expect]]",
        ),
        (
            "b.toml",
            "[[expect]]\nmethod = \"rk4\"\narea_preserving = 1\n",
            "key 'area_preserving': expected true or false",
        ),
    ];
    assert_specs_refused(&cases);
}

#[test]
fn an_svg_that_cannot_be_written_says_why() {
    assert_bad_input(
        &[
            "converge",
            "--scene",
            "oscillator",
            "-m",
            "rk4",
            "--svg",
            "/proc/steplab.svg",
        ],
        "cannot write '/proc/steplab.svg'",
    );
    let dir = std::env::temp_dir().join(format!("steplab-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("c.svg");
    let o = steplab(&[
        "converge",
        "--scene",
        "oscillator",
        "-m",
        "rk4",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // Nothing left behind but the figure.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}

#[test]
fn omega_and_delta_past_1e8_are_refused_everywhere_with_the_largest_accepted_value() {
    let cases: &[&[&str]] = &[
        &["eig", "-m", "rk4", "--omega", "1e308"],
        &["eig", "-m", "symplectic-euler", "--omega", "1e154"],
        &["eig", "-m", "rk4", "--omega", "1", "--delta", "1e200"],
        &["limits", "-m", "backward-euler", "--max", "1e308"],
        &["sweep", "-m", "backward-euler", "--omega", "0:1e308"],
        &["sweep", "-m", "rk4", "--delta", "0:1.0000001e8"],
        &["family", "newmark", "--omega", "1e9"],
        &["report", "--omega-max", "1e9"],
    ];
    for args in cases {
        assert_bad_input(args, "give at most 1e8");
    }
    // advise names the largest Δt for the given K (1e8/√K) or D (1e8/D).
    assert_bad_input(
        &["advise", "--k", "1e300", "--dt", "1e300"],
        "--dt at most 1e-142",
    );
    assert_bad_input(
        &["advise", "--k", "1", "--d", "1e10", "--dt", "1"],
        "--dt at most 0.01",
    );
    // 1e8 itself is accepted, and gives finite numbers.
    let o = steplab(&["eig", "-m", "rk4", "--omega", "1e8", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["spectral_radius"].as_f64().unwrap().is_finite());
    let o = steplab(&["limits", "-m", "backward-euler", "--max", "1e8"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("unbounded"));
}

#[test]
fn every_csv_output_is_rfc4180_with_rows_as_wide_as_the_header() {
    // A spec with commas in its name must be one quoted field everywhere.
    let m = "newmark:beta=0.3,gamma=0.6";
    let cases: &[&[&str]] = &[
        &["methods", "-m", m, "--format", "csv"],
        &["eig", "-m", m, "--omega", "1", "--format", "csv"],
        &["limits", "-m", m, "--format", "csv"],
        &["sweep", "-m", m, "-r", "3", "--format", "csv"],
        &[
            "advise", "--k", "4", "--dt", "0.1", "-m", m, "--format", "csv",
        ],
        &[
            "family", "newmark", "--gamma", "0.5:0.6", "-p", "2", "--format", "csv",
        ],
        &[
            "simulate",
            "--scene",
            "oscillator",
            "-m",
            m,
            "--steps",
            "3",
            "--format",
            "csv",
        ],
        &[
            "converge",
            "--scene",
            "oscillator",
            "-m",
            m,
            "--format",
            "csv",
        ],
    ];
    for args in cases {
        let o = steplab(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        let mut reader = csv::ReaderBuilder::new().from_reader(&o.stdout[..]);
        let width = reader.headers().unwrap().len();
        let mut rows = 0;
        for record in reader.records() {
            let record = record.unwrap_or_else(|e| panic!("{args:?}: {e}"));
            assert_eq!(record.len(), width, "{args:?}: {record:?}");
            rows += 1;
        }
        assert!(rows > 0, "{args:?}: no rows");
    }
}

#[test]
fn csv_sweeps_stream_in_order_and_do_not_depend_on_the_thread_count() {
    // 130 rows: two full blocks of 64 and a remainder of 2.
    let args = [
        "sweep", "-m", "rk4", "-m", "bdf2", "-r", "130", "--omega", "0:3", "--delta", "0:3",
        "--format", "csv",
    ];
    let run = |threads: &str, simd: &str| steplab_stdout_with(&args, threads, simd);
    let (one, two) = (run("1", "on"), run("2", "on"));
    assert!(one == two, "CSV bytes differ between 1 and 2 threads");
    assert!(
        one == run("2", "off"),
        "CSV bytes differ with the SIMD kernels forced off"
    );
    // In order: δ-major, then Ω, method by method — as the points of `sweep`.
    let grid = steplab::analysis::Grid {
        omega: steplab::analysis::Interval { lo: 0.0, hi: 3.0 },
        delta: steplab::analysis::Interval { lo: 0.0, hi: 3.0 },
        resolution: 130,
    };
    let mut reader = csv::Reader::from_reader(&one[..]);
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2 * 130 * 130);
    for (k, spec) in ["rk4", "bdf2"].iter().enumerate() {
        let method: steplab::method::Method = spec.parse().unwrap();
        let points = steplab::analysis::sweep(&method, &grid, 1e-12);
        for (p, row) in points.iter().zip(&rows[k * 130 * 130..]) {
            assert_eq!(&row[0], *spec);
            assert_eq!(row[1].parse::<f64>().unwrap(), p.omega);
            assert_eq!(row[2].parse::<f64>().unwrap(), p.delta);
            assert_eq!(&row[3], p.status());
            assert_eq!(&row[4], p.class.unwrap().name());
        }
    }
}

#[test]
fn summaries_do_not_depend_on_the_thread_count_or_the_instruction_set() {
    // One method per kind of kernel: explicit and implicit 2×2, 3×3, 4×4; a
    // resolution that is not a multiple of any lane count.
    let args = [
        "sweep",
        "-m",
        "symplectic-euler",
        "-m",
        "trapezoidal",
        "-m",
        "hht-alpha:alpha=-0.1",
        "-m",
        "bdf2",
        "-r",
        "203",
        "--omega",
        "0:3",
        "--delta",
        "0:6",
        "--format",
        "json",
    ];
    let run = |threads: &str, simd: &str| steplab_stdout_with(&args, threads, simd);
    let reference = run("2", "on");
    for (threads, simd) in [("1", "on"), ("1", "off"), ("2", "off")] {
        assert!(
            run(threads, simd) == reference,
            "JSON differs with {threads} thread(s), SIMD {simd}"
        );
    }
    let summary = [
        "sweep",
        "-m",
        "rk4",
        "-m",
        "wbz-alpha:alpha=-0.1",
        "-r",
        "203",
    ];
    let run = |threads: &str, simd: &str| steplab_stdout_with(&summary, threads, simd);
    let reference = run("2", "on");
    assert!(!reference.is_empty());
    for (threads, simd) in [("1", "on"), ("1", "off"), ("2", "off")] {
        assert!(
            run(threads, simd) == reference,
            "summary differs with {threads}, {simd}"
        );
    }
}
