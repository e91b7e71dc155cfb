//! Benchmark of the reference gearbox: wall time per simulated second and force evaluations
//! per simulated second, for the linear acceleration method at its default step.
//!
//! `cargo bench -p rattle-model --bench reference`

use criterion::{Criterion, criterion_group, criterion_main};
use model::{reference_config, simulate};
use std::hint::black_box;
use std::time::Instant;

/// Simulated time of one benchmark iteration, s.
const SIMULATED: f64 = 0.05;

fn gearbox() -> model::Gearbox {
    let mut c = reference_config();
    c.simulation.duration_s = SIMULATED;
    c.simulation.discard_s = 0.01;
    c.validate().unwrap()
}

fn bench(c: &mut Criterion) {
    let g = gearbox();
    // One run outside criterion to print the figures per simulated second.
    let start = Instant::now();
    let r = simulate(&g).unwrap();
    let wall = start.elapsed().as_secs_f64();
    println!(
        "reference gearbox, newmark (step {:.1e} s): {:.3} s wall per simulated s, {:.3e} force \
         evaluations per simulated s, {:.3e} steps per simulated s",
        g.config().simulation.step_s,
        wall / SIMULATED,
        r.solver.force_evaluations as f64 / SIMULATED,
        r.solver.steps as f64 / SIMULATED,
    );
    let mut group = c.benchmark_group("reference_gearbox");
    group.sample_size(10);
    group.bench_function("newmark_50ms", |b| {
        b.iter(|| simulate(black_box(&g)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
