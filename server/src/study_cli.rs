//! `rattle study`: a study run locally on all cores, with a CI gate (issue 11).

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use model::metrics::Metrics;
use model::study::{Criterion, StudyError, StudySpec, margins, run_members, summarize};
use quick_junit::{NonSuccessKind, Report, TestCase, TestCaseStatus, TestSuite};
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Most members a local study may have.
const MAX_MEMBERS: usize = 100_000;

/// Arguments of `rattle study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The study (JSON: kind `grid` or `monte_carlo`, a `base` configuration, `parameters`).
    #[arg(long)]
    spec: PathBuf,
    /// Directory for `study.json` (the summary and every member's parameters and metrics).
    #[arg(long)]
    out: PathBuf,
    /// Fail (exit status 1) when any member meets `METRIC OP VALUE`, e.g.
    /// 'total_rattle_power_w > 0.05' or 'gears.3rd.impacts_per_cycle_drive > 2'; repeatable.
    #[arg(long = "fail-if", value_name = "CRITERION")]
    fail_if: Vec<Criterion>,
    /// Write a JUnit XML report (one test case per member) for a CI pipeline.
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

/// Runs the study; exit 0 when every member ran and passed the gate, 1 when a member failed
/// the gate or its run, 2 when the study could not run.
pub fn run(args: StudyArgs) -> ExitCode {
    match study(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

fn study(args: &StudyArgs) -> Result<bool, String> {
    let text = std::fs::read_to_string(&args.spec)
        .map_err(|e| format!("cannot read study {}: {e}", args.spec.display()))?;
    let spec: StudySpec = serde_json::from_str(&text)
        .map_err(|e| format!("invalid study {}: {e}", args.spec.display()))?;
    let members = spec
        .members(MAX_MEMBERS)
        .map_err(|e| describe(&args.spec, &e))?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let bar = progress_bar(members.len());
    let start = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()
        .map_err(|e| e.to_string())?;
    let outcomes = pool.install(|| {
        run_members(&members, |done, _| {
            if let Some(b) = &bar {
                b.set_position(done as u64);
            }
        })
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let wall = start.elapsed().as_secs_f64();
    let parameters: Vec<_> = members.iter().map(|m| m.parameters.clone()).collect();
    let metrics: Vec<Option<Metrics>> = outcomes.iter().map(|o| o.as_ref().ok().cloned()).collect();
    let summary = summarize(&spec, &parameters, &metrics, &margins(&members));
    // The gate: every criterion on every member.
    let mut verdicts = Vec::with_capacity(members.len());
    for outcome in &outcomes {
        let verdict = match outcome {
            Err(e) => Err(format!("the run failed: {e}")),
            Ok(m) => {
                let mut failed = Vec::new();
                for c in &args.fail_if {
                    if c.fails(m)? {
                        failed.push(format!("{c} (value {})", c.value_in(m)?));
                    }
                }
                Ok(failed)
            }
        };
        verdicts.push(verdict);
    }
    let members_json: Vec<_> = members
        .iter()
        .zip(&outcomes)
        .zip(&verdicts)
        .enumerate()
        .map(|(i, ((m, o), v))| {
            json!({
                "index": i,
                "parameters": m.parameters,
                "status": if o.is_ok() { "succeeded" } else { "failed" },
                "error": o.as_ref().err().map(ToString::to_string),
                "metrics": o.as_ref().ok(),
                "gate_failures": v.as_ref().ok(),
            })
        })
        .collect();
    let document = json!({
        "name": spec.name(),
        "model_version": model::MODEL_VERSION,
        "wall_s": wall,
        "fail_if": args.fail_if.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "summary": summary,
        "members": members_json,
    });
    let path = args.out.join("study.json");
    let bytes = serde_json::to_vec_pretty(&document).map_err(|e| e.to_string())?;
    std::fs::write(&path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    if let Some(junit) = &args.junit {
        write_junit(junit, spec.name(), &parameters, &verdicts)?;
    }
    let failing = verdicts
        .iter()
        .filter(|v| !matches!(v, Ok(f) if f.is_empty()))
        .count();
    eprintln!(
        "{} members in {wall:.1} s; {failing} failed{}; wrote {}",
        members.len(),
        if args.fail_if.is_empty() {
            String::new()
        } else {
            format!(
                " (gate: {})",
                args.fail_if
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        },
        path.display()
    );
    for (i, v) in verdicts.iter().enumerate() {
        match v {
            Ok(f) if f.is_empty() => {}
            Ok(f) => eprintln!("  member {i} {}: {}", label(&parameters[i]), f.join("; ")),
            Err(e) => eprintln!("  member {i} {}: {e}", label(&parameters[i])),
        }
    }
    Ok(failing == 0)
}

/// A progress bar with members done and time left, on a terminal only.
fn progress_bar(total: usize) -> Option<ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} members, {elapsed} elapsed, {eta} left")
    {
        bar.set_style(style);
    }
    Some(bar)
}

fn label(parameters: &std::collections::BTreeMap<String, f64>) -> String {
    let values: Vec<String> = parameters.iter().map(|(p, v)| format!("{p}={v}")).collect();
    format!("({})", values.join(", "))
}

fn write_junit(
    path: &Path,
    name: &str,
    parameters: &[std::collections::BTreeMap<String, f64>],
    verdicts: &[Result<Vec<String>, String>],
) -> Result<(), String> {
    let suite_name = if name.is_empty() {
        "rattle study"
    } else {
        name
    };
    let mut suite = TestSuite::new(suite_name);
    for (i, v) in verdicts.iter().enumerate() {
        let status = match v {
            Ok(f) if f.is_empty() => TestCaseStatus::success(),
            Ok(f) => {
                let mut s = TestCaseStatus::non_success(NonSuccessKind::Failure);
                s.set_message(f.join("; "));
                s
            }
            Err(e) => {
                let mut s = TestCaseStatus::non_success(NonSuccessKind::Error);
                s.set_message(e.clone());
                s
            }
        };
        suite.add_test_case(TestCase::new(
            format!("member {i} {}", label(&parameters[i])),
            status,
        ));
    }
    let mut report = Report::new(suite_name);
    report.add_test_suite(suite);
    let xml = report.to_string().map_err(|e| e.to_string())?;
    std::fs::write(path, xml).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn describe(spec: &Path, e: &StudyError) -> String {
    let mut message = format!("study {} cannot run: ", spec.display());
    match e {
        StudyError::Spec(errors) => {
            message.push_str("the study has problems:");
            for f in errors {
                message.push_str(&format!("\n  {}: {}", f.field, f.message));
            }
        }
        StudyError::TooManyMembers { .. } => message.push_str(&e.to_string()),
        StudyError::InvalidMembers(bad) => {
            message.push_str(&format!(
                "{} member(s) have invalid configurations:",
                bad.len()
            ));
            for m in bad.iter().take(20) {
                message.push_str(&format!("\n  member {} {}:", m.index, label(&m.parameters)));
                for f in &m.errors {
                    message.push_str(&format!("\n    {}: {}", f.field, f.message));
                }
            }
        }
    }
    message
}
