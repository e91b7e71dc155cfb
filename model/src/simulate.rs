//! A run of the gearbox: integrate, sample the time histories after the transient, and
//! accumulate the metrics.

use crate::Gearbox;
use crate::analysis::analyse;
use crate::config::{IntegratorKind, MeshId};
use crate::error::SimulationError;
use crate::integrate::adaptive::{self, AdaptiveSettings, PairKind};
use crate::integrate::newmark::{self, NewmarkSettings};
use crate::integrate::{SolverStats, Step, StepObserver};
use crate::math::cos;
use crate::metrics::{GearData, Impact, Metrics, MetricsAccumulator};
use crate::modal::{FilmSource, ModalResult, modal, modal_with};
use crate::orders::{EngineOrders, FiringSource, Resonance, engine_orders, firing_order};
use crate::spectrum::{Peak, Spectra};
use crate::system::{DOF_NAMES, Dynamics, Evaluation, GEARBOX_DOF, System};
use crate::timefreq::TimeFrequencyMap;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::ops::ControlFlow;

/// Version of the model: results of the same configuration under the same version are equal.
pub const MODEL_VERSION: &str = concat!("rattle-model ", env!("CARGO_PKG_VERSION"));

pub use crate::analysis::TimeHistories;

/// Fixed geometry of one pair, reported with the result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshSummary {
    /// Transverse contact ratio.
    pub transverse_contact_ratio: f64,
    /// Overlap ratio.
    pub overlap_ratio: f64,
    /// Working transverse pressure angle, deg.
    pub working_pressure_angle_deg: f64,
    /// Base helix angle, deg.
    pub base_helix_angle_deg: f64,
    /// Base radii of pinion and wheel, m.
    pub base_radii_m: [f64; 2],
    /// Mesh frequency at the mean input speed, Hz.
    pub mesh_frequency_hz: f64,
}

/// The result of `rattle simulate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationResult {
    /// Model version that produced it.
    pub model_version: String,
    /// Rattle metrics.
    pub metrics: Metrics,
    /// Time histories after the transient.
    pub time_histories: TimeHistories,
    /// Integrator counters.
    pub solver: SolverStats,
    /// Per-pair geometry.
    pub geometry: BTreeMap<MeshId, MeshSummary>,
    /// One-sided amplitude spectra (see [`crate::analysis`]).
    pub spectra: Spectra,
    /// The same spectra at full resolution, for the files of a stored run (the service's
    /// `*.spectra.parquet`); not part of the JSON document, whose `spectra` are the pooled
    /// ones above.
    #[serde(skip)]
    pub full_spectra: Spectra,
    /// The largest peaks of each spectrum channel.
    pub peaks: BTreeMap<String, Vec<Peak>>,
    /// The order axis: engine speed, firing order and harmonics, mesh orders
    /// ([`crate::orders`]).
    #[serde(default)]
    pub orders: Option<EngineOrders>,
    /// The firing comb of each spectrum grouped into resonances, strongest first.
    #[serde(default)]
    pub resonances: BTreeMap<String, Vec<Resonance>>,
    /// Every impact counted by the metrics, in time order ([`crate::metrics::Impact`]).
    #[serde(default)]
    pub impacts: Vec<Impact>,
    /// Time-frequency maps of the shaft accelerations and the first bearing of each shaft.
    pub time_frequency: BTreeMap<String, TimeFrequencyMap>,
    /// Linearised modes with the configured reference film (`modal.reference_film`).
    pub modal: Option<ModalResult>,
    /// Linearised modes with each film's time-mean stiffness over this run.
    pub modal_run_mean: Option<ModalResult>,
    /// What could not be computed, and why.
    pub warnings: Vec<String>,
}

impl SimulationResult {
    /// The largest of the reported peaks of spectrum `channel` strictly inside `band` (Hz).
    pub fn largest_peak(&self, channel: &str, band: (f64, f64)) -> Option<&Peak> {
        self.peaks
            .get(channel)?
            .iter()
            .filter(|p| p.frequency_hz > band.0 && p.frequency_hz < band.1)
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
    }

    /// Largest absolute differences from `other` over the time-history samples both have, m:
    /// (along the lines of action: every film; laterally: x1, y1, x2, y2). For comparing
    /// trajectories of two integrations of the same configuration.
    pub fn max_trajectory_difference(&self, other: &SimulationResult) -> (f64, f64) {
        let (mut line_of_action, mut lateral) = (0.0f64, 0.0f64);
        for (name, x) in &self.time_histories.channels {
            let Some(y) = other.time_histories.channels.get(name) else {
                continue;
            };
            let d = x
                .iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            if name.starts_with("film_") {
                line_of_action = line_of_action.max(d);
            } else if ["x1", "y1", "x2", "y2"].contains(&name.as_str()) {
                lateral = lateral.max(d);
            }
        }
        (line_of_action, lateral)
    }
}

/// The fixed data the metrics need of each gear. The rattle ratio (MODEL.md 7) compares the
/// inertia torque of the wheel at the largest input acceleration over [t0, t1], carried
/// through the kinematic chain to the wheel's pinion, with the drag the wheel carries
/// ([`System::carried_drag_torques`]: the 1st wheel also drives the reverse wheel).
pub fn gear_data(system: &System<GEARBOX_DOF>, t0: f64, t1: f64) -> Vec<GearData> {
    let mass = system.mass();
    let omega_in = system.excitation().mean_speed();
    let alpha_in = system.excitation().max_abs_accel(t0, t1);
    let drags = system.carried_drag_torques();
    system
        .meshes()
        .iter()
        .zip(system.nominal_speeds())
        .zip(drags)
        .map(|((m, (_, omega_w)), drag)| {
            // The pinion's acceleration per input acceleration times the mesh ratio.
            let wheel_per_input = omega_w / omega_in;
            let inertia = mass[m.wheel()];
            GearData {
                id: m.id,
                wheel: m.wheel(),
                inertia,
                base_radius_wheel: m.contact().geometry().base_radius.1,
                cos_beta_b: cos(m.contact().geometry().beta_b),
                drag_torque: drag,
                rattle_ratio: (drag > 0.0).then(|| inertia * wheel_per_input * alpha_in / drag),
            }
        })
        .collect()
}

/// Most accepted steps between two progress reports (about a millisecond of computation at
/// the smallest steps).
const PROGRESS_STEPS: u32 = 256;

/// What every run of the gearbox keeps at its accepted steps: the output samples the step
/// reaches (sample k at `discard_s + k x (1 / sample_rate_hz)`, k below
/// [`SimulationConfig::output_samples`](crate::config::SimulationConfig::output_samples)) and
/// the rattle metrics. Shared by [`simulate_with`] and the ensemble's statistics
/// (`crate::ensemble`), so that both sample and measure a run alike.
pub(crate) struct RunRecord<'a> {
    system: &'a System<GEARBOX_DOF>,
    discard: f64,
    t_end: f64,
    sample_dt: f64,
    next_sample: usize,
    sample_count: usize,
    metrics: MetricsAccumulator,
}

impl<'a> RunRecord<'a> {
    /// The record of a run of `system` with the simulation and physics settings of `gearbox`.
    pub(crate) fn new(system: &'a System<GEARBOX_DOF>, gearbox: &Gearbox) -> RunRecord<'a> {
        let cfg = gearbox.config();
        let sim = &cfg.simulation;
        RunRecord {
            system,
            discard: sim.discard_s,
            t_end: sim.duration_s,
            sample_dt: 1.0 / sim.sample_rate_hz,
            next_sample: 0,
            sample_count: sim.output_samples() as usize,
            metrics: MetricsAccumulator::new(
                gear_data(system, sim.discard_s, sim.duration_s),
                cfg.physics.impact_level_um * 1e-6,
                cfg.physics.rearm_level_um * 1e-6,
            ),
        }
    }

    /// Output samples per channel.
    pub(crate) fn sample_count(&self) -> usize {
        self.sample_count
    }

    /// Time of output sample `k`, s from the start of the run.
    pub(crate) fn sample_time(&self, k: usize) -> f64 {
        self.discard + k as f64 * self.sample_dt
    }

    /// At an accepted step: `sample(t)` at each output sample time up to the step's end not
    /// yet taken, in order; then the step's metrics.
    pub(crate) fn accepted_step(
        &mut self,
        step: &Step<'_, GEARBOX_DOF>,
        eval: &Evaluation<GEARBOX_DOF>,
        mut sample: impl FnMut(f64),
    ) {
        while self.next_sample < self.sample_count {
            let t = self.sample_time(self.next_sample);
            if t > step.next.t {
                break;
            }
            sample(t);
            self.next_sample += 1;
        }
        let floor = self.system.film_floor();
        self.metrics
            .accepted_step(self.discard, step.prev, step.next, eval, floor);
    }

    /// The metrics over the kept time, per engine cycle (two crank revolutions).
    pub(crate) fn metrics(&self) -> Metrics {
        let engine_cycles =
            (self.t_end - self.discard) * self.system.excitation().mean_speed() / (4.0 * PI);
        self.metrics.finish(engine_cycles)
    }

    /// The impacts found, in time order.
    pub(crate) fn impacts(&self) -> Vec<Impact> {
        self.metrics.impacts()
    }
}

/// The samples of the time histories, in the channel order of [`Recorder::channel_names`].
struct Samples<'a> {
    system: &'a System<GEARBOX_DOF>,
    discard: f64,
    time: Vec<f64>,
    channels: Vec<Vec<f64>>,
    scratch: Evaluation<GEARBOX_DOF>,
}

struct Recorder<'a, F: FnMut(f64) -> ControlFlow<()>> {
    run: RunRecord<'a>,
    samples: Samples<'a>,
    progress: F,
    next_progress: f64,
    steps_since_progress: u32,
}

impl<F: FnMut(f64) -> ControlFlow<()>> Recorder<'_, F> {
    fn channel_names(system: &System<GEARBOX_DOF>) -> Vec<(String, &'static str)> {
        let mut names: Vec<String> = DOF_NAMES.iter().map(|n| n.to_string()).collect();
        names.extend(DOF_NAMES.iter().map(|n| format!("accel_{n}")));
        for id in MeshId::ALL {
            for flank in ["drive", "coast"] {
                names.push(format!("film_{id}_{flank}"));
            }
        }
        for id in MeshId::ALL {
            for flank in ["drive", "coast"] {
                names.push(format!("load_{id}_{flank}"));
            }
        }
        for b in system.bearing_names() {
            names.push(format!("bearing_{b}"));
        }
        names.push("speed_in".to_string());
        names
            .into_iter()
            .map(|name| {
                let unit = channel_unit(&name).unwrap_or_default();
                (name, unit)
            })
            .collect()
    }
}

/// The SI unit of the time-history channel `name` (and of its spectrum): angles in rad, the
/// shafts' lateral coordinates and the films in m, their second derivatives in rad/s^2 and
/// m/s^2, film loads and bearing forces in N, the input speed in rad/s; `None` for a name
/// that is not a channel's. The one rule by which a run's channels get their units (and the
/// units of tables written before they carried them).
pub fn channel_unit(name: &str) -> Option<&'static str> {
    let angle_or_length = |dof: &str| DOF_NAMES.contains(&dof).then_some(dof.starts_with("phi"));
    if let Some(dof) = name.strip_prefix("accel_") {
        return angle_or_length(dof).map(|angle| if angle { "rad/s^2" } else { "m/s^2" });
    }
    if let Some(angle) = angle_or_length(name) {
        return Some(if angle { "rad" } else { "m" });
    }
    if name.starts_with("film_") {
        Some("m")
    } else if name.starts_with("load_") || name.starts_with("bearing_") {
        Some("N")
    } else if name == "speed_in" {
        Some("rad/s")
    } else {
        None
    }
}

impl Samples<'_> {
    fn record(&mut self, step: &Step<'_, GEARBOX_DOF>, t: f64) {
        let (q, v, a) = step.interpolate(t);
        self.system.evaluate(t, &q, &v, false, &mut self.scratch);
        let e = &self.scratch;
        let mut c = 0;
        let mut push = |x: f64| {
            self.channels[c].push(x);
            c += 1;
        };
        q.iter().for_each(|&x| push(x));
        a.iter().for_each(|&x| push(x));
        e.films[..e.film_count].iter().for_each(|f| push(f.h));
        e.films[..e.film_count].iter().for_each(|f| push(f.load));
        e.bearing_forces[..e.bearing_count]
            .iter()
            .for_each(|&x| push(x));
        push(e.input.speed);
        self.time.push(t - self.discard);
    }
}

impl<F: FnMut(f64) -> ControlFlow<()>> StepObserver<GEARBOX_DOF> for Recorder<'_, F> {
    fn accepted_step(
        &mut self,
        step: &Step<'_, GEARBOX_DOF>,
        eval: &Evaluation<GEARBOX_DOF>,
    ) -> ControlFlow<()> {
        let samples = &mut self.samples;
        self.run
            .accepted_step(step, eval, |t| samples.record(step, t));
        let next = step.next;
        // Every simulated millisecond, and every PROGRESS_STEPS accepted steps: with tiny
        // steps a millisecond can take seconds, and a caller's time limit or cancel is
        // checked here.
        self.steps_since_progress += 1;
        if next.t >= self.next_progress || self.steps_since_progress >= PROGRESS_STEPS {
            self.next_progress = self.next_progress.max(next.t + 1e-3);
            self.steps_since_progress = 0;
            return (self.progress)(next.t / self.run.t_end);
        }
        ControlFlow::Continue(())
    }
}

/// Runs the gearbox and returns time histories and metrics (spectra and modes come from
/// their own modules). `progress` receives the fraction done (0..1) about every simulated
/// millisecond, and at least every 256 accepted steps; returning `Break` cancels the run.
pub fn simulate_with(
    gearbox: &Gearbox,
    progress: impl FnMut(f64) -> ControlFlow<()>,
) -> Result<SimulationResult, SimulationError> {
    let cfg = gearbox.config();
    let sim = &cfg.simulation;
    let system = System::gearbox(gearbox);
    let (q0, v0) = system.initial_state();
    let t_end = sim.duration_s;
    let run = RunRecord::new(&system, gearbox);
    let sample_count = run.sample_count();
    let names = Recorder::<fn(f64) -> ControlFlow<()>>::channel_names(&system);
    let mut recorder = Recorder {
        run,
        samples: Samples {
            system: &system,
            discard: sim.discard_s,
            time: Vec::with_capacity(sample_count),
            channels: vec![Vec::with_capacity(sample_count); names.len()],
            scratch: Evaluation::default(),
        },
        progress,
        next_progress: 0.0,
        steps_since_progress: 0,
    };
    let solver = match sim.integrator {
        IntegratorKind::Newmark => newmark::integrate(
            &system,
            0.0,
            t_end,
            q0,
            v0,
            &NewmarkSettings::new(sim.step_s, sim.max_film_change),
            &mut recorder,
        )?,
        IntegratorKind::Dopri5 | IntegratorKind::Dop853 => adaptive::integrate(
            &system,
            0.0,
            t_end,
            q0,
            v0,
            &AdaptiveSettings::new(sim.tolerance).with_pair(match sim.integrator {
                IntegratorKind::Dop853 => PairKind::Dop853,
                _ => PairKind::Dopri5,
            }),
            &mut recorder,
        )?,
    };
    let metrics = recorder.run.metrics();
    let impacts = recorder.run.impacts();
    let mut channels = BTreeMap::new();
    let mut units = BTreeMap::new();
    for ((name, unit), values) in names.into_iter().zip(recorder.samples.channels) {
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            return Err(SimulationError::NonFinite {
                time: recorder.run.sample_time(i),
                what: format!("output channel {name}"),
            });
        }
        units.insert(name.clone(), unit.to_string());
        channels.insert(name, values);
    }
    let geometry = mesh_summaries(&system);
    let time_histories = TimeHistories {
        sample_rate_hz: sim.sample_rate_hz,
        time_s: recorder.samples.time,
        channels,
        units,
    };
    let orders = run_orders(cfg, &system, &time_histories, &geometry);
    let analysis = analyse(
        &time_histories,
        &map_channels(cfg),
        Some((orders.engine_frequency_hz, orders.firing_frequency_hz)),
    );
    let mut warnings = analysis.warnings;
    if solver.film_floor_steps > 0 {
        warnings.push(format!(
            "{} accepted steps ended with a film below the floor of {} nm: the loads there were \
             evaluated at the floor (physics.film_floor_nm)",
            solver.film_floor_steps, cfg.physics.film_floor_nm
        ));
    }
    let modal_result = modal(gearbox)
        .map_err(|e| warnings.push(format!("no linearised modes: {e}")))
        .ok();
    let modal_run_mean = modal_with(
        gearbox,
        &FilmSource::Stiffness(run_mean_stiffness(&metrics)),
    )
    .map_err(|e| warnings.push(format!("no run-mean linearised modes: {e}")))
    .ok();
    Ok(SimulationResult {
        model_version: MODEL_VERSION.to_string(),
        metrics,
        time_histories,
        solver,
        geometry,
        spectra: analysis.spectra,
        full_spectra: analysis.full_spectra,
        peaks: analysis.peaks,
        orders: Some(orders),
        resonances: analysis.resonances,
        impacts,
        time_frequency: analysis.time_frequency,
        modal: modal_result,
        modal_run_mean,
        warnings,
    })
}

/// The fixed geometry of every pair, reported with the result.
fn mesh_summaries(system: &System<GEARBOX_DOF>) -> BTreeMap<MeshId, MeshSummary> {
    system
        .meshes()
        .iter()
        .zip(system.nominal_speeds())
        .map(|(m, (pinion_speed, _))| {
            let g = m.contact().geometry();
            (
                m.id,
                MeshSummary {
                    transverse_contact_ratio: g.transverse_contact_ratio(),
                    overlap_ratio: g.overlap_ratio(),
                    working_pressure_angle_deg: g.alpha_wt.to_degrees(),
                    base_helix_angle_deg: g.beta_b.to_degrees(),
                    base_radii_m: [g.base_radius.0, g.base_radius.1],
                    mesh_frequency_hz: g.mesh_frequency_hz(pinion_speed),
                },
            )
        })
        .collect()
}

/// The order axis of a run: the mean input speed, the firing order from the configured
/// orders (Fourier) or the recorded input speed (measured), the mesh orders.
fn run_orders(
    cfg: &crate::config::GearboxConfig,
    system: &System<GEARBOX_DOF>,
    histories: &TimeHistories,
    geometry: &BTreeMap<MeshId, MeshSummary>,
) -> EngineOrders {
    let rpm = system.excitation().mean_speed() * 60.0 / (2.0 * PI);
    let engine_hz = rpm / 60.0;
    let configured: Vec<(f64, f64)>;
    let source = match &cfg.excitation {
        crate::config::ExcitationConfig::Fourier { orders, .. } => {
            configured = orders.iter().map(|o| (o.order, o.amplitude_rpm)).collect();
            FiringSource::Fourier(&configured)
        }
        crate::config::ExcitationConfig::Measured { .. } => FiringSource::Record(
            histories
                .channels
                .get("speed_in")
                .map_or(&[][..], Vec::as_slice),
            histories.sample_rate_hz,
        ),
    };
    let mesh = geometry
        .iter()
        .map(|(id, m)| (*id, m.mesh_frequency_hz))
        .collect();
    engine_orders(
        rpm,
        firing_order(source, engine_hz),
        &mesh,
        histories.sample_rate_hz / 2.0,
    )
}

/// The channels of the time-frequency maps: x and y of the first bearing of each shaft.
fn map_channels(cfg: &crate::config::GearboxConfig) -> Vec<String> {
    [&cfg.output_shafts.shaft_1, &cfg.output_shafts.shaft_2]
        .iter()
        .filter_map(|s| s.bearings.first())
        .flat_map(|b| {
            [
                format!("bearing_{}_x", b.name),
                format!("bearing_{}_y", b.name),
            ]
        })
        .collect()
}

/// Each pair's time-mean film stiffness of the run (drive, coast), N/m: the run-mean
/// linearisation's films.
fn run_mean_stiffness(metrics: &Metrics) -> BTreeMap<MeshId, [f64; 2]> {
    metrics
        .gears
        .iter()
        .map(|(id, g)| {
            (
                *id,
                [
                    g.mean_film_stiffness_drive_n_per_m,
                    g.mean_film_stiffness_coast_n_per_m,
                ],
            )
        })
        .collect()
}

/// [`simulate_with`] without progress reports.
pub fn simulate(gearbox: &Gearbox) -> Result<SimulationResult, SimulationError> {
    simulate_with(gearbox, |_| ControlFlow::Continue(()))
}
