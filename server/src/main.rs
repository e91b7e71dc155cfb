//! The `rattle` binary: a thin entry point that parses the command line and dispatches.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::run()
}
