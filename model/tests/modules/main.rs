//! The tests of single modules of the model (spectra, maps, levels, orders, the resampler,
//! the eigen-solver, the metrics, the DOP853 tableau, ...), through the crate's public API:
//! one file here per module of `model/src`. They were unit tests inside the modules; as one
//! integration test the model's library is compiled once for the test build instead of
//! twice (`[lib] test = false` in `model/Cargo.toml`; `docs/performance.md`, "Test time").

mod analysis;
mod dop853;
mod eigen;
mod envelope;
mod levels;
mod math;
mod metrics;
mod orders;
mod ranges;
mod resample;
mod spectrum;
mod timefreq;
mod whole;
