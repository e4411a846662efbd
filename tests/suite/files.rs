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
        &["theta", "θ ≥ 1"],
    );
    assert_refused(
        &["eig", "-m", "wbz-alpha", "--omega", "1"],
        &["wbz-alpha:alpha=X"],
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
        Some("method,omega,delta,class,spectral_radius,det")
    );
    for line in lines {
        assert!(
            line.starts_with("\"newmark:beta=0.3,gamma=0.6\","),
            "{line}"
        );
        // Six fields once the quoted one is taken as one.
        assert_eq!(line.rsplitn(6, ',').count(), 6, "{line}");
        assert_eq!(line.split(',').count(), 7, "{line}");
    }
}
