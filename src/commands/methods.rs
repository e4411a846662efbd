//! `steplab methods`.

use std::io::Write;

use crate::analysis::{Dispersion, cost_per_step, dispersion};
use crate::method::{Integrator, Method, MethodInfo};
use serde::Serialize;

use super::{Failure, all_if_empty};
use crate::cli::MethodsArgs;
use crate::export::{self, Cell, Table, Tabular};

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
    /// Dispersion and dissipation on `a = −ω²x` (left out where a step at
    /// a small `H` fails).
    #[serde(flatten)]
    dispersion: Option<Dispersion>,
}

/// The methods listed.
#[derive(Serialize)]
#[serde(transparent)]
struct Listing(Vec<Listed>);

impl Tabular for Listing {
    /// The dispersion and dissipation orders as `disp` and `diss` (`none`:
    /// no dissipation; `-`: not readable above round-off); their constants
    /// are in the JSON.
    fn table(&self) -> Table {
        let mut t = Table::rows([
            "name",
            "family",
            "state",
            "evals",
            "solve",
            "symplectic",
            "order",
            "disp",
            "diss",
            "description",
        ]);
        for l in &self.0 {
            t.push(vec![
                Cell::text(&l.info.name),
                Cell::text(l.info.family),
                Cell::Text(format!("{} ({})", l.state.len(), l.state.join(", "))),
                Cell::Count(l.force_evaluations),
                Cell::Text(l.info.solve.to_string()),
                Cell::Flag(l.info.symplectic),
                Cell::opt_count(l.info.order),
                Cell::opt_count(l.dispersion.as_ref().and_then(|d| d.dispersion_order)),
                l.dispersion
                    .as_ref()
                    .map_or(Cell::Missing, super::dissipation_order_cell),
                Cell::text(&l.info.description),
            ]);
        }
        t
    }
}

pub fn run(a: MethodsArgs, out: &mut impl Write) -> Result<(), Failure> {
    let listed = all_if_empty(a.method)
        .iter()
        .map(|m: &Method| {
            let (force_evaluations, linear_solves) = cost_per_step(m, 0.5, 0.0);
            Listed {
                info: m.info(),
                state: m.layout().iter().map(|c| c.name).collect(),
                force_evaluations,
                linear_solves,
                dispersion: dispersion(m).ok(),
            }
        })
        .collect();
    Ok(export::write(&Listing(listed), a.format, out)?)
}
