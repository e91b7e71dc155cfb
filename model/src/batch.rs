//! Parallel batches of runs: the seed of parameter studies (oil temperatures, backlash,
//! drag, idle speeds). Each configuration is an independent run, so a batch spreads them
//! over a pool of worker threads (rayon's work stealing) with near-linear speed-up; results
//! come back in input order.

use crate::Gearbox;
use crate::error::SimulationError;
use crate::simulate::{SimulationResult, simulate};
use rayon::prelude::*;

/// Runs every gearbox and returns the results in input order. `threads` is the number of
/// worker threads (0: one per core). If a pool of that size cannot be built the batch runs
/// on the calling thread, one run after the other.
pub fn simulate_batch(
    gearboxes: &[Gearbox],
    threads: usize,
) -> Vec<Result<SimulationResult, SimulationError>> {
    let run = || gearboxes.par_iter().map(simulate).collect::<Vec<_>>();
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(run),
        Err(_) => gearboxes.iter().map(simulate).collect(),
    }
}
