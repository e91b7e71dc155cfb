//! Cost of the explicit method's unit of work on the reference gearbox, for side-by-side
//! comparisons of two builds on a shared machine (run both binaries alternately and compare
//! the medians):
//!
//! - ns per force evaluation (no tangents) over the accepted states of the first 50 ms, and
//!   with tangents (the linear acceleration method's);
//! - wall time per simulated second of the full default run (1 s, first 0.2 s dropped), with
//!   its solver counters.
//!
//! `cargo run --release -p rattle-model --example eval_cost -- [repeats]`

#[path = "../benches/common/mod.rs"]
mod common;

use model::system::{Dynamics, Evaluation, System};
use model::{reference_gearbox, simulate};
use std::hint::black_box;
use std::time::Instant;

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .map_or(5, |s| s.parse().expect("repeats"));
    let gearbox = reference_gearbox();
    let system = System::gearbox(&gearbox);
    let states = common::accepted_states(&system, 0.05);
    let mut out = Evaluation::default();
    // A fingerprint of the forces and film loads at every state: equal between two builds
    // if and only if their results are bit-identical there.
    let mut fingerprint = 0u64;
    for (t, q, v) in &states {
        system.evaluate(*t, q, v, false, &mut out);
        for x in out.force.iter().chain(out.films.iter().map(|f| &f.load)) {
            fingerprint = fingerprint.rotate_left(7) ^ x.to_bits();
        }
    }
    println!("force fingerprint over the 50 ms states: {fingerprint:016x}");
    for (name, jacobian, rounds) in [("forces", false, 200), ("forces_and_tangents", true, 20)] {
        let per_eval: Vec<f64> = (0..repeats)
            .map(|_| {
                let start = Instant::now();
                for _ in 0..rounds {
                    for (t, q, v) in &states {
                        system.evaluate(*t, q, v, jacobian, &mut out);
                        black_box(&out);
                    }
                }
                start.elapsed().as_secs_f64() * 1e9 / (rounds * states.len()) as f64
            })
            .collect();
        let fastest = per_eval.iter().copied().fold(f64::INFINITY, f64::min);
        println!(
            "{name}: {:.1} ns per evaluation (median of {repeats}, {} states; fastest {fastest:.1} ns)",
            median(per_eval),
            states.len()
        );
    }
    let mut walls = Vec::new();
    let mut solver = None;
    for _ in 0..repeats.div_ceil(2) {
        let start = Instant::now();
        let r = simulate(&gearbox).expect("full run");
        walls.push(start.elapsed().as_secs_f64() / gearbox.config().simulation.duration_s);
        solver = Some(r.solver);
    }
    let s = solver.expect("at least one run");
    println!(
        "full run: {:.4} s wall per simulated s (median of {}), {} steps, {} evaluations, {} rejected",
        median(walls),
        repeats.div_ceil(2),
        s.steps,
        s.force_evaluations,
        s.rejected_steps
    );
}
