//! `steplab methods`.

use std::io::Write;

use serde::Serialize;
use steplab::analysis::cost_per_step;
use steplab::method::{Integrator, Method, MethodInfo};

use super::{Failure, all_if_empty, write_table_or_csv};
use crate::cli::{Format, MethodsArgs};
use crate::output::{Table, write_json};

/// A method as `methods` lists it: its info, its state and its measured cost.
#[derive(Serialize)]
struct Listed {
    #[serde(flatten)]
    info: MethodInfo,
    /// Names of the state's components; `G` is `state.len()` square.
    state: Vec<&'static str>,
    /// Force evaluations per steady-state step on a velocity-free linear force.
    force_evaluations: u64,
    /// Linear solves per steady-state step on the same force.
    linear_solves: u64,
}

pub fn run(a: MethodsArgs, out: &mut impl Write) -> Result<(), Failure> {
    let listed: Vec<Listed> = all_if_empty(a.method)
        .iter()
        .map(|m: &Method| {
            let (force_evaluations, linear_solves) = cost_per_step(m, 0.5, 0.0);
            Listed {
                info: m.info(),
                state: m.layout().iter().map(|c| c.name).collect(),
                force_evaluations,
                linear_solves,
            }
        })
        .collect();
    if a.format == Format::Json {
        return Ok(write_json(out, &listed)?);
    }
    let mut t = Table::new(vec![
        "name",
        "family",
        "state",
        "evals",
        "solve",
        "symplectic",
        "order",
        "description",
    ]);
    for l in listed {
        t.push(vec![
            l.info.name,
            l.info.family.into(),
            format!("{} ({})", l.state.len(), l.state.join(", ")),
            l.force_evaluations.to_string(),
            l.info.solve.to_string(),
            if l.info.symplectic { "yes" } else { "no" }.into(),
            l.info.order.map_or_else(|| "?".into(), |o| o.to_string()),
            l.info.description,
        ]);
    }
    Ok(write_table_or_csv(&t, a.format, out)?)
}
