//! `steplab report`.

use std::io::Write;

use steplab::report::ReportOptions;

use super::Failure;
use crate::cli::ReportArgs;

pub fn run(a: ReportArgs, out: &mut impl Write) -> Result<(), Failure> {
    use std::io::IsTerminal;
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
    // A progress bar only for a person watching; scripts and CI get silence.
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(steplab::report::progress_steps());
        bar.set_message("rendering figures");
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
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
