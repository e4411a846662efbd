//! The TOML spec of `steplab check`: a tolerance, and `[[expect]]` tables
//! naming a method and what is expected of it.

use std::fmt;

use serde::Deserialize;
use toml::Spanned;

use super::{CheckOptions, DEFAULT_CHECK_TOLERANCE, Expect};
use crate::analysis::{DEFAULT_MAX, DEFAULT_TOLERANCE, Limit, LimitOptions, SCALED_MAX};
use crate::method::Method;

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
    declared: Option<bool>,
    periodicity_interval: Option<Spanned<RawLimit>>,
    dispersion_order: Option<Spanned<f64>>,
    dispersion_constant: Option<Spanned<f64>>,
    dissipation_order: Option<Spanned<RawLimit>>,
    dissipation_constant: Option<Spanned<f64>>,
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

/// A parsed spec: how to judge, and each method with what is expected of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// Tolerances and the limit search.
    pub options: CheckOptions,
    /// The methods, in file order, each with its expectations.
    pub expectations: Vec<(Method, Vec<Expect>)>,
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
    for kind in crate::method::catalogue::FILE_KINDS {
        let prefix = format!("{}:", kind.prefix);
        if let Some(path) = spec.strip_prefix(&prefix) {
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
        for key in [
            "omega_stable",
            "delta_stable",
            "delta_monotone",
            "periodicity_interval",
        ] {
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
        if let Some(v) = e
            .get("dissipation_order")
            .filter(|v| !(number(v) || matches!(v, Value::String(s) if s == NO_DISSIPATION_ORDER)))
        {
            return Err(err(
                "dissipation_order",
                Some(n),
                format!(
                    "key 'dissipation_order': expected a whole number ≥ 1 or \"none\", got {v}"
                ),
            ));
        }
        for key in [
            "rho_infinity",
            "order",
            "dispersion_order",
            "dispersion_constant",
            "dissipation_constant",
        ] {
            if let Some(v) = e.get(key).filter(|v| !number(v)) {
                return Err(err(
                    key,
                    Some(n),
                    format!("key '{key}': expected a number, got {v}"),
                ));
            }
        }
        for key in ["area_preserving", "unconditionally_stable", "declared"] {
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

/// Where a spec's errors point: the file and the text, for line numbers.
struct At<'a> {
    text: &'a str,
    file: &'a str,
}

impl At<'_> {
    fn error(&self, span: Option<std::ops::Range<usize>>, message: String) -> SpecFileError {
        SpecFileError {
            location: match span {
                Some(s) => format!("{}:{}", self.file, line_of(self.text, s.start)),
                None => self.file.to_string(),
            },
            message,
        }
    }
}

/// Parses a spec; `file` names the file in errors and locates file methods.
pub fn parse_spec(text: &str, file: &str) -> Result<Spec, SpecFileError> {
    let at = At { text, file };
    shapes(text, file)?;
    let raw: RawSpec = toml::from_str(text).map_err(|e| {
        let message = e.message().trim().replace('\n', " ");
        at.error(e.span(), message)
    })?;
    let positive = |v: &Option<Spanned<f64>>, key: &str, default: f64| match v {
        None => Ok(default),
        Some(s) if s.get_ref().is_finite() && *s.get_ref() > 0.0 => Ok(*s.get_ref()),
        Some(s) => Err(at.error(
            Some(s.span()),
            format!("'{key}' must be a finite number > 0"),
        )),
    };
    let tolerance = positive(&raw.tolerance, "tolerance", DEFAULT_CHECK_TOLERANCE)?;
    let max = positive(&raw.max, "max", DEFAULT_MAX)?;
    if max > SCALED_MAX {
        return Err(at.error(
            raw.max.as_ref().map(|s| s.span()),
            "'max' is above 1e8, the largest Ω or δ steplab analyses (every method is at its Ω → ∞ limit there): give at most 1e8".into(),
        ));
    }
    let options = CheckOptions {
        tolerance,
        limits: LimitOptions {
            max,
            tolerance: positive(&raw.rho_tolerance, "rho_tolerance", DEFAULT_TOLERANCE)?,
            ..LimitOptions::default()
        },
    };
    if raw.expect.is_empty() {
        return Err(at.error(
            None,
            "no expectations: add an [[expect]] table with method = \"...\" and e.g. omega_stable = 2.0".into(),
        ));
    }
    let expectations = raw
        .expect
        .iter()
        .map(|e| expectation(e, &at))
        .collect::<Result<_, _>>()?;
    Ok(Spec {
        options,
        expectations,
    })
}

impl At<'_> {
    /// The number `v` where `ok` holds; else an error at it saying `message`.
    fn number(
        &self,
        v: &Spanned<f64>,
        ok: fn(f64) -> bool,
        message: &str,
    ) -> Result<f64, SpecFileError> {
        let x = *v.get_ref();
        if ok(x) {
            Ok(x)
        } else {
            Err(self.error(Some(v.span()), message.to_string()))
        }
    }
}

/// The expectations on the limits an `[[expect]]` table gives: each a
/// number ≥ 0 or "unbounded".
fn limit_expectations(e: &RawExpect, at: &At<'_>) -> Result<Vec<Expect>, SpecFileError> {
    type LimitKey<'e> = (
        &'static str,
        &'e Option<Spanned<RawLimit>>,
        fn(Limit) -> Expect,
    );
    let limits: [LimitKey<'_>; 4] = [
        ("omega_stable", &e.omega_stable, Expect::OmegaStable),
        ("delta_stable", &e.delta_stable, Expect::DeltaStable),
        ("delta_monotone", &e.delta_monotone, Expect::DeltaMonotone),
        (
            "periodicity_interval",
            &e.periodicity_interval,
            Expect::PeriodicityInterval,
        ),
    ];
    let mut expects = Vec::new();
    for (key, value, expect) in limits {
        let Some(value) = value else { continue };
        let limit = match value.get_ref() {
            RawLimit::Number(v) if v.is_finite() && *v >= 0.0 => Limit::Finite(*v),
            RawLimit::Word(w) if w == "unbounded" => Limit::Unbounded,
            _ => {
                return Err(at.error(
                    Some(value.span()),
                    format!("key '{key}': expected a number ≥ 0 or \"unbounded\""),
                ));
            }
        };
        expects.push(expect(limit));
    }
    Ok(expects)
}

/// The expected spectral radius at a point of the (Ω, δ) plane, checked to
/// lie in it.
fn spectral_radius_expectation(
    p: &Spanned<RawPoint>,
    at: &At<'_>,
) -> Result<Expect, SpecFileError> {
    let RawPoint {
        omega,
        delta,
        value,
    } = *p.get_ref();
    if !((0.0..=SCALED_MAX).contains(&omega)
        && (0.0..=SCALED_MAX).contains(&delta)
        && value.is_finite())
    {
        return Err(at.error(
            Some(p.span()),
            "key 'spectral_radius': expected { omega = W, delta = D, value = X } with 0 ≤ W, D ≤ 1e8".into(),
        ));
    }
    Ok(Expect::SpectralRadius {
        omega,
        delta,
        value,
    })
}

/// The word for "no dissipation order" (`ρ = 1` at every small `H`).
const NO_DISSIPATION_ORDER: &str = "none";

/// A whole number ≥ 1 (an order), or the message for `key`.
fn whole_order(v: &Spanned<f64>, key: &str, at: &At<'_>) -> Result<u32, SpecFileError> {
    let x = at.number(
        v,
        |x| x.fract() == 0.0 && (1.0..=100.0).contains(&x),
        &format!("key '{key}': expected a whole number from 1 to 100, e.g. {key} = 4"),
    )?;
    Ok(x as u32)
}

/// The expectations on dispersion and dissipation an `[[expect]]` table gives.
fn dispersion_expectations(e: &RawExpect, at: &At<'_>) -> Result<Vec<Expect>, SpecFileError> {
    let mut expects = Vec::new();
    if let Some(q) = &e.dispersion_order {
        expects.push(Expect::DispersionOrder(whole_order(
            q,
            "dispersion_order",
            at,
        )?));
    }
    if let Some(r) = &e.dissipation_order {
        let order = match r.get_ref() {
            RawLimit::Word(w) if w == NO_DISSIPATION_ORDER => None,
            RawLimit::Number(x) => Some(whole_order(
                &Spanned::new(r.span(), *x),
                "dissipation_order",
                at,
            )?),
            RawLimit::Word(_) => {
                return Err(at.error(
                    Some(r.span()),
                    "key 'dissipation_order': expected a whole number ≥ 1 or \"none\"".into(),
                ));
            }
        };
        expects.push(Expect::DissipationOrder(order));
    }
    for (key, value, expect) in [
        (
            "dispersion_constant",
            &e.dispersion_constant,
            Expect::DispersionConstant as fn(f64) -> Expect,
        ),
        (
            "dissipation_constant",
            &e.dissipation_constant,
            Expect::DissipationConstant,
        ),
    ] {
        if let Some(c) = value {
            let c = at.number(
                c,
                |c| c.is_finite() && c != 0.0,
                &format!("key '{key}': expected a finite number other than 0"),
            )?;
            expects.push(expect(c));
        }
    }
    Ok(expects)
}

/// One `[[expect]]` table: its method and what is expected of it.
fn expectation(e: &RawExpect, at: &At<'_>) -> Result<(Method, Vec<Expect>), SpecFileError> {
    let method: Method = method_in_spec(e.method.get_ref(), at.file)
        .parse()
        .map_err(|err| at.error(Some(e.method.span()), format!("key 'method': {err}")))?;
    let mut expects = limit_expectations(e, at)?;
    expects.extend(e.area_preserving.map(Expect::AreaPreserving));
    expects.extend(e.unconditionally_stable.map(Expect::UnconditionallyStable));
    if let Some(r) = &e.rho_infinity {
        let v = at.number(
            r,
            |v| v.is_finite() && v >= 0.0,
            "key 'rho_infinity': expected a number ≥ 0",
        )?;
        expects.push(Expect::RhoInfinity(v));
    }
    if let Some(p) = &e.spectral_radius {
        expects.push(spectral_radius_expectation(p, at)?);
    }
    if let Some(o) = &e.order {
        let v = at.number(
            o,
            |v| v.is_finite() && v > 0.0,
            "key 'order': expected a number > 0, e.g. order = 2",
        )?;
        expects.push(Expect::Order(v));
    }
    expects.extend(dispersion_expectations(e, at)?);
    if e.declared == Some(true) {
        expects.extend(Expect::declared(&method));
    }
    if expects.is_empty() {
        return Err(at.error(
            Some(e.method.span()),
            format!(
                "the expectation for '{}' checks nothing: add omega_stable, delta_stable, delta_monotone, area_preserving, rho_infinity, spectral_radius, order, unconditionally_stable, dispersion_order, dissipation_order, periodicity_interval or declared = true",
                e.method.get_ref()
            ),
        ));
    }
    Ok((method, expects))
}
