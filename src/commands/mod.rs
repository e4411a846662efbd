//! One module per subcommand: compute with the library, write with `output`.

mod advise;
mod check;
mod eig;
mod family;
mod limits;
mod methods;
mod plot;
mod report;
mod simulate;
mod study;
mod sweep;

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::io::{self, BufWriter, Write};

use crate::method::Method;

use crate::cli::Command;
use crate::export::{Cell, exact};

/// Why a command did not succeed, with the exit code it maps to.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    /// Bad input: exit 2.
    pub fn input(message: impl Into<String>) -> Self {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Self {
        Failure::input(format!("cannot write the output: {e}"))
    }
}

impl From<csv::Error> for Failure {
    fn from(e: csv::Error) -> Self {
        io::Error::from(e).into()
    }
}

/// A progress bar of `len` units on stderr for a person watching a long
/// command; hidden when stderr is not a terminal (pipes, CI) or the work is
/// not `long`, so output stays clean.
pub(crate) fn progress_bar(len: u64, long: bool, message: &'static str) -> ProgressBar {
    if long && io::stderr().is_terminal() {
        let bar = ProgressBar::new(len);
        if let Ok(style) = ProgressStyle::with_template("{msg} {wide_bar} {pos}/{len} ({eta} left)")
        {
            bar.set_style(style);
        }
        bar.set_message(message);
        bar
    } else {
        ProgressBar::hidden()
    }
}

/// Runs a command; `Ok` carries the exit code (0, or 1 when `check` finds a failure).
pub fn run(command: Command) -> Result<u8, Failure> {
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let code = match command {
        Command::Methods(a) => methods::run(a, &mut out).map(|_| 0),
        Command::Eig(a) => eig::run(a, &mut out).map(|_| 0),
        Command::Limits(a) => limits::run(a, &mut out).map(|_| 0),
        Command::Sweep(a) => sweep::run(a, &mut out).map(|_| 0),
        Command::Check(a) => check::run(a, &mut out),
        Command::Advise(a) => advise::run(a, &mut out).map(|_| 0),
        Command::Family(a) => family::run(a, &mut out).map(|_| 0),
        Command::Report(a) => report::run(a, &mut out).map(|_| 0),
        Command::Plot(a) => plot::run(a, &mut out).map(|_| 0),
        Command::Simulate(a) => simulate::run(a, &mut out).map(|_| 0),
        Command::WorkPrecision(a) => study::work_precision(a, &mut out).map(|_| 0),
        Command::Converge(a) => study::converge(a, &mut out).map(|_| 0),
    };
    let flushed = out.flush().map_err(Failure::from);
    match (code, flushed) {
        (Err(f), _) | (Ok(_), Err(f)) if !f.message.contains("Broken pipe") => Err(f),
        (Ok(code), _) => Ok(code),
        // A reader that closed the pipe (`| head`) wanted no more: not an error.
        (Err(_), _) => Ok(0),
    }
}

/// Writes a plot's SVG at its own size (`--svg`; [`outfile::write`]: an
/// existing file only with `--force`, never one of `inputs`).
pub(crate) fn write_plot(
    plot: &crate::plot::Plot,
    path: &std::path::Path,
    force: bool,
    inputs: &[std::path::PathBuf],
) -> Result<(), Failure> {
    let rules = crate::outfile::Rules {
        flag: "--svg",
        force,
        inputs,
    };
    crate::outfile::write(path, plot.svg().as_bytes(), &rules)
}

/// A dissipation order: `none` where the principal pair stays on the unit
/// circle, `-` where it damps by less than round-off can resolve.
pub(crate) fn dissipation_order_cell(d: &crate::analysis::Dispersion) -> Cell {
    match d.dissipation_order {
        Some(o) => Cell::Count(o.into()),
        None if d.dissipates_unknown() => Cell::Missing,
        None => Cell::text("none"),
    }
}

/// The dispersion and dissipation fields of a record, as `eig` shows them
/// (`none`: the principal pair stays on the unit circle).
pub(crate) fn dispersion_cells(d: &crate::analysis::Dispersion) -> Vec<(String, Cell)> {
    vec![
        (
            "dispersion_order".into(),
            Cell::opt_count(d.dispersion_order),
        ),
        (
            "dispersion_constant".into(),
            Cell::opt(d.dispersion_constant),
        ),
        ("dissipation_order".into(), dissipation_order_cell(d)),
        (
            "dissipation_constant".into(),
            Cell::opt(d.dissipation_constant),
        ),
        (
            "periodicity_interval".into(),
            Cell::Limit(d.periodicity_interval),
        ),
    ]
}

/// The first axis, Ω (δ = 0) or δ (K = 0), on which `method` cannot take
/// a step at `start`, the first point of a limit's scan, with why.
pub(crate) fn unsteppable_axis(
    method: &Method,
    start: f64,
) -> Option<(&'static str, crate::model::StepError)> {
    [(start, 0.0, "Ω"), (0.0, start, "δ")]
        .into_iter()
        .find_map(|(omega, delta, axis)| {
            crate::analysis::amplification_matrix(method, omega, delta)
                .err()
                .map(|e| (axis, e))
        })
}

/// Refuses a method that cannot step with damping (a special-form RKN
/// method) where `what` reads the δ axis: its δ limits do not exist, and
/// drawing them as 0 would be wrong.
pub(crate) fn steps_with_damping(method: &Method, what: &str) -> Result<(), Failure> {
    let start = crate::analysis::LimitOptions::default().ladder_start;
    match unsteppable_axis(method, start) {
        Some(("δ", crate::model::StepError::VelocityDependent)) => Err(Failure::input(format!(
            "{method} is a special-form RKN method for x'' = a(x): {what} reads the damping axis δ, where it cannot step (give its file an 'a' matrix for the stage velocities, or leave it out)"
        ))),
        _ => Ok(()),
    }
}

pub(crate) fn all_if_empty(methods: Vec<Method>) -> Vec<Method> {
    if methods.is_empty() {
        Method::builtin()
    } else {
        methods
    }
}

pub(crate) fn opt_exact(x: Option<f64>) -> String {
    x.map_or_else(String::new, exact)
}
