//! Command-line interface: `rattle reference-config`, `rattle simulate`, `rattle bench`,
//! `rattle modal`, `rattle validation-report`, `rattle study`, `rattle serve`.

// `rattle bench` and `rattle study` live in their own files beside this one.
#[path = "bench.rs"]
mod bench;
#[path = "study_cli.rs"]
mod study;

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
    /// Run a simulation and write the result JSON. Several `--config` files run as a
    /// parallel batch; their results go to `--out-dir` as `<config stem>.result.json`.
    Simulate {
        /// Configuration file (JSON); repeat for a batch.
        #[arg(long, required = true)]
        config: Vec<PathBuf>,
        /// Where to write the result of a single run (default: standard output).
        #[arg(long, conflicts_with = "out_dir")]
        out: Option<PathBuf>,
        /// Directory for the results of a batch (default: beside each configuration).
        #[arg(long)]
        out_dir: Option<PathBuf>,
        /// Worker threads of a batch (0: one per core).
        #[arg(long, default_value_t = 0)]
        threads: usize,
    },
    /// Benchmark the integrators on the reference gearbox and print the tables.
    Bench {
        /// Short runs: checks the command, the figures are not to be quoted.
        #[arg(long)]
        quick: bool,
        /// Instead of the tables: the full-run statistics of the default run against an
        /// ensemble of this many reference runs from perturbed starts (1879 members give an
        /// exact integrator 95 % odds of every statistic inside; about 0.5 s per member and
        /// core).
        #[arg(long, value_name = "MEMBERS", value_parser = clap::value_parser!(u32).range(2..=100_000))]
        ensemble: Option<u32>,
    },
    /// Run the reference gearbox and write the paper-versus-model validation report (Markdown).
    ValidationReport {
        /// Where to write it (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Natural frequencies and mode shapes of the linearised model (JSON on standard output).
    Modal {
        /// Configuration file (JSON).
        #[arg(long)]
        config: PathBuf,
    },
    /// Run a study (a grid or a Monte Carlo sample of one gearbox) on all cores and write
    /// `study.json`; with `--fail-if`, exit 1 when any member fails the gate.
    Study(study::StudyArgs),
    /// Run the HTTP service (API, share links, web page) until SIGINT or SIGTERM.
    Serve(rattle_server::Settings),
}

/// Runs the command line; failures print a message on standard error and exit non-zero.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    if let Command::Study(args) = cli.command {
        return study::run(args);
    }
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
        Command::Bench {
            ensemble: Some(members),
            ..
        } => {
            let table = bench::ensemble(members as usize)?;
            println!("{table}");
            Ok(())
        }
        Command::Bench { quick, .. } => {
            let tables = bench::run(bench::BenchOptions { quick })?;
            println!("{tables}");
            Ok(())
        }
        Command::Simulate {
            config,
            out_dir,
            threads,
            ..
        } if config.len() > 1 || out_dir.is_some() => batch(&config, out_dir.as_deref(), threads),
        Command::Simulate { config, out, .. } => {
            let gearbox = load_gearbox(&config[0])?;
            let result =
                model::simulate(&gearbox).map_err(|e| format!("simulation failed: {e}"))?;
            let json = serde_json::to_vec(&result).map_err(|e| e.to_string())?;
            write_output(out.as_deref(), &json)
        }
        Command::ValidationReport { out } => {
            let report = crate::report::validation_report(&model::reference_gearbox())?;
            write_output(out.as_deref(), report.as_bytes())
        }
        Command::Modal { config } => {
            let gearbox = load_gearbox(&config)?;
            let result =
                model::modal::modal(&gearbox).map_err(|e| format!("modal analysis failed: {e}"))?;
            let json = serde_json::to_vec_pretty(&result).map_err(|e| e.to_string())?;
            write_output(None, &json)
        }
        Command::Serve(settings) => rattle_server::serve(settings),
        Command::Study(_) => unreachable!("run() handles studies"),
    }
}

/// Runs several configurations in parallel; each result goes to `<stem>.result.json` in
/// `out_dir` (or beside its configuration). Every failure is reported.
fn batch(
    configs: &[PathBuf],
    out_dir: Option<&std::path::Path>,
    threads: usize,
) -> Result<(), String> {
    let gearboxes = configs
        .iter()
        .map(|c| load_gearbox(c))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(dir) = out_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let results = model::integrate::batch::simulate_batch(&gearboxes, threads);
    let mut failures = Vec::new();
    for (path, result) in configs.iter().zip(results) {
        let stem = path
            .file_stem()
            .map_or("run".into(), |s| s.to_string_lossy());
        let dir = out_dir
            .or(path.parent())
            .unwrap_or(std::path::Path::new("."));
        let target = dir.join(format!("{stem}.result.json"));
        match result {
            Ok(r) => {
                let json = serde_json::to_vec(&r).map_err(|e| e.to_string())?;
                write_output(Some(&target), &json)?;
                eprintln!("{} -> {}", path.display(), target.display());
            }
            Err(e) => failures.push(format!("{}: simulation failed: {e}", path.display())),
        }
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n"))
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
