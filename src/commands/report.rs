//! `steplab report`.

use std::io::Write;

use crate::report::ReportOptions;

use super::{Failure, progress_bar};
use crate::cli::ReportArgs;

pub fn run(a: ReportArgs, out: &mut impl Write) -> Result<(), Failure> {
    crate::report::check_target(&a.out).map_err(|e| {
        Failure::input(format!(
            "cannot write the report into '{}': {e} (choose a writable folder with --out)",
            a.out.display()
        ))
    })?;
    let mut stems: Vec<(String, String)> = Vec::new();
    for m in &a.method {
        super::steps_with_damping(m, "the report")?;
        let stem = crate::report::file_stem(m);
        if let Some((other, _)) = stems.iter().find(|(_, s)| *s == stem) {
            return Err(Failure::input(format!(
                "-m {} and -m {other} would write the same figure files ({stem}): give each method once, under its own name",
                m.name()
            )));
        }
        stems.push((m.name(), stem));
    }
    for k in &a.only {
        crate::plot::kind(k).map_err(|e| Failure::input(format!("--only: {e}")))?;
    }
    let options = ReportOptions {
        methods_named: !a.method.is_empty(),
        methods: if a.method.is_empty() {
            crate::method::Method::seed()
        } else {
            a.method
        },
        omega_max: a.omega_max,
        delta_max: a.delta_max,
        resolution: a.resolution as usize,
        tolerance: a.tolerance.tolerance,
        only: a.only,
    };
    let bar = progress_bar(crate::report::progress_steps(), true, "rendering figures");
    let files = crate::report::render(options, &|| bar.inc(1)).map_err(Failure::input)?;
    bar.finish_and_clear();
    crate::report::write_atomically(&a.out, &files).map_err(|e| {
        Failure::input(format!(
            "cannot write the report into '{}': {e} (choose a writable folder with --out)",
            a.out.display()
        ))
    })?;
    let noun = if files.len() == 1 { "file" } else { "files" };
    writeln!(out, "wrote {} {noun} to {}", files.len(), a.out.display())?;
    Ok(())
}
