//! The `rattle` binary: a thin entry point that parses the command line and dispatches.

mod cli;
mod report;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::run()
}
