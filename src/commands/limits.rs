//! `steplab limits`.

use std::io::Write;

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::{LimitOptions, Limits, SpringDamper, StepLimits, limits, step_limits};
use crate::method::Method;

use super::{Failure, all_if_empty};
use crate::cli::LimitsArgs;
use crate::export::{self, Cell, Table, Tabular, exact, num};

/// A method's limits, and as time steps when an oscillator is given.
#[derive(Serialize)]
pub(crate) struct Row {
    #[serde(flatten)]
    limits: Limits,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    steps: Option<StepLimits>,
}

/// Every method's limits.
#[derive(Serialize)]
#[serde(transparent)]
pub(crate) struct LimitTable {
    #[serde(skip)]
    oscillator: Option<SpringDamper>,
    rows: Vec<Row>,
}

impl LimitTable {
    /// The limits of `methods` (in parallel, order kept: the 4×4 ones take
    /// tens of milliseconds each), as time steps for `oscillator` too.
    pub(crate) fn of(
        methods: &[Method],
        options: &LimitOptions,
        oscillator: Option<SpringDamper>,
    ) -> Self {
        let rows = methods
            .par_iter()
            .map(|m| {
                let l = limits(m, options);
                let steps = oscillator.map(|o| step_limits(m, &l, &o, options));
                Row { limits: l, steps }
            })
            .collect();
        LimitTable { oscillator, rows }
    }
}

impl Tabular for LimitTable {
    fn table(&self) -> Table {
        let mut columns = vec!["method", "omega_stable", "delta_stable", "delta_monotone"];
        if self.oscillator.is_some() {
            columns.extend([
                "dt_omega_stable",
                "dt_delta_stable",
                "dt_delta_monotone",
                "dt_stable",
            ]);
        }
        let mut t = Table::rows(columns);
        for r in &self.rows {
            let l = &r.limits;
            let mut row = vec![
                Cell::text(&l.method),
                Cell::Limit(l.omega_stable),
                Cell::Limit(l.delta_stable),
                Cell::Limit(l.delta_monotone),
            ];
            if let Some(s) = &r.steps {
                row.extend([
                    Cell::Limit(s.dt_omega_stable),
                    Cell::Limit(s.dt_delta_stable),
                    Cell::Limit(s.dt_delta_monotone),
                    Cell::Limit(s.dt_stable),
                ]);
            }
            t.push(row);
        }
        if let Some(o) = self.oscillator {
            let (w, d) = o.rates();
            t.before.push(format!(
                "K = {}, D = {}, M = {}: Ω = Δt·{} and δ = Δt·{}; dt_stable is the largest Δt stable on this oscillator.",
                num(o.k),
                num(o.d),
                num(o.mass),
                num(w),
                num(d)
            ));
        }
        t
    }
}

/// A limit is searched from the first point of its scan; where the step
/// fails there (a special-form RKN method under damping), no limit along
/// that axis exists to report, and 0 ("unstable for every Δt") would be wrong.
fn searchable(method: &Method, options: &LimitOptions) -> Result<(), Failure> {
    match super::unsteppable_axis(method, options.ladder_start) {
        Some((axis, e)) => Err(Failure::input(format!(
            "{method}: no limit in {axis} can be searched: at {axis} = {} the step fails: {e}",
            exact(options.ladder_start)
        ))),
        None => Ok(()),
    }
}

pub fn run(a: LimitsArgs, out: &mut impl Write) -> Result<(), Failure> {
    let options = LimitOptions {
        max: a.max,
        tolerance: a.tolerance.tolerance,
        ..LimitOptions::default()
    };
    let oscillator = a.k.map(|k| SpringDamper {
        k,
        d: a.d.unwrap_or(0.0),
        mass: a.mass.unwrap_or(1.0),
    });
    let methods = all_if_empty(a.method);
    for m in &methods {
        searchable(m, &options)?;
    }
    let table = LimitTable::of(&methods, &options, oscillator);
    Ok(export::write(&table, a.format, out)?)
}
