//! Rattle metrics per gear (MODEL.md section 7), accumulated at every accepted step after
//! the transient.
//!
//! An impact on a flank is counted when its film falls below the impact level (default
//! 5 um) after having risen above the re-arm level (default 10 um) since the last impact:
//! counting every local minimum would also count the mesh-frequency ripple of sustained
//! contact. The impact velocity is the largest closing speed of the film along the transverse
//! line of action, |dh/dt| / cos(beta_b), from the crossing of the impact level until the
//! film stops closing; the impact energy is 0.5 (I_w / r_bw^2) v^2. An engine cycle is two
//! crankshaft revolutions (four-stroke), at the mean input speed.
//!
//! The same state machine writes the **impact log** ([`Impact`], one record per counted
//! impact, [`MetricsAccumulator::impacts`]): so the log's count per gear and flank is the
//! metrics' count by construction. A record runs from the crossing of the impact level until
//! the film rises above the impact level again (or the record ends): its smallest film and
//! its largest film load are taken over that span, its approach velocity and energy are the
//! metrics' (the largest closing speed until the film stops closing, and
//! 0.5 m_eq v^2 with m_eq = I_w / r_bw^2, the wheel's inertia reduced to the line of action).

use crate::config::MeshId;
use crate::integrate::StepState;
use crate::system::{Evaluation, FilmState};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Metrics of one idle gear (keyed by its pair).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GearMetrics {
    /// Impacts counted on the drive flank.
    pub impacts_drive: u64,
    /// Impacts counted on the coast flank.
    pub impacts_coast: u64,
    /// Drive-flank impacts per engine cycle.
    pub impacts_per_cycle_drive: f64,
    /// Coast-flank impacts per engine cycle.
    pub impacts_per_cycle_coast: f64,
    /// Mean impact velocity over both flanks, m/s (0 without impacts).
    pub mean_impact_velocity_m_s: f64,
    /// Largest impact velocity, m/s.
    pub max_impact_velocity_m_s: f64,
    /// Mean impact energy, J.
    pub mean_impact_energy_j: f64,
    /// Rattle power: impact energy per second, W.
    pub rattle_power_w: f64,
    /// RMS angular acceleration of the wheel, rad/s^2.
    pub rms_acceleration_rad_s2: f64,
    /// Peak |angular acceleration| of the wheel, rad/s^2.
    pub peak_acceleration_rad_s2: f64,
    /// Smallest drive-flank film, m.
    pub min_film_drive_m: f64,
    /// Smallest coast-flank film, m.
    pub min_film_coast_m: f64,
    /// Time-mean film stiffness of the rolling term on the drive flank, N/m (eq 19 averaged
    /// over the run: the input of the `run_mean` linearisation).
    pub mean_film_stiffness_drive_n_per_m: f64,
    /// Time-mean film stiffness of the rolling term on the coast flank, N/m.
    pub mean_film_stiffness_coast_n_per_m: f64,
    /// Needle-bearing drag torque the wheel carries at its nominal speed, N m: its own, plus
    /// (for the 1st wheel, which carries the reverse pinion) the reverse wheel's reflected
    /// through the reverse mesh.
    pub drag_torque_n_m: f64,
    /// Rattle ratio R = I_w (r_bp / r_bw) max|pinion acceleration| / T_drag; rattle is
    /// expected when R > 1. Absent when there is no drag.
    pub rattle_ratio: Option<f64>,
    /// Whether the gear rattles: at least one impact per engine cycle (both flanks).
    pub rattles: bool,
}

/// Metrics of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Per gear, keyed `1st` .. `6th`, `reverse`.
    pub gears: BTreeMap<MeshId, GearMetrics>,
    /// The gears that rattle, in mesh order.
    pub rattling_gears: Vec<MeshId>,
    /// Engine cycles in the recorded window.
    pub engine_cycles: f64,
    /// Recorded (post-transient) time, s.
    pub recorded_s: f64,
    /// Total rattle power of all gears, W.
    pub total_rattle_power_w: f64,
    /// Accepted steps after the transient that ended with a film below the floor.
    pub film_floor_steps: u64,
}

/// Which flank of a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Flank {
    /// The pinion pushes the wheel forwards.
    Drive,
    /// The other side of the backlash.
    Coast,
}

impl Flank {
    /// `drive` or `coast`.
    pub fn as_str(self) -> &'static str {
        match self {
            Flank::Drive => "drive",
            Flank::Coast => "coast",
        }
    }
}

/// One impact of the log (see the module docs for the definitions).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Impact {
    /// When the film fell below the impact level, s from the start of the record (the time
    /// axis of the time histories), linearly interpolated inside the step.
    pub time_s: f64,
    /// The pair.
    pub gear: MeshId,
    /// The flank.
    pub flank: Flank,
    /// Approach velocity: the largest closing speed along the transverse line of action,
    /// |dh/dt| / cos(beta_b), from the crossing until the film stops closing, m/s.
    pub approach_velocity_m_s: f64,
    /// Impact energy 0.5 (I_w / r_bw^2) v^2, J.
    pub energy_j: f64,
    /// Smallest film from the crossing until the film rises above the impact level, m.
    pub min_film_m: f64,
    /// Largest load of the flank's film over the same span, N.
    pub peak_load_n: f64,
    /// Time spent below the impact level, s.
    pub duration_s: f64,
    /// The record ended before the impact did (its values are those reached until then).
    pub truncated: bool,
}

/// Fixed data of one gear for the metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearData {
    /// Which pair.
    pub id: MeshId,
    /// The wheel's coordinate.
    pub wheel: usize,
    /// Inertia of the wheel's coordinate, kg m^2.
    pub inertia: f64,
    /// Wheel base radius, m.
    pub base_radius_wheel: f64,
    /// cos(beta_b).
    pub cos_beta_b: f64,
    /// Drag torque at the nominal speed, N m.
    pub drag_torque: f64,
    /// Rattle ratio (None without drag).
    pub rattle_ratio: Option<f64>,
}

/// Impact state machine of one flank.
#[derive(Debug, Clone, Copy, Default)]
struct FlankCounter {
    armed: bool,
    in_impact: bool,
    peak_speed: f64,
    impacts: u64,
    speed_sum: f64,
    speed_max: f64,
    energy_sum: f64,
    min_film: f64,
    stiffness_integral: f64,
    /// Rolling stiffness at the end of the last step (NaN before the first).
    last_stiffness: f64,
    /// Film at the end of the last step (NaN before the first).
    last_h: f64,
    /// The log entry of the impact whose film is still below the impact level.
    open: Option<usize>,
}

/// Accumulates the metrics step by step.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    gears: Vec<GearData>,
    flanks: Vec<FlankCounter>,
    accel_sq: Vec<f64>,
    accel_peak: Vec<f64>,
    impact_level: f64,
    rearm_level: f64,
    recorded: f64,
    floor_steps: u64,
    /// Whether the record (after the transient) has begun.
    started: bool,
    /// Every impact counted, in the order counted.
    log: Vec<Impact>,
}

impl MetricsAccumulator {
    /// Counters for `gears`; each flank is armed when the record starts ([`Self::start`]).
    pub fn new(gears: Vec<GearData>, impact_level: f64, rearm_level: f64) -> MetricsAccumulator {
        let n = gears.len();
        MetricsAccumulator {
            flanks: vec![
                FlankCounter {
                    armed: false,
                    min_film: f64::INFINITY,
                    last_stiffness: f64::NAN,
                    last_h: f64::NAN,
                    ..FlankCounter::default()
                };
                2 * n
            ],
            accel_sq: vec![0.0; n],
            accel_peak: vec![0.0; n],
            gears,
            impact_level,
            rearm_level,
            recorded: 0.0,
            floor_steps: 0,
            started: false,
            log: Vec::new(),
        }
    }

    /// Arms the counters from the films at the start of the record (MODEL.md 7 and 10): a
    /// flank is armed only when its film is above the re-arm level, as after a rise above it;
    /// one that starts between the impact and re-arm levels must rise above the re-arm level
    /// before its next fall below the impact level counts.
    pub fn start(&mut self, films: &[FilmState]) {
        for (c, f) in self.flanks.iter_mut().zip(films) {
            c.armed = f.h > self.rearm_level;
        }
    }

    /// Takes an accepted step of an integrator, from `prev` to `next` with `eval` at `next`,
    /// recording only its part after the transient (`discard`, s): starts the record at the
    /// first step that ends after it.
    pub fn accepted_step<const N: usize>(
        &mut self,
        discard: f64,
        prev: &StepState<N>,
        next: &StepState<N>,
        eval: &Evaluation<N>,
        floor: f64,
    ) {
        if next.t <= discard {
            return;
        }
        let films = &eval.films[..eval.film_count];
        if !self.started {
            self.started = true;
            self.start(films);
        }
        self.step(
            next.t - prev.t.max(discard),
            films,
            prev.a.as_slice(),
            next.a.as_slice(),
            floor,
        );
    }

    /// Takes one accepted step of length `dt` ending with `films` and accelerations
    /// `a_prev`, `a_next` of the coordinates.
    pub fn step(
        &mut self,
        dt: f64,
        films: &[FilmState],
        a_prev: &[f64],
        a_next: &[f64],
        floor: f64,
    ) {
        self.recorded += dt;
        let now = self.recorded;
        if films.iter().any(|f| f.h < floor) {
            self.floor_steps += 1;
        }
        for (g, gear) in self.gears.iter().enumerate() {
            let (a0, a1) = (a_prev[gear.wheel], a_next[gear.wheel]);
            // Exact integral of the square of the linear acceleration over the step.
            self.accel_sq[g] += dt * (a0 * a0 + a0 * a1 + a1 * a1) / 3.0;
            self.accel_peak[g] = self.accel_peak[g].max(a1.abs());
            let energy_per_v2 =
                0.5 * gear.inertia / (gear.base_radius_wheel * gear.base_radius_wheel);
            for k in 0..2 {
                let c = &mut self.flanks[2 * g + k];
                let f = films[2 * g + k];
                c.min_film = c.min_film.min(f.h);
                // Trapezoidal rule over the step: the right-end rectangle rule biased the
                // time mean low by up to 1.6 % at tol 1e-6 (shorter steps end nearer the
                // stiffness peaks of the impacts; docs/model.md, issue 14 item 5).
                let start = if c.last_stiffness.is_nan() {
                    f.rolling_stiffness
                } else {
                    c.last_stiffness
                };
                c.stiffness_integral += 0.5 * (start + f.rolling_stiffness) * dt;
                c.last_stiffness = f.rolling_stiffness;
                let closing = (-f.h_dot).max(0.0) / gear.cos_beta_b;
                if c.armed && f.h < self.impact_level {
                    c.armed = false;
                    c.in_impact = true;
                    c.impacts += 1;
                    c.peak_speed = closing;
                    // The crossing of the impact level, linear inside the step.
                    let back = if c.last_h > f.h {
                        dt * ((self.impact_level - f.h) / (c.last_h - f.h)).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    c.open = Some(self.log.len());
                    self.log.push(Impact {
                        time_s: now - back,
                        gear: gear.id,
                        flank: if k == 0 { Flank::Drive } else { Flank::Coast },
                        approach_velocity_m_s: closing,
                        energy_j: energy_per_v2 * closing * closing,
                        min_film_m: f.h,
                        peak_load_n: f.load,
                        duration_s: back,
                        truncated: true,
                    });
                }
                if c.in_impact {
                    c.peak_speed = c.peak_speed.max(closing);
                    if f.h_dot >= 0.0 {
                        c.in_impact = false;
                        c.speed_sum += c.peak_speed;
                        c.speed_max = c.speed_max.max(c.peak_speed);
                        c.energy_sum += energy_per_v2 * c.peak_speed * c.peak_speed;
                    }
                }
                if let Some(i) = c.open {
                    let entry = &mut self.log[i];
                    entry.min_film_m = entry.min_film_m.min(f.h);
                    entry.peak_load_n = entry.peak_load_n.max(f.load);
                    entry.approach_velocity_m_s = c.peak_speed;
                    entry.energy_j = energy_per_v2 * c.peak_speed * c.peak_speed;
                    entry.duration_s = now - entry.time_s;
                    if f.h >= self.impact_level && !c.in_impact {
                        entry.truncated = false;
                        c.open = None;
                    }
                }
                c.last_h = f.h;
                if !c.armed && !c.in_impact && f.h > self.rearm_level {
                    c.armed = true;
                }
            }
        }
    }

    /// The impact log: every impact counted, in time order; one whose film was still below the impact level when the record ended is
    /// marked `truncated`.
    pub fn impacts(&self) -> Vec<Impact> {
        let mut log = self.log.clone();
        log.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        log
    }

    /// The metrics, with `engine_cycles` in the recorded window.
    pub fn finish(&self, engine_cycles: f64) -> Metrics {
        let mut gears = BTreeMap::new();
        let mut rattling = Vec::new();
        let mut total_power = 0.0;
        let t = self.recorded.max(f64::MIN_POSITIVE);
        let cycles = engine_cycles.max(f64::MIN_POSITIVE);
        for (g, gear) in self.gears.iter().enumerate() {
            let (d, c) = (&self.flanks[2 * g], &self.flanks[2 * g + 1]);
            let finished = |f: &FlankCounter| f.impacts - u64::from(f.in_impact);
            let n_done = finished(d) + finished(c);
            let n = d.impacts + c.impacts;
            let mean = |x: f64| if n_done > 0 { x / n_done as f64 } else { 0.0 };
            let power = (d.energy_sum + c.energy_sum) / t;
            total_power += power;
            let rattles = n as f64 / cycles >= 1.0;
            if rattles {
                rattling.push(gear.id);
            }
            gears.insert(
                gear.id,
                GearMetrics {
                    impacts_drive: d.impacts,
                    impacts_coast: c.impacts,
                    impacts_per_cycle_drive: d.impacts as f64 / cycles,
                    impacts_per_cycle_coast: c.impacts as f64 / cycles,
                    mean_impact_velocity_m_s: mean(d.speed_sum + c.speed_sum),
                    max_impact_velocity_m_s: d.speed_max.max(c.speed_max),
                    mean_impact_energy_j: mean(d.energy_sum + c.energy_sum),
                    rattle_power_w: power,
                    rms_acceleration_rad_s2: (self.accel_sq[g] / t).sqrt(),
                    peak_acceleration_rad_s2: self.accel_peak[g],
                    min_film_drive_m: d.min_film,
                    min_film_coast_m: c.min_film,
                    mean_film_stiffness_drive_n_per_m: d.stiffness_integral / t,
                    mean_film_stiffness_coast_n_per_m: c.stiffness_integral / t,
                    drag_torque_n_m: gear.drag_torque,
                    rattle_ratio: gear.rattle_ratio,
                    rattles,
                },
            );
        }
        Metrics {
            gears,
            rattling_gears: rattling,
            engine_cycles,
            recorded_s: self.recorded,
            total_rattle_power_w: total_power,
            film_floor_steps: self.floor_steps,
        }
    }
}
