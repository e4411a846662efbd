//! `steplab limits`.

use std::io::Write;

use rayon::prelude::*;

use steplab::analysis::{LimitOptions, limits};
use steplab::method::Method;

use super::{Failure, all_if_empty, write_table_or_csv};
use crate::cli::{Format, LimitsArgs};
use crate::output::{Table, limit, write_json};

pub(crate) fn limits_table(
    methods: &[Method],
    options: &LimitOptions,
    format: Format,
    out: &mut impl Write,
) -> Result<(), Failure> {
    // Methods in parallel (order kept): the 4×4 ones take tens of milliseconds each.
    let rows: Vec<_> = methods.par_iter().map(|m| limits(m, options)).collect();
    if format == Format::Json {
        return Ok(write_json(out, &rows)?);
    }
    let mut t = Table::new(vec![
        "method",
        "omega_stable",
        "delta_stable",
        "delta_monotone",
    ]);
    for l in rows {
        t.push(vec![
            l.method,
            limit(l.omega_stable),
            limit(l.delta_stable),
            limit(l.delta_monotone),
        ]);
    }
    Ok(write_table_or_csv(&t, format, out)?)
}

pub fn run(a: LimitsArgs, out: &mut impl Write) -> Result<(), Failure> {
    let options = LimitOptions {
        max: a.max,
        tolerance: a.tolerance.tolerance,
        ..LimitOptions::default()
    };
    limits_table(&all_if_empty(a.method), &options, a.format, out)
}
