//! Time series and the energy, decay and phase-area figures: samples carry
//! the scene's own energy and exact solution at the sampled state, a sampled
//! run is the same run, `simulate --trajectory` streams them to CSV by the
//! output rules, and the figures draw what the theory says (closed-form
//! bounds, decay factors, divergence steps), with captions that name what is
//! drawn and the styles it is drawn with.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use steplab::figure::{Layer, RenderOptions, to_svg};
use steplab::method::Method;
use steplab::plot::{Plot, Request, kind};
use steplab::scene::{
    AdaptiveOptions, BuiltinScene, Chain, Orbit, Oscillator, Run, Sample, SampledError, Sampling,
    run_adaptive, run_adaptive_sampled, run_sampled,
};

use crate::support::{assert_bad_input, steplab};

fn method(spec: &str) -> Method {
    spec.parse().unwrap()
}

/// What a test keeps of a sample.
#[derive(Clone, Debug, PartialEq)]
struct Row {
    step: usize,
    t: f64,
    x: Vec<f64>,
    v: Vec<f64>,
    energy: Option<f64>,
    energy_error: Option<f64>,
    position_error: Option<f64>,
}

fn row(s: &Sample<'_>) -> Row {
    Row {
        step: s.step,
        t: s.t,
        x: s.x.to_vec(),
        v: s.v.to_vec(),
        energy: s.energy,
        energy_error: s.energy_error,
        position_error: s.position_error,
    }
}

/// A fixed-step sampled run of `scene`, every `every` steps.
fn sampled(
    scene: &BuiltinScene,
    m: &Method,
    dt: f64,
    steps: usize,
    every: usize,
) -> (Run, Vec<Row>) {
    let mut rows = Vec::new();
    let mut sink = |s: &Sample<'_>| -> Result<(), ()> {
        rows.push(row(s));
        Ok(())
    };
    let sampling = Sampling {
        every,
        sink: &mut sink,
    };
    let r = scene.run_sampled(m, dt, steps, &|_| {}, sampling).unwrap();
    (r, rows)
}

/// The run without its wall time (the one field that differs between runs).
fn timeless(mut r: Run) -> Run {
    r.wall_seconds = 0.0;
    r
}

#[test]
fn samples_come_every_n_steps_with_the_start_and_the_last_step() {
    let scene = BuiltinScene::Oscillator(Oscillator::new(4.0, 0.0));
    let (r, rows) = sampled(&scene, &method("rk4"), 0.01, 103, 25);
    let steps: Vec<usize> = rows.iter().map(|r| r.step).collect();
    assert_eq!(steps, [0, 25, 50, 75, 100, 103]);
    for row in &rows {
        assert_eq!(row.t, row.step as f64 * 0.01, "t of step {}", row.step);
    }
    assert_eq!(r.steps_taken, 103);
    // The last sample is the run's final state.
    let last = rows.last().unwrap();
    assert_eq!(last.x, r.final_state.x);
    assert_eq!(last.v, r.final_state.v);
}

#[test]
fn the_energy_and_error_columns_are_the_scenes_formulas_at_the_sampled_state() {
    // x'' = −Kx from (1, 1): E = (v² + Kx²)/2, E₀ = (1 + K)/2, and the exact
    // x(t) = cos ωt + sin(ωt)/ω with ω = √K.
    let k: f64 = 4.0;
    let w = k.sqrt();
    let scene = BuiltinScene::Oscillator(Oscillator::new(k, 0.0));
    for spec in ["symplectic-euler", "rk4", "backward-euler", "leapfrog"] {
        let (_, rows) = sampled(&scene, &method(spec), 0.05, 400, 7);
        let e0 = 0.5 * (1.0 + k);
        for r in &rows {
            let (x, v) = (r.x[0], r.v[0]);
            let e = 0.5 * (v * v + k * x * x);
            assert_eq!(r.energy, Some(e), "{spec} step {}", r.step);
            let err = r.energy_error.unwrap();
            assert!(((e - e0).abs() / e0 - err).abs() <= 1e-15, "{spec}: {err}");
            let exact = (w * r.t).cos() + (w * r.t).sin() / w;
            let pos = r.position_error.unwrap();
            assert!(
                ((x - exact).abs() - pos).abs() <= 1e-13,
                "{spec} at t = {}: {pos} vs |{x} − {exact}|",
                r.t
            );
        }
        assert_eq!(rows[0].energy_error, Some(0.0));
    }
}

#[test]
fn sampling_changes_nothing_about_the_run() {
    let scenes = [
        BuiltinScene::Oscillator(Oscillator::new(1.0, 0.3)),
        BuiltinScene::Orbit(Orbit::new(0.6)),
        BuiltinScene::Chain(Chain::new(5, 1.0, 0.0)),
    ];
    for scene in &scenes {
        for spec in ["rk4", "leapfrog", "trapezoidal", "hht-alpha:alpha=-0.1"] {
            let m = method(spec);
            let plain = scene.run(&m, 0.02, 300);
            let (with, rows) = sampled(scene, &m, 0.02, 300, 1);
            assert_eq!(timeless(plain), timeless(with), "{scene} {spec}");
            assert_eq!(rows.len(), 301);
        }
    }
    let o = AdaptiveOptions::new(1e-7, 1e-10, 6.0);
    let orbit = Orbit::new(0.6);
    let (plain, history) = run_adaptive(&orbit, &method("dopri5"), &o).unwrap();
    let mut rows = Vec::new();
    let mut sink = |s: &Sample<'_>| -> Result<(), ()> {
        rows.push(row(s));
        Ok(())
    };
    let (with, history2) = run_adaptive_sampled(
        &orbit,
        &method("dopri5"),
        &o,
        Sampling {
            every: 1,
            sink: &mut sink,
        },
    )
    .unwrap();
    assert_eq!(timeless(plain), timeless(with.clone()));
    assert_eq!(history, history2);
    // One sample per accepted step and the start; times increase to the end.
    assert_eq!(rows.len(), with.accepted_steps + 1);
    assert!(rows.windows(2).all(|w| w[1].t > w[0].t));
    assert_eq!(rows.last().unwrap().t, 6.0);
    // The orbit's energy v²/2 − 1/r (GM = 1) at each sampled state.
    for r in &rows {
        let e = 0.5 * (r.v[0].powi(2) + r.v[1].powi(2)) - 1.0 / r.x[0].hypot(r.x[1]);
        assert!((r.energy.unwrap() - e).abs() <= 1e-15, "{}", r.t);
    }
}

#[test]
fn a_sink_error_stops_the_run_and_is_returned() {
    let mut calls = 0;
    let mut sink = |s: &Sample<'_>| -> Result<(), String> {
        calls += 1;
        if s.step >= 20 {
            Err(format!("full at step {}", s.step))
        } else {
            Ok(())
        }
    };
    let sampling = Sampling {
        every: 10,
        sink: &mut sink,
    };
    let e = run_sampled(
        &Oscillator::new(1.0, 0.0),
        &method("rk4"),
        0.01,
        1000,
        &|_| {},
        sampling,
    );
    assert_eq!(e, Err("full at step 20".to_string()));
    assert_eq!(calls, 3, "steps 0, 10, 20 and nothing after the error");
    let mut sink = |_: &Sample<'_>| -> Result<(), &str> { Err("no") };
    let o = AdaptiveOptions::new(1e-6, 1e-9, 1.0);
    let r = run_adaptive_sampled(
        &Orbit::new(0.0),
        &method("bs3"),
        &o,
        Sampling {
            every: 1,
            sink: &mut sink,
        },
    );
    assert_eq!(r.unwrap_err(), SampledError::Sink("no"));
    // A method without an estimate is the run's error, not the sink's.
    let mut sink = |_: &Sample<'_>| -> Result<(), &str> { Ok(()) };
    let r = run_adaptive_sampled(
        &Orbit::new(0.0),
        &method("rk4"),
        &o,
        Sampling {
            every: 1,
            sink: &mut sink,
        },
    );
    assert!(matches!(r, Err(SampledError::Run(_))));
}

#[test]
fn a_diverging_run_is_sampled_up_to_the_step_it_diverges_at() {
    // Forward Euler on x'' = −x multiplies x² + v² by exactly 1 + Δt² per
    // step, so E_n = 1.25ⁿ·E₀ at Δt = 0.5 and E passes 10⁶·E₀ at n = 62.
    let n = (1e6f64.ln() / 1.25f64.ln()).ceil() as usize;
    assert_eq!(n, 62);
    let scene = BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0));
    let (r, rows) = sampled(&scene, &method("forward-euler"), 0.5, 10_000, 25);
    assert!(r.diverged);
    let last = rows.last().unwrap();
    assert_eq!(last.step, n);
    let expected = 1.25f64.powi(n as i32) - 1.0;
    assert!((last.energy_error.unwrap() / expected - 1.0).abs() < 1e-12);
    let steps: Vec<usize> = rows.iter().map(|r| r.step).collect();
    assert_eq!(steps, [0, 25, 50, 62]);
}

/// A fresh path in this test's temporary folder (nothing there).
fn fresh(name: &str) -> PathBuf {
    let p = crate::support::temp_file(name, "");
    std::fs::remove_file(&p).unwrap();
    p
}

fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let o = steplab(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

fn no_staging_files_beside(path: &Path) {
    let dir = path.parent().unwrap();
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".steplab-"))
        .collect();
    assert!(left.is_empty(), "staging files left: {left:?}");
}

#[test]
fn simulate_streams_the_trajectory_of_the_issues_example() {
    let path = fresh("orbit.csv");
    let p = path.to_str().unwrap();
    let v = json_of(&[
        "simulate",
        "--scene",
        "orbit",
        "-m",
        "rk4",
        "--steps",
        "200",
        "--trajectory",
        p,
        "--format",
        "json",
    ]);
    let (header, rows) = csv_rows(&path);
    assert_eq!(
        header,
        [
            "t",
            "x0",
            "x1",
            "v0",
            "v1",
            "energy",
            "energy_error",
            "position_error"
        ]
    );
    assert_eq!(rows.len(), 201);
    let number = |s: &str| s.parse::<f64>().unwrap();
    for (n, r) in rows.iter().enumerate() {
        assert_eq!(number(&r[0]), n as f64 * 0.01);
        let (x, y, vx, vy) = (number(&r[1]), number(&r[2]), number(&r[3]), number(&r[4]));
        // The Kepler energy v²/2 − 1/r at the written (rounded-back) state.
        let e = 0.5 * (vx * vx + vy * vy) - 1.0 / x.hypot(y);
        assert!((number(&r[5]) - e).abs() <= 1e-15, "row {n}");
        assert!((number(&r[6]) - (e + 0.5).abs() / 0.5).abs() <= 1e-14);
        assert!(number(&r[7]) >= 0.0);
    }
    // The numbers read back exactly: each cell is the shortest text of its
    // number, and the last row is the summary's final state, to the bit.
    for cell in rows.iter().flatten() {
        assert_eq!(&shortest(number(cell)), cell);
    }
    let last = rows.last().unwrap();
    let summary = fresh("summary.csv");
    let o = steplab(&[
        "simulate",
        "--scene",
        "orbit",
        "-m",
        "rk4",
        "--steps",
        "200",
        "--trajectory",
        summary.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    let text = String::from_utf8(o.stdout).unwrap();
    let (header, row) = text.split_once('\n').unwrap();
    let cell = |name: &str| {
        let at = header.split(',').position(|h| h == name).unwrap();
        row.trim_end().split(',').nth(at).unwrap().to_string()
    };
    for (name, column) in [
        ("final_x0", 1),
        ("final_x1", 2),
        ("final_v0", 3),
        ("final_v1", 4),
    ] {
        assert_eq!(cell(name), last[column], "{name}");
    }
    assert_eq!(cell("final_position_error"), last[7]);
    // And they are the JSON's (which serde_json parses to within an ulp).
    let fin = &v["final"];
    for (k, json) in [
        fin["x"][0].as_f64(),
        fin["x"][1].as_f64(),
        fin["v"][0].as_f64(),
    ]
    .into_iter()
    .enumerate()
    {
        let (a, b) = (number(&last[k + 1]), json.unwrap());
        assert!((a - b).abs() <= 2.0 * f64::EPSILON * a.abs(), "{a} vs {b}");
    }
    no_staging_files_beside(&path);
}

#[test]
fn simulate_trajectory_every_n_adaptive_and_without_an_exact_solution() {
    let path = fresh("every.csv");
    let p = path.to_str().unwrap();
    json_of(&[
        "simulate",
        "--scene",
        "oscillator",
        "-m",
        "leapfrog",
        "--dt",
        "0.01",
        "--steps",
        "20",
        "--every",
        "7",
        "--trajectory",
        p,
        "--format",
        "json",
    ]);
    let (_, rows) = csv_rows(&path);
    let t: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(t, ["0", "0.07", "0.14", "0.2"]);
    // The exact solution of x'' = −x from (1, 1): cos t + sin t.
    for r in &rows {
        let (t, x): (f64, f64) = (r[0].parse().unwrap(), r[1].parse().unwrap());
        let err: f64 = r[5].parse().unwrap();
        assert!((err - (x - (t.cos() + t.sin())).abs()).abs() < 1e-14);
    }
    // Adaptive: a row per accepted step and the start, ending at --t-end.
    let path = fresh("adaptive.csv");
    let v = json_of(&[
        "simulate",
        "--scene",
        "orbit",
        "-m",
        "dopri5",
        "--adaptive",
        "--t-end",
        "3",
        "--trajectory",
        path.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let (_, rows) = csv_rows(&path);
    assert_eq!(rows.len() as u64, v["accepted_steps"].as_u64().unwrap() + 1);
    assert_eq!(rows.last().unwrap()[0], "3");
    // The chain has an energy but no exact solution: that column is empty.
    let path = fresh("chain.csv");
    json_of(&[
        "simulate",
        "--scene",
        "chain",
        "--particles",
        "3",
        "-m",
        "rk4",
        "--steps",
        "10",
        "--trajectory",
        path.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let (header, rows) = csv_rows(&path);
    assert_eq!(
        header,
        [
            "t",
            "x0",
            "x1",
            "x2",
            "v0",
            "v1",
            "v2",
            "energy",
            "energy_error",
            "position_error"
        ]
    );
    assert!(rows.iter().all(|r| r[9].is_empty() && !r[7].is_empty()));
}

#[test]
fn simulate_trajectory_follows_the_output_rules() {
    let path = crate::support::temp_file("taken.csv", "mine");
    let p = path.to_str().unwrap();
    let args = [
        "simulate",
        "--scene",
        "oscillator",
        "-m",
        "rk4",
        "--steps",
        "5",
        "--trajectory",
        p,
    ];
    assert_bad_input(&args, "--force");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "mine");
    let forced: Vec<&str> = args.iter().copied().chain(["--force"]).collect();
    assert!(steplab(&forced).status.success());
    assert!(
        std::fs::read_to_string(&path)
            .unwrap()
            .starts_with("t,x0,v0,")
    );
    no_staging_files_beside(&path);
    // A device is written into.
    assert!(
        steplab(&[
            "simulate",
            "--scene",
            "oscillator",
            "-m",
            "rk4",
            "--steps",
            "5",
            "--trajectory",
            "/dev/null"
        ])
        .status
        .success()
    );
    // A run that fails leaves no file.
    let failed = fresh("failed.csv");
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "orbit",
            "-m",
            "dopri5",
            "--adaptive",
            "--max-steps",
            "10",
            "--trajectory",
            failed.to_str().unwrap(),
        ],
        "--max-steps",
    );
    assert!(!failed.exists());
    no_staging_files_beside(&failed);
    let base = ["simulate", "--scene", "oscillator", "-m", "rk4"];
    for (extra, mentions) in [
        (&["--trajectory", "-"][..], "standard output"),
        (&["--every", "5"][..], "--trajectory"),
        (
            &["--trajectory", "x.csv", "--every", "0"][..],
            "1 to 100000000",
        ),
        (
            &["--trajectory", "x.csv", "--every", "100000001"][..],
            "1 to 100000000",
        ),
    ] {
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        assert_bad_input(&args, mentions);
    }
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "fireworks",
            "-m",
            "rk4",
            "--trajectory",
            "x.csv",
        ],
        "--trajectory",
    );
    assert_bad_input(
        &[
            "simulate",
            "--scene",
            "orbit",
            "-m",
            "dopri5",
            "--adaptive",
            "--steps-out",
            "same.csv",
            "--trajectory",
            "same.csv",
        ],
        "two files",
    );
}

#[test]
fn simulate_csv_is_one_number_per_column() {
    let args = [
        "simulate", "--scene", "orbit", "-m", "rk4", "--steps", "10", "--format",
    ];
    let csv_args: Vec<&str> = args.iter().copied().chain(["csv"]).collect();
    let o = steplab(&csv_args);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(lines.next(), None);
    assert_eq!(header.len(), row.len());
    for name in [
        "final_x0",
        "final_x1",
        "final_v0",
        "final_v1",
        "steps",
        "steps_taken",
    ] {
        assert!(header.contains(&name), "{name} missing from {header:?}");
    }
    let cell = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(cell("steps"), "10");
    assert_eq!(cell("steps_taken"), "10");
    for (h, c) in header.iter().zip(&row) {
        match *h {
            "scene" => assert_eq!(*c, "orbit"),
            "method" => assert_eq!(*c, "rk4"),
            "diverged" => assert_eq!(*c, "false"),
            _ => assert!(
                c.is_empty() || c.parse::<f64>().is_ok(),
                "{h} = {c:?} is not a number"
            ),
        }
    }
    // The numbers read back exactly (each cell is the shortest text of its
    // number), and they are the JSON's (which serde_json parses to within an ulp).
    for (h, c) in header.iter().zip(&row) {
        if let Ok(x) = c.parse::<f64>() {
            assert_eq!(&shortest(x), c, "{h}");
        }
    }
    let json_args: Vec<&str> = args.iter().copied().chain(["json"]).collect();
    let v = json_of(&json_args);
    for (name, value) in [
        ("final_x0", &v["final"]["x"][0]),
        ("final_x1", &v["final"]["x"][1]),
        ("final_v1", &v["final"]["v"][1]),
        ("max_energy_error", &v["max_energy_error"]),
    ] {
        let (a, b) = (cell(name).parse::<f64>().unwrap(), value.as_f64().unwrap());
        assert!(
            (a - b).abs() <= 2.0 * f64::EPSILON * a.abs(),
            "{name}: {a} vs {b}"
        );
    }
    // A quantity that does not apply is an empty cell (the oscillator has no angular momentum).
    let o = steplab(&[
        "simulate",
        "--scene",
        "oscillator",
        "-m",
        "rk4",
        "--format",
        "csv",
    ]);
    let text = String::from_utf8(o.stdout).unwrap();
    let (header, row) = text.split_once('\n').unwrap();
    let at = header
        .split(',')
        .position(|h| h == "max_angular_momentum_error")
        .unwrap();
    assert_eq!(row.trim_end().split(',').nth(at), Some(""));
}

// ---- the figures ----

fn build(name: &str, request: &Request) -> Plot {
    (kind(name).unwrap().build)(request).unwrap()
}

fn svg_of(plot: &Plot, size: (u32, u32)) -> String {
    to_svg(
        &plot.figure,
        &RenderOptions {
            width: size.0,
            height: size.1,
            ..RenderOptions::default()
        },
    )
}

/// The points of every line layer labelled `label`, over all panels.
fn line(plot: &Plot, label: &str) -> Vec<(f64, f64)> {
    plot.figure
        .panels
        .iter()
        .flat_map(|p| &p.layers)
        .filter_map(|l| match l {
            Layer::Line {
                points, label: l, ..
            } if l == label => Some(points.clone()),
            _ => None,
        })
        .flatten()
        .collect()
}

/// Every method name the caption mentions is in the legend.
fn caption_names_only_what_the_legend_shows(plot: &Plot) {
    let legend = plot.figure.legend_labels();
    let words: BTreeSet<&str> = plot
        .caption
        .split(|c: char| !(c.is_alphanumeric() || c == '-' || c == ':' || c == '='))
        .collect();
    for m in Method::builtin() {
        let name = m.name();
        if words.contains(name.as_str()) {
            assert!(
                legend
                    .iter()
                    .any(|l| l.split(' ').next() == Some(name.as_str())),
                "caption names {name}, the legend has {legend:?}: {}",
                plot.caption
            );
        }
    }
}

/// No panel repeats a tick label on one axis.
fn ticks_are_distinct(svg: &str) {
    let doc = roxmltree::Document::parse(svg).unwrap();
    for axis in doc
        .descendants()
        .filter(|n| matches!(n.attribute("class"), Some("x-axis" | "y-axis")))
    {
        let labels: Vec<&str> = axis
            .descendants()
            .filter(|n| n.attribute("class") == Some("tick"))
            .filter_map(|n| n.text())
            .collect();
        let distinct: BTreeSet<&&str> = labels.iter().collect();
        assert_eq!(distinct.len(), labels.len(), "repeated ticks {labels:?}");
    }
}

/// The pixel points of the polylines of the first series labelled `label`
/// (in the first panel that has one), and the dash pattern each polyline is
/// drawn with, as a caption would name it.
fn series_pixels(svg: &str, label: &str) -> (Vec<(f64, f64)>, Vec<&'static str>) {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let mut points = Vec::new();
    let mut dashes = Vec::new();
    for g in doc
        .descendants()
        .filter(|n| {
            n.attribute("class") == Some("series") && n.attribute("data-label") == Some(label)
        })
        .take(1)
    {
        for pl in g.descendants().filter(|n| n.has_tag_name("polyline")) {
            for pair in pl.attribute("points").unwrap().split(' ') {
                let (x, y) = pair.split_once(',').unwrap();
                points.push((x.parse().unwrap(), y.parse().unwrap()));
            }
            let dash = match (
                pl.attribute("stroke-dasharray"),
                pl.attribute("stroke-linecap"),
            ) {
                (None, _) => "solid",
                (Some(_), Some("round")) => "dotted",
                (Some(d), _) if d.split(' ').count() == 4 => "dash-dotted",
                (Some(_), _) => "dashed",
            };
            dashes.push(dash);
        }
    }
    (points, dashes)
}

#[test]
fn the_conserved_form_bound_has_its_closed_form() {
    use steplab::analysis::internals::{conserved_form_energy_bound, modified_energy_bound};
    // Kick–drift symplectic Euler on x'' = −x conserves Q = x² + v² − h·x·v,
    // whose matrix has eigenvalues 1 ∓ h/2 along (1, ±1), as E's does. From
    // (1, 0) (Q₀ = 1, E₀ = 1/2), |q|² on the ellipse ranges over
    // [1/(1 + h/2), 1/(1 − h/2)]: the bound is h/(2 − h). From (1, 1)
    // (Q₀ = 2 − h, E₀ = 1) it is 1 − (2 − h)/(2 + h) = 2h/(2 + h).
    let se = method("symplectic-euler");
    for h in [0.1, 0.5, 1.0, 1.9] {
        let b = modified_energy_bound(&se, h).unwrap();
        assert!((b / (h / (2.0 - h)) - 1.0).abs() < 1e-9, "h = {h}: {b}");
        let b = conserved_form_energy_bound(&se, 1.0, h, (1.0, 1.0)).unwrap();
        assert!(
            (b / (2.0 * h / (2.0 + h)) - 1.0).abs() < 1e-9,
            "h = {h}: {b}"
        );
        // x'' = −Kx with Δt is x'' = −x with Ω = Δt·√K (x kept, v scaled by
        // √K, E by K): the same relative bound from (1, 0).
        let b4 = conserved_form_energy_bound(&se, 4.0, h / 2.0, (1.0, 0.0)).unwrap();
        assert!((b4 / (h / (2.0 - h)) - 1.0).abs() < 1e-9, "K = 4: {b4}");
    }
    // Past the limit Ω = 2 nothing is conserved; a method carrying more than
    // (x, v) gets no bound from a 2 × 2 form.
    assert!(modified_energy_bound(&se, 2.1).is_none());
    assert!(modified_energy_bound(&method("generalized-alpha:rho=1"), 0.5).is_none());
}

#[test]
fn the_energy_figure_draws_bounds_named_as_drawn_and_envelopes_within_them() {
    let plot = build("energy", &Request::default());
    let seed: Vec<String> = Method::seed().iter().map(Method::name).collect();
    let legend = plot.figure.legend_labels();
    for name in &seed {
        assert!(
            legend
                .iter()
                .any(|l| l.split(' ').next() == Some(name.as_str())),
            "{name} not in {legend:?}"
        );
    }
    caption_names_only_what_the_legend_shows(&plot);
    assert_eq!(plot.figure.panels[0].x.label, "t / T (periods)");
    assert_eq!(plot.figure.panels[0].y.label, "|E − E₀| / E₀");
    // The vertical range comes from the data.
    assert_eq!(
        (plot.figure.panels[0].y.min, plot.figure.panels[0].y.max),
        (None, None)
    );
    // Symplectic Euler's envelope stays within its bound 2h/(2 + h) (h = 0.1,
    // from (1, 1)) and reaches it: the reduction keeps the peaks.
    let bound = 0.2 / 2.1;
    let se = line(&plot, "symplectic-euler");
    assert!(se.len() <= 800 && se.len() >= 90, "{} points", se.len());
    let top = se.iter().map(|p| p.1).fold(0.0, f64::max);
    assert!(
        top <= bound * (1.0 + 1e-9) && top >= 0.9 * bound,
        "{top} vs {bound}"
    );
    let drawn = line(&plot, "symplectic-euler: bound from conserved Q");
    assert!((drawn[0].1 / bound - 1.0).abs() < 1e-9);
    // Across the whole span, which the curve fills (100 periods, 6283 steps).
    assert_eq!(drawn.last().unwrap().0, 100.0);
    assert!(se.last().unwrap().0 > 100.0 - 0.1 / std::f64::consts::TAU);
    // A step that conserves E itself (the trapezoidal rule) has no bound above round-off.
    assert!(line(&plot, "trapezoidal: bound from conserved Q").is_empty());
    // The caption names the bound's dash as the SVG draws it, and no other.
    let svg = svg_of(&plot, (1000, 680));
    let (_, dashes) = series_pixels(&svg, "symplectic-euler: bound from conserved Q");
    let drawn_as = dashes[0];
    assert_eq!(drawn_as, steplab::plot::BOUND_DASH.name());
    assert!(
        plot.caption.contains(&format!("Thin {drawn_as} lines")),
        "{}",
        plot.caption
    );
    for other in ["solid", "dotted", "dashed", "dash-dotted"] {
        if other != drawn_as {
            assert!(
                !plot.caption.contains(other),
                "caption says {other}: {}",
                plot.caption
            );
        }
    }
    ticks_are_distinct(&svg);
}

#[test]
fn a_diverging_method_is_drawn_until_it_diverges_and_the_caption_says_so() {
    // Forward Euler at Ω = 1.9 multiplies E by 1 + Ω² = 4.61 per step: past
    // 10⁶·E₀ at step n = ⌈ln 10⁶ / ln 4.61⌉ = 10, t/T = 10·1.9/2π ≈ 3.02.
    let n = (1e6f64.ln() / 4.61f64.ln()).ceil();
    assert_eq!(n, 10.0);
    let plot = build(
        "energy",
        &Request {
            methods: vec![method("forward-euler"), method("symplectic-euler")],
            dt: Some(1.9),
            t_end: Some(200.0 * std::f64::consts::TAU),
            ..Request::default()
        },
    );
    let at = n * 1.9 / std::f64::consts::TAU;
    assert!(
        plot.caption
            .contains(&format!("forward-euler at t/T = {at:.2}")),
        "{}",
        plot.caption
    );
    assert!(plot.figure.legend_labels().contains(&"diverged there"));
    let fe = line(&plot, "forward-euler");
    assert!((fe.last().unwrap().0 - at).abs() < 1e-12, "{fe:?}");
    caption_names_only_what_the_legend_shows(&plot);
    // Symplectic Euler near its limit: bounded by 2h/(2 + h) at h = 1.9.
    let bound = 3.8 / 3.9;
    let top = line(&plot, "symplectic-euler")
        .iter()
        .map(|p| p.1)
        .fold(0.0, f64::max);
    assert!(top <= bound * (1.0 + 1e-9) && top > 0.5 * bound, "{top}");
}

#[test]
fn the_energy_figure_runs_on_any_scene_with_an_energy() {
    for (scene, x_label) in [
        (BuiltinScene::Orbit(Orbit::new(0.6)), "t / T (periods)"),
        (BuiltinScene::Chain(Chain::new(4, 1.0, 0.0)), "t"),
        (BuiltinScene::Oscillator(Oscillator::new(1.0, 0.5)), "t"),
    ] {
        let plot = build(
            "energy",
            &Request {
                methods: vec![method("leapfrog"), method("rk4")],
                scene: Some(scene.clone()),
                t_end: Some(20.0),
                ..Request::default()
            },
        );
        assert_eq!(plot.figure.panels[0].x.label, x_label, "{scene}");
        // Bounds are drawn for the undamped oscillator only.
        assert!(!plot.caption.contains("Thin"), "{scene}: {}", plot.caption);
        assert!(plot.title.contains(scene.name()));
        assert!(!line(&plot, "rk4").is_empty());
        caption_names_only_what_the_legend_shows(&plot);
    }
    // The command line, with a scene the issue's example style names.
    let out = fresh("orbit-energy.svg");
    let o = steplab(&[
        "plot",
        "energy",
        "--scene",
        "orbit",
        "-m",
        "leapfrog",
        "-m",
        "forward-euler",
        "--t-end",
        "30",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("data-label=\"leapfrog\""));
    assert_bad_input(
        &["plot", "energy", "--scene", "fireworks", "--out", "x.svg"],
        "fireworks",
    );
}

#[test]
fn decay_curves_are_the_closed_forms_with_their_limits() {
    let plot = build("decay", &Request::default());
    let legend = plot.figure.legend_labels();
    // Symplectic Euler's v₊ = v − Δt·D·v is forward Euler's: the same curve, said so.
    assert!(
        legend.contains(&"symplectic-euler (= forward-euler)"),
        "{legend:?}"
    );
    for (label, r) in [
        ("forward-euler", &(|d: f64| 1.0 - d) as &dyn Fn(f64) -> f64),
        ("backward-euler", &|d: f64| 1.0 / (1.0 + d)),
        ("trapezoidal", &|d: f64| (1.0 - d / 2.0) / (1.0 + d / 2.0)),
    ] {
        let points = line(&plot, label);
        assert!(!points.is_empty(), "{label}");
        for (d, value) in points {
            assert!((value - r(d)).abs() < 1e-12, "{label} at δ = {d}: {value}");
        }
    }
    // Forward Euler leaves the monotone band at δ = 1 and the stable one at δ = 2.
    assert!(
        plot.caption
            .contains("forward-euler monotone to δ = 1, stable to δ = 2"),
        "{}",
        plot.caption
    );
    assert!(
        plot.caption
            .contains("backward-euler monotone to every δ, stable to every δ")
    );
    let bands: Vec<(f64, f64)> = plot.figure.panels[0]
        .layers
        .iter()
        .filter_map(|l| match l {
            Layer::Band { y: Some(y), .. } => Some(*y),
            _ => None,
        })
        .collect();
    assert_eq!(bands, [(-1.0, 1.0), (0.0, 1.0)]);
    caption_names_only_what_the_legend_shows(&plot);
    let svg = svg_of(&plot, (640, 480));
    ticks_are_distinct(&svg);
    // Past δ = 2 forward Euler is drawn in the style the caption names.
    let (_, dashes) = series_pixels(&svg, "forward-euler past its stability limit");
    let past = dashes[0];
    assert!(
        plot.caption.contains(&format!("turn {past} past")),
        "{}",
        plot.caption
    );
    // With one method named, only it is drawn and named.
    let plot = build(
        "decay",
        &Request {
            methods: vec![method("backward-euler")],
            ..Request::default()
        },
    );
    assert!(!plot.caption.contains("forward-euler") && !plot.caption.contains("◆"));
}

#[test]
fn phase_area_grids_are_sized_to_the_methods_and_drawn_to_equal_scale() {
    for (specs, columns) in [
        (&["rk4"][..], 1),
        (&["rk4", "leapfrog"][..], 2),
        (&["rk4", "leapfrog", "bdf2", "trapezoidal"][..], 2),
        (&[][..], 3),
    ] {
        let request = Request {
            methods: specs.iter().map(|s| method(s)).collect(),
            ..Request::default()
        };
        let plot = build("phase-area", &request);
        let drawn = if specs.is_empty() { 5 } else { specs.len() };
        assert_eq!(plot.figure.panels.len(), drawn, "{specs:?}");
        assert_eq!(plot.figure.columns, columns, "{specs:?}");
        caption_names_only_what_the_legend_shows(&plot);
        // The exact orbit of the centre is the unit circle: as wide as high.
        for size in [plot.size, (640, 480)] {
            let svg = svg_of(&plot, size);
            let (px, _) = series_pixels(&svg, "exact orbit of the centre");
            let span = |pick: fn(&(f64, f64)) -> f64| {
                let v: Vec<f64> = px.iter().map(pick).collect();
                v.iter().cloned().fold(f64::MIN, f64::max)
                    - v.iter().cloned().fold(f64::MAX, f64::min)
            };
            let (w, h) = (span(|p| p.0), span(|p| p.1));
            assert!(
                (w - h).abs() <= 0.05 * w.max(h),
                "{specs:?} {size:?}: {w} × {h}"
            );
            ticks_are_distinct(&svg);
        }
    }
    // The notes' numbers are (det G)ⁿ of the closed forms at Ω = 0.25 after 24 steps.
    let plot = build("phase-area", &Request::default());
    let fe = plot.figure.panels[0].notes.join(" ");
    let det = (1.0f64 + 0.0625).powi(24);
    assert!(fe.contains(&format!("(det G)ⁿ = {det:.4}")), "{fe}");
    assert_eq!(plot.figure.panels[0].title, "forward-euler");
}

#[test]
fn the_report_draws_the_ported_figures_by_kind() {
    use steplab::report::{ReportOptions, entries, render};
    let options = ReportOptions::default();
    let files: Vec<(String, &str)> = entries(&options)
        .into_iter()
        .map(|e| (e.file, e.kind.name))
        .collect();
    for (file, kind) in [
        ("damping-decay.svg", "decay"),
        ("phase-space-area.svg", "phase-area"),
        ("energy-drift.svg", "energy"),
        ("energy-drift-near-limit.svg", "energy"),
    ] {
        assert!(files.contains(&(file.to_string(), kind)), "{file}");
    }
    // --only energy,phase-area -m rk4: those figures, drawing rk4 alone.
    let options = ReportOptions {
        methods: vec![method("rk4")],
        methods_named: true,
        only: vec!["energy".into(), "phase-area".into()],
        ..ReportOptions::default()
    };
    let out = render(options, &|| {}).unwrap();
    let names: Vec<&str> = out.iter().map(|(f, _)| f.as_str()).collect();
    assert_eq!(
        names,
        [
            "phase-space-area.svg",
            "energy-drift.svg",
            "energy-drift-near-limit.svg",
            "energy-drift-pendulum.svg"
        ]
    );
    for (file, svg) in &out {
        let doc = roxmltree::Document::parse(svg).unwrap();
        let labels: Vec<&str> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("legend-label"))
            .filter_map(|n| n.text())
            .collect();
        assert_eq!(labels[0], "rk4", "{file}: {labels:?}");
        assert!(!svg.contains("forward-euler"), "{file}");
    }
    // One panel for one method: no empty panels.
    let panels = out[1].1.matches("class=\"panel\"").count();
    assert_eq!(panels, 1);
}

/// The shortest text that reads back as `x`, scientific below 1e-5 and from 1e16.
fn shortest(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}
