//! Errors of a run. Configuration problems are [`crate::config::ValidationErrors`]; these are
//! the ways a valid configuration can still fail to integrate.

/// Why a simulation stopped without a result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The step control needed a step smaller than the smallest allowed.
    #[error(
        "the step size fell to {step:.3e} s at t = {time:.6} s (below the smallest allowed, \
         {min_step:.1e} s): {reason}"
    )]
    StepSizeTooSmall {
        /// Simulated time, s.
        time: f64,
        /// The step that was refused, s.
        step: f64,
        /// The smallest allowed step, s.
        min_step: f64,
        /// What forced the step down.
        reason: String,
    },
    /// A value of the state or the forces stopped being a finite number.
    #[error("{what} became non-finite at t = {time:.6} s")]
    NonFinite {
        /// Simulated time, s.
        time: f64,
        /// Which quantity.
        what: String,
    },
    /// The records of a run could not be analysed (too short for a spectrum, for example).
    #[error("the analysis of the run failed: {0}")]
    Analysis(#[from] crate::spectrum::SpectrumError),
    /// The caller asked to stop.
    #[error("cancelled at t = {time:.6} s")]
    Cancelled {
        /// Simulated time, s.
        time: f64,
    },
}
