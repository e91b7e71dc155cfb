//! `rattle bench`: the speed and accuracy of every integrator on the reference gearbox,
//! printed as tables (the figures of `docs/performance.md`).
//!
//! 1. A converged reference for the first 20 ms: Dormand-Prince at a very tight tolerance,
//!    shown converged by tightening it tenfold, and cross-checked against the linear
//!    acceleration method at its smallest step.
//! 2. Every integrator setting over those 20 ms: wall time, force evaluations and steps per
//!    simulated second, and the largest difference from the reference along every line of
//!    action (the 14 film gaps) and laterally (x1, y1, x2, y2).
//! 3. A full run of the reference gearbox with the default integrator.
//! 4. Batch throughput on 1 and 2 worker threads.
//!
//! `rattle bench --ensemble N` instead compares the full-run statistics of the default run
//! with an ensemble of N reference runs from perturbed starts ([`ensemble`]).
//!
//! Wall times are measured side by side in one process; on a shared machine compare the
//! ratios, and the CPU time (of all the process's threads) printed beside them.

use model::batch::simulate_batch;
use model::config::IntegratorKind;
use model::ensemble as stats;
use model::{Gearbox, SimulationResult, reference_config, simulate};
use std::fmt::Write as _;
use std::time::Instant;

/// What `rattle bench` runs.
#[derive(Debug, Clone, Copy)]
pub struct BenchOptions {
    /// Shorter runs (a smoke test of the command, not figures to quote).
    pub quick: bool,
}

/// One integrator setting.
#[derive(Debug, Clone, Copy)]
enum Setting {
    Newmark(f64),
    Dopri5(f64),
    Dop853(f64),
}

impl Setting {
    fn label(&self) -> String {
        match self {
            Setting::Newmark(dt) => format!("newmark dt={:.3} us", dt * 1e6),
            Setting::Dopri5(tol) => format!("dopri5 tol={tol:.0e}"),
            Setting::Dop853(tol) => format!("dop853 tol={tol:.0e}"),
        }
    }
}

fn gearbox(setting: Setting, duration: f64, discard: f64, sample_rate: f64) -> Gearbox {
    let mut c = reference_config();
    c.simulation.duration_s = duration;
    c.simulation.discard_s = discard;
    c.simulation.sample_rate_hz = sample_rate;
    match setting {
        Setting::Newmark(dt) => {
            c.simulation.integrator = IntegratorKind::Newmark;
            c.simulation.step_s = dt;
            // As the convergence test: the film-change limit scales with the step.
            c.simulation.max_film_change = (0.1 * dt / 1e-6).min(0.1);
        }
        Setting::Dopri5(tol) => {
            c.simulation.integrator = IntegratorKind::Dopri5;
            c.simulation.tolerance = tol;
        }
        Setting::Dop853(tol) => {
            c.simulation.integrator = IntegratorKind::Dop853;
            c.simulation.tolerance = tol;
        }
    }
    c.validate().expect("valid benchmark configuration")
}

/// CPU time (user + system) of this process so far, all its threads, exited ones included
/// (`CLOCK_PROCESS_CPUTIME_ID` through the `cpu-time` crate, ns resolution), s.
fn cpu_time() -> Option<f64> {
    Some(
        cpu_time::ProcessTime::try_now()
            .ok()?
            .as_duration()
            .as_secs_f64(),
    )
}

struct Timed {
    result: SimulationResult,
    wall: f64,
    cpu: Option<f64>,
}

/// Runs `g` repeatedly until at least `min_wall` seconds have passed (at least once) and
/// returns the result with the mean wall and CPU time of one run.
fn timed(g: &Gearbox, min_wall: f64) -> Result<Timed, String> {
    let (c0, start) = (cpu_time(), Instant::now());
    let mut runs = 0u32;
    loop {
        let result = simulate(g).map_err(|e| format!("benchmark run failed: {e}"))?;
        runs += 1;
        let wall = start.elapsed().as_secs_f64();
        if wall >= min_wall {
            let n = f64::from(runs);
            let cpu = cpu_time().zip(c0).map(|(a, b)| (a - b) / n);
            return Ok(Timed {
                result,
                wall: wall / n,
                cpu,
            });
        }
    }
}

/// Runs the benchmark and returns the tables as text.
pub fn run(options: BenchOptions) -> Result<String, String> {
    let mut out = String::new();
    let window = if options.quick { 0.005 } else { 0.02 };
    let rate = 48_000.0;
    // 1. Converged reference.
    let reference = converged_reference(&mut out, options, window, rate)?;
    // 2. Every setting against it.
    let rows = accuracy_table(&mut out, options, window, rate, &reference)?;
    cheapest_at_target(&mut out, &rows, window);
    // 3. A full run with the default integrator.
    let (duration, discard) = if options.quick {
        (0.1, 0.02)
    } else {
        (1.0, 0.2)
    };
    let full = full_runs(&mut out, options, duration, discard)?;
    // 4. Batch throughput.
    batch_throughput(&mut out, options)?;
    // 5. Writing the result of the full run in each format.
    emit(&mut out, write_costs(&full.result, duration, full.wall)?);
    Ok(out)
}

/// Appends `s` and a newline to `out`, and prints it to stderr as it comes.
fn emit(out: &mut String, s: String) {
    eprintln!("{s}");
    let _ = writeln!(out, "{s}");
}

/// Section 1: the converged reference, checked by a looser tolerance and by dop853.
fn converged_reference(
    out: &mut String,
    options: BenchOptions,
    window: f64,
    rate: f64,
) -> Result<Timed, String> {
    let reference_tol = if options.quick { 1e-9 } else { 1e-11 };
    let reference = timed(
        &gearbox(Setting::Dopri5(reference_tol), window, 0.0, rate),
        0.0,
    )?;
    let check = timed(
        &gearbox(Setting::Dopri5(reference_tol * 10.0), window, 0.0, rate),
        0.0,
    )?;
    let (l, x) = check.result.max_trajectory_difference(&reference.result);
    // The other pair, with its own error estimate and continuous extension, at a tighter
    // tolerance.
    let other = timed(
        &gearbox(Setting::Dop853(reference_tol * 0.1), window, 0.0, rate),
        0.0,
    )?;
    let (lo, xo) = other.result.max_trajectory_difference(&reference.result);
    emit(
        out,
        format!(
            "## Converged reference: first {:.0} ms, dopri5 tol={reference_tol:.0e}\n\n\
             Tolerance x10 changes it by {:.4} nm along the lines of action, {:.4} nm laterally; \
             dop853 at tol={:.0e} differs from it by {:.4} nm and {:.4} nm.\n",
            window * 1e3,
            l * 1e9,
            x * 1e9,
            reference_tol * 0.1,
            lo * 1e9,
            xo * 1e9
        ),
    );
    Ok(reference)
}

/// The integrator settings of the accuracy table.
fn accuracy_settings(options: BenchOptions) -> Vec<Setting> {
    if options.quick {
        vec![Setting::Newmark(1e-6), Setting::Dopri5(1e-6)]
    } else {
        vec![
            Setting::Newmark(1e-6),
            Setting::Newmark(0.5e-6),
            Setting::Newmark(0.35e-6),
            Setting::Newmark(0.25e-6),
            Setting::Newmark(0.125e-6),
            Setting::Dopri5(1e-5),
            Setting::Dopri5(3e-6),
            Setting::Dopri5(1e-6),
            Setting::Dopri5(3e-7),
            Setting::Dopri5(1e-7),
            Setting::Dopri5(1e-8),
            Setting::Dopri5(1e-9),
            Setting::Dop853(1e-5),
            Setting::Dop853(1e-6),
            Setting::Dop853(1e-7),
            Setting::Dop853(1e-8),
            Setting::Dop853(1e-9),
        ]
    }
}

/// One row of the accuracy table: mean wall and CPU time of a run, its largest errors (m).
struct AccuracyRow {
    setting: Setting,
    wall: f64,
    line_error: f64,
    lateral_error: f64,
    cpu: Option<f64>,
}

/// The cells both cost tables start with: the setting, times and counts of `run`.
fn cost_cells(setting: Setting, run: &Timed, duration: f64) -> String {
    let st = &run.result.solver;
    format!(
        "| {} | {:.3} | {} | {:.3e} | {:.3e} | {} | {} |",
        setting.label(),
        run.wall / duration,
        run.cpu
            .map_or("-".to_string(), |c| format!("{:.3}", c / duration)),
        st.force_evaluations as f64 / duration,
        st.steps as f64 / duration,
        st.rejected_steps,
        st.stiff_steps,
    )
}

/// Section 2: every setting over the first `window` s against the reference; its rows.
fn accuracy_table(
    out: &mut String,
    options: BenchOptions,
    window: f64,
    rate: f64,
    reference: &Timed,
) -> Result<Vec<AccuracyRow>, String> {
    let settings = accuracy_settings(options);
    emit(
        out,
        format!(
            "## Accuracy and cost over the first {:.0} ms\n\n\
             | integrator | wall s / sim s | cpu s / sim s | evaluations / sim s | steps / sim s | rejected | stiff steps | line of action error, nm | lateral error, nm |\n\
             |---|---|---|---|---|---|---|---|---|",
            window * 1e3
        ),
    );
    let mut rows = Vec::new();
    for s in &settings {
        let r = timed(
            &gearbox(*s, window, 0.0, rate),
            if options.quick { 0.0 } else { 0.5 },
        )?;
        let (l, x) = r.result.max_trajectory_difference(&reference.result);
        emit(
            out,
            format!(
                "{} {:.4} | {:.4} |",
                cost_cells(*s, &r, window),
                l * 1e9,
                x * 1e9
            ),
        );
        rows.push(AccuracyRow {
            setting: *s,
            wall: r.wall,
            line_error: l,
            lateral_error: x,
            cpu: r.cpu,
        });
    }
    Ok(rows)
}

/// The lines comparing the cheapest runs at the target accuracy, after the accuracy table.
fn cheapest_at_target(out: &mut String, rows: &[AccuracyRow], window: f64) {
    // The cheapest run of each method that meets the target accuracy (1 nm, 0.1 nm),
    // against the cheapest dopri5 run that does.
    let cheapest = |method: fn(&Setting) -> bool| {
        rows.iter()
            .filter(|r| method(&r.setting))
            .filter(|r| r.line_error <= 1e-9 && r.lateral_error <= 0.1e-9)
            .min_by(|a, b| a.wall.total_cmp(&b.wall))
    };
    let dopri5 = cheapest(|s| matches!(s, Setting::Dopri5(_)));
    let others: [fn(&Setting) -> bool; 2] = [
        |s| matches!(s, Setting::Newmark(_)),
        |s| matches!(s, Setting::Dop853(_)),
    ];
    for other in others {
        let line = match (cheapest(other), dopri5) {
            (Some(n), Some(d)) => format!(
                "Cheapest runs at the target accuracy (1 nm / 0.1 nm over {:.0} ms): {} takes \
                 {:.1}x the wall time ({}x the CPU time) of {}.",
                window * 1e3,
                n.setting.label(),
                n.wall / d.wall,
                match (n.cpu, d.cpu) {
                    (Some(a), Some(b)) if b > 0.0 => format!("{:.1}", a / b),
                    _ => "-".to_string(),
                },
                d.setting.label()
            ),
            _ => "No run of one of the methods met the target accuracy.".to_string(),
        };
        emit(out, format!("\n{line}"));
    }
    emit(out, String::new());
}

/// Section 3: full runs of the reference gearbox; returns the default integrator's run.
fn full_runs(
    out: &mut String,
    options: BenchOptions,
    duration: f64,
    discard: f64,
) -> Result<Timed, String> {
    // The default, and dop853 at the loosest tolerance that meets the 20 ms targets.
    let mut table = String::from(
        "| integrator | wall s / sim s | cpu s / sim s | evaluations / sim s | steps / sim s | rejected | stiff steps | smallest step, s | largest step, s |\n\
         |---|---|---|---|---|---|---|---|---|",
    );
    let mut full = None;
    for setting in [Setting::Dopri5(1e-6), Setting::Dop853(1e-7)] {
        let run = timed(
            &gearbox(setting, duration, discard, 12_000.0),
            if options.quick { 0.0 } else { 2.0 },
        )?;
        let st = &run.result.solver;
        let _ = write!(
            table,
            "\n{} {:.2e} | {:.2e} |",
            cost_cells(setting, &run, duration),
            st.smallest_step_s,
            st.largest_step_s,
        );
        full.get_or_insert(run);
    }
    emit(
        out,
        format!("## Full run: reference gearbox, {duration} s (discard {discard} s)\n\n{table}\n"),
    );
    Ok(full.expect("the default run"))
}

/// Section 4: the throughput of a small batch of runs on 1 and 2 worker threads.
fn batch_throughput(out: &mut String, options: BenchOptions) -> Result<(), String> {
    let (runs, run_length) = if options.quick { (4, 0.02) } else { (8, 0.5) };
    let batch: Vec<Gearbox> = (0..runs)
        .map(|i| {
            let mut c = reference_config();
            c.simulation.duration_s = run_length;
            c.simulation.discard_s = 0.05 * run_length;
            c.simulation.integrator = IntegratorKind::Dopri5;
            // A small parameter study: backlash of the 3rd pair.
            c.gear_pairs.third.backlash_um = 100.0 + 5.0 * i as f64;
            c.validate().expect("valid batch configuration")
        })
        .collect();
    let mut table = String::from(
        "| worker threads | wall s | cpu s | runs / wall s | speed-up |\n|---|---|---|---|---|",
    );
    let mut base = None;
    for threads in [1, 2] {
        let (c0, start) = (cpu_time(), Instant::now());
        let results = simulate_batch(&batch, threads);
        let wall = start.elapsed().as_secs_f64();
        let cpu = cpu_time().zip(c0).map(|(a, b)| a - b);
        if let Some(e) = results.iter().find_map(|r| r.as_ref().err()) {
            return Err(format!("batch run failed: {e}"));
        }
        let throughput = runs as f64 / wall;
        let b = *base.get_or_insert(throughput);
        let _ = write!(
            table,
            "\n| {threads} | {wall:.2} | {} | {throughput:.3} | {:.2} |",
            cpu.map_or("-".to_string(), |c| format!("{c:.2}")),
            throughput / b
        );
    }
    emit(
        out,
        format!(
            "## Batch: {runs} runs of {run_length} s (dopri5 tol=1e-6), `simulate_batch`\n\n{table}\n"
        ),
    );
    Ok(())
}

/// Wall time and size of writing `result` (a run of `duration` simulated seconds that took
/// `run_wall` s) in each format, per simulated second, each repeated for at least 0.3 s.
fn write_costs(
    result: &model::SimulationResult,
    duration: f64,
    run_wall: f64,
) -> Result<String, String> {
    use rattle_server::artifacts::{Artifacts, RunData, csv, gzip, summary, write_tables};
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let (th, sp) = (dir.path().join("t.parquet"), dir.path().join("s.parquet"));
    let json_path = dir.path().join("r.json");
    let repeat = |f: &mut dyn FnMut() -> Result<u64, String>| -> Result<(f64, u64), String> {
        let start = Instant::now();
        let mut n = 0u32;
        loop {
            let bytes = f()?;
            n += 1;
            if start.elapsed().as_secs_f64() >= 0.3 {
                return Ok((start.elapsed().as_secs_f64() / f64::from(n), bytes));
            }
        }
    };
    let mut rows = Vec::new();
    rows.push((
        "full JSON (`--format json`)",
        repeat(&mut || {
            let json = serde_json::to_vec(result).map_err(|e| e.to_string())?;
            std::fs::write(&json_path, &json).map_err(|e| e.to_string())?;
            Ok(json.len() as u64)
        })?,
    ));
    let data = RunData::from_result(result.clone()).map_err(|e| e.to_string())?;
    rows.push((
        "Parquet, both files (`--format parquet`)",
        repeat(&mut || {
            write_tables(&data, &th, &sp, |_| Ok(()))
                .map(|r| r.2)
                .map_err(|e| e.to_string())
        })?,
    ));
    // A new run each time, as in the service (no earlier files of the same run to remove).
    let store = Artifacts::new(dir.path().join("artifacts"), u64::MAX);
    let mut runs = 0;
    rows.push((
        "the service's output (both files, the impact log, the summary's gzip)",
        repeat(&mut || {
            runs += 1;
            store
                .write(&format!("run-{runs}"), &data)
                .map(|w| w.artifact_bytes)
                .map_err(|e| e.to_string())
        })?,
    ));
    rows.push((
        "summary JSON, gzip (the service's database row)",
        repeat(&mut || {
            let json = serde_json::to_vec(&summary::summary(&data)).map_err(|e| e.to_string())?;
            gzip(&json)
                .map(|g| g.len() as u64)
                .map_err(|e| e.to_string())
        })?,
    ));
    let names = rattle_server::artifacts::columns::TableFile::open(&th)
        .map_err(|e| e.to_string())?
        .names();
    rows.push((
        "time-histories CSV from the Parquet file",
        repeat(&mut || {
            let mut bytes = 0u64;
            csv::write_csv(th.clone(), names.clone(), false, |b: bytes::Bytes| {
                bytes += b.len() as u64;
                true
            })
            .map_err(|e| e.to_string())?;
            Ok(bytes)
        })?,
    ));
    let mut table = String::from(
        "| format | ms / sim s | MB / sim s | share of the run's wall time |\n|---|---|---|---|",
    );
    for (label, (wall, bytes)) in rows {
        let _ = write!(
            table,
            "\n| {label} | {:.1} | {:.2} | {:.0} % |",
            1e3 * wall / duration,
            bytes as f64 / 1e6 / duration,
            100.0 * wall / (run_wall + wall)
        );
    }
    Ok(format!(
        "## Writing the result of the full run ({duration} s), per simulated second\n\n{table}\n"
    ))
}

/// The tolerance of the reference ensemble: converged (issue 14, item 5: tol 1e-9 or
/// tighter), 1000 x tighter than the default.
const ENSEMBLE_TOLERANCE: f64 = 1e-9;

/// `rattle bench --ensemble N`: every full-run statistic of the reference gearbox's default
/// run (nominal start) against the range of `members` reference runs (tol 1e-9), each from
/// its own perturbed start, as a Markdown table.
pub fn ensemble(members: usize) -> Result<String, String> {
    let gearbox = model::reference_gearbox();
    let tolerance = gearbox.config().simulation.tolerance;
    let cases: Vec<(f64, Option<usize>)> = std::iter::once((tolerance, None))
        .chain((0..members).map(|j| (ENSEMBLE_TOLERANCE, Some(j))))
        .collect();
    let start = Instant::now();
    let runs =
        stats::run_many(&gearbox, &cases).map_err(|e| format!("an ensemble run failed: {e}"))?;
    let wall = start.elapsed().as_secs_f64();
    let (nominal, reference) = runs.split_first().expect("the nominal run is first");
    let rows = stats::compare(nominal, reference);
    let inside = rows.iter().filter(|r| r.inside).count();
    let mut out = format!(
        "## Full-run statistics: the default run (dopri5 tol={tolerance:.0e}, nominal start) \
         against {members} reference runs (tol={ENSEMBLE_TOLERANCE:.0e}, starts perturbed by \
         {:.0} nm)\n\n\
         | statistic | default run | reference min | reference max | reference mean | reference sd | inside |\n\
         |---|---|---|---|---|---|---|\n",
        stats::PERTURBATION_M * 1e9
    );
    for r in &rows {
        let _ = writeln!(
            out,
            "| {} | {:.5e} | {:.5e} | {:.5e} | {:.5e} | {:.2e} | {} |",
            r.name,
            r.value,
            r.range.0,
            r.range.1,
            r.mean,
            r.sd,
            if r.inside { "yes" } else { "**no**" }
        );
    }
    let n = rows.len();
    let chance = (1.0 - 2.0 * n as f64 / (members as f64 + 1.0)).max(0.0);
    let _ = writeln!(
        out,
        "\n{inside} of {n} statistics inside the reference range. A run statistically \
         identical to the members would have all {n} inside with probability at least {:.0} % \
         (union bound; {} members give 95 %). {} runs took {wall:.0} s wall on {} threads.",
        100.0 * chance,
        stats::members_for(n, 0.95),
        cases.len(),
        std::thread::available_parallelism().map_or(1, usize::from)
    );
    Ok(out)
}
