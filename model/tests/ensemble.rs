//! Full-run statistics of the default integrator against an ensemble of reference runs from
//! slightly perturbed starts (issue 4; MODEL.md 10: the response is chaotic, so over a full
//! run only statistics can be compared, judged against the spread of such an ensemble).
//!
//! One run is the reference gearbox's full run (1 s, the first 0.2 s dropped). The reference
//! ensemble: Dormand-Prince at tol 1e-8 (100 x tighter than the default) from the nominal
//! start with every wheel displaced by about 1 nm (a different pattern per member). The
//! statistics: per gear and flank impacts per engine cycle and smallest film, per gear RMS
//! angular acceleration, and per lateral coordinate (x1, y1, x2, y2) the RMS and the
//! frequency and amplitude of the largest spectral peak between 1 and 3 kHz.
//!
//! The criterion. Issue 4 asks for every statistic of a default run inside the range of the
//! reference ensemble. For one run that is ill-posed: a run statistically identical to the
//! members falls outside the range of n members with probability 2 / (n + 1), so with 47
//! statistics and 12 members about 7 would be outside for a perfect integrator (the test
//! prints the count for the nominal run). What the criterion is after, that the default
//! integrator does not change the statistics, is tested directly: an ensemble of default
//! runs from their own perturbed starts has, statistic by statistic, the same mean as the
//! reference ensemble within four standard errors (Welch).

use model::integrate::adaptive::{self, AdaptiveSettings};
use model::integrate::{Step, StepObserver, StepState};
use model::metrics::{Metrics, MetricsAccumulator};
use model::reference_gearbox;
use model::simulate::gear_data;
use model::spectrum::{PeakOptions, SpectrumSettings, spectra};
use model::system::{Dynamics, Evaluation, GEARBOX_DOF, System};
use rayon::prelude::*;
use std::ops::ControlFlow;

const DURATION: f64 = 1.0;
const DISCARD: f64 = 0.2;
const RATE: f64 = 12_000.0;
const REFERENCE_MEMBERS: usize = 12;
const DEFAULT_MEMBERS: usize = 6;

/// Samples x1..y2 with the step's interpolant and accumulates the metrics at every step, as
/// `simulate` does.
struct Statistics<'a> {
    system: &'a System<GEARBOX_DOF>,
    next_sample: usize,
    lateral: [Vec<f64>; 4],
    metrics: MetricsAccumulator,
    started: bool,
}

impl StepObserver<GEARBOX_DOF> for Statistics<'_> {
    fn accepted(
        &mut self,
        _: &StepState<GEARBOX_DOF>,
        _: &StepState<GEARBOX_DOF>,
        _: &Evaluation<GEARBOX_DOF>,
    ) -> ControlFlow<()> {
        unreachable!("the adaptive method reports steps with their interpolant")
    }

    fn accepted_step(
        &mut self,
        step: &Step<'_, GEARBOX_DOF>,
        eval: &Evaluation<GEARBOX_DOF>,
    ) -> ControlFlow<()> {
        let (prev, next) = (step.prev, step.next);
        loop {
            let t = DISCARD + self.next_sample as f64 / RATE;
            if t > next.t || t > DURATION {
                break;
            }
            let (q, _, _) = step.interpolate(t);
            for (k, x) in self.lateral.iter_mut().enumerate() {
                x.push(q[7 + k]);
            }
            self.next_sample += 1;
        }
        if next.t > DISCARD {
            let films = &eval.films[..eval.film_count];
            if !self.started {
                self.started = true;
                self.metrics.start(films);
            }
            self.metrics.step(
                next.t - prev.t.max(DISCARD),
                films,
                prev.a.as_slice(),
                next.a.as_slice(),
                self.system.film_floor(),
            );
        }
        ControlFlow::Continue(())
    }
}

/// Named statistics of one run.
fn run(tolerance: f64, member: Option<usize>) -> Vec<(String, f64)> {
    let gearbox = reference_gearbox();
    let system = System::gearbox(&gearbox);
    let (mut q0, v0) = system.initial_state();
    let scale = system.length_scale();
    if let Some(j) = member {
        for i in 0..7 {
            q0[i] += 1e-9 * (1.0 + 7.0 * j as f64 + 3.0 * i as f64).sin() / scale[i];
        }
    }
    let physics = &gearbox.config().physics;
    let mut stats = Statistics {
        system: &system,
        next_sample: 0,
        lateral: Default::default(),
        metrics: MetricsAccumulator::new(
            gear_data(&system, DISCARD, DURATION),
            physics.impact_level_um * 1e-6,
            physics.rearm_level_um * 1e-6,
        ),
        started: false,
    };
    adaptive::integrate(
        &system,
        0.0,
        DURATION,
        q0,
        v0,
        &AdaptiveSettings::new(tolerance),
        &mut stats,
    )
    .unwrap();
    let cycles =
        (DURATION - DISCARD) * system.excitation().mean_speed() / (4.0 * std::f64::consts::PI);
    let metrics: Metrics = stats.metrics.finish(cycles);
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
        out.push((format!("{id} min film drive"), g.min_film_drive_m));
        out.push((format!("{id} min film coast"), g.min_film_coast_m));
        out.push((format!("{id} rms acceleration"), g.rms_acceleration_rad_s2));
    }
    let names = ["x1", "y1", "x2", "y2"];
    let s = spectra(
        RATE,
        names
            .iter()
            .zip(&stats.lateral)
            .map(|(n, x)| (*n, x.as_slice())),
        &SpectrumSettings::default(),
    )
    .unwrap();
    let peaks = s.peaks(&PeakOptions {
        max_peaks: 1,
        min_separation_hz: 50.0,
        frequency_range_hz: Some((1000.0, 3000.0)),
    });
    for (n, x) in names.iter().zip(&stats.lateral) {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let rms = (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / x.len() as f64).sqrt();
        out.push((format!("{n} rms"), rms));
        out.push((format!("{n} peak frequency"), peaks[*n][0].frequency_hz));
        out.push((format!("{n} peak amplitude"), peaks[*n][0].amplitude));
    }
    out
}

/// Mean and sample standard deviation.
fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

#[test]
fn full_run_statistics_of_the_default_integrator_match_the_reference_ensemble() {
    // 12 reference members (tol 1e-8) and 6 default members (tol 1e-6, the default), each
    // from its own perturbed start, plus the default run from the nominal start.
    let cases: Vec<(f64, Option<usize>)> = (0..REFERENCE_MEMBERS)
        .map(|j| (1e-8, Some(j)))
        .chain((0..DEFAULT_MEMBERS).map(|j| (1e-6, Some(100 + j))))
        .chain([(1e-6, None)])
        .collect();
    let runs: Vec<Vec<(String, f64)>> = cases.par_iter().map(|&(t, m)| run(t, m)).collect();
    let (reference, rest) = runs.split_at(REFERENCE_MEMBERS);
    let (defaults, nominal) = rest.split_at(DEFAULT_MEMBERS);
    let nominal = &nominal[0];
    let record_hz = 1.0 / (DURATION - DISCARD);
    let cycles = (DURATION - DISCARD) * 794.4 / 120.0;
    let (mut inside, mut failures) = (0, Vec::new());
    for (k, (name, value)) in nominal.iter().enumerate() {
        let r: Vec<f64> = reference.iter().map(|x| x[k].1).collect();
        let d: Vec<f64> = defaults.iter().map(|x| x[k].1).collect();
        let (lo, hi) = r
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        if (lo..=hi).contains(value) {
            inside += 1;
        }
        let ((mr, sr), (md, sd)) = (mean_sd(&r), mean_sd(&d));
        // Welch: the two ensemble means agree within 4 standard errors of their difference,
        // with a floor for statistics that hardly scatter: the frequency resolution of the
        // record for peak frequencies, one impact per record for impact rates.
        let floor = if name.ends_with("peak frequency") {
            record_hz
        } else if name.contains("impacts/cycle") {
            1.0 / cycles
        } else {
            1e-3 * mr.abs()
        };
        let se = (sr * sr / r.len() as f64 + sd * sd / d.len() as f64).sqrt();
        let allowed = 4.0 * se.max(floor);
        println!(
            "{name:28} nominal {value:11.4e} | reference {mr:11.4e} +- {sr:9.2e} [{lo:11.4e}, {hi:11.4e}] | default {md:11.4e} +- {sd:9.2e}"
        );
        if (md - mr).abs() > allowed {
            failures.push(format!(
                "{name}: default {md:e}, reference {mr:e}, allowed {allowed:e}"
            ));
        }
    }
    println!(
        "nominal default run: {inside} of {} statistics inside the reference ensemble's \
         [min, max] (a further member would be inside with probability {:.2} each)",
        nominal.len(),
        (REFERENCE_MEMBERS as f64 - 1.0) / (REFERENCE_MEMBERS as f64 + 1.0)
    );
    assert!(
        failures.is_empty(),
        "ensemble means disagree: {failures:#?}"
    );
    // Every gear rattles in every run (the reference gearbox's design point).
    for r in &runs {
        for (name, v) in r {
            if name.contains("impacts/cycle") {
                assert!(*v > 0.0, "{name}");
            }
        }
    }
}
