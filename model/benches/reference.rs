//! Benchmarks of the reference gearbox: wall time per simulated second, force evaluations
//! and steps per simulated second, for each integrator; and batch throughput on 1 and 2
//! worker threads. The accuracy of each setting against the converged reference is printed
//! by `rattle bench` (and tested in `model/tests/adaptive.rs`). And the cost of one force
//! evaluation (the explicit method's unit of work) over the states of a real trajectory.
//!
//! `cargo bench -p rattle-model --bench reference`

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use model::batch::simulate_batch;
use model::config::IntegratorKind;
use model::system::{Dynamics, Evaluation, System};
use model::{Gearbox, reference_config, reference_gearbox, simulate};
use std::hint::black_box;
use std::time::Instant;

/// Simulated time of one benchmark iteration, s.
const SIMULATED: f64 = 0.05;

fn gearbox(integrator: IntegratorKind, step: f64) -> Gearbox {
    let mut c = reference_config();
    c.simulation.duration_s = SIMULATED;
    c.simulation.discard_s = 0.01;
    c.simulation.integrator = integrator;
    c.simulation.step_s = step;
    c.simulation.max_film_change = (0.1 * step / 1e-6).min(0.1);
    c.validate().unwrap()
}

fn bench(c: &mut Criterion) {
    let cases = [
        ("newmark_1us_50ms", gearbox(IntegratorKind::Newmark, 1e-6)),
        (
            "newmark_0.35us_50ms",
            gearbox(IntegratorKind::Newmark, 0.35e-6),
        ),
        ("dopri5_tol1e-6_50ms", gearbox(IntegratorKind::Dopri5, 1e-6)),
    ];
    for (name, g) in &cases {
        // One run outside criterion to print the figures per simulated second.
        let start = Instant::now();
        let r = simulate(g).unwrap();
        let wall = start.elapsed().as_secs_f64();
        println!(
            "{name}: {:.3} s wall per simulated s, {:.3e} force evaluations and {:.3e} steps \
             per simulated s",
            wall / SIMULATED,
            r.solver.force_evaluations as f64 / SIMULATED,
            r.solver.steps as f64 / SIMULATED,
        );
    }
    let mut group = c.benchmark_group("reference_gearbox");
    group.sample_size(10);
    for (name, g) in &cases {
        group.bench_function(*name, |b| b.iter(|| simulate(black_box(g)).unwrap()));
    }
    group.finish();
    // Batch throughput: 4 runs of 50 ms with the default integrator, on 1 and 2 threads.
    let batch: Vec<Gearbox> = (0..4)
        .map(|i| {
            let mut c = reference_config();
            c.simulation.duration_s = SIMULATED;
            c.simulation.discard_s = 0.01;
            c.simulation.integrator = IntegratorKind::Dopri5;
            c.gear_pairs.third.backlash_um = 100.0 + 5.0 * f64::from(i);
            c.validate().unwrap()
        })
        .collect();
    let mut group = c.benchmark_group("batch_4_runs");
    group.sample_size(10);
    for threads in [1, 2] {
        group.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| simulate_batch(black_box(&batch), threads))
        });
    }
    group.finish();
}

/// One force evaluation (no tangents) per state of the first 50 ms of the reference gearbox,
/// reported per evaluation; and one with tangents (the linear acceleration method's).
fn force_evaluation(c: &mut Criterion) {
    let gearbox = reference_gearbox();
    let system = System::gearbox(&gearbox);
    let states = common::accepted_states(&system, SIMULATED);
    let mut group = c.benchmark_group("force_evaluation");
    group.throughput(criterion::Throughput::Elements(states.len() as u64));
    let mut out = Evaluation::default();
    for (name, jacobian) in [("forces", false), ("forces_and_tangents", true)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                for (t, q, v) in &states {
                    system.evaluate(*t, q, v, jacobian, &mut out);
                    black_box(&out);
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, force_evaluation, bench);
criterion_main!(benches);
