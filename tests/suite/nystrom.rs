//! Nyström's classical fourth-order method against its closed forms: `G` on
//! `a = −ω²x` from the special three-stage form worked by hand, the
//! stability interval where `1 + tr G + det G = 0`, the phase lag and the
//! dissipation from that `G`, and the order in the general form.

use steplab::analysis::{
    Class, LimitOptions, amplification_matrix, cost_per_step, dispersion, limits, spectrum,
};
use steplab::check::{CheckOptions, Expect, check};
use steplab::method::Method;
use steplab::scene::{BuiltinScene, Oscillator};

use crate::common::root;

fn nystrom4() -> Method {
    "nystrom4".parse().unwrap()
}

/// With `w = H²`, the special form (`k₁ = −wx`, `X₂ = x + v/2 − wx/8`,
/// `X₄ = x + v + k₂/2`, `x₊ = x + v + (k₁ + 2k₂)/6`, `v₊ = v + (k₁ + 4k₂ + k₄)/6`)
/// gives `G = [[1 − w/2 + w²/24, 1 − w/6], [−w + w²/6 − w³/96, 1 − w/2 + w²/24]]`.
fn g_by_hand(h: f64) -> [[f64; 2]; 2] {
    let w = h * h;
    let diagonal = 1.0 - w / 2.0 + w * w / 24.0;
    [
        [diagonal, 1.0 - w / 6.0],
        [-w + w * w / 6.0 - w * w * w / 96.0, diagonal],
    ]
}

#[test]
fn g_is_the_special_form_worked_by_hand() {
    let m = nystrom4();
    for h in [0.1, 0.5, 1.0, 2.0, 2.5] {
        let g = amplification_matrix(&m, h, 0.0).unwrap();
        let expected = g_by_hand(h);
        for i in 0..2 {
            for j in 0..2 {
                assert!((g[i][j] - expected[i][j]).abs() < 1e-14, "H = {h}: g{i}{j}");
            }
        }
        let w = h * h;
        let (tr, det) = (g[0][0] + g[1][1], g[0][0] * g[1][1] - g[0][1] * g[1][0]);
        assert!((tr - (2.0 - w + w * w / 12.0)).abs() < 1e-14, "H = {h}: tr");
        assert!(
            (det - (1.0 - w * w * w / 288.0)).abs() < 1e-14,
            "H = {h}: det"
        );
    }
}

#[test]
fn stable_up_to_where_one_plus_trace_plus_det_vanishes() {
    // det < 1 throughout, so the pair leaves the unit disc through −1:
    // 1 + tr + det = 4 − w + w²/12 − w³/288 = 0.
    let edge = root(
        |h| {
            let w = h * h;
            4.0 - w + w * w / 12.0 - w * w * w / 288.0
        },
        2.0,
        3.0,
    );
    let m = nystrom4();
    let l = limits(&m, &LimitOptions::default())
        .omega_stable
        .value()
        .unwrap();
    assert!((l - edge).abs() < 1e-9 * edge, "{l} against {edge}");
    let class = |h: f64| spectrum(&m, h, 0.0).unwrap().class;
    assert_ne!(class(edge * (1.0 - 1e-6)), Class::Unstable);
    assert_eq!(class(edge * (1.0 + 1e-6)), Class::Unstable);
}

#[test]
fn phase_lag_and_dissipation_are_one_over_320_and_576() {
    // From G: cos θ = tr/(2√det) and ρ = √det = 1 − H⁶/576 + …; the series
    // of θ gives H − θ = H⁵/320 + ….
    let d = dispersion(&nystrom4()).unwrap();
    assert_eq!(
        (d.dispersion_order, d.dissipation_order),
        (Some(4), Some(5))
    );
    assert!(
        (d.dispersion_constant.unwrap() * 320.0 - 1.0).abs() < 1e-7,
        "{d:?}"
    );
    assert!(
        (d.dissipation_constant.unwrap() * 576.0 - 1.0).abs() < 1e-7,
        "{d:?}"
    );
}

#[test]
fn three_evaluations_without_velocity_four_with() {
    let m = nystrom4();
    assert_eq!(cost_per_step(&m, 0.5, 0.0), (3, 0));
    assert_eq!(cost_per_step(&m, 0.5, 0.1), (4, 0));
}

#[test]
fn fourth_order_in_the_general_form_and_on_the_orbit() {
    // On a damped oscillator every stage velocity is read: the general form
    // is fourth order there as well.
    let m = nystrom4();
    for d in [0.0, 0.5] {
        let order = BuiltinScene::Oscillator(Oscillator::new(1.0, d))
            .convergence(&m)
            .order
            .unwrap();
        assert!((order - 4.0).abs() < 0.1, "D = {d}: order {order}");
    }
    let outcomes = check(&m, &Expect::declared(&m), &CheckOptions::default());
    assert!(outcomes.iter().all(|o| o.pass), "{outcomes:?}");
    // And a fifth-order claim is refused.
    let o = check(&m, &[Expect::NonlinearOrder(5.0)], &CheckOptions::default());
    assert!(!o[0].pass, "{o:?}");
}

/// The special form of nystrom4 as a file, with `extra` lines appended.
fn special_form(extra: &str) -> String {
    format!(
        "c = [0, \"1/2\", 1]\na_bar = [[0, 0, 0], [\"1/8\", 0, 0], [0, \"1/2\", 0]]\n\
         b_bar = [\"1/6\", \"1/3\", 0]\nb = [\"1/6\", \"2/3\", \"1/6\"]\n{extra}"
    )
}

#[test]
fn an_rkn_file_is_the_method_it_writes_down() {
    use steplab::method::parse_nystrom;
    // The special form: G as worked by hand; velocity-free only.
    let special = Method::Nystrom(std::sync::Arc::new(
        parse_nystrom(&special_form("order = 4\n"), "n4.toml").unwrap(),
    ));
    let g = amplification_matrix(&special, 1.0, 0.0).unwrap();
    let expected = g_by_hand(1.0);
    assert!((g[0][0] - expected[0][0]).abs() < 1e-15 && (g[1][0] - expected[1][0]).abs() < 1e-15);
    assert_eq!(
        amplification_matrix(&special, 1.0, 0.1).unwrap_err(),
        steplab::model::StepError::VelocityDependent
    );
    // The general form: stage velocities a = RK4's, the built-in at every (Ω, δ).
    let general = Method::Nystrom(std::sync::Arc::new(
        parse_nystrom(
            "c = [0, 0.5, 0.5, 1]\na_bar = [[0, 0, 0, 0], [\"1/8\", 0, 0, 0], [\"1/8\", 0, 0, 0], [0, 0, 0.5, 0]]\n\
             a = [[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1, 0]]\n\
             b_bar = [\"1/6\", \"1/6\", \"1/6\", 0]\nb = [\"1/6\", \"1/3\", \"1/3\", \"1/6\"]\n",
            "n4g.toml",
        )
        .unwrap(),
    ));
    for (w, d) in [(1.0, 0.0), (0.5, 0.3), (0.0, 2.0)] {
        let (a, b) = (
            amplification_matrix(&general, w, d).unwrap(),
            amplification_matrix(&nystrom4(), w, d).unwrap(),
        );
        for i in 0..2 {
            for j in 0..2 {
                assert!((a[i][j] - b[i][j]).abs() < 1e-15, "Ω = {w}, δ = {d}");
            }
        }
    }
}

#[test]
fn an_rkn_file_is_refused_where_it_is_wrong() {
    use steplab::method::parse_nystrom;
    let refused = |text: &str, says: &str| {
        let e = parse_nystrom(text, "f.toml").unwrap_err().0;
        assert!(e.contains(says), "{says:?} not in {e}");
    };
    // Orders from the Nyström trees, on both sides of the true one.
    refused(&special_form("order = 5\n"), "only to order 4");
    refused(&special_form("order = 3\n"), "write order = 4");
    // Out of the checkable range: below 1 is no order, above the trees' reach
    // is refused as uncheckable.
    refused(
        &special_form("order = 0\n"),
        "must be a whole number from 1 to",
    );
    refused(&special_form("order = 99\n"), "checked only up to order");
    // Explicit only; consistent velocity stages; consistent weights.
    refused(
        &special_form("").replace("[0, 0, 0], [\"1/8\"", "[0, 0.1, 0], [\"1/8\""),
        "on or above the diagonal",
    );
    refused(
        &special_form("a = [[0, 0, 0], [0.4, 0, 0], [0, 1, 0]]\n"),
        "row 2 sums to 0.4",
    );
    refused(
        &special_form("").replace("b = [\"1/6\", \"2/3\", \"1/6\"]", "b = [0.2, 0.6, 0.1]"),
        "not 1/2 and 1",
    );
    refused(&special_form("stages = 3\n"), "unknown key 'stages'");
    refused(
        &special_form("").replace("c = [0, \"1/2\", 1]", "c = [0, 1]"),
        "key 'c' has 2",
    );
}

#[test]
fn the_cli_reads_rkn_files_and_refuses_damping_for_the_special_form() {
    use crate::support::{assert_bad_input, steplab};
    let path = "examples/methods/nystrom4.toml";
    let spec = format!("rkn:{path}");
    let o = steplab(&["methods", "-m", &spec, "--format", "json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v[0]["order"], 4);
    assert_eq!(v[0]["force_evaluations"], 3);
    assert_eq!(v[0]["dispersion_order"], 4);
    assert_bad_input(
        &["eig", "-m", &spec, "--omega", "1", "--delta", "0.1"],
        "'a' matrix",
    );
    assert_bad_input(&["limits", "-m", &spec], "no limit in δ");
    // Where a command reads the δ axis it refuses, and writes nothing.
    let out = std::env::temp_dir().join(format!("steplab-rkn-report-{}", std::process::id()));
    assert_bad_input(
        &["report", "-m", &spec, "--out", out.to_str().unwrap()],
        "special-form RKN method",
    );
    assert!(!out.exists());
    assert_bad_input(
        &["plot", "stability", "-m", &spec, "--out", "-"],
        "damping axis",
    );
    let o = steplab(&["sweep", "-m", &spec, "-r", "4", "--format", "csv"]);
    let csv = String::from_utf8(o.stdout).unwrap();
    assert!(o.status.success());
    assert!(
        csv.lines().any(|l| l.contains(",velocity-dependent,")),
        "{csv}"
    );
    assert!(csv.lines().any(|l| l.contains(",ok,")), "{csv}");
}

#[test]
fn dprkn6_is_a_six_four_pair_by_its_trees_and_on_the_orbit() {
    use steplab::method::read_nystrom;
    use steplab::method::trees::NystromTableau;
    let m = read_nystrom("examples/methods/dprkn6.toml").unwrap();
    let square: Vec<Vec<f64>> = (0..6)
        .map(|i| {
            (0..6)
                .map(|j| m.a_bar[i].get(j).copied().unwrap_or(0.0))
                .collect()
        })
        .collect();
    let main = NystromTableau::new(&m.c, &square, &m.b_bar, &m.b)
        .unwrap()
        .orders();
    assert_eq!((main.position, main.velocity), (6, 6), "{main:?}");
    let (b_bar_hat, b_hat, order) = m.embedded.clone().unwrap();
    let embedded = NystromTableau::new(&m.c, &square, &b_bar_hat, &b_hat)
        .unwrap()
        .orders();
    assert_eq!((embedded.method(), order), (4, 4), "{embedded:?}");
    // The last stage is a(x₊): five evaluations a step, not six.
    let method = Method::Nystrom(std::sync::Arc::new(m));
    assert_eq!(cost_per_step(&method, 0.5, 0.0), (5, 0));
    // On the orbit the sixth order holds as check asserts orders (at
    // least the claim, less 0.2), and a seventh-order claim is refused.
    let claims = [Expect::NonlinearOrder(6.0), Expect::NonlinearOrder(7.0)];
    let o = check(&method, &claims, &CheckOptions::default());
    assert!(o[0].pass && !o[1].pass, "{o:?}");
    // A special-form pair: damping is refused, not integrated wrongly.
    assert!(amplification_matrix(&method, 1.0, 0.1).is_err());
}

#[test]
fn dprkn6_adapts_its_step_to_the_tolerance() {
    // On the ten-orbit Kepler scene (e = 0.6) the final error falls with the
    // tolerance, about as rtol^(6/7) for a sixth-order solution controlled by
    // its fourth-order estimate (local extrapolation): at least tenfold per
    // two decades.
    use crate::support::steplab;
    let o = steplab(&[
        "work-precision",
        "--scene",
        "orbit",
        "--t-end",
        "62.83185307179586",
        "--adaptive",
        "rkn:examples/methods/dprkn6.toml",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let header = rows.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (rtol, error) = (col("rtol"), col("final_position_error"));
    let points: Vec<(f64, f64)> = rows
        .records()
        .map(|r| {
            let r = r.unwrap();
            (r[rtol].parse().unwrap(), r[error].parse().unwrap())
        })
        .collect();
    let at = |t: f64| {
        points
            .iter()
            .find(|p| (p.0 / t - 1.0).abs() < 1e-9)
            .unwrap()
            .1
    };
    for (loose, tight) in [(1e-4, 1e-6), (1e-6, 1e-8), (1e-8, 1e-10)] {
        assert!(
            at(tight) * 10.0 < at(loose),
            "{loose} → {tight}: {points:?}"
        );
    }
    assert!(at(1e-10) < 1e-10, "{points:?}");
}

/// A published pair's `(c, Ā, b̄, b, b̄̂, b̂)`.
type Pair<'a, const S: usize> = (
    &'a [f64; S],
    &'a [[f64; S]; S],
    &'a [f64; S],
    &'a [f64; S],
    &'a [f64; S],
    &'a [f64; S],
);

/// Whether a file's method is the published pair: `(c, Ā, b̄, b, b̄̂, b̂)`
/// entry by entry within `tol`.
fn is_pair<const S: usize>(
    file: &steplab::method::Nystrom,
    (c, a, b_bar, b, b_bar_hat, b_hat): Pair<'_, S>,
    tol: f64,
) -> bool {
    let close = |x: &[f64], y: &[f64]| {
        x.len() == y.len() && x.iter().zip(y).all(|(x, y)| (x - y).abs() <= tol)
    };
    let (hat_bar, hat, _) = file.embedded.as_ref().unwrap();
    close(&file.c, c)
        && close(&file.b_bar, b_bar)
        && close(&file.b, b)
        && close(hat_bar, b_bar_hat)
        && close(hat, b_hat)
        && (0..S).all(|i| close(&file.a_bar[i], &a[i][..i]))
}

#[test]
fn the_rkn_pair_files_are_the_published_pairs() {
    use crate::trees::tableaux::*;
    use steplab::method::read_nystrom;
    // DPRKN6 against its closed forms in √8581, DPRKN8 against its fractions.
    let d6 = read_nystrom("examples/methods/dprkn6.toml").unwrap();
    assert_eq!(
        (d6.order, d6.embedded.as_ref().map(|e| e.2)),
        (Some(6), Some(4))
    );
    let (c, a, b_bar, b, b_bar_hat, b_hat) = dprkn6();
    assert!(is_pair(
        &d6,
        (&c, &a, &b_bar, &b, &b_bar_hat, &b_hat),
        1e-15
    ));
    let d8 = read_nystrom("examples/methods/dprkn8.toml").unwrap();
    let published = (
        &DPRKN8_C,
        &DPRKN8_A,
        &DPRKN8_B_BAR,
        &DPRKN8_B,
        &DPRKN8_B_BAR_HAT,
        &DPRKN8_B_HAT,
    );
    assert!(is_pair(&d8, published, 1e-15));
    // Embedded weights equal to the main ones are refused.
    let text = std::fs::read_to_string("examples/methods/dprkn6.toml").unwrap();
    let start = text.find("b_bar_embedded").unwrap();
    let same = format!(
        "{}b_bar_embedded = {:?}\nb_embedded = {:?}\n",
        &text[..start],
        d6.b_bar,
        d6.b
    );
    let e = steplab::method::parse_nystrom(&same, "same.toml")
        .unwrap_err()
        .0;
    assert!(e.contains("identically zero"), "{e}");
}

/// `(force evaluations, final position error)` of the adaptive runs of
/// `spec` on the ten-orbit Kepler scene (e = 0.6), loosest tolerance first.
fn orbit_work(spec: &str) -> Vec<(f64, f64)> {
    let o = crate::support::steplab(&[
        "work-precision",
        "--scene",
        "orbit",
        "--t-end",
        "62.83185307179586",
        "--adaptive",
        spec,
        "--rtol",
        "1e-3:1e-13",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rows = csv::Reader::from_reader(&o.stdout[..]);
    let header = rows.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (evals, error) = (col("force_evaluations"), col("final_position_error"));
    rows.records()
        .map(|r| {
            let r = r.unwrap();
            (r[evals].parse().unwrap(), r[error].parse().unwrap())
        })
        .collect()
}

/// Evaluations at final error `target` by log–log interpolation between
/// the runs that bracket it.
fn evaluations_at(points: &[(f64, f64)], target: f64) -> f64 {
    let w = points
        .windows(2)
        .find(|w| w[0].1 >= target && w[1].1 <= target)
        .unwrap_or_else(|| panic!("{target} not bracketed by {points:?}"));
    let s = (w[0].1 / target).ln() / (w[0].1 / w[1].1).ln();
    (w[0].0.ln() + s * (w[1].0 / w[0].0).ln()).exp()
}

/// scipy DOP853's `(force evaluations, final position error)` on the same
/// scene: its own counts, measured with `solve_ivp` (data/peers/orbit.csv).
fn scipy_dop853() -> Vec<(f64, f64)> {
    let peers = std::fs::read_to_string("data/peers/orbit.csv").unwrap();
    let mut rows = csv::Reader::from_reader(peers.as_bytes());
    let header = rows.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (method, evals, error) = (
        col("method"),
        col("force_evaluations"),
        col("final_position_error"),
    );
    rows.records()
        .map(|r| r.unwrap())
        .filter(|r| &r[method] == "DOP853")
        .map(|r| (r[evals].parse().unwrap(), r[error].parse().unwrap()))
        .collect()
}

#[test]
fn dprkn8_needs_fewer_evaluations_than_scipy_dop853() {
    let dop853 = scipy_dop853();
    let dprkn8 = orbit_work("rkn:examples/methods/dprkn8.toml");
    for target in [1e-8, 1e-10] {
        let (ours, theirs) = (
            evaluations_at(&dprkn8, target),
            evaluations_at(&dop853, target),
        );
        assert!(
            ours < theirs,
            "at {target}: dprkn8 {ours:.0}, DOP853 {theirs:.0}"
        );
    }
}

#[test]
fn dop853_needs_within_15_percent_of_scipy_dop853s_evaluations() {
    // The same pair and estimate; the controllers differ (steplab's PI
    // controller, scipy's err^(−1/8) with a growth cap of 10).
    let scipy = scipy_dop853();
    let ours = orbit_work("dop853");
    for target in [1e-8, 1e-10] {
        let (ours, theirs) = (
            evaluations_at(&ours, target),
            evaluations_at(&scipy, target),
        );
        assert!(
            (ours / theirs - 1.0).abs() < 0.15,
            "at {target}: dop853 {ours:.0}, scipy DOP853 {theirs:.0}"
        );
    }
}

#[test]
fn the_dprkn8_file_is_an_eight_six_pair_by_its_trees() {
    use steplab::method::{parse_nystrom, read_nystrom};
    let m = read_nystrom("examples/methods/dprkn8.toml").unwrap();
    assert_eq!(
        (m.order, m.embedded.as_ref().map(|e| e.2)),
        (Some(8), Some(6))
    );
    let text = std::fs::read_to_string("examples/methods/dprkn8.toml").unwrap();
    for (claim, says) in [
        ("order = 9", "only to order 8"),
        ("order_embedded = 7", "only to order 6"),
    ] {
        let key = claim.split(" =").next().unwrap();
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{key} =")))
            .unwrap();
        let e = parse_nystrom(&text.replace(line, claim), "d8.toml")
            .unwrap_err()
            .0;
        assert!(e.contains(says), "{claim}: {e}");
    }
    // Eight evaluations a step: the ninth stage is a(x₊), the next step's first.
    let method = Method::Nystrom(std::sync::Arc::new(m));
    assert_eq!(cost_per_step(&method, 0.5, 0.0), (8, 0));
}
