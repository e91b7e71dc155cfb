//! Engine orders: the order axis, the firing order with its harmonics, the mesh orders, and
//! the grouping of the firing comb of a spectrum into resonances.
//!
//! - **Order** of a frequency: `order = f / (n / 60)`, `n` the mean engine (= input-shaft)
//!   speed in rpm ([`order_of`]); the engine orders of the excitation are relative to the
//!   crankshaft (`docs/model.md`, Excitation).
//! - **Firing order (decision).** The configuration does not say how many cylinders the
//!   engine has; a four-stroke engine of z cylinders fires at order z/2 (2 for the reference
//!   gearbox's 4-cylinder engine, `config::OrderConfig`). For a Fourier excitation the firing
//!   order is the configured order with the largest speed amplitude (the reference gearbox:
//!   order 2 at 28.7 rpm, beside order 4 at 4 rpm); for a measured excitation, the half order
//!   0.5 ... 12 with the largest amplitude in the recorded input speed (`speed_in`); 2 when
//!   neither says (no orders, no record).
//! - **Firing harmonics**: k times the firing order, k = 1, 2, ... up to the spectra's last
//!   frequency (at most [`MAX_HARMONICS`]), labelled by their engine order (`EO2`, `EO4`).
//! - **Mesh orders**: each pair's mesh frequency (teeth x pinion speed) over the engine
//!   frequency. Pairs that mesh at the same frequency (the 4th and 6th share the 38-tooth
//!   input pinion) are one mark labelled with every pair (`4th, 6th`), so labels never sit
//!   on top of each other.
//! - **Resonances** ([`group_resonances`]): the response of a periodically excited gearbox is
//!   a comb of lines at the firing harmonics, and a structural resonance shows as a hump of
//!   several neighbouring lines. Each firing harmonic's slice of the spectrum
//!   (`(k - 1/2) f_f .. (k + 1/2) f_f`) gives its line (the refined largest peak there,
//!   [`crate::spectrum::find_peaks`]). A line is *prominent* when it stands at least
//!   [`RESONANCE_PROMINENCE_DB`] above its local floor, the median of the lines within
//!   [`FLOOR_WINDOW`] harmonics. The prominent local maxima of the lines, largest first, each
//!   claim the unclaimed prominent lines next to them: a resonance is a run of neighbouring
//!   harmonics standing out of the comb. It is reported once, with its band (lowest and
//!   highest line), its power-weighted centre frequency and its strongest line (frequency,
//!   amplitude, harmonic number, engine order), instead of five neighbouring "peaks". (On the
//!   reference run the x1 spectrum's line at 1774 Hz stands 20-27 dB above its neighbours,
//!   which stand 10 dB above the comb further away: one resonance, about 1640-1900 Hz.)

use crate::config::MeshId;
use crate::math::{powf, sin_cos};
use crate::spectrum::{PeakOptions, find_peaks_in_bins};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Most firing harmonics reported.
pub const MAX_HARMONICS: usize = 512;
/// A line belongs to a resonance when it stands this many dB above its local floor.
pub const RESONANCE_PROMINENCE_DB: f64 = 6.0;
/// The local floor of a line is the median of the lines within this many harmonics of it.
pub const FLOOR_WINDOW: usize = 10;
/// Resonances reported per spectrum.
pub const MAX_RESONANCES: usize = 10;

/// The engine order of `frequency_hz` at `engine_speed_rpm`: `f / (n / 60)`.
pub fn order_of(frequency_hz: f64, engine_speed_rpm: f64) -> f64 {
    frequency_hz / (engine_speed_rpm / 60.0)
}

/// A mark on the order axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderMark {
    /// Engine order.
    pub order: f64,
    /// Frequency at the mean engine speed, Hz.
    pub frequency_hz: f64,
    /// The label to draw (`EO2`).
    pub label: String,
}

/// A mesh-order mark: one per distinct mesh frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshOrder {
    /// Engine order of the mesh frequency.
    pub order: f64,
    /// Mesh frequency at the mean engine speed, Hz.
    pub frequency_hz: f64,
    /// The pairs meshing at this frequency, in mesh order.
    pub pairs: Vec<MeshId>,
    /// The label to draw: the pairs joined (`4th, 6th`).
    pub label: String,
}

/// The order axis and its marks for a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineOrders {
    /// Mean engine (= input-shaft) speed, rpm.
    pub engine_speed_rpm: f64,
    /// Engine rotation frequency, Hz (order 1).
    pub engine_frequency_hz: f64,
    /// The firing order (see the module docs).
    pub firing_order: f64,
    /// Where the firing order comes from.
    pub firing_order_source: String,
    /// Firing frequency, Hz.
    pub firing_frequency_hz: f64,
    /// Firing harmonics k = 1, 2, ... up to the spectra's last frequency.
    pub firing_harmonics: Vec<OrderMark>,
    /// Mesh orders, one mark per distinct mesh frequency, ascending.
    pub mesh: Vec<MeshOrder>,
}

/// The firing order and where it comes from (see the module docs).
pub enum FiringSource<'a> {
    /// Configured engine orders with their speed amplitudes (rpm).
    Fourier(&'a [(f64, f64)]),
    /// The recorded input speed (rad/s) at its sample rate (Hz).
    Record(&'a [f64], f64),
}

/// The firing order from `source` and a description of how it was found.
pub fn firing_order(source: FiringSource<'_>, engine_frequency_hz: f64) -> (f64, String) {
    match source {
        FiringSource::Fourier(orders) => orders
            .iter()
            .filter(|(o, a)| *o > 0.0 && a.abs() > 0.0)
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()).then(b.0.total_cmp(&a.0)))
            .map(|&(o, _)| {
                (
                    o,
                    "the configured engine order of largest amplitude".to_string(),
                )
            }),
        FiringSource::Record(speed, fs) if speed.len() >= 16 && fs > 0.0 => {
            let n = speed.len() as f64;
            let mean = speed.iter().sum::<f64>() / n;
            let amplitude = |order: f64| {
                let w = 2.0 * std::f64::consts::PI * order * engine_frequency_hz / fs;
                let (mut re, mut im) = (0.0, 0.0);
                for (i, &x) in speed.iter().enumerate() {
                    let (s, c) = sin_cos(w * i as f64);
                    re += (x - mean) * c;
                    im += (x - mean) * s;
                }
                (re * re + im * im).sqrt()
            };
            (1..=24)
                .map(|h| 0.5 * f64::from(h))
                .map(|o| (o, amplitude(o)))
                .filter(|(_, a)| *a > 0.0)
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(o, _)| {
                    (
                        o,
                        "the largest half order of the recorded input speed".into(),
                    )
                })
        }
        FiringSource::Record(..) => None,
    }
    .unwrap_or((
        2.0,
        "the default of a four-stroke 4-cylinder engine (no excitation order found)".into(),
    ))
}

/// The order axis of a run at `engine_speed_rpm`, with the firing order from `firing`, the
/// firing harmonics up to `max_frequency_hz`, and the mesh orders of `mesh_frequency_hz`.
pub fn engine_orders(
    engine_speed_rpm: f64,
    firing: (f64, String),
    mesh_frequency_hz: &BTreeMap<MeshId, f64>,
    max_frequency_hz: f64,
) -> EngineOrders {
    let engine_hz = engine_speed_rpm / 60.0;
    let (firing_order, firing_order_source) = firing;
    let firing_hz = firing_order * engine_hz;
    let firing_harmonics = (1..=MAX_HARMONICS)
        .map(|k| k as f64 * firing_order)
        .take_while(|o| o * engine_hz <= max_frequency_hz)
        .map(|order| OrderMark {
            order,
            frequency_hz: order * engine_hz,
            label: format!("EO{}", trim(order)),
        })
        .collect();
    // One mark per distinct mesh frequency (equal within 1e-9 relative).
    let mut by_frequency: Vec<(f64, Vec<MeshId>)> = Vec::new();
    for id in MeshId::ALL {
        let Some(&f) = mesh_frequency_hz.get(&id) else {
            continue;
        };
        match by_frequency
            .iter_mut()
            .find(|(g, _)| (g - f).abs() <= 1e-9 * f.abs())
        {
            Some((_, pairs)) => pairs.push(id),
            None => by_frequency.push((f, vec![id])),
        }
    }
    by_frequency.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mesh = by_frequency
        .into_iter()
        .map(|(f, pairs)| MeshOrder {
            order: f / engine_hz,
            frequency_hz: f,
            label: pairs
                .iter()
                .map(|p| p.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            pairs,
        })
        .collect();
    EngineOrders {
        engine_speed_rpm,
        engine_frequency_hz: engine_hz,
        firing_order,
        firing_order_source,
        firing_frequency_hz: firing_hz,
        firing_harmonics,
        mesh,
    }
}

/// `x` without trailing zeros (2 -> "2", 6.5 -> "6.5").
fn trim(x: f64) -> String {
    let s = format!("{:.3}", x);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// One line of the firing comb.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CombLine {
    /// Harmonic number k of the firing frequency.
    pub harmonic: usize,
    /// Engine order of the refined frequency.
    pub order: f64,
    /// Refined frequency, Hz.
    pub frequency_hz: f64,
    /// Refined amplitude, in the signal's unit (peak).
    pub amplitude: f64,
}

/// A resonance: neighbouring firing harmonics on one hump of the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Resonance {
    /// Power-weighted mean frequency of its lines, Hz.
    pub centre_hz: f64,
    /// Frequencies of its lowest and highest lines, Hz.
    pub band_hz: [f64; 2],
    /// How many lines it holds.
    pub lines: usize,
    /// Its strongest line.
    pub strongest: CombLine,
}

/// The resonances of a full-resolution Hann amplitude spectrum under a firing comb of
/// `firing_hz` at engine frequency `engine_hz` (see the module docs), strongest first, at
/// most `max`. Empty when the comb is not resolved (firing frequency below 4 bins).
pub fn group_resonances(
    frequency_hz: &[f64],
    amplitude: &[f64],
    engine_hz: f64,
    firing_hz: f64,
    max: usize,
) -> Vec<Resonance> {
    let n = frequency_hz.len().min(amplitude.len());
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if n < 3 || !positive(firing_hz) || !positive(engine_hz) {
        return Vec::new();
    }
    let df = frequency_hz[1] - frequency_hz[0];
    if firing_hz < 4.0 * df {
        return Vec::new();
    }
    let last = frequency_hz[n - 1];
    let lines: Vec<CombLine> = (1..)
        .take_while(|&k| (k as f64 + 0.5) * firing_hz <= last)
        .map(|k| {
            let centre = k as f64 * firing_hz;
            let (lo, hi) = (centre - 0.5 * firing_hz, centre + 0.5 * firing_hz);
            let options = PeakOptions {
                max_peaks: 1,
                min_separation_hz: 0.0,
                frequency_range_hz: Some((lo, hi)),
            };
            // Only the bins of this line's window: the same peaks as over the whole axis,
            // without scanning it once per harmonic.
            let bin = |f: f64| ((f - frequency_hz[0]) / df).max(0.0);
            let bins = (bin(lo).floor() as usize)..(bin(hi).ceil() as usize + 1);
            let peak = find_peaks_in_bins(frequency_hz, amplitude, bins, &options);
            let (f, a) = match peak.first() {
                Some(p) => (p.frequency_hz, p.amplitude),
                None => (centre, 0.0),
            };
            CombLine {
                harmonic: k,
                order: f / engine_hz,
                frequency_hz: f,
                amplitude: a,
            }
        })
        .collect();
    let m = lines.len();
    // The local floor of each line: the median of the lines within FLOOR_WINDOW of it.
    let floor: Vec<f64> = (0..m)
        .map(|i| {
            let (lo, hi) = (
                i.saturating_sub(FLOOR_WINDOW),
                (i + FLOOR_WINDOW).min(m - 1),
            );
            let mut w: Vec<f64> = lines[lo..=hi].iter().map(|l| l.amplitude).collect();
            w.sort_by(f64::total_cmp);
            w[w.len() / 2]
        })
        .collect();
    let above = powf(10.0, RESONANCE_PROMINENCE_DB / 20.0);
    let prominent = |i: usize| lines[i].amplitude >= above * floor[i] && lines[i].amplitude > 0.0;
    let mut claimed = vec![false; m];
    let mut maxima: Vec<usize> = (0..m)
        .filter(|&i| {
            let a = lines[i].amplitude;
            prominent(i)
                && (i == 0 || lines[i - 1].amplitude < a)
                && (i + 1 == m || lines[i + 1].amplitude <= a)
        })
        .collect();
    maxima.sort_by(|&a, &b| lines[b].amplitude.total_cmp(&lines[a].amplitude));
    let mut out = Vec::new();
    for i in maxima {
        if claimed[i] {
            continue;
        }
        let (mut lo, mut hi) = (i, i);
        while lo > 0 && !claimed[lo - 1] && prominent(lo - 1) {
            lo -= 1;
        }
        while hi + 1 < m && !claimed[hi + 1] && prominent(hi + 1) {
            hi += 1;
        }
        claimed[lo..=hi].iter_mut().for_each(|c| *c = true);
        let members = &lines[lo..=hi];
        let power: f64 = members.iter().map(|l| l.amplitude * l.amplitude).sum();
        let centre = members
            .iter()
            .map(|l| l.frequency_hz * l.amplitude * l.amplitude)
            .sum::<f64>()
            / power;
        out.push(Resonance {
            centre_hz: centre,
            band_hz: [
                members[0].frequency_hz,
                members[members.len() - 1].frequency_hz,
            ],
            lines: members.len(),
            strongest: lines[i],
        });
        if out.len() == max {
            break;
        }
    }
    out
}
