//! `steplab report`: every figure is well-formed SVG with its axis titles,
//! output is deterministic, the markers and areas drawn are the computed ones.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use steplab::analysis::{LimitOptions, limits};
use steplab::method::Method;
use steplab::report::{ReportOptions, render, write_atomically};

/// A smaller grid than the default keeps the debug-build test quick; the
/// figures are otherwise the same.
fn options() -> ReportOptions {
    ReportOptions {
        resolution: 120,
        ..ReportOptions::default()
    }
}

fn report() -> &'static BTreeMap<String, String> {
    static FILES: OnceLock<BTreeMap<String, String>> = OnceLock::new();
    FILES.get_or_init(|| render(options(), &|| {}).unwrap().into_iter().collect())
}

fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|s| s.trim().to_string())
        .collect()
}

#[test]
fn every_svg_is_xml_with_axis_titles_and_readable_text() {
    let files = report();
    let svgs: Vec<_> = files.iter().filter(|(f, _)| f.ends_with(".svg")).collect();
    for entry in steplab::report::entries(&options()) {
        assert!(files.contains_key(&entry.file), "{} is missing", entry.file);
    }
    for (file, svg) in svgs {
        let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        let t = texts(svg);
        let expect: &[&str] = match file.as_str() {
            f if f.starts_with("stability-") => &["Ω = Δt·√K", "δ = Δt·D"],
            "spectral-radius.svg" => &["Ω = Δt·√K", "ρ(G)"],
            "damping-decay.svg" => &["δ = Δt·D", "r(δ)"],
            "period-error.svg" => &["Ω = Δt·√K", "|T̄/T − 1|"],
            "damping-ratio.svg" => &["Ω = Δt·√K", "|ξ̄| = |ln ρ| / θ"],
            "phase-lag.svg" => &["Ω = Δt·√K", "|Ω − θ|  (radians per step)"],
            "phase-space-area.svg" => &["x", "v"],
            f if f.starts_with("energy-drift") => &["t / T (periods)", "|E − E₀| / E₀"],
            "first-order-stability.svg" => &["Re z = Re Δt·λ", "Im z"],
            "newmark-family.svg" => &["β", "γ"],
            f if f.starts_with("work-precision-") => &["force evaluations", "final position error"],
            f if f.starts_with("convergence-") => &["Δt", "max |x − x_exact|"],
            "orbit-trajectories.svg" => &["x", "y"],
            "chain-limit.svg" => &["N particles", "Δt limit"],
            "fireworks.svg" => &[],
            "structural-spectral-radius.svg" => &["Δt / T  (T = 2π/√K)", "ρ(G)"],
            "structural-period-elongation.svg" => &["Δt / T  (T = 2π/√K)", "(T̄ − T) / T"],
            "structural-damping.svg" => &["Δt / T  (T = 2π/√K)", "ξ̄ = −ln ρ / θ"],
            "compositions-energy.svg" => &["force evaluations", "largest relative energy error"],
            "controller-stability-limit.svg" => &["t (s)", "accepted Δt·D"],
            other => panic!("unexpected figure {other}"),
        };
        for title in expect {
            assert!(
                t.iter().any(|s| s == title),
                "{file}: axis title {title:?} missing"
            );
        }
        // Every text at least 14 px.
        for node in doc.descendants().filter(|n| n.has_tag_name("text")) {
            let size: f64 = node.attribute("font-size").unwrap().parse().unwrap();
            assert!(size >= 14.0, "{file}: text {:?} at {size}px", node.text());
        }
        assert!(svg.len() < 300_000, "{file} is {} bytes", svg.len());
    }
}

#[test]
fn the_index_references_every_figure_and_the_limits() {
    let files = report();
    let index = &files["README.md"];
    for file in files.keys().filter(|f| f.ends_with(".svg")) {
        assert!(
            index.contains(&format!("]({file})")),
            "index does not embed {file}"
        );
    }
    for m in Method::seed() {
        assert!(
            index.contains(&format!("| {} |", m.name())),
            "limits table lacks {m}"
        );
    }
    // The summary's verdicts are measured: symplectic Euler is first order under gravity, leapfrog exact.
    let row = |name: &str| {
        index
            .lines()
            .filter(|l| l.starts_with(&format!("| {name} |")))
            .nth(1)
            .unwrap()
            .to_string()
    };
    assert!(
        row("symplectic-euler").contains("order 1.00"),
        "{}",
        row("symplectic-euler")
    );
    assert!(row("leapfrog").contains("exact"));
    assert!(row("forward-euler").contains("unstable for every Δt"));
}

#[test]
fn two_runs_give_identical_bytes() {
    let again: BTreeMap<String, String> = render(options(), &|| {}).unwrap().into_iter().collect();
    assert_eq!(&again, report());
}

#[test]
fn limit_markers_are_the_computed_limits() {
    // Each map lists its limits in the legend (`Ω_stable ▲ 2.8284`) and marks
    // the finite, positive ones inside the plane on its axes.
    let files = report();
    for m in Method::seed() {
        let l = limits(&m, &LimitOptions::default());
        let svg = &files[&format!("stability-{}.svg", m.name().replace([':', '=', ','], "-"))];
        let t = texts(svg);
        let listed = |symbol: &str| -> String {
            t.iter()
                .find_map(|s| {
                    s.strip_prefix(&format!("{symbol} "))
                        .and_then(|rest| rest.split_whitespace().last())
                        .map(str::to_string)
                })
                .unwrap_or_else(|| panic!("{m}: {symbol} not listed"))
        };
        let marked = |symbol: &str| -> Option<f64> {
            t.iter().find_map(|s| {
                s.strip_prefix(&format!("{symbol} = "))
                    .map(|v| v.parse().unwrap())
            })
        };
        for (symbol, limit) in [
            ("Ω_stable", l.omega_stable),
            ("δ_stable", l.delta_stable),
            ("δ_monotone", l.delta_monotone),
        ] {
            match limit.value() {
                Some(v) => {
                    let d: f64 = listed(symbol).parse().unwrap();
                    assert!(
                        (d - v).abs() <= 5e-5,
                        "{m}: {symbol} listed {d}, computed {v}"
                    );
                }
                None => assert_eq!(listed(symbol), "unbounded", "{m}: {symbol}"),
            }
            let inside = limit.value().filter(|v| *v > 0.0 && *v <= 4.0);
            match (inside, marked(symbol)) {
                (Some(v), Some(d)) => {
                    assert!(
                        (d - v).abs() <= 5e-5,
                        "{m}: {symbol} marked {d}, computed {v}"
                    )
                }
                // A marker shares its text with another at the same point.
                (Some(_), None) => assert!(symbol == "δ_monotone", "{m}: no {symbol} marker"),
                (None, Some(d)) => panic!("{m}: {symbol} marked at {d} but outside the plane"),
                (None, None) => {}
            }
        }
    }
}

#[test]
fn measured_polygon_areas_follow_det_g_to_the_n() {
    for m in [
        "forward-euler",
        "backward-euler",
        "symplectic-euler",
        "rk4",
        "trapezoidal",
    ] {
        let method: Method = m.parse().unwrap();
        for (n, measured, predicted) in steplab::plot::area_ratios(&method) {
            assert!(
                (measured / predicted - 1.0).abs() < 1e-12,
                "{m} after {n} steps: {measured} vs {predicted}"
            );
        }
    }
    // And the measured areas are the theory's, from det G in closed form at
    // Ω = 0.25: 1 + Ω² (forward Euler), 1/(1 + Ω²) (backward Euler), 1
    // (symplectic Euler, trapezoidal), |R(iΩ)|² with R the degree-4 Taylor
    // polynomial (rk4).
    let w2 = 0.25f64 * 0.25;
    let rk4 = (1.0 - w2 / 2.0 + w2 * w2 / 24.0).powi(2) + (0.25 * (1.0 - w2 / 6.0)).powi(2);
    for (m, det) in [
        ("forward-euler", 1.0 + w2),
        ("backward-euler", 1.0 / (1.0 + w2)),
        ("symplectic-euler", 1.0),
        ("trapezoidal", 1.0),
        ("rk4", rk4),
    ] {
        let method: Method = m.parse().unwrap();
        for (n, measured, _) in steplab::plot::area_ratios(&method) {
            let theory = det.powi(n as i32);
            assert!(
                (measured / theory - 1.0).abs() < 1e-11,
                "{m} after {n} steps: measured {measured}, theory {theory}"
            );
        }
    }
}

#[test]
fn symplectic_energy_error_stays_within_the_conserved_form_bound() {
    for (m, omega) in [
        ("symplectic-euler", 0.1),
        ("symplectic-euler", 1.9),
        ("leapfrog", 1.9),
        ("central-difference", 1.0),
    ] {
        let method: Method = m.parse().unwrap();
        let bound = steplab::analysis::internals::modified_energy_bound(&method, omega)
            .expect("a conserved form exists");
        let worst = steplab::analysis::internals::energy_errors(&method, omega, 20_000)
            .into_iter()
            .fold(0.0, f64::max);
        assert!(
            worst <= bound * (1.0 + 1e-9),
            "{m} at Ω = {omega}: error {worst} beyond bound {bound}"
        );
        assert!(
            worst >= 0.5 * bound,
            "{m}: the bound should be nearly reached ({worst} vs {bound})"
        );
    }
    // No conserved form where the step damps or amplifies.
    for m in ["forward-euler", "backward-euler", "rk4"] {
        assert!(
            steplab::analysis::internals::modified_energy_bound(&m.parse::<Method>().unwrap(), 0.5)
                .is_none(),
            "{m}"
        );
    }
}

#[test]
fn writing_is_atomic_and_leaves_foreign_files_alone() {
    let dir = std::env::temp_dir().join(format!("steplab-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let files = vec![
        ("a.svg".to_string(), "<svg/>".to_string()),
        ("README.md".to_string(), "# r".to_string()),
    ];
    write_atomically(&dir, &files).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("a.svg")).unwrap(),
        "<svg/>"
    );
    let leftovers: Vec<_> = std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with(&format!(".steplab-report-{}.steplab", std::process::id()))
        })
        .collect();
    assert!(leftovers.is_empty(), "the staging folder is removed");
    // An output path under a regular file cannot be written.
    assert!(write_atomically(&dir.join("notes.txt").join("sub"), &files).is_err());
}

#[test]
fn the_structural_chart_ends_at_each_methods_rho_infinity() {
    // The dots at Δt/T = 100 are ρ∞ from the analysis; the curve's last point
    // is ρ at Δt/T = 100 and lies within 0.05 of it (the α family converges like Ω^(−2/3)).
    use crate::common::spectral_radius_at;
    use steplab::analysis::rho_infinity;
    for spec in [
        "generalized-alpha:rho=0.5",
        "hht-alpha:alpha=-0.1",
        "bathe",
        "bdf2",
    ] {
        let m: Method = spec.parse().unwrap();
        let at_edge = spectral_radius_at(&m, std::f64::consts::TAU * 100.0, 0.0);
        assert!(
            (at_edge - rho_infinity(&m)).abs() < 0.05,
            "{spec}: {at_edge}"
        );
    }
    assert!(report().contains_key("structural-spectral-radius.svg"));
}

#[test]
fn a_file_method_gets_its_own_figures() {
    let options = ReportOptions {
        methods: vec![
            "rk:examples/methods/ralston3.toml".parse().unwrap(),
            "rk4".parse().unwrap(),
        ],
        resolution: 40,
        ..ReportOptions::default()
    };
    let files: BTreeMap<String, String> = render(options, &|| {}).unwrap().into_iter().collect();
    assert!(
        files.contains_key("stability-ralston3.svg"),
        "{:?}",
        files.keys()
    );
    assert!(files["spectral-radius.svg"].contains("ralston3"));
    assert!(files["README.md"].contains("| ralston3 |"));
}

#[test]
fn the_adaptive_work_precision_figure_marks_the_peers_as_measured_elsewhere() {
    let files = report();
    let (_, svg) = files
        .iter()
        .find(|(f, _)| *f == "work-precision-orbit-adaptive.svg")
        .expect("the figure");
    let t = texts(svg);
    let peers = steplab::report::orbit_peers().unwrap();
    assert_eq!(
        peers.series(),
        ["scipy RK45", "scipy DOP853", "ode_solvers Dopri5"]
    );
    for series in peers.series() {
        assert!(t.contains(&format!("{series} †")), "{series} missing");
    }
    assert!(t.iter().any(|s| s == "† measured elsewhere:"));
    assert!(t.contains(&peers.date));
    for label in ["dopri5 (adaptive)", "bs3 (adaptive)", "rk4 (fixed Δt)"] {
        assert!(t.iter().any(|s| s == label), "{label} missing");
    }
}
