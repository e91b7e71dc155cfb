//! Command-line interface: `rattle reference-config`, `rattle simulate`, `rattle bench`,
//! `rattle validate`, `rattle modal`, `rattle validation-report`, `rattle study`, `rattle serve`.

// `rattle bench` and `rattle study` live in their own files beside this one.
#[path = "bench.rs"]
mod bench;
#[path = "study_cli.rs"]
mod study;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use model::{Gearbox, reference_config};
use rattle_server::artifacts::{RunData, write_tables};
use rayon::prelude::*;
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};

/// Rattle: idle gear rattle of a manual transmission, by the tribo-dynamic model of
/// Tangasawi, Theodossiades and Rahnejat (2007).
#[derive(Debug, Parser)]
#[command(name = "rattle", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
#[expect(
    clippy::large_enum_variant,
    reason = "parsed once at start-up; the service's settings are simply the largest"
)]
enum Command {
    /// Print the reference gearbox configuration (JSON) on standard output.
    ReferenceConfig,
    /// Run a simulation and write its result: the full JSON document, or Apache Parquet
    /// (`<out>` holds `time_s` and every time-history channel, the summary JSON in its file
    /// metadata `rattle.summary`; `<out stem>.spectra.parquet` the full-resolution spectra,
    /// `<out stem>.impacts.json` the impact log).
    /// Several `--config` files run as a parallel batch; their results go to `--out-dir` as
    /// `<config stem>.result.json` or `<config stem>.parquet`. On a terminal a progress bar
    /// shows the simulated time and an estimate of the time left.
    Simulate {
        /// Configuration file (JSON); repeat for a batch.
        #[arg(long, required = true)]
        config: Vec<PathBuf>,
        /// Where to write the result of a single run (default: standard output, JSON only).
        #[arg(long, conflicts_with = "out_dir")]
        out: Option<PathBuf>,
        /// `json` or `parquet` (default: from the extension of `--out`, else JSON).
        #[arg(long, value_enum)]
        format: Option<Format>,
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
    /// Check configuration files without running them: each file's problems with their field
    /// paths, values and allowed ranges; exit 2 when any file has one. With `--json`, one JSON
    /// document on standard output instead: `{"files": [{"path", "valid", "errors"}]}`, each
    /// error `{field, message, allowed}` as in the service's problem bodies.
    Validate {
        /// Configuration file (JSON); repeat for several.
        #[arg(long, required = true)]
        config: Vec<PathBuf>,
        /// Write the problems as JSON on standard output.
        #[arg(long)]
        json: bool,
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
    /// Run the jobs of a shared PostgreSQL database (no HTTP) until SIGINT or SIGTERM:
    /// any number of these, on any machines, beside `rattle serve --workers 0`.
    Worker(rattle_server::WorkerSettings),
}

/// The file format of `rattle simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// The full result document (`model_version`, `metrics`, `time_histories`, ...).
    Json,
    /// Apache Parquet: time histories, and the spectra beside (`*.spectra.parquet`; the
    /// impact log as `*.impacts.json`).
    Parquet,
}

impl Format {
    /// The format asked for, else the one of the output's extension, else JSON.
    fn resolve(asked: Option<Format>, out: Option<&Path>) -> Format {
        asked.unwrap_or_else(|| {
            let parquet = out
                .and_then(Path::extension)
                .is_some_and(|e| e.eq_ignore_ascii_case("parquet"));
            if parquet {
                Format::Parquet
            } else {
                Format::Json
            }
        })
    }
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
            format,
            ..
        } if config.len() > 1 || out_dir.is_some() => batch(
            &config,
            out_dir.as_deref(),
            threads,
            format.unwrap_or(Format::Json),
        ),
        Command::Simulate {
            config,
            out,
            format,
            ..
        } => {
            let format = Format::resolve(format, out.as_deref());
            if format == Format::Parquet && out.is_none() {
                return Err("--format parquet writes files: give --out FILE.parquet".into());
            }
            let gearbox = load_gearbox(&config[0])?;
            let progress = Progress::new(gearbox.config().simulation.duration_s);
            let result = model::simulate_with(&gearbox, |f| progress.advance(0, f))
                .map_err(|e| format!("simulation failed: {e}"))?;
            progress.finish();
            write_result(result, out.as_deref(), format)
        }
        Command::ValidationReport { out } => {
            let report = crate::report::validation_report(&model::reference_gearbox())?;
            write_output(out.as_deref(), report.as_bytes())
        }
        Command::Validate { config, json } => validate(&config, json),
        Command::Modal { config } => {
            let gearbox = load_gearbox(&config)?;
            let result =
                model::modal::modal(&gearbox).map_err(|e| format!("modal analysis failed: {e}"))?;
            let json = serde_json::to_vec_pretty(&result).map_err(|e| e.to_string())?;
            write_output(None, &json)
        }
        Command::Serve(settings) => rattle_server::serve(settings),
        Command::Worker(settings) => rattle_server::app::work(settings),
        Command::Study(_) => unreachable!("run() handles studies"),
    }
}

/// Writes a result in `format` to `out` (JSON: standard output without `out`).
fn write_result(
    result: model::SimulationResult,
    out: Option<&Path>,
    format: Format,
) -> Result<(), String> {
    match (format, out) {
        (Format::Json, out) => {
            let json = serde_json::to_vec(&result).map_err(|e| e.to_string())?;
            write_output(out, &json)
        }
        (Format::Parquet, Some(path)) => {
            let data = RunData::from_result(result).map_err(|e| e.to_string())?;
            write_tables(&data, path, &spectra_path(path), |_| Ok(()))
                .map(|_| ())
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            let log = beside(path, "impacts.json");
            rattle_server::artifacts::impacts::write_file(
                &log,
                data.impacts.as_deref().unwrap_or_default(),
            )
            .map(|_| ())
            .map_err(|e| format!("cannot write {}: {e}", log.display()))
        }
        (Format::Parquet, None) => Err("Parquet needs an output file".into()),
    }
}

/// `run.parquet` -> `run.spectra.parquet`, beside it.
fn spectra_path(path: &Path) -> PathBuf {
    beside(path, "spectra.parquet")
}

/// `run.parquet` -> `run.{suffix}`, beside it.
fn beside(path: &Path, suffix: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or("run".into(), |s| s.to_string_lossy());
    path.with_file_name(format!("{stem}.{suffix}"))
}

/// A progress bar over the simulated time of one or more runs, on standard error when it is
/// a terminal; nothing at all otherwise.
struct Progress {
    bar: Option<ProgressBar>,
    /// Simulated time of every run, s.
    durations: Vec<f64>,
    /// Fraction done of every run, as f64 bits.
    done: Vec<AtomicU64>,
}

impl Progress {
    fn new(duration_s: f64) -> Progress {
        Progress::batch(vec![duration_s])
    }

    fn batch(durations: Vec<f64>) -> Progress {
        let total: f64 = durations.iter().sum();
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {msg} simulated, {elapsed} elapsed, about {eta} left",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar.set_message(format!("0 of {total:.3} s"));
            bar
        });
        Progress {
            bar,
            done: durations.iter().map(|_| AtomicU64::new(0)).collect(),
            durations,
        }
    }

    /// Run `run` is `fraction` done; never stops it.
    fn advance(&self, run: usize, fraction: f64) -> ControlFlow<()> {
        if let Some(bar) = &self.bar {
            self.done[run].store(fraction.to_bits(), Ordering::Relaxed);
            let simulated: f64 = self
                .done
                .iter()
                .zip(&self.durations)
                .map(|(f, d)| f64::from_bits(f.load(Ordering::Relaxed)) * d)
                .sum();
            let total: f64 = self.durations.iter().sum();
            bar.set_position((1000.0 * simulated / total.max(1e-12)) as u64);
            bar.set_message(format!("{simulated:.3} of {total:.3} s"));
        }
        ControlFlow::Continue(())
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Runs several configurations in parallel; each result goes to `<stem>.result.json` (or
/// `<stem>.parquet`) in `out_dir` (or beside its configuration) as soon as it is done.
/// Every failure is reported.
fn batch(
    configs: &[PathBuf],
    out_dir: Option<&Path>,
    threads: usize,
    format: Format,
) -> Result<(), String> {
    let gearboxes = configs
        .iter()
        .map(|c| load_gearbox(c))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(dir) = out_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let progress = Progress::batch(
        gearboxes
            .iter()
            .map(|g| g.config().simulation.duration_s)
            .collect(),
    );
    let run = |(i, (path, gearbox)): (usize, (&PathBuf, &Gearbox))| -> Result<(), String> {
        let stem = path
            .file_stem()
            .map_or("run".into(), |s| s.to_string_lossy());
        let dir = out_dir.or(path.parent()).unwrap_or(Path::new("."));
        let target = dir.join(match format {
            Format::Json => format!("{stem}.result.json"),
            Format::Parquet => format!("{stem}.parquet"),
        });
        let result = model::simulate_with(gearbox, |f| progress.advance(i, f))
            .map_err(|e| format!("{}: simulation failed: {e}", path.display()))?;
        write_result(result, Some(&target), format)?;
        if progress.bar.is_none() {
            eprintln!("{} -> {}", path.display(), target.display());
        }
        Ok(())
    };
    let jobs = configs.iter().zip(&gearboxes).enumerate();
    let outcomes: Vec<Result<(), String>> = match rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
    {
        Ok(pool) => pool.install(|| jobs.collect::<Vec<_>>().into_par_iter().map(run).collect()),
        Err(_) => jobs.map(run).collect(),
    };
    progress.finish();
    let failures: Vec<String> = outcomes.into_iter().filter_map(Result::err).collect();
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n"))
    }
}

/// Reads and validates a configuration file; every problem is listed with its field path.
fn load_gearbox(path: &Path) -> Result<Gearbox, String> {
    read_gearbox(path).map_err(|errors| problems_text(path, &errors))
}

/// A configuration file's gearbox, or its problems (an unreadable file is one problem of the
/// document as a whole, with an empty field).
fn read_gearbox(path: &Path) -> Result<Gearbox, Vec<model::FieldError>> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        vec![model::FieldError::new(
            "",
            format!("cannot read configuration {}: {e}", path.display()),
        )]
    })?;
    Gearbox::from_json(&text).map_err(|errors| errors.0)
}

/// The problems of configuration `path`, one per line with its field path.
fn problems_text(path: &Path, errors: &[model::FieldError]) -> String {
    let mut message = format!("invalid configuration {}:", path.display());
    for e in errors {
        let field = if e.field.is_empty() {
            "(document)"
        } else {
            &e.field
        };
        message.push_str(&format!("\n  {field}: {}", e.message));
    }
    message
}

/// `rattle validate`: every file checked, all problems reported, in text on standard error or
/// as one JSON document on standard output.
fn validate(paths: &[PathBuf], json: bool) -> Result<(), String> {
    let checked: Vec<(&PathBuf, Vec<model::FieldError>)> = paths
        .iter()
        .map(|p| (p, read_gearbox(p).err().unwrap_or_default()))
        .collect();
    let invalid = checked.iter().filter(|(_, e)| !e.is_empty()).count();
    if json {
        let files: Vec<serde_json::Value> = checked
            .iter()
            .map(|(path, errors)| {
                serde_json::json!({
                    "path": path.display().to_string(),
                    "valid": errors.is_empty(),
                    "errors": errors,
                })
            })
            .collect();
        let doc = serde_json::json!({ "files": files });
        let text = serde_json::to_vec_pretty(&doc).map_err(|e| e.to_string())?;
        write_output(None, &text)?;
    } else {
        for (path, errors) in &checked {
            if errors.is_empty() {
                println!("{}: valid", path.display());
            } else {
                eprintln!("{}", problems_text(path, errors));
            }
        }
    }
    match invalid {
        0 => Ok(()),
        n => Err(format!(
            "{n} of {} configurations failed validation",
            paths.len()
        )),
    }
}

fn write_output(out: Option<&Path>, bytes: &[u8]) -> Result<(), String> {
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
