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
//! ```

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::analysis::{DEFAULT_MAX, DEFAULT_TOLERANCE, Limit};
use crate::analysis::{LimitOptions, Limits, amplification_matrix, limits};
use crate::method::{Integrator, Method};

/// Default relative tolerance between an expected and a measured limit.
pub const DEFAULT_CHECK_TOLERANCE: f64 = 1e-9;
/// Ω samples (geometric over `[1e-3, max]`) at which `area_preserving` is tested.
pub const AREA_SAMPLES: usize = 200;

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
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawLimit {
    Number(f64),
    Word(String),
}

/// A quantity an expectation can name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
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

/// Parses a spec; `file` only names the file in errors.
pub fn parse_spec(text: &str, file: &str) -> Result<CheckSpec, SpecFileError> {
    let at = |span: Option<std::ops::Range<usize>>, message: String| SpecFileError {
        location: match span {
            Some(s) => format!("{file}:{}", line_of(text, s.start)),
            None => file.to_string(),
        },
        message,
    };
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
    let options = LimitOptions {
        max: positive(&raw.max, "max", DEFAULT_MAX)?,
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
        let method: Method = e
            .method
            .get_ref()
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
        if let Some(holds) = e.area_preserving {
            expectations.push(Expectation {
                method,
                quantity: Quantity::AreaPreserving,
                expected: Expected::Holds(holds),
            });
        }
        if expectations.len() == before {
            return Err(at(
                Some(e.method.span()),
                format!(
                    "the expectation for '{}' checks nothing: add omega_stable, delta_stable, delta_monotone or area_preserving",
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

/// The largest `|det G(Ω, 0) − 1|` over [`AREA_SAMPLES`] Ω in `[1e-3, max]`,
/// relative to the round-off scale `max(1, |g₀₀g₁₁| + |g₀₁g₁₀|)` of the determinant.
pub fn area_defect<M: Integrator + ?Sized>(method: &M, max: f64) -> f64 {
    let (lo, hi) = (1e-3_f64, max.max(1e-3));
    (0..AREA_SAMPLES)
        .map(|i| {
            let omega = lo * (hi / lo).powf(i as f64 / (AREA_SAMPLES - 1) as f64);
            match amplification_matrix(method, omega, 0.0) {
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
        /// The largest relative defect.
        defect: f64,
    },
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
                Expected::Holds(expected) => {
                    let defect = area_defect(&e.method, spec.options.max);
                    let holds = defect <= spec.tolerance;
                    (Measured::Holds { holds, defect }, holds == expected)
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
