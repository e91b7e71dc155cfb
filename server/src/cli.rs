//! Command-line interface: `rattle reference-config`, `rattle simulate`, `rattle serve`.

use clap::{Parser, Subcommand};
use model::{Gearbox, reference_config};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Rattle: idle gear rattle of a manual transmission, by the tribo-dynamic model of
/// Tangasawi, Theodossiades and Rahnejat (2007).
#[derive(Debug, Parser)]
#[command(name = "rattle", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the reference gearbox configuration (JSON) on standard output.
    ReferenceConfig,
    /// Run a simulation and write the result JSON.
    Simulate {
        /// Configuration file (JSON).
        #[arg(long)]
        config: PathBuf,
        /// Where to write the result (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run the HTTP service (API, share links, web page) until SIGINT or SIGTERM.
    Serve(rattle_server::Settings),
}

/// Runs the command line; failures print a message on standard error and exit non-zero.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    match execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

fn execute(command: Command) -> Result<(), String> {
    match command {
        Command::ReferenceConfig => {
            let json =
                serde_json::to_string_pretty(&reference_config()).map_err(|e| e.to_string())?;
            println!("{json}");
            Ok(())
        }
        Command::Simulate { config, out } => {
            let gearbox = load_gearbox(&config)?;
            let result =
                model::simulate(&gearbox).map_err(|e| format!("simulation failed: {e}"))?;
            let json = serde_json::to_vec(&result).map_err(|e| e.to_string())?;
            write_output(out.as_deref(), &json)
        }
        Command::Serve(settings) => rattle_server::serve(settings),
    }
}

/// Reads and validates a configuration file; every problem is listed with its field path.
fn load_gearbox(path: &std::path::Path) -> Result<Gearbox, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read configuration {}: {e}", path.display()))?;
    Gearbox::from_json(&text).map_err(|errors| {
        let mut message = format!("invalid configuration {}:", path.display());
        for e in &errors.0 {
            message.push_str(&format!(
                "\n  {}: {}",
                if e.field.is_empty() {
                    "(document)"
                } else {
                    &e.field
                },
                e.message
            ));
        }
        message
    })
}

fn write_output(out: Option<&std::path::Path>, bytes: &[u8]) -> Result<(), String> {
    match out {
        Some(path) => {
            std::fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
        }
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(bytes)
                .and_then(|()| stdout.write_all(b"\n"))
                .map_err(|e| format!("cannot write to standard output: {e}"))
        }
    }
}
