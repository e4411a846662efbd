//! `steplab check`: expectations about methods' limits and properties, read
//! from a TOML spec and asserted against the analysis.
//!
//! ```toml
//! tolerance = 1e-9            # relative, for limits; optional
//! [[expect]]
//! method = "symplectic-euler"
//! omega_stable = 2.0
//! delta_monotone = 1.0
//! area_preserving = true      # det G(Ω, 0) = 1 for every Ω
//! [[expect]]
//! method = "backward-euler"
//! omega_stable = "unbounded"
//! [[expect]]
//! method = "generalized-alpha:rho=0.8"   # or "rk:my-tableau.toml" (relative to the spec)
//! rho_infinity = 0.8                      # lim ρ(G(Ω, 0)) as Ω → ∞
//! spectral_radius = { omega = 1.0, delta = 0.0, value = 0.98931 }
//! order = 2                               # observed on the oscillator, ±0.1
//! unconditionally_stable = true           # stable at every Ω and every δ (1e-4 to 1e8)
//! ```

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::analysis::{
    Class, LimitOptions, Limits, SCALED_MAX, amplification_matrix, classify_matrix, limits,
    one_step_map, rho_infinity, spectral_radius_at,
};
use crate::analysis::{DEFAULT_MAX, DEFAULT_TOLERANCE, Limit};
use crate::method::{Integrator, Method};
use crate::scene::{BuiltinScene, Oscillator};

/// Default relative tolerance between an expected and a measured limit.
pub const DEFAULT_CHECK_TOLERANCE: f64 = 1e-9;
/// Ω samples (geometric over `[1e-3, max]`) at which `area_preserving` is tested.
pub const AREA_SAMPLES: usize = 200;
/// Samples (geometric over `[1e-4, 1e8]`) of Ω and of δ at which
/// `unconditionally_stable` is tested.
pub const UNCONDITIONAL_SAMPLES: usize = 240;
/// How far an observed order may be from the expected one.
pub const ORDER_TOLERANCE: f64 = 0.1;

/// A spec file that cannot be used, located by file and line.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecFileError {
    /// Where: `file:line` (or just the file).
    pub location: String,
    /// What is wrong and what to write instead.
    pub message: String,
}

impl fmt::Display for SpecFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, self.message)
    }
}

impl std::error::Error for SpecFileError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    tolerance: Option<Spanned<f64>>,
    max: Option<Spanned<f64>>,
    rho_tolerance: Option<Spanned<f64>>,
    #[serde(default)]
    expect: Vec<RawExpect>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExpect {
    method: Spanned<String>,
    omega_stable: Option<Spanned<RawLimit>>,
    delta_stable: Option<Spanned<RawLimit>>,
    delta_monotone: Option<Spanned<RawLimit>>,
    area_preserving: Option<bool>,
    rho_infinity: Option<Spanned<f64>>,
    spectral_radius: Option<Spanned<RawPoint>>,
    order: Option<Spanned<f64>>,
    unconditionally_stable: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPoint {
    omega: f64,
    #[serde(default)]
    delta: f64,
    value: f64,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawLimit {
    Number(f64),
    Word(String),
}

/// A quantity an expectation can name.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// `lim ρ(G(Ω, 0))` as Ω → ∞ ([`rho_infinity`]).
    RhoInfinity,
    /// `ρ(G(Ω, δ))` at one point.
    SpectralRadius {
        /// Ω.
        omega: f64,
        /// δ.
        delta: f64,
    },
    /// The order observed by `converge` on the oscillator.
    Order,
    /// Stable at every Ω (δ = 0) and every δ (K = 0) of [`UNCONDITIONAL_SAMPLES`] values in `[1e-4, 1e8]`.
    UnconditionallyStable,
    /// [`Limits::omega_stable`].
    OmegaStable,
    /// [`Limits::delta_stable`].
    DeltaStable,
    /// [`Limits::delta_monotone`].
    DeltaMonotone,
    /// `det G(Ω, 0) = 1` for every sampled Ω.
    AreaPreserving,
}

impl Quantity {
    /// The spec key.
    pub fn key(&self) -> &'static str {
        match self {
            Quantity::OmegaStable => "omega_stable",
            Quantity::DeltaStable => "delta_stable",
            Quantity::DeltaMonotone => "delta_monotone",
            Quantity::AreaPreserving => "area_preserving",
            Quantity::RhoInfinity => "rho_infinity",
            Quantity::SpectralRadius { .. } => "spectral_radius",
            Quantity::Order => "order",
            Quantity::UnconditionallyStable => "unconditionally_stable",
        }
    }
}

/// What is expected of a quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expected {
    /// A limit.
    Limit(Limit),
    /// A property that holds or not.
    Holds(bool),
    /// A number (ρ∞, ρ at a point, an order).
    Value(f64),
}

/// One expectation: a method, a quantity, a value.
#[derive(Clone, Debug, PartialEq)]
pub struct Expectation {
    /// The method.
    pub method: Method,
    /// The quantity.
    pub quantity: Quantity,
    /// Its expected value.
    pub expected: Expected,
}

/// A parsed spec.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckSpec {
    /// Relative tolerance between expected and measured limits.
    pub tolerance: f64,
    /// How limits are searched.
    pub options: LimitOptions,
    /// The expectations, in file order.
    pub expectations: Vec<Expectation>,
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|b| *b == b'\n')
        .count()
        + 1
}

/// A method named in a spec: a file method's path is taken relative to the
/// spec's folder when it is relative and exists there.
fn method_in_spec(spec: &str, file: &str) -> String {
    for prefix in ["rk:", "partitioned:"] {
        if let Some(path) = spec.strip_prefix(prefix) {
            let path = std::path::Path::new(path.trim());
            if let Some(dir) = std::path::Path::new(file).parent()
                && path.is_relative()
            {
                let joined = dir.join(path);
                if joined.exists() {
                    return format!("{prefix}{}", joined.display());
                }
            }
        }
    }
    spec.to_string()
}

/// The line of `key = …` in the `nth` `[[expect]]` table (top level when `None`).
fn line_of_key(text: &str, key: &str, nth: Option<usize>) -> Option<usize> {
    let mut table: Option<usize> = None;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if t.starts_with("[[expect]]") {
            table = Some(table.map_or(0, |k| k + 1));
        } else if table == nth
            && t.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        {
            return Some(i + 1);
        }
    }
    None
}

/// Checks the shape of every known key before serde sees it, so that a
/// wrong value is named with its key, the form expected and the line (serde's
/// own messages speak of untagged enums and sequences).
fn shapes(text: &str, file: &str) -> Result<(), SpecFileError> {
    use toml::Value;
    let Ok(table) = toml::from_str::<toml::Table>(text) else {
        return Ok(()); // a syntax error: toml's message, with its line, follows
    };
    let err = |key: &str, nth: Option<usize>, message: String| SpecFileError {
        location: match line_of_key(text, key, nth) {
            Some(l) => format!("{file}:{l}"),
            None => file.to_string(),
        },
        message,
    };
    let number = |v: &Value| matches!(v, Value::Float(_) | Value::Integer(_));
    for key in ["tolerance", "max", "rho_tolerance"] {
        if let Some(v) = table.get(key).filter(|v| !number(v)) {
            return Err(err(
                key,
                None,
                format!("key '{key}' must be a number, e.g. {key} = 1e-9 (got {v})"),
            ));
        }
    }
    let expects = match table.get("expect") {
        None => return Ok(()),
        Some(Value::Array(items)) => items,
        Some(_) => {
            return Err(SpecFileError {
                location: file.to_string(),
                message: "'expect' must be an array of tables: write each as [[expect]] (two brackets), not [expect]".into(),
            });
        }
    };
    for (n, e) in expects.iter().enumerate() {
        let Value::Table(e) = e else { continue };
        for key in ["omega_stable", "delta_stable", "delta_monotone"] {
            match e.get(key) {
                None | Some(Value::Float(_) | Value::Integer(_)) => {}
                Some(Value::String(s)) if s == "unbounded" => {}
                Some(v) => {
                    return Err(err(
                        key,
                        Some(n),
                        format!("key '{key}': expected a number ≥ 0 or \"unbounded\", got {v}"),
                    ));
                }
            }
        }
        for key in ["rho_infinity", "order"] {
            if let Some(v) = e.get(key).filter(|v| !number(v)) {
                return Err(err(
                    key,
                    Some(n),
                    format!("key '{key}': expected a number, got {v}"),
                ));
            }
        }
        for key in ["area_preserving", "unconditionally_stable"] {
            if let Some(v) = e.get(key).filter(|v| !matches!(v, Value::Boolean(_))) {
                return Err(err(
                    key,
                    Some(n),
                    format!("key '{key}': expected true or false, got {v}"),
                ));
            }
        }
        if let Some(v) = e
            .get("spectral_radius")
            .filter(|v| !matches!(v, Value::Table(_)))
        {
            return Err(err(
                "spectral_radius",
                Some(n),
                format!(
                    "key 'spectral_radius': expected {{ omega = W, delta = D, value = X }}, got {v}"
                ),
            ));
        }
    }
    Ok(())
}

/// Parses a spec; `file` names the file in errors and locates file methods.
pub fn parse_spec(text: &str, file: &str) -> Result<CheckSpec, SpecFileError> {
    let at = |span: Option<std::ops::Range<usize>>, message: String| SpecFileError {
        location: match span {
            Some(s) => format!("{file}:{}", line_of(text, s.start)),
            None => file.to_string(),
        },
        message,
    };
    shapes(text, file)?;
    let raw: RawSpec = toml::from_str(text).map_err(|e| {
        let message = e.message().trim().replace('\n', " ");
        at(e.span(), message)
    })?;
    let positive = |v: &Option<Spanned<f64>>, key: &str, default: f64| match v {
        None => Ok(default),
        Some(s) if s.get_ref().is_finite() && *s.get_ref() > 0.0 => Ok(*s.get_ref()),
        Some(s) => Err(at(
            Some(s.span()),
            format!("'{key}' must be a finite number > 0"),
        )),
    };
    let tolerance = positive(&raw.tolerance, "tolerance", DEFAULT_CHECK_TOLERANCE)?;
    let max = positive(&raw.max, "max", DEFAULT_MAX)?;
    if max > SCALED_MAX {
        return Err(at(
            raw.max.as_ref().map(|s| s.span()),
            "'max' is above 1e8, the largest Ω or δ steplab analyses (every method is at its Ω → ∞ limit there): give at most 1e8".into(),
        ));
    }
    let options = LimitOptions {
        max,
        tolerance: positive(&raw.rho_tolerance, "rho_tolerance", DEFAULT_TOLERANCE)?,
        ..LimitOptions::default()
    };
    if raw.expect.is_empty() {
        return Err(at(
            None,
            "no expectations: add an [[expect]] table with method = \"...\" and e.g. omega_stable = 2.0".into(),
        ));
    }
    let mut expectations = Vec::new();
    for e in raw.expect {
        let method: Method = method_in_spec(e.method.get_ref(), file)
            .parse()
            .map_err(|err| at(Some(e.method.span()), format!("key 'method': {err}")))?;
        let before = expectations.len();
        for (quantity, value) in [
            (Quantity::OmegaStable, &e.omega_stable),
            (Quantity::DeltaStable, &e.delta_stable),
            (Quantity::DeltaMonotone, &e.delta_monotone),
        ] {
            let Some(value) = value else { continue };
            let limit = match value.get_ref() {
                RawLimit::Number(v) if v.is_finite() && *v >= 0.0 => Limit::Finite(*v),
                RawLimit::Word(w) if w == "unbounded" => Limit::Unbounded,
                _ => {
                    return Err(at(
                        Some(value.span()),
                        format!(
                            "key '{}': expected a number ≥ 0 or \"unbounded\"",
                            quantity.key()
                        ),
                    ));
                }
            };
            expectations.push(Expectation {
                method: method.clone(),
                quantity,
                expected: Expected::Limit(limit),
            });
        }
        let mut push = |quantity, expected| {
            expectations.push(Expectation {
                method: method.clone(),
                quantity,
                expected,
            })
        };
        if let Some(holds) = e.area_preserving {
            push(Quantity::AreaPreserving, Expected::Holds(holds));
        }
        if let Some(holds) = e.unconditionally_stable {
            push(Quantity::UnconditionallyStable, Expected::Holds(holds));
        }
        if let Some(r) = &e.rho_infinity {
            let v = *r.get_ref();
            if !(v.is_finite() && v >= 0.0) {
                return Err(at(
                    Some(r.span()),
                    "key 'rho_infinity': expected a number ≥ 0".into(),
                ));
            }
            push(Quantity::RhoInfinity, Expected::Value(v));
        }
        if let Some(p) = &e.spectral_radius {
            let RawPoint {
                omega,
                delta,
                value,
            } = *p.get_ref();
            if !((0.0..=SCALED_MAX).contains(&omega)
                && (0.0..=SCALED_MAX).contains(&delta)
                && value.is_finite())
            {
                return Err(at(
                    Some(p.span()),
                    "key 'spectral_radius': expected { omega = W, delta = D, value = X } with 0 ≤ W, D ≤ 1e8".into(),
                ));
            }
            push(
                Quantity::SpectralRadius { omega, delta },
                Expected::Value(value),
            );
        }
        if let Some(o) = &e.order {
            let v = *o.get_ref();
            if !(v.is_finite() && v > 0.0) {
                return Err(at(
                    Some(o.span()),
                    "key 'order': expected a number > 0, e.g. order = 2".into(),
                ));
            }
            push(Quantity::Order, Expected::Value(v));
        }
        if expectations.len() == before {
            return Err(at(
                Some(e.method.span()),
                format!(
                    "the expectation for '{}' checks nothing: add omega_stable, delta_stable, delta_monotone, area_preserving, rho_infinity, spectral_radius, order or unconditionally_stable",
                    e.method.get_ref()
                ),
            ));
        }
    }
    Ok(CheckSpec {
        tolerance,
        options,
        expectations,
    })
}

/// The largest `|det G(Ω, 0) − 1|` over [`AREA_SAMPLES`] Ω in `[1e-3, max]`
/// (for a larger state, of its map on the observed `(x, v)`, [`one_step_map`]),
/// relative to the round-off scale `max(1, |g₀₀g₁₁| + |g₀₁g₁₀|)` of the determinant.
pub fn area_defect<M: Integrator + ?Sized>(method: &M, max: f64) -> f64 {
    let (lo, hi) = (1e-3_f64, max.max(1e-3));
    (0..AREA_SAMPLES)
        .map(|i| {
            let omega = lo * (hi / lo).powf(i as f64 / (AREA_SAMPLES - 1) as f64);
            match one_step_map(method, omega, 0.0) {
                Ok(g) => {
                    let scale = (g[0][0] * g[1][1]).abs() + (g[0][1] * g[1][0]).abs();
                    ((g[0][0] * g[1][1] - g[0][1] * g[1][0]) - 1.0).abs() / scale.max(1.0)
                }
                Err(_) => f64::INFINITY,
            }
        })
        .fold(0.0, f64::max)
}

/// A measured value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Measured {
    /// A limit.
    Limit(Limit),
    /// A property, with the largest defect seen.
    Holds {
        /// Whether it holds within the tolerance.
        holds: bool,
        /// The largest relative defect (for `unconditionally_stable`: max ρ − 1).
        defect: f64,
    },
    /// A number.
    Value(f64),
}

/// Whether every one of [`UNCONDITIONAL_SAMPLES`] values of Ω (δ = 0) and of
/// δ (K = 0) in `[1e-4, 1e8]` classifies as stable (the rule of `eig` and
/// `limits`, round-off bounds included), and the largest `ρ − 1` seen
/// (infinite when a step fails).
pub fn unconditionally_stable<M: Integrator + ?Sized>(method: &M, tol: f64) -> (bool, f64) {
    let (lo, hi) = (1e-4_f64, 1e8_f64);
    (0..UNCONDITIONAL_SAMPLES)
        .flat_map(|i| {
            let s = lo * (hi / lo).powf(i as f64 / (UNCONDITIONAL_SAMPLES - 1) as f64);
            [(s, 0.0), (0.0, s)]
        })
        .map(
            |(omega, delta)| match amplification_matrix(method, omega, delta) {
                Ok(g) => {
                    let (class, rho) = classify_matrix(&g, omega, tol);
                    (
                        class != Class::Unstable,
                        if rho.is_nan() {
                            f64::INFINITY
                        } else {
                            rho - 1.0
                        },
                    )
                }
                Err(_) => (false, f64::INFINITY),
            },
        )
        .fold((true, f64::NEG_INFINITY), |(h, d), (hi, di)| {
            (h && hi, d.max(di))
        })
}

/// One checked expectation.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// What was expected.
    pub expectation: Expectation,
    /// What was measured.
    pub measured: Measured,
    /// Whether they agree.
    pub pass: bool,
}

/// Relative agreement `|m − e| ≤ tol·|e|` (so an expected 0 must be exactly 0).
fn limits_agree(expected: Limit, measured: Limit, tol: f64) -> bool {
    match (expected, measured) {
        (Limit::Unbounded, Limit::Unbounded) => true,
        (Limit::Finite(e), Limit::Finite(m)) => (m - e).abs() <= tol * e.abs(),
        _ => false,
    }
}

/// Checks every expectation of a spec (limits computed once per method).
pub fn run(spec: &CheckSpec) -> Vec<Outcome> {
    let mut cache: BTreeMap<String, Limits> = BTreeMap::new();
    spec.expectations
        .iter()
        .map(|e| {
            let (measured, pass) = match e.expected {
                Expected::Limit(expected) => {
                    let l = cache
                        .entry(e.method.name())
                        .or_insert_with(|| limits(&e.method, &spec.options));
                    let measured = match e.quantity {
                        Quantity::OmegaStable => l.omega_stable,
                        Quantity::DeltaStable => l.delta_stable,
                        _ => l.delta_monotone,
                    };
                    (
                        Measured::Limit(measured),
                        limits_agree(expected, measured, spec.tolerance),
                    )
                }
                Expected::Holds(expected) if e.quantity == Quantity::UnconditionallyStable => {
                    let (holds, defect) = unconditionally_stable(&e.method, spec.options.tolerance);
                    (Measured::Holds { holds, defect }, holds == expected)
                }
                Expected::Holds(expected) => {
                    let defect = area_defect(&e.method, spec.options.max);
                    let holds = defect <= spec.tolerance;
                    (Measured::Holds { holds, defect }, holds == expected)
                }
                Expected::Value(expected) => {
                    let measured = match e.quantity {
                        Quantity::RhoInfinity => rho_infinity(&e.method),
                        Quantity::SpectralRadius { omega, delta } => {
                            spectral_radius_at(&e.method, omega, delta)
                        }
                        _ => BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0))
                            .convergence(&e.method)
                            .order
                            .unwrap_or(f64::INFINITY),
                    };
                    let pass = if e.quantity == Quantity::Order {
                        (measured - expected).abs() <= ORDER_TOLERANCE
                    } else {
                        (measured - expected).abs() <= spec.tolerance * expected.abs().max(1.0)
                    };
                    (Measured::Value(measured), pass)
                }
            };
            Outcome {
                expectation: e.clone(),
                measured,
                pass,
            }
        })
        .collect()
}
