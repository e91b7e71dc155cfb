//! Full-run statistics of a run and their comparison with an ensemble of runs from slightly
//! perturbed starts (issue 4; MODEL.md section 10: the response is chaotic, so over a full
//! run only statistics can be compared, judged against the spread of such an ensemble).
//!
//! The statistics are those engineers read: per gear and flank, impacts per engine cycle, the
//! smallest film and the time-mean film stiffness (the input of the run-mean linearisation);
//! per gear, the RMS angular acceleration; per lateral coordinate (x1, y1,
//! x2, y2), the RMS and the frequency and amplitude of the largest spectral peak between 1
//! and 3 kHz (the shaft modes). They are computed from the adaptive method's steps and
//! continuous extension with the same metrics accumulator and spectrum code as
//! [`crate::simulate`], without the rest of a result (maps, modes, histories of every
//! channel), so that an ensemble of hundreds of runs stays cheap.
//!
//! A member `j` starts from the nominal state with wheel `i` displaced along its line of
//! action by `1 nm * sin(1 + 7 j + 3 i)`: a different pattern per member, each far below the
//! backlash (100 um) and the films (> 25 nm) but far above the integrators' errors per step.

use crate::Gearbox;
use crate::error::SimulationError;
use crate::integrate::adaptive::{self, AdaptiveSettings};
use crate::integrate::{Step, StepObserver};
use crate::math::sin;
use crate::simulate::RunRecord;
use crate::spectrum::{PeakOptions, spectra};
use crate::system::{Dynamics, Evaluation, GEARBOX_DOF, System};
use rayon::prelude::*;
use std::ops::ControlFlow;

/// Size of the start perturbation of an ensemble member, m along each wheel's line of action.
pub const PERTURBATION_M: f64 = 1e-9;

/// Index of x1 in the state (x1, y1, x2, y2 follow).
const LATERAL: usize = 7;

/// Named statistics of one run, in a fixed order.
pub type RunStatistics = Vec<(String, f64)>;

/// Samples x1..y2 with the step's interpolant and accumulates the metrics at every step, as
/// `simulate` does (the same [`RunRecord`]).
struct Statistics<'a> {
    run: RunRecord<'a>,
    lateral: [Vec<f64>; 4],
}

impl StepObserver<GEARBOX_DOF> for Statistics<'_> {
    fn accepted_step(
        &mut self,
        step: &Step<'_, GEARBOX_DOF>,
        eval: &Evaluation<GEARBOX_DOF>,
    ) -> ControlFlow<()> {
        let lateral = &mut self.lateral;
        self.run.accepted_step(step, eval, |t| {
            let (q, _, _) = step.interpolate(t);
            for (k, x) in lateral.iter_mut().enumerate() {
                x.push(q[LATERAL + k]);
            }
        });
        ControlFlow::Continue(())
    }
}

/// The statistics of one run of `gearbox` (its duration, transient and sample rate) with the
/// adaptive method at `tolerance`, from the nominal start (`member: None`) or from the
/// perturbed start of ensemble member `member`.
pub fn run_statistics(
    gearbox: &Gearbox,
    tolerance: f64,
    member: Option<usize>,
) -> Result<RunStatistics, SimulationError> {
    let system = System::gearbox(gearbox);
    let (mut q0, v0) = system.initial_state();
    let scale = system.length_scale();
    if let Some(j) = member {
        for (i, q) in q0.iter_mut().take(LATERAL).enumerate() {
            *q += PERTURBATION_M * sin(1.0 + 7.0 * j as f64 + 3.0 * i as f64) / scale[i];
        }
    }
    let config = gearbox.config();
    let duration = config.simulation.duration_s;
    let mut stats = Statistics {
        run: RunRecord::new(&system, gearbox),
        lateral: Default::default(),
    };
    adaptive::integrate(
        &system,
        0.0,
        duration,
        q0,
        v0,
        &AdaptiveSettings::new(tolerance),
        &mut stats,
    )?;
    let metrics = stats.run.metrics();
    let mut out = Vec::new();
    for (id, g) in &metrics.gears {
        out.push((
            format!("{id} impacts/cycle drive"),
            g.impacts_per_cycle_drive,
        ));
        out.push((
            format!("{id} impacts/cycle coast"),
            g.impacts_per_cycle_coast,
        ));
        out.push((format!("{id} min film drive, m"), g.min_film_drive_m));
        out.push((format!("{id} min film coast, m"), g.min_film_coast_m));
        out.push((
            format!("{id} rms acceleration, rad/s^2"),
            g.rms_acceleration_rad_s2,
        ));
        out.push((
            format!("{id} mean film stiffness drive, N/m"),
            g.mean_film_stiffness_drive_n_per_m,
        ));
        out.push((
            format!("{id} mean film stiffness coast, N/m"),
            g.mean_film_stiffness_coast_n_per_m,
        ));
    }
    let names = ["x1", "y1", "x2", "y2"];
    let s = spectra(
        config.simulation.sample_rate_hz,
        names
            .iter()
            .zip(&stats.lateral)
            .map(|(n, x)| (*n, x.as_slice())),
    )?;
    let peaks = s.peaks(&PeakOptions {
        max_peaks: 1,
        min_separation_hz: 50.0,
        frequency_range_hz: Some((1000.0, 3000.0)),
    });
    for (n, x) in names.iter().zip(&stats.lateral) {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let rms = (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / x.len() as f64).sqrt();
        out.push((format!("{n} rms, m"), rms));
        let peak = peaks.get(*n).and_then(|p| p.first());
        out.push((
            format!("{n} peak frequency, Hz"),
            peak.map_or(f64::NAN, |p| p.frequency_hz),
        ));
        out.push((
            format!("{n} peak amplitude, m"),
            peak.map_or(f64::NAN, |p| p.amplitude),
        ));
    }
    Ok(out)
}

/// The statistics of several runs, in parallel (rayon's global pool), in input order.
pub fn run_many(
    gearbox: &Gearbox,
    runs: &[(f64, Option<usize>)],
) -> Result<Vec<RunStatistics>, SimulationError> {
    runs.par_iter()
        .map(|&(tolerance, member)| run_statistics(gearbox, tolerance, member))
        .collect()
}

/// One statistic of a run against an ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Name, with unit.
    pub name: String,
    /// The run's value.
    pub value: f64,
    /// Smallest and largest value over the ensemble.
    pub range: (f64, f64),
    /// Ensemble mean.
    pub mean: f64,
    /// Ensemble sample standard deviation.
    pub sd: f64,
    /// Whether `value` lies in `range` (ends included).
    pub inside: bool,
}

/// Mean and sample standard deviation.
pub fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

/// Each statistic of `run` against the values of the same statistic over `ensemble`.
pub fn compare(run: &RunStatistics, ensemble: &[RunStatistics]) -> Vec<Comparison> {
    run.iter()
        .enumerate()
        .map(|(k, (name, value))| {
            let values: Vec<f64> = ensemble.iter().map(|m| m[k].1).collect();
            let range = values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            let (mean, sd) = mean_sd(&values);
            Comparison {
                name: name.clone(),
                value: *value,
                range,
                mean,
                sd,
                inside: (range.0..=range.1).contains(value),
            }
        })
        .collect()
}

/// Members an ensemble needs so that a run statistically indistinguishable from its members
/// has every one of `statistics` statistics inside the ensemble's range with probability at
/// least `confidence`: a further exchangeable draw falls outside the range of n draws with
/// probability 2 / (n + 1), so by the union bound n + 1 >= 2 statistics / (1 - confidence).
pub fn members_for(statistics: usize, confidence: f64) -> usize {
    // The small allowance keeps rounding (2 * 2 / (1 - 0.9) = 40.000000000000004) from
    // asking for one member more.
    (2.0 * statistics as f64 / (1.0 - confidence) - 1e-9).ceil() as usize - 1
}
