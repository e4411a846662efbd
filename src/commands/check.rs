//! `steplab check`.

use std::fs;
use std::io::Write;

use serde_json::json;
use steplab::check::{self, Expected, Measured, Outcome, Quantity};

use super::Failure;
use crate::cli::{CheckArgs, CheckFormat};
use crate::output::{Table, limit, num, write_json};

fn expected_text(e: &Expected) -> String {
    match e {
        Expected::Limit(l) => limit(*l),
        Expected::Holds(h) => h.to_string(),
        Expected::Value(v) => num(*v),
    }
}

fn measured_text(m: &Measured, quantity: Quantity) -> String {
    match m {
        Measured::Limit(l) => limit(*l),
        Measured::Value(v) => num(*v),
        Measured::Holds { holds, defect } if quantity == Quantity::UnconditionallyStable => {
            format!("{holds} (max ρ − 1 = {})", num(*defect))
        }
        Measured::Holds { holds, defect } => {
            format!("{holds} (max |det G − 1| = {})", num(*defect))
        }
    }
}

pub fn run(a: CheckArgs, out: &mut impl Write) -> Result<u8, Failure> {
    let file = a.spec.display().to_string();
    let text = fs::read_to_string(&a.spec).map_err(|e| {
        Failure::input(format!("cannot read the spec file '{file}': {e} (give the path of a TOML spec, e.g. examples/seed-limits.toml)"))
    })?;
    let spec = check::parse_spec(&text, &file).map_err(|e| Failure::input(e.to_string()))?;
    let outcomes: Vec<Outcome> = check::run(&spec);
    let failed = outcomes.iter().filter(|o| !o.pass).count();
    match a.format {
        CheckFormat::Json => {
            let rows: Vec<_> = outcomes
                .iter()
                .map(|o| {
                    let value = |m: &Measured| match m {
                        Measured::Limit(l) => json!(l.value()),
                        Measured::Value(v) => json!(v),
                        Measured::Holds { holds, defect } => {
                            json!({"holds": holds, "defect": defect})
                        }
                    };
                    json!({
                        "method": o.expectation.method.name(),
                        "quantity": o.expectation.quantity.key(),
                        "expected": match o.expectation.expected {
                            Expected::Limit(l) => json!(l.value()),
                            Expected::Holds(h) => json!(h),
                            Expected::Value(v) => json!(v),
                        },
                        "measured": value(&o.measured),
                        "pass": o.pass,
                    })
                })
                .collect();
            write_json(
                out,
                &json!({"tolerance": spec.tolerance, "failed": failed, "outcomes": rows}),
            )?;
        }
        CheckFormat::Table => {
            let mut t = Table::new(vec!["method", "quantity", "expected", "measured", "result"]);
            for o in &outcomes {
                t.push(vec![
                    o.expectation.method.name(),
                    o.expectation.quantity.key().into(),
                    expected_text(&o.expectation.expected),
                    measured_text(&o.measured, o.expectation.quantity),
                    if o.pass { "ok" } else { "FAIL" }.into(),
                ]);
            }
            t.write_table(out)?;
            writeln!(
                out,
                "{} of {} expectations hold (relative tolerance {:e}){}",
                outcomes.len() - failed,
                outcomes.len(),
                spec.tolerance,
                if failed > 0 {
                    format!("; {failed} FAIL")
                } else {
                    String::new()
                }
            )?;
        }
    }
    Ok(if failed > 0 { 1 } else { 0 })
}
