//! Property tests: random methods (every built-in, family members with
//! random parameters, random Runge–Kutta tableaux), tolerances, grids and
//! points against what the analysis must give by its definitions. The seed
//! is fixed and nothing is persisted: a failure prints its shrunk input and
//! recurs on every run.
//!
//! - **One class per point.** `eig` (`spectrum`), `sweep` and `limits`
//!   decide through the one `classify`, and a sweep's lanes compute what the
//!   scalar step computes, bit for bit: the sweep's class at a grid point is
//!   the class `spectrum` gives at that `(Ω, δ)`, at any tolerance, with the
//!   same ρ; a point whose step fails has its error for a class and NaN ρ. A limit `L` is
//!   the largest value with its predicate true on all of `(0, L]` (to `max`
//!   when unbounded): every point inside is stable (decays monotonically, for
//!   `delta_monotone`) by `spectrum`, and a sweep inside finds nothing else.
//! - **Monotone in the tolerance.** Stable means `ρ ≤ 1 + tol` and monotone
//!   means every root real and in `[−tol, 1 + tol]`: a looser tolerance only
//!   widens what counts, so a limit never falls as the tolerance grows
//!   (ordered 0 < finite < unbounded). A limit reported as 0 (unstable for
//!   every Δt > 0, the tolerance's artefact) may rise.
//! - **Both sides of a limit.** The predicate holds on `(0, L]` and fails
//!   just above: `L·(1 − 10⁻⁶)` is stable and `L·(1 + 10⁻⁶)` is not (the
//!   offset is far above the bisection's 10⁻¹² and the √ε of coalescing
//!   roots), for every built-in method, family members and random explicit
//!   tableaux.
//! - **One result in every format.** A command's table, CSV and JSON carry
//!   the same values: JSON and CSV each number exactly (both shortest
//!   round-trip forms), the table each rounded (ten decimals in
//!   `[1e-4, 1e7)`, seven significant digits elsewhere); a sweep's counts
//!   are the tally of its points' classes.
//! - **No panic.** Any method spec, valid or not (out-of-range parameters,
//!   odd numbers, odd strings, malformed tableau files), and any `--omega`
//!   or `--delta` text gives a method or a `SpecError` in the parser, and a
//!   result (exit 0) or one line of error (exit 2) from the command line.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use steplab::analysis::{
    BuiltinSweep, Class, ClassCounts, DEFAULT_TOLERANCE, Grid, Interval, Limit, LimitOptions,
    limits, spectrum,
};
use steplab::method::{CATALOGUE, Entry, Method, Tableau, catalogue};

use crate::support::{steplab, temp_file};

/// `cases` cases from a fixed seed, shrunk on failure, nothing written to disk.
fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(23),
        ..Config::default()
    }
}

/// The scan's first value (`LimitOptions::default().ladder_start`): a limit
/// speaks for `(ladder_start, L]`.
fn ladder_start() -> f64 {
    LimitOptions::default().ladder_start
}

// ---------------------------------------------------------------------------
// Random methods, points and tolerances.

/// An explicit tableau with `s` stages: `lower` fills `a` below the diagonal
/// row by row, `weights` are `b_1 … b_{s−1}` and `b_s = 1 − Σ` (consistent),
/// and `c` the row sums of `a`.
fn explicit_tableau(s: usize, lower: &[f64], weights: &[f64]) -> Tableau {
    let mut a = vec![vec![0.0; s]; s];
    let mut k = 0;
    for (i, row) in a.iter_mut().enumerate() {
        for entry in row.iter_mut().take(i) {
            *entry = lower[k];
            k += 1;
        }
    }
    tableau("random-explicit", a, weights)
}

/// A tableau from `a` and `b_1 … b_{s−1}` (`b_s = 1 − Σ`), `c` the row sums.
fn tableau(name: &str, a: Vec<Vec<f64>>, weights: &[f64]) -> Tableau {
    let mut b = weights.to_vec();
    b.push(1.0 - weights.iter().sum::<f64>());
    let c = a.iter().map(|r| r.iter().sum()).collect();
    Tableau {
        name: name.into(),
        description: "a random tableau".into(),
        order: None,
        a,
        b,
        c,
        b_embedded: None,
        b_stretch: None,
    }
}

/// Random explicit Runge–Kutta tableaux of 2 to 4 stages.
fn explicit() -> impl Strategy<Value = Tableau> {
    (2usize..=4).prop_flat_map(|s| {
        (
            prop::collection::vec(-1.0..1.5f64, s * (s - 1) / 2),
            prop::collection::vec(-0.5..1.5f64, s - 1),
        )
            .prop_map(move |(lower, b)| explicit_tableau(s, &lower, &b))
    })
}

/// Random implicit tableaux of 1 to 3 stages: `a` full, its diagonal in
/// `[0.1, 1]` (a singular stage system is possible, and is an error).
fn implicit() -> impl Strategy<Value = Tableau> {
    (1usize..=3).prop_flat_map(|s| {
        (
            prop::collection::vec(-0.5..1.0f64, s * s),
            prop::collection::vec(0.1..1.0f64, s),
            prop::collection::vec(-0.5..1.5f64, s - 1),
        )
            .prop_map(move |(full, diagonal, b)| {
                let a = (0..s)
                    .map(|i| {
                        (0..s)
                            .map(|j| if i == j { diagonal[i] } else { full[i * s + j] })
                            .collect()
                    })
                    .collect();
                tableau("random-implicit", a, &b)
            })
    })
}

/// Every built-in method.
fn builtin() -> impl Strategy<Value = Method> {
    prop::sample::select(Method::builtin())
}

/// A parameterised family and `u ∈ [0, 1]` per parameter: the member at
/// `lo + u·(hi − lo)` of each parameter's plane range (the default where
/// that is outside the admitted range).
fn family_values() -> impl Strategy<Value = (&'static Entry, Vec<f64>)> {
    let families: Vec<&'static Entry> = CATALOGUE
        .iter()
        .filter(|e| !e.parameters.is_empty())
        .collect();
    (
        prop::sample::select(families),
        prop::collection::vec(0.0..=1.0f64, 2),
    )
        .prop_map(|(e, u)| {
            let values = e
                .parameters
                .iter()
                .zip(&u)
                .map(|(p, u)| {
                    let v = p.plane.0 + u * (p.plane.1 - p.plane.0);
                    if p.admits(v) { v } else { p.default }
                })
                .collect();
            (e, values)
        })
}

/// A random family member.
fn member() -> impl Strategy<Value = Method> {
    family_values().prop_map(|(e, values)| (e.build)(&values))
}

/// A built-in method, a family member or a random explicit tableau.
fn method() -> impl Strategy<Value = Method> {
    prop_oneof![
        builtin(),
        member(),
        explicit().prop_map(|t| Method::Tableau(Arc::new(t))),
    ]
}

/// [`method`] or a random implicit tableau.
fn any_method() -> impl Strategy<Value = Method> {
    prop_oneof![
        3 => method(),
        1 => implicit().prop_map(|t| Method::Tableau(Arc::new(t))),
    ]
}

/// A value of Ω or δ: 0, a moderate value, or one from 1e-3 to 1e8.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        3 => 0.0..4.0f64,
        2 => (-3.0..8.0f64).prop_map(|e| 10f64.powf(e)),
    ]
}

/// `lo ≤ hi`, each a [`coordinate`].
fn range() -> impl Strategy<Value = (f64, f64)> {
    (coordinate(), coordinate()).prop_map(|(a, b)| (a.min(b), a.max(b)))
}

/// The default tolerance or one from 1e-14 to 1e-3.
fn tolerance() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(DEFAULT_TOLERANCE),
        (-14.0..-3.0f64).prop_map(|e| 10f64.powf(e)),
    ]
}

// ---------------------------------------------------------------------------
// One class per point.

/// A limit's reach: its value, `max` when unbounded.
fn reach(limit: Limit, options: &LimitOptions) -> f64 {
    limit.value().unwrap_or(options.max)
}

/// The three limits with where each lives and what it asks: `(name, limit,
/// on the Ω axis, monotone)`.
fn each_limit(l: &steplab::Limits) -> [(&'static str, Limit, bool, bool); 3] {
    [
        ("omega_stable", l.omega_stable, true, false),
        ("delta_stable", l.delta_stable, false, false),
        ("delta_monotone", l.delta_monotone, false, true),
    ]
}

/// Whether `class` satisfies a limit's predicate.
fn holds(class: Class, monotone: bool) -> bool {
    if monotone {
        class == Class::StableMonotone
    } else {
        class != Class::Unstable
    }
}

/// The class `spectrum` gives at `s` on a limit's axis; a failed step counts as unstable.
fn class_on_axis(method: &Method, s: f64, on_omega: bool, tol: f64) -> Class {
    let (omega, delta) = if on_omega { (s, 0.0) } else { (0.0, s) };
    spectrum(method, omega, delta).map_or(Class::Unstable, |sp| sp.class(tol))
}

proptest! {
    #![proptest_config(config(256))]

    /// The sweep's point `(i, j)` is `(Ω_i, δ_j)` of the grid, with the class
    /// and ρ that `spectrum` gives there; its counts tally its points.
    #[test]
    fn the_sweep_gives_each_point_the_class_eig_gives_it(
        method in any_method(),
        (w0, w1) in range(),
        (d0, d1) in range(),
        n in 1usize..=6,
        tol in tolerance(),
    ) {
        let grid = Grid {
            omega: Interval { lo: w0, hi: w1 },
            delta: Interval { lo: d0, hi: d1 },
            resolution: n,
        };
        let sweeper = BuiltinSweep { grid: &grid, tol, row_done: &|| {} };
        let points = sweeper.points(&method);
        prop_assert_eq!(points.len(), n * n);
        let mut tally = ClassCounts::default();
        for (k, p) in points.iter().enumerate() {
            prop_assert_eq!(p.omega, grid.omega.point(k % n, n));
            prop_assert_eq!(p.delta, grid.delta.point(k / n, n));
            match spectrum(&method, p.omega, p.delta) {
                Ok(s) => {
                    prop_assert_eq!(p.class, Ok(s.class(tol)), "at ({}, {})", p.omega, p.delta);
                    if tol == DEFAULT_TOLERANCE {
                        prop_assert_eq!(p.class, Ok(s.class));
                    }
                    // At Ω = 0 the sweep's ρ is the deflated one (the rigid-body 1 once).
                    if p.omega > 0.0 {
                        prop_assert!(
                            p.spectral_radius.to_bits() == s.spectral_radius.to_bits(),
                            "ρ at ({}, {}): sweep {} eig {}",
                            p.omega, p.delta, p.spectral_radius, s.spectral_radius
                        );
                    }
                }
                Err(e) => {
                    prop_assert_eq!(p.class, Err(e), "failed step ({}): {}", e, p.omega);
                    prop_assert!(p.spectral_radius.is_nan());
                }
            }
            match p.class {
                Ok(Class::Unstable) => tally.unstable += 1,
                Ok(Class::StableOscillating) => tally.stable_oscillating += 1,
                Ok(Class::StableMonotone) => tally.stable_monotone += 1,
                Err(_) => tally.failed += 1,
            }
        }
        prop_assert_eq!(sweeper.counts(&method), tally);
    }

    /// Inside a limit (`u·L`, `u ∈ [1e-6, 1]`; `u·max` when unbounded)
    /// `spectrum` finds the limit's predicate true, and so does every point
    /// of a sweep of `[u·L, L]` on the limit's axis.
    #[test]
    fn inside_a_limit_eig_and_sweep_find_it_stable(
        method in method(),
        u in (-6.0..0.0f64).prop_map(|e| 10f64.powf(e)),
        tol in tolerance(),
    ) {
        let options = LimitOptions { tolerance: tol, ..LimitOptions::default() };
        let l = limits(&method, &options);
        for (name, limit, on_omega, monotone) in each_limit(&l) {
            let top = reach(limit, &options);
            let s = u * top;
            if s <= ladder_start() {
                continue;
            }
            let class = class_on_axis(&method, s, on_omega, tol);
            prop_assert!(holds(class, monotone), "{} {}: {:?} at {} inside {:?}", method, name, class, s, limit);
            let span = Interval { lo: s, hi: top };
            let still = Interval { lo: 0.0, hi: 0.0 };
            let grid = Grid {
                omega: if on_omega { span } else { still },
                delta: if on_omega { still } else { span },
                resolution: 8,
            };
            let c = BuiltinSweep { grid: &grid, tol, row_done: &|| {} }.counts(&method);
            let failing = if monotone { c.unstable + c.stable_oscillating } else { c.unstable };
            prop_assert_eq!(failing, 0, "{} {}: sweep of [{}, {}]: {:?}", method, name, s, top, c);
        }
    }
}

// ---------------------------------------------------------------------------
// Monotone in the tolerance.

/// A limit on the line 0 < finite < unbounded.
fn rank(limit: Limit) -> f64 {
    limit.value().unwrap_or(f64::INFINITY)
}

proptest! {
    #![proptest_config(config(256))]

    /// A larger tolerance never gives a smaller limit.
    #[test]
    fn a_limit_never_falls_as_the_tolerance_grows(
        method in method(),
        t1 in tolerance(),
        t2 in tolerance(),
    ) {
        let (small, large) = (t1.min(t2), t1.max(t2));
        let at = |tolerance| limits(&method, &LimitOptions { tolerance, ..LimitOptions::default() });
        let (a, b) = (at(small), at(large));
        for ((name, la, _, _), (_, lb, _, _)) in each_limit(&a).into_iter().zip(each_limit(&b)) {
            prop_assert!(
                rank(lb) >= rank(la),
                "{} {}: {:?} at tolerance {:e}, {:?} at {:e}", method, name, la, small, lb, large
            );
        }
    }
}

/// Where [`a_limit_never_falls_as_the_tolerance_grows`] finds shallow
/// crossings: a real boundary at which ρ − 1 or a root's sign changes
/// slowly moves by more than 1 % when the tolerance grows tenfold, so a
/// test for artefacts at a large tolerance would call it one. Each limit
/// stays real and grows with the tolerance; the trapezoidal rule's root
/// (1 − δ/2)/(1 + δ/2) ≥ −tol gives δ_monotone = 2(1 + tol)/(1 − tol) exactly.
#[test]
fn real_limits_stay_real_at_larger_tolerances() {
    let at = |m: &str, tolerance| {
        let m: Method = m.parse().unwrap();
        limits(
            &m,
            &LimitOptions {
                tolerance,
                ..LimitOptions::default()
            },
        )
    };
    let mut failures = Vec::new();
    for (m, small, large) in [
        ("dopri5", 1e-7, 1e-6),
        ("trapezoidal", 5e-4, 6e-4),
        ("bathe", 1e-4, 5e-4),
    ] {
        let (a, b) = (at(m, small), at(m, large));
        for ((name, la, _, _), (_, lb, _, _)) in each_limit(&a).into_iter().zip(each_limit(&b)) {
            if rank(lb) < rank(la) || lb == Limit::Finite(0.0) && la != lb {
                failures.push(format!(
                    "{m} {name}: {la:?} at tolerance {small:e}, {lb:?} at {large:e}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    for tol in [1e-6, 6e-4, 1e-3] {
        let exact = 2.0 * (1.0 + tol) / (1.0 - tol);
        let found = at("trapezoidal", tol).delta_monotone.value().unwrap();
        assert!(
            (found - exact).abs() <= 1e-9 * exact,
            "trapezoidal δ_monotone at {tol:e}: {found}, exact {exact}"
        );
    }
}

// ---------------------------------------------------------------------------
// Both sides of a limit.

/// Relative offset of the points tested just inside and just outside a limit.
const OFFSET: f64 = 1e-6;

/// `L·(1 − OFFSET)` satisfies each finite, nonzero limit's predicate and
/// `L·(1 + OFFSET)` does not; the failures, described.
fn sides_of_limits(method: &Method, tol: f64) -> Vec<String> {
    let options = LimitOptions {
        tolerance: tol,
        ..LimitOptions::default()
    };
    let l = limits(method, &options);
    let mut failures = Vec::new();
    for (name, limit, on_omega, monotone) in each_limit(&l) {
        let Limit::Finite(v) = limit else { continue };
        if v == 0.0 {
            continue;
        }
        let inside = class_on_axis(method, v * (1.0 - OFFSET), on_omega, tol);
        let outside = class_on_axis(method, v * (1.0 + OFFSET), on_omega, tol);
        if !holds(inside, monotone) || holds(outside, monotone) {
            failures.push(format!(
                "{method} {name} = {v} (tol {tol:e}): {inside:?} just inside, {outside:?} just outside"
            ));
        }
    }
    failures
}

#[test]
fn every_builtin_is_stable_just_inside_its_limits_and_not_just_outside() {
    let failures: Vec<String> = Method::builtin()
        .iter()
        .flat_map(|m| sides_of_limits(m, DEFAULT_TOLERANCE))
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn random_members_and_tableaux_are_stable_just_inside_their_limits_and_not_outside(
        method in prop_oneof![
            member(),
            explicit().prop_map(|t| Method::Tableau(Arc::new(t))),
        ],
        tol in tolerance(),
    ) {
        let failures = sides_of_limits(&method, tol);
        prop_assert!(failures.is_empty(), "{:#?}", failures);
    }
}

// ---------------------------------------------------------------------------
// One result in every format (through the binary).

/// A tableau file for `t` in this thread's temporary folder; its path.
fn tableau_file(t: &Tableau) -> String {
    static FILES: AtomicUsize = AtomicUsize::new(0);
    let rows = |v: &[f64]| {
        let cells: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        format!("[{}]", cells.join(", "))
    };
    let a: Vec<String> = t.a.iter().map(|r| rows(r)).collect();
    let text = format!(
        "a = [{}]\nb = {}\nc = {}\n",
        a.join(", "),
        rows(&t.b),
        rows(&t.c)
    );
    let n = FILES.fetch_add(1, Ordering::Relaxed);
    temp_file(&format!("random-{n}.toml"), &text)
        .to_string_lossy()
        .into_owned()
}

/// A method spec for the command line: a built-in name, a family member's
/// spec, or `rk:FILE` of a random explicit tableau.
fn spec() -> impl Strategy<Value = String> {
    let names: Vec<String> = Method::builtin().iter().map(Method::name).collect();
    prop_oneof![
        prop::sample::select(names),
        family_values().prop_map(|(e, v)| catalogue::member_name(e.name, &v)),
        explicit().prop_map(|t| format!("rk:{}", tableau_file(&t))),
    ]
}

/// Standard output of `steplab args… --format format`, which must succeed.
fn run(args: &[String], format: &str) -> Result<String, TestCaseError> {
    let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
    all.extend(["--format", format]);
    let o = steplab(&all);
    prop_assert_eq!(
        o.status.code(),
        Some(0),
        "{:?}: {}",
        all,
        String::from_utf8_lossy(&o.stderr)
    );
    Ok(String::from_utf8(o.stdout).expect("UTF-8"))
}

/// `(header, rows)` of a CSV document.
fn csv_table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// Marks a number of a JSON document read by [`json`] (no string of
/// these documents starts with it).
const NUMBER: char = '#';

/// A JSON document with every number kept as its text (a string that
/// starts with [`NUMBER`]): serde_json's own parsing of floats is not
/// correctly rounded (it can miss by an ulp), Rust's `str::parse` is.
fn json(text: &str) -> serde_json::Value {
    let mut marked = String::with_capacity(text.len() * 2);
    let (mut in_string, mut escaped, mut in_number) = (false, false, false);
    for c in text.chars() {
        if in_number && !matches!(c, '0'..='9' | '.' | 'e' | 'E' | '+' | '-') {
            marked.push('"');
            in_number = false;
        }
        if in_string {
            in_string = escaped || c != '"';
            escaped = !escaped && c == '\\';
        } else if c == '"' {
            in_string = true;
        } else if !in_number && matches!(c, '0'..='9' | '-') {
            marked.push('"');
            marked.push(NUMBER);
            in_number = true;
        }
        marked.push(c);
    }
    if in_number {
        marked.push('"');
    }
    serde_json::from_str(&marked).expect("JSON")
}

/// The number a [`json`] value holds, read exactly.
fn number(v: &serde_json::Value) -> Option<f64> {
    v.as_str()?.strip_prefix(NUMBER)?.parse().ok()
}

/// Whether a CSV cell and a [`json`] value carry the same thing: the same
/// `f64` bit for bit; `null` for an empty cell, a NaN or `unbounded`; the
/// same text otherwise.
fn same(cell: &str, v: &serde_json::Value) -> bool {
    match (cell.parse::<f64>(), number(v)) {
        (Ok(c), Some(j)) => c.to_bits() == j.to_bits(),
        (Ok(c), None) if c.is_nan() => v.is_null(),
        _ if cell.is_empty() || cell == "unbounded" => v.is_null(),
        _ => v.as_str() == Some(cell),
    }
}

/// Whether the terminal table's `table` is `csv` rounded: text alike, a
/// number to ten decimals in `[1e-4, 1e7)` and to seven significant digits
/// elsewhere, a missing value `-`.
fn rounded_alike(table: &str, csv: &str) -> bool {
    if csv.is_empty() {
        return table == "-";
    }
    match (table.parse::<f64>(), csv.parse::<f64>()) {
        (Ok(t), Ok(c)) if c.is_finite() => {
            let a = c.abs();
            // Half a unit of the last digit shown, and the ulp the shown
            // decimal takes to read back as an f64.
            let digit = if (1e-4..1e7).contains(&a) {
                1e-10
            } else {
                1e-6 * a
            };
            (t - c).abs() <= 0.5 * digit + 2.0 * f64::EPSILON * a
        }
        (Ok(t), Ok(c)) => t.is_nan() && c.is_nan() || t == c,
        _ => table == csv,
    }
}

/// The terminal table's rows, split on runs of spaces (no cell of these
/// commands holds a space).
fn text_table(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|l| l.split_whitespace().map(str::to_string).collect())
        .collect()
}

proptest! {
    #![proptest_config(config(16))]

    /// `sweep` as CSV and JSON gives the same points, bit for bit, and the
    /// library's; the summary counts them.
    #[test]
    fn sweep_csv_json_and_summary_carry_the_same_points(
        spec in spec(),
        (w0, w1) in range(),
        (d0, d1) in range(),
        n in 1usize..=5,
        tol in tolerance(),
    ) {
        let args: Vec<String> = [
            "sweep", "-m", &spec,
            "--omega", &format!("{w0}:{w1}"),
            "--delta", &format!("{d0}:{d1}"),
            "-r", &n.to_string(),
            "--tolerance", &format!("{tol:e}"),
        ].iter().map(|s| s.to_string()).collect();
        let (header, rows) = csv_table(&run(&args, "csv")?);
        prop_assert_eq!(header, ["method", "omega", "delta", "status", "class", "spectral_radius", "det"]);
        let json: serde_json::Value = json(&run(&args, "json")?);
        let summary = text_table(&run(&args, "summary")?);

        let m: Method = spec.parse().unwrap();
        let grid = Grid {
            omega: Interval { lo: w0, hi: w1 },
            delta: Interval { lo: d0, hi: d1 },
            resolution: n,
        };
        let library = BuiltinSweep { grid: &grid, tol, row_done: &|| {} }.points(&m);
        let points = json[0]["points"].as_array().unwrap();
        prop_assert_eq!(rows.len(), n * n);
        prop_assert_eq!(points.len(), n * n);
        let mut tally = [0u64; 4];
        for ((row, point), p) in rows.iter().zip(points).zip(&library) {
            prop_assert_eq!(&row[0], &m.name());
            for (k, key) in ["omega", "delta", "status", "class", "spectral_radius", "det"].iter().enumerate() {
                prop_assert!(same(&row[k + 1], &point[key]), "{} in {:?}: {}", key, row, point[key]);
            }
            let expected = [p.omega, p.delta, 0.0, 0.0, p.spectral_radius, p.det];
            for k in [0, 1, 4, 5] {
                let x: f64 = row[k + 1].parse().unwrap();
                prop_assert!(x.to_bits() == expected[k].to_bits() || x.is_nan() && expected[k].is_nan(),
                    "{:?} against the library's {:?}", row, p);
            }
            prop_assert_eq!(&row[3], p.status());
            prop_assert_eq!(&row[4], p.class.as_ref().map_or("", Class::name));
            tally[[Some(Class::Unstable), Some(Class::StableOscillating), Some(Class::StableMonotone), None]
                .iter().position(|c| *c == p.class.ok()).unwrap()] += 1;
        }
        let counts = &json[0]["counts"];
        let counted = ["unstable", "stable_oscillating", "stable_monotone", "failed"].map(|k| number(&counts[k]));
        prop_assert_eq!(counted, tally.map(|t| Some(t as f64)));
        prop_assert_eq!(&summary[0], &["method", "points", "unstable", "stable_oscillating", "stable_monotone", "failed"]);
        let expected_row: Vec<String> = [m.name(), (n * n).to_string()]
            .into_iter()
            .chain(tally.iter().map(u64::to_string))
            .collect();
        prop_assert_eq!(&summary[1], &expected_row);
    }
}

proptest! {
    #![proptest_config(config(12))]

    /// `limits` as table, CSV and JSON: the same methods and limits, exact
    /// in CSV and JSON, rounded in the table.
    #[test]
    fn limits_table_csv_and_json_carry_the_same_limits(
        specs in prop::collection::vec(spec(), 1..=3),
        tol in tolerance(),
    ) {
        let mut args = vec!["limits".to_string(), "--tolerance".into(), format!("{tol:e}")];
        for s in &specs {
            args.extend(["-m".to_string(), s.clone()]);
        }
        let (header, rows) = csv_table(&run(&args, "csv")?);
        let columns = ["method", "omega_stable", "delta_stable", "delta_monotone"];
        prop_assert_eq!(&header, &columns);
        let json: serde_json::Value = json(&run(&args, "json")?);
        let table = text_table(&run(&args, "table")?);
        prop_assert_eq!(&table[0], &columns);
        prop_assert_eq!(rows.len(), specs.len());
        prop_assert_eq!(table.len(), specs.len() + 1);
        for (i, row) in rows.iter().enumerate() {
            for (k, key) in columns.iter().enumerate() {
                prop_assert!(same(&row[k], &json[i][key]), "{} in {:?}: {}", key, row, json[i][key]);
                prop_assert!(rounded_alike(&table[i + 1][k], &row[k]),
                    "{}: table {} against CSV {}", key, table[i + 1][k], row[k]);
            }
        }
    }

    /// `eig` as table, CSV and JSON: the same matrix, eigenvalues, ρ, det,
    /// period error, damping ratio and class.
    #[test]
    fn eig_table_csv_and_json_carry_the_same_spectrum(
        spec in spec(),
        omega in coordinate(),
        delta in coordinate(),
    ) {
        let args: Vec<String> = [
            "eig", "-m", &spec, "--omega", &format!("{omega}"), "--delta", &format!("{delta}"),
        ].iter().map(|s| s.to_string()).collect();
        let refused = |format: &str| {
            let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
            all.extend(["--format", format]);
            steplab(&all).status.code() == Some(2)
        };
        if refused("csv") {
            // A point the method cannot step is refused alike in every format.
            prop_assert!(refused("json") && refused("table"), "{:?}", args);
            return Ok(());
        }
        let (header, rows) = csv_table(&run(&args, "csv")?);
        let row = &rows[0];
        let cell = |key: &str| &row[header.iter().position(|h| h == key).unwrap()];
        let json: serde_json::Value = json(&run(&args, "json")?);
        let table: Vec<(String, String)> = run(&args, "table")?
            .lines()
            .skip(1)
            .map(|l| {
                let (k, v) = l.split_once(' ').unwrap();
                (k.to_string(), v.trim().to_string())
            })
            .collect();
        let size = json["state"].as_array().unwrap().len();
        for i in 0..size {
            for j in 0..size {
                prop_assert!(same(cell(&format!("g{i}{j}")), &json["matrix"][i][j]), "g{}{}", i, j);
            }
        }
        for (k, l) in json["eigenvalues"].as_array().unwrap().iter().enumerate() {
            prop_assert!(same(cell(&format!("eig{}_re", k + 1)), &l["re"]), "eigenvalue {}", k + 1);
            prop_assert!(same(cell(&format!("eig{}_im", k + 1)), &l["im"]), "eigenvalue {}", k + 1);
        }
        for key in ["omega", "delta", "spectral_radius", "det", "period_error", "damping_ratio", "class"] {
            prop_assert!(same(cell(key), &json[key]), "{}: CSV {} JSON {}", key, cell(key), json[key]);
            let shown = &table.iter().find(|(k, _)| k == key).unwrap().1;
            prop_assert!(rounded_alike(shown, cell(key)), "{}: table {} against CSV {}", key, shown, cell(key));
        }
    }
}

// ---------------------------------------------------------------------------
// No panic.

/// Texts of numbers, valid and not.
const NUMBERS: &[&str] = &[
    "0.3",
    "1/4",
    "-1/3",
    "0",
    "-0",
    "1",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1/0",
    "0/0",
    "-1/0",
    "abc",
    "1e400",
    "  2 ",
    "0x10",
    "1_000",
    "",
    "/",
    "1/2/3",
    "+0.5",
    ".5",
    "5.",
    "1e",
    "-",
    "1e8",
    "100000001",
    "1.4",
    "0.25",
    "10",
    "-0.1",
    "2e-9",
];

/// A number's text: one of [`NUMBERS`] or a random `f64` written out.
fn number_text() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(NUMBERS).prop_map(str::to_string),
        any::<f64>().prop_map(|x| x.to_string()),
        (-1.0..2.0f64).prop_map(|x| x.to_string()),
    ]
}

/// A TOML value: a number, a fraction string, or something that is not a number.
fn toml_value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-2.0..2.0f64).prop_map(|x| format!("{x:?}")),
        2 => number_text().prop_map(|t| format!("{t:?}")),
        1 => prop::sample::select(&["1e308", "-1e308", "true", "[]", "{}", "0", "1", "nan", "inf"][..])
            .prop_map(str::to_string),
    ]
}

/// A TOML list of `len` values.
fn toml_list(len: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = String> {
    prop::collection::vec(toml_value(), len).prop_map(|v| format!("[{}]", v.join(", ")))
}

/// A tableau file's text: `a`, `b`, `c` of random (often mismatched)
/// sizes and values, optional keys, sometimes a broken line.
fn tableau_text() -> impl Strategy<Value = String> {
    (
        prop::collection::vec(toml_list(0..=4), 0..=4),
        toml_list(0..=4),
        prop::option::of(toml_list(0..=4)),
        prop::option::of(toml_list(0..=4)),
        prop::option::of(-2i64..14),
        prop::sample::select(
            &[
                "",
                "name = \"x\"\n",
                "name = 3\n",
                "bogus = 1\n",
                "a = 1\n",
                "[",
                "order_embedded = 2\n",
            ][..],
        ),
    )
        .prop_map(|(a, b, c, embedded, order, extra)| {
            let mut text = format!("a = [{}]\nb = {b}\n", a.join(", "));
            if let Some(c) = c {
                text += &format!("c = {c}\n");
            }
            if let Some(e) = embedded {
                text += &format!("b_embedded = {e}\n");
            }
            if let Some(o) = order {
                text += &format!("order = {o}\n");
            }
            text + extra
        })
}

/// Parameter keys, known and not.
const KEYS: &[&str] = &[
    "beta", "gamma", "rho", "alpha", "theta", "x", "", " beta", "beta=",
];

/// A method spec, valid or not.
fn odd_spec() -> impl Strategy<Value = String> {
    let mut names: Vec<&'static str> = CATALOGUE.iter().map(|e| e.name).collect();
    names.extend([
        "rk",
        "partitioned",
        "",
        "RK4",
        " rk4 ",
        "newmark ",
        "linear-acceleration",
    ]);
    let chars: Vec<char> = "ab:=,/ -.0123456789eé∞\t_krnmwxyz".chars().collect();
    prop_oneof![
        3 => (
            prop::sample::select(names),
            prop::collection::vec((prop::sample::select(KEYS), number_text()), 0..4),
            prop::sample::select(&[",", ";", ",,", ", "][..]),
        )
            .prop_map(|(name, pairs, sep)| {
                let pairs: Vec<String> = pairs.iter().map(|(k, v)| format!("{k}={v}")).collect();
                if pairs.is_empty() { name.to_string() } else { format!("{name}:{}", pairs.join(sep)) }
            }),
        2 => prop::collection::vec(prop::sample::select(chars), 0..24).prop_map(String::from_iter),
        2 => tableau_text().prop_map(|t| {
            static FILES: AtomicUsize = AtomicUsize::new(0);
            let n = FILES.fetch_add(1, Ordering::Relaxed);
            format!("rk:{}", temp_file(&format!("odd-{n}.toml"), &t).display())
        }),
        1 => prop::sample::select(&[
            "rk:", "rk:/nonexistent/file.toml", "partitioned:/dev/null", "rk:/", "rk:/dev/null",
            "partitioned:", "rk: ", ":", "::", "newmark:beta", "newmark:=", "hht-alpha:alpha=-1/3,alpha=0",
        ][..]).prop_map(str::to_string),
    ]
}

/// Exit 0 with output, or exit 2 with one line of error and nothing on
/// standard output; never a panic.
fn result_or_one_line_error(args: &[&str]) -> Result<(), TestCaseError> {
    let o = steplab(args);
    let err = String::from_utf8_lossy(&o.stderr);
    prop_assert!(!err.contains("panicked"), "{:?}: {}", args, err);
    match o.status.code() {
        Some(0) => prop_assert!(!o.stdout.is_empty(), "{:?}: exit 0, no output", args),
        Some(2) => {
            prop_assert_eq!(err.trim_end().lines().count(), 1, "{:?}: {}", args, err);
            prop_assert!(err.contains("error"), "{:?}: {}", args, err);
            prop_assert!(o.stdout.is_empty(), "{:?}: output beside an error", args);
        }
        code => prop_assert!(false, "{:?}: exit {:?}: {}", args, code, err),
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(64))]

    /// The parser gives a method or an error, and a method's spectrum at a
    /// point is a result or an error; the command line, a result or one
    /// line of error.
    #[test]
    fn no_spec_or_number_makes_steplab_panic(
        spec in odd_spec(),
        omega in number_text(),
        delta in number_text(),
        command in 0usize..3,
    ) {
        if let Ok(m) = spec.parse::<Method>() {
            let (w, d) = (omega.trim().parse().unwrap_or(1.0f64), delta.trim().parse().unwrap_or(0.0f64));
            if (0.0..=1e8).contains(&w) && (0.0..=1e8).contains(&d) {
                let _ = spectrum(&m, w, d);
            }
        }
        let omega_flag = format!("--omega={omega}");
        let delta_flag = format!("--delta={delta}");
        let args: Vec<&str> = match command {
            0 => vec!["eig", "-m", &spec, &omega_flag, &delta_flag],
            1 => vec!["limits", "-m", &spec, "--max", "10"],
            _ => vec!["sweep", "-m", &spec, "-r", "3", "--omega", "0:4", "--format", "csv"],
        };
        result_or_one_line_error(&args)?;
    }
}
