//! Methods defined in TOML files: `rk:FILE.toml` (a Butcher tableau) and
//! `partitioned:FILE.toml` (a splitting's drift and kick coefficients).
//! Numbers may be written as TOML numbers or as fraction strings (`"1/6"`).
//!
//! ```toml
//! # rk:ralston3.toml
//! name = "ralston3"          # optional; default: the spec "rk:FILE"
//! order = 3                  # optional; checked against the order conditions
//! a = [[0, 0, 0], ["1/2", 0, 0], [0, "3/4", 0]]
//! b = ["2/9", "1/3", "4/9"]
//! c = [0, "1/2", "3/4"]
//! # b_embedded = [...]       # optional: the weights of an error estimate
//! # order_embedded = 2       # optional, with b_embedded; checked likewise
//! ```
//!
//! ```toml
//! # partitioned:forest-ruth.toml
//! order = 4                  # optional; checked against the order conditions
//! drift = [0.675603595979829, -0.175603595979829, -0.175603595979829, 0.675603595979829]
//! kick  = [1.351207191959658, -1.702414383919315, 1.351207191959658, 0]
//! ```
//!
//! Every order is the one the order conditions give ([`super::trees`]: the
//! rooted trees of a tableau, the Nyström trees of a splitting on
//! `x'' = a(x)`), up to [`MAX_ORDER`]: a declared order must be it, and
//! without the key it is what the method reports.

use crate::input::exact;
use toml::Value;

use super::splitting::{self, Splitting};
use super::trees::{self, ButcherTableau, COEFFICIENT_PRECISION, MAX_ORDER};
use super::{SpecError, Tableau, parse_value};

type Table = toml::map::Map<String, Value>;

fn read(path: &str, what: &str) -> Result<String, SpecError> {
    crate::input::read_capped(std::path::Path::new(path)).map_err(|e| {
        SpecError(format!(
            "cannot read the {what} file '{path}': {e} (see examples/methods/ for the format)"
        ))
    })
}

fn parse(text: &str, path: &str) -> Result<Table, SpecError> {
    toml::from_str::<Table>(text).map_err(|e| {
        SpecError(format!(
            "{path}: not valid TOML: {}",
            e.message().trim().replace('\n', " ")
        ))
    })
}

fn number(path: &str, key: &str, value: &Value) -> Result<f64, SpecError> {
    let located = |e: SpecError| SpecError(format!("{path}: {}", e.0));
    match value {
        Value::Integer(i) => Ok(*i as f64),
        Value::Float(f) if f.is_finite() => Ok(*f),
        Value::String(s) => parse_value(&format!("key '{key}'"), s).map_err(located),
        other => Err(SpecError(format!(
            "{path}: key '{key}': {other} is not a number (write a number or a fraction string such as \"1/6\")"
        ))),
    }
}

fn list(path: &str, table: &Table, key: &str) -> Result<Option<Vec<f64>>, SpecError> {
    match table.get(key) {
        None => Ok(None),
        Some(Value::Array(items)) => items
            .iter()
            .enumerate()
            .map(|(i, v)| number(path, &format!("{key}[{}]", i + 1), v))
            .collect::<Result<Vec<_>, _>>()
            .map(Some),
        Some(_) => Err(SpecError(format!(
            "{path}: key '{key}' must be a list of numbers, e.g. {key} = [0.5, 0.5]"
        ))),
    }
}

fn required(path: &str, table: &Table, key: &str) -> Result<Vec<f64>, SpecError> {
    list(path, table, key)?.ok_or_else(|| SpecError(format!("{path}: key '{key}' is missing")))
}

fn name_and_order(
    path: &str,
    table: &Table,
    prefix: &str,
    known: &[&str],
) -> Result<(String, Option<u32>), SpecError> {
    if let Some(key) = table.keys().find(|k| !known.contains(&k.as_str())) {
        return Err(SpecError(format!(
            "{path}: unknown key '{key}' (known keys: {})",
            known.join(", ")
        )));
    }
    let name = match table.get("name") {
        None => format!("{prefix}:{path}"),
        Some(Value::String(s)) if !s.trim().is_empty() => s.trim().to_string(),
        Some(_) => {
            return Err(SpecError(format!(
                "{path}: key 'name' must be a non-empty string"
            )));
        }
    };
    Ok((name, declared_order(path, table, "order")?))
}

/// An order key: a whole number from 1 to [`MAX_ORDER`], where given.
fn declared_order(path: &str, table: &Table, key: &str) -> Result<Option<u32>, SpecError> {
    match table.get(key) {
        None => Ok(None),
        Some(Value::Integer(o)) if (1..=i64::from(MAX_ORDER)).contains(o) => Ok(Some(*o as u32)),
        Some(Value::Integer(o)) if *o > i64::from(MAX_ORDER) => Err(SpecError(format!(
            "{path}: key '{key}': the file says {o}, but order conditions are checked only up to order {MAX_ORDER} (the largest checkable order)"
        ))),
        Some(_) => Err(SpecError(format!(
            "{path}: key '{key}' must be a whole number from 1 to {MAX_ORDER}"
        ))),
    }
}

/// The declared order against the one the conditions give (`found`, of
/// `what`): refused unless equal.
fn check_order(
    path: &str,
    key: &str,
    declared: Option<u32>,
    found: u32,
    what: &str,
) -> Result<(), SpecError> {
    match declared {
        Some(p) if p > found => Err(SpecError(format!(
            "{path}: key '{key}': the file says {p} but {what} the order conditions only to order {found}"
        ))),
        Some(p) if p < found => Err(SpecError(format!(
            "{path}: key '{key}': the file says {p} but {what} the order conditions to order {found}: write {key} = {found}"
        ))),
        _ => Ok(()),
    }
}

/// Reads a Butcher tableau (see the module docs); every malformed field is
/// refused with the file and the field named.
pub fn read_tableau(path: &str) -> Result<Tableau, SpecError> {
    parse_tableau(&read(path, "tableau")?, path)
}

/// The tableau's `a`: `s` rows of `s` numbers each.
fn stage_matrix(path: &str, table: &Table, s: usize) -> Result<Vec<Vec<f64>>, SpecError> {
    let rows = match table.get("a") {
        Some(Value::Array(rows)) => rows,
        Some(_) => {
            return Err(SpecError(format!(
                "{path}: key 'a' must be a list of {s} rows, e.g. a = [[0, 0], [\"1/2\", 0]]"
            )));
        }
        None => return Err(SpecError(format!("{path}: key 'a' is missing"))),
    };
    if rows.len() != s {
        return Err(SpecError(format!(
            "{path}: key 'a' has {} rows but 'b' has {s} weights: a must be {s}×{s}",
            rows.len()
        )));
    }
    let mut a = Vec::with_capacity(s);
    for (i, row) in rows.iter().enumerate() {
        let Value::Array(row) = row else {
            return Err(SpecError(format!(
                "{path}: key 'a': row {} is not a list",
                i + 1
            )));
        };
        if row.len() != s {
            return Err(SpecError(format!(
                "{path}: key 'a': row {} has {} entries, expected {s} (a must be {s}×{s})",
                i + 1,
                row.len()
            )));
        }
        a.push(
            row.iter()
                .enumerate()
                .map(|(j, v)| number(path, &format!("a[{}][{}]", i + 1, j + 1), v))
                .collect::<Result<Vec<_>, _>>()?,
        );
    }
    Ok(a)
}

/// The tableau's nodes `c`: one per row of `a`, each its row's sum.
fn stage_nodes(path: &str, table: &Table, a: &[Vec<f64>]) -> Result<Vec<f64>, SpecError> {
    let s = a.len();
    let c = required(path, table, "c")?;
    if c.len() != s {
        return Err(SpecError(format!(
            "{path}: key 'c' has {} nodes but 'b' has {s} weights",
            c.len()
        )));
    }
    for (i, row) in a.iter().enumerate() {
        if !trees::row_sum_agrees(row, c[i]) {
            return Err(SpecError(format!(
                "{path}: key 'c': c[{}] = {} but row {} of 'a' sums to {} (they must agree to {COEFFICIENT_PRECISION:e} of the row's size, |c| + Σ|a|)",
                i + 1,
                exact(c[i]),
                i + 1,
                exact(row.iter().sum::<f64>())
            )));
        }
    }
    Ok(c)
}

/// Checks the embedded weights `b_embedded` and their declared order
/// against the order conditions: consistent, not the main solution, and of
/// the order the file says.
fn check_embedded(
    path: &str,
    table: &Table,
    conditions: &ButcherTableau,
    b_embedded: Option<&[f64]>,
) -> Result<(), SpecError> {
    let declared_embedded = declared_order(path, table, "order_embedded")?;
    let Some(e) = b_embedded else {
        if declared_embedded.is_some() {
            return Err(SpecError(format!(
                "{path}: key 'order_embedded' is the order of 'b_embedded', which the file does not give"
            )));
        }
        return Ok(());
    };
    let embedded = conditions.order_of_weights(e);
    if embedded == 0 {
        return Err(SpecError(format!(
            "{path}: key 'b_embedded': the weights sum to {}, not 1: the embedded solution would not be consistent",
            exact(e.iter().sum::<f64>())
        )));
    }
    if conditions.estimate_order(e).is_none() {
        return Err(SpecError(format!(
            "{path}: key 'b_embedded': the embedded solution is the main one (the elementary weights of 'b' through order {MAX_ORDER}): the error estimate Σ(b_i − b̂_i)·k_i would be identically zero"
        )));
    }
    check_order(
        path,
        "order_embedded",
        declared_embedded,
        embedded,
        "the embedded weights satisfy",
    )
}

/// [`read_tableau`] on the text of a file (`path` names it in messages and the default name).
pub fn parse_tableau(text: &str, path: &str) -> Result<Tableau, SpecError> {
    let table = parse(text, path)?;
    let (name, declared) = name_and_order(
        path,
        &table,
        "rk",
        &[
            "name",
            "order",
            "description",
            "a",
            "b",
            "c",
            "b_embedded",
            "order_embedded",
        ],
    )?;
    let b = required(path, &table, "b")?;
    let s = b.len();
    if s == 0 {
        return Err(SpecError(format!(
            "{path}: key 'b' is empty: a tableau needs at least one stage"
        )));
    }
    let a = stage_matrix(path, &table, s)?;
    let c = stage_nodes(path, &table, &a)?;
    let b_embedded = list(path, &table, "b_embedded")?;
    if let Some(e) = &b_embedded
        && e.len() != s
    {
        return Err(SpecError(format!(
            "{path}: key 'b_embedded' has {} weights but 'b' has {s}",
            e.len()
        )));
    }
    let description = match table.get("description") {
        Some(Value::String(d)) => d.clone(),
        _ => format!("Runge–Kutta tableau from {path}"),
    };
    let conditions =
        ButcherTableau::new(&a, &b, &c).map_err(|e| SpecError(format!("{path}: {e}")))?;
    let satisfied = conditions.order();
    if satisfied == 0 {
        return Err(SpecError(format!(
            "{path}: key 'b': the weights sum to {}, not 1: the method would not be consistent",
            exact(b.iter().sum::<f64>())
        )));
    }
    check_order(path, "order", declared, satisfied, "the tableau satisfies")?;
    check_embedded(path, &table, &conditions, b_embedded.as_deref())?;
    Ok(Tableau {
        name,
        description,
        order: Some(satisfied),
        a,
        b,
        c,
        b_embedded,
    })
}

/// Reads a splitting method (see the module docs).
pub fn read_splitting(path: &str) -> Result<Splitting, SpecError> {
    let table = parse(&read(path, "splitting")?, path)?;
    let (name, order) = name_and_order(
        path,
        &table,
        "partitioned",
        &["name", "order", "description", "drift", "kick"],
    )?;
    let drift = required(path, &table, "drift")?;
    let kick = required(path, &table, "kick")?;
    let located = |e: String| SpecError(format!("{path}: {e}"));
    splitting::validate(&drift, &kick).map_err(located)?;
    let satisfied = trees::splitting_order(&drift, &kick).map_err(|e| located(e.0))?;
    check_order(
        path,
        "order",
        order,
        satisfied,
        "on x'' = a(x) the splitting satisfies",
    )?;
    let description = match table.get("description") {
        Some(Value::String(d)) => d.clone(),
        _ => format!("splitting from {path}"),
    };
    Ok(Splitting {
        name,
        description,
        order: Some(satisfied),
        drift,
        kick,
    })
}
