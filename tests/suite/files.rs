//! Methods from files and parameterised families on the command line: every
//! malformed file and out-of-range parameter refused with exit 2 and the
//! field named; `family` and the new `check` quantities.

use crate::support::{steplab, temp_file};

fn assert_refused(args: &[&str], mentions: &[&str]) {
    let o = steplab(args);
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: one line: {err}"
    );
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for m in mentions {
        assert!(err.contains(m), "{args:?} should mention {m:?}: {err}");
    }
}

#[test]
fn malformed_tableaux_are_refused_naming_the_file_and_the_field() {
    let cases: [(&str, &str, &str); 9] = [
        (
            "ragged.toml",
            "a = [[0, 0], [1]]\nb = [0.5, 0.5]\nc = [0, 1]\n",
            "row 2 has 1 entries",
        ),
        (
            "rows.toml",
            "a = [[0, 0]]\nb = [0.5, 0.5]\nc = [0, 1]\n",
            "'a' has 1 rows",
        ),
        (
            "c.toml",
            "a = [[0, 0], [1, 0]]\nb = [0.5, 0.5]\nc = [0]\n",
            "key 'c'",
        ),
        (
            "sums.toml",
            "a = [[0, 0], [1, 0]]\nb = [0.5, 0.5]\nc = [0, 0.9]\n",
            "row 2 of 'a' sums to 1",
        ),
        (
            "nan.toml",
            "a = [[0, 0], [\"x\", 0]]\nb = [0.5, 0.5]\nc = [0, 1]\n",
            "a[2][1]",
        ),
        (
            "empty.toml",
            "a = []\nb = []\nc = []\n",
            "at least one stage",
        ),
        (
            "weights.toml",
            "a = [[0, 0], [1, 0]]\nb = [0.5, 0.6]\nc = [0, 1]\n",
            "key 'b'",
        ),
        (
            "order.toml",
            "order = 4\na = [[0, 0], [1, 0]]\nb = [0.5, 0.5]\nc = [0, 1]\n",
            "key 'order'",
        ),
        (
            "embedded.toml",
            "a = [[0, 0], [1, 0]]\nb = [0.5, 0.5]\nc = [0, 1]\nb_embedded = [1]\n",
            "b_embedded",
        ),
    ];
    for (name, text, field) in cases {
        let path = temp_file(name, text);
        let spec = format!("rk:{}", path.display());
        assert_refused(&["limits", "-m", &spec], &[name, field]);
    }
    assert_refused(
        &["eig", "-m", "rk:/no/such/file.toml", "--omega", "1"],
        &["/no/such/file.toml"],
    );
    assert_refused(&["limits", "-m", "rk"], &["rk:FILE.toml"]);
}

#[test]
fn malformed_splittings_are_refused_naming_the_file_and_the_key() {
    let cases: [(&str, &str, &str); 3] = [
        (
            "lengths.toml",
            "drift = [0, 1]\nkick = [1]\n",
            "'drift' and 'kick'",
        ),
        (
            "drift.toml",
            "drift = [0.5, 0.4]\nkick = [1, 0]\n",
            "key 'drift'",
        ),
        (
            "kick.toml",
            "drift = [0, 1]\nkick = [\"1/2\", \"1/3\"]\n",
            "key 'kick'",
        ),
    ];
    for (name, text, key) in cases {
        let path = temp_file(name, text);
        let spec = format!("partitioned:{}", path.display());
        assert_refused(&["limits", "-m", &spec], &[name, key]);
    }
    // A correct file in fractions: symplectic Euler as a splitting.
    let path = temp_file(
        "se.toml",
        "name = \"se-file\"\ndrift = [0, 1]\nkick = [1, \"0/1\"]\n",
    );
    let o = steplab(&[
        "limits",
        "-m",
        &format!("partitioned:{}", path.display()),
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v[0]["omega_stable"].as_f64().unwrap() - 2.0).abs() < 1e-11);
    assert!((v[0]["delta_monotone"].as_f64().unwrap() - 1.0).abs() < 1e-11);
}

#[test]
fn family_parameters_out_of_range_are_refused_with_the_range() {
    assert_refused(
        &["eig", "-m", "hht-alpha:alpha=0.1", "--omega", "1"],
        &["alpha", "[−1/3, 0]"],
    );
    assert_refused(
        &["eig", "-m", "generalized-alpha:rho=1.5", "--omega", "1"],
        &["rho", "[0, 1]"],
    );
    assert_refused(
        &["eig", "-m", "wilson-theta:theta=0.9", "--omega", "1"],
        &["theta", "θ ∈ [1, 100]"],
    );
    assert_refused(
        &["eig", "-m", "wbz-alpha:alpha", "--omega", "1"],
        &["malformed parameter 'alpha'", "wbz-alpha:alpha=-0.1"],
    );
    assert_refused(
        &["eig", "-m", "hht-alpha:rho=0.5", "--omega", "1"],
        &["unknown parameter 'rho'"],
    );
    // Negative values and fractions parse where the family needs them.
    let o = steplab(&[
        "eig",
        "-m",
        "hht-alpha:alpha=-1/3",
        "--omega",
        "1",
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["state"].as_array().unwrap().len(), 3);
    assert_eq!(v["spurious"].as_array().unwrap().len(), 1);
    assert!(v["spurious_radius"].as_f64().unwrap() < 1.0);
}

#[test]
fn family_sweeps_rho_infinity_across_the_parameter() {
    let o = steplab(&[
        "family",
        "generalized-alpha",
        "--rho",
        "0:1",
        "-p",
        "5",
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let rows: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    for (i, row) in rows.iter().enumerate() {
        let r = i as f64 / 4.0;
        assert!(
            (row["rho_infinity"].as_f64().unwrap() - r).abs() < 1e-10,
            "{row}"
        );
        assert!(
            row["omega_stable"].is_null(),
            "unconditionally stable: {row}"
        );
    }
    // Newmark: 1/√(γ/2 − β) where 2β < γ, over a β × γ grid.
    let o = steplab(&[
        "family", "newmark", "--beta", "0:0.2", "--gamma", "0.5:0.6", "-p", "3", "--format", "json",
    ]);
    let rows: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 9);
    for row in rows {
        let p = row["parameters"].as_array().unwrap();
        let (beta, gamma) = (p[0][1].as_f64().unwrap(), p[1][1].as_f64().unwrap());
        let w = row["omega_stable"].as_f64().unwrap();
        let theory = 1.0 / (gamma / 2.0 - beta).sqrt();
        assert!(
            (w - theory).abs() < 1e-9 * theory,
            "β={beta} γ={gamma}: {w} vs {theory}"
        );
    }
    let svg = std::env::temp_dir().join(format!("steplab-family-{}.svg", std::process::id()));
    let o = steplab(&[
        "family",
        "hht-alpha",
        "-p",
        "4",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert_refused(
        &["family", "newmark", "--rho", "0:1"],
        &["--rho is not a parameter of newmark"],
    );
    assert_refused(
        &["family", "hht-alpha", "--alpha", "-1:0"],
        &["out of range"],
    );
}

#[test]
fn check_gains_the_new_quantities_and_fails_a_wrong_one() {
    let o = steplab(&["check", "examples/family-limits.toml"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let wrong = temp_file(
        "wrong.toml",
        "[[expect]]\nmethod = \"hht-alpha:alpha=-0.1\"\nrho_infinity = 0.9\norder = 3\n\
         [[expect]]\nmethod = \"bathe\"\nspectral_radius = { omega = 1e3, value = 0.5 }\nunconditionally_stable = false\n",
    );
    let o = steplab(&["check", wrong.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let out = String::from_utf8(o.stdout).unwrap();
    assert_eq!(out.matches("FAIL").count(), 5, "{out}");
    let bad = temp_file(
        "bad.toml",
        "[[expect]]\nmethod = \"bathe\"\nspectral_radius = { omega = -1, value = 1 }\n",
    );
    assert_refused(&["check", bad.to_str().unwrap()], &["spectral_radius"]);
}

#[test]
fn fireworks_refuses_methods_that_carry_more_than_x_and_v() {
    assert_refused(
        &[
            "simulate",
            "--scene",
            "fireworks",
            "-m",
            "generalized-alpha:rho=0.5",
        ],
        &["a_n"],
    );
}

#[test]
fn sweep_csv_quotes_a_spec_with_commas() {
    let o = steplab(&[
        "sweep",
        "-m",
        "newmark:beta=0.3,gamma=0.6",
        "-r",
        "3",
        "--format",
        "csv",
    ]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("method,omega,delta,status,class,spectral_radius,det")
    );
    for line in lines {
        assert!(
            line.starts_with("\"newmark:beta=0.3,gamma=0.6\","),
            "{line}"
        );
        // Seven fields once the quoted one is taken as one.
        assert_eq!(line.rsplitn(7, ',').count(), 7, "{line}");
        assert_eq!(line.split(',').count(), 8, "{line}");
    }
}

/// `methods -m SPEC --format json`: the method's listed order and embedded
/// order (exit 0 asserted).
fn listed_order(spec: &str) -> Option<u64> {
    let o = steplab(&["methods", "-m", spec, "--format", "json"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{spec}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    v[0]["order"].as_u64()
}

const RK4_BODY: &str = "a = [[0, 0, 0, 0], [\"1/2\", 0, 0, 0], [0, \"1/2\", 0, 0], [0, 0, 1, 0]]\n\
                        b = [\"1/6\", \"1/3\", \"1/3\", \"1/6\"]\nc = [0, \"1/2\", \"1/2\", 1]\n";

/// Butcher's seven-stage method of order 6 (J. Austral. Math. Soc. 4 (1964) 179).
const BUTCHER6_BODY: &str = "a = [[0, 0, 0, 0, 0, 0, 0], [\"1/3\", 0, 0, 0, 0, 0, 0], \
     [0, \"2/3\", 0, 0, 0, 0, 0], [\"1/12\", \"1/3\", \"-1/12\", 0, 0, 0, 0], \
     [\"-1/16\", \"9/8\", \"-3/16\", \"-3/8\", 0, 0, 0], [0, \"9/8\", \"-3/8\", \"-3/4\", \"1/2\", 0, 0], \
     [\"9/44\", \"-9/11\", \"63/44\", \"18/11\", 0, \"-16/11\", 0]]\n\
     b = [\"11/120\", 0, \"27/40\", \"27/40\", \"-4/15\", \"-4/15\", \"11/120\"]\n\
     c = [0, \"1/3\", \"2/3\", \"1/3\", \"1/2\", \"1/2\", 1]\n";

#[test]
fn a_tableaus_declared_order_is_accepted_at_the_true_order_and_refused_off_it() {
    let file = |name: &str, header: &str, body: &str| {
        format!(
            "rk:{}",
            temp_file(name, &format!("{header}{body}")).display()
        )
    };
    for (body, p) in [(RK4_BODY, 4), (BUTCHER6_BODY, 6)] {
        let spec = file("true.toml", &format!("order = {p}\n"), body);
        assert_eq!(listed_order(&spec), Some(p));
        // Without the key, the order found is the one listed.
        assert_eq!(listed_order(&file("none.toml", "", body)), Some(p));
        for claim in [p + 1, p + 2] {
            let spec = file("above.toml", &format!("order = {claim}\n"), body);
            assert_refused(
                &["methods", "-m", &spec],
                &[
                    "above.toml",
                    "key 'order'",
                    &format!("the tableau satisfies the order conditions only to order {p}"),
                ],
            );
        }
        let spec = file("below.toml", &format!("order = {}\n", p - 1), body);
        assert_refused(
            &["methods", "-m", &spec],
            &["below.toml", "key 'order'", &format!("to order {p}")],
        );
    }
    // Beyond what the trees reach: refused with the largest checkable order.
    let spec = file("nine.toml", "order = 15\n", RK4_BODY);
    assert_refused(
        &["limits", "-m", &spec],
        &["nine.toml", "key 'order'", "up to order 14"],
    );
}

#[test]
fn embedded_weights_are_checked_like_the_main_ones() {
    // RK4 with a first-same-as-last fifth stage; b̂ = (1/6, 1/3, 1/3, 0, 1/6)
    // is of order 3 (the estimate Δt/6·(k₄ − k₅)).
    let body = "a = [[0, 0, 0, 0, 0], [\"1/2\", 0, 0, 0, 0], [0, \"1/2\", 0, 0, 0], [0, 0, 1, 0, 0], \
                [\"1/6\", \"1/3\", \"1/3\", \"1/6\", 0]]\n\
                b = [\"1/6\", \"1/3\", \"1/3\", \"1/6\", 0]\nc = [0, \"1/2\", \"1/2\", 1, 1]\n";
    let spec = |name: &str, extra: &str| {
        format!(
            "rk:{}",
            temp_file(name, &format!("order = 4\n{extra}{body}")).display()
        )
    };
    let good = "b_embedded = [\"1/6\", \"1/3\", \"1/3\", 0, \"1/6\"]\n";
    for extra in [good.to_string(), format!("order_embedded = 3\n{good}")] {
        let s = spec("pair.toml", &extra);
        assert_eq!(listed_order(&s), Some(4));
        let method: steplab::Method = s.parse().unwrap();
        assert_eq!(steplab::Integrator::embedded_order(&method), Some(3));
    }
    let cases = [
        (
            "high.toml",
            format!("order_embedded = 4\n{good}"),
            "only to order 3",
        ),
        (
            "low.toml",
            format!("order_embedded = 2\n{good}"),
            "to order 3",
        ),
        (
            "same.toml",
            "b_embedded = [\"1/6\", \"1/3\", \"1/3\", \"1/6\", 0]\n".to_string(),
            "identically zero",
        ),
        (
            "sum.toml",
            "b_embedded = [\"1/6\", \"1/3\", \"1/3\", 0, \"1/3\"]\n".to_string(),
            "not 1",
        ),
        (
            "alone.toml",
            "order_embedded = 3\n".to_string(),
            "'b_embedded'",
        ),
    ];
    for (name, extra, says) in cases {
        let key = if name == "sum.toml" || name == "same.toml" {
            "key 'b_embedded'"
        } else {
            "key 'order_embedded'"
        };
        assert_refused(&["methods", "-m", &spec(name, &extra)], &[name, key, says]);
    }
}

#[test]
fn a_splittings_declared_order_is_checked_on_x_double_prime_equals_a_of_x() {
    // Forest–Ruth (order 4) and Yoshida's solution A (order 6) as drifts and kicks.
    let theta = 1.0 / (2.0 - 2f64.cbrt());
    let forest_ruth = format!(
        "drift = [{}, {}, {}, {}]\nkick = [{}, {}, {}, 0]\n",
        0.5 * theta,
        0.5 * (1.0 - theta),
        0.5 * (1.0 - theta),
        0.5 * theta,
        theta,
        1.0 - 2.0 * theta,
        theta
    );
    let (w1, w2, w3) = (-1.17767998417887, 0.235573213359357, 0.784513610477560);
    let w = [w3, w2, w1, 1.0 - 2.0 * (w1 + w2 + w3), w1, w2, w3];
    let kick: Vec<String> = (0..=w.len())
        .map(|k| {
            let before = if k == 0 { 0.0 } else { w[k - 1] };
            (0.5 * (before + w.get(k).copied().unwrap_or(0.0))).to_string()
        })
        .collect();
    let drift: Vec<String> = std::iter::once(0.0)
        .chain(w)
        .map(|x| x.to_string())
        .collect();
    let yoshida6 = format!(
        "drift = [{}]\nkick = [{}]\n",
        drift.join(", "),
        kick.join(", ")
    );
    for (body, p) in [(forest_ruth, 4), (yoshida6, 6)] {
        let file = |name: &str, header: &str| {
            format!(
                "partitioned:{}",
                temp_file(name, &format!("{header}{body}")).display()
            )
        };
        assert_eq!(
            listed_order(&file("true.toml", &format!("order = {p}\n"))),
            Some(p)
        );
        assert_eq!(listed_order(&file("none.toml", "")), Some(p));
        assert_refused(
            &[
                "methods",
                "-m",
                &file("above.toml", &format!("order = {}\n", p + 1)),
            ],
            &["above.toml", "key 'order'", &format!("only to order {p}")],
        );
        assert_refused(
            &[
                "methods",
                "-m",
                &file("below.toml", &format!("order = {}\n", p - 1)),
            ],
            &["below.toml", "key 'order'", &format!("to order {p}")],
        );
    }
}
