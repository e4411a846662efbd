//! The `steplab` command (feature `cli`): parse the command line, run the
//! command, map the outcome to an exit code (0 success, 1 a `check`
//! expectation failed, 2 bad input). The binary's `main` is [`run`].
//!
//! The commands live in the library, not in the binary, so that the
//! library's generic analysis is compiled once, for both: a binary crate
//! compiles its own copy of every generic function it calls with `Method`.

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;

use crate::{cli, commands};

/// Runs `steplab` with the process's arguments.
pub fn run() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("steplab: {}", one_line(&e.render().to_string()));
            return ExitCode::from(2);
        }
    };
    match commands::run(cli.command) {
        Ok(code) => ExitCode::from(code),
        Err(failure) => {
            eprintln!("steplab: error: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}

/// Clap's message on one line: everything before its usage block, joined, plus a pointer to --help.
fn one_line(rendered: &str) -> String {
    let message: Vec<&str> = rendered
        .lines()
        .take_while(|l| !l.starts_with("Usage:"))
        .map(str::trim)
        .filter(|l| {
            !l.is_empty() && !l.starts_with("tip:") && !l.starts_with("For more information")
        })
        .collect();
    format!("{} (see --help)", message.join(" "))
}
