//! `steplab`: the command line, run by the library's [`steplab::app::run`].

fn main() -> std::process::ExitCode {
    steplab::app::run()
}
