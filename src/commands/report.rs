//! `steplab report`.

use std::io::Write;

use steplab::report::ReportOptions;

use super::{Failure, progress_bar};
use crate::cli::ReportArgs;

pub fn run(a: ReportArgs, out: &mut impl Write) -> Result<(), Failure> {
    steplab::report::check_target(&a.out).map_err(|e| {
        Failure::input(format!(
            "cannot write the report into '{}': {e} (choose a writable folder with --out)",
            a.out.display()
        ))
    })?;
    let options = ReportOptions {
        methods: if a.method.is_empty() {
            steplab::method::Method::seed()
        } else {
            a.method
        },
        omega_max: a.omega_max,
        delta_max: a.delta_max,
        resolution: a.resolution as usize,
        tolerance: a.tolerance.tolerance,
    };
    let bar = progress_bar(steplab::report::progress_steps(), true, "rendering figures");
    let files = steplab::report::render(options, &|| bar.inc(1)).map_err(Failure::input)?;
    bar.finish_and_clear();
    steplab::report::write_atomically(&a.out, &files).map_err(|e| {
        Failure::input(format!(
            "cannot write the report into '{}': {e} (choose a writable folder with --out)",
            a.out.display()
        ))
    })?;
    writeln!(out, "wrote {} files to {}", files.len(), a.out.display())?;
    Ok(())
}
