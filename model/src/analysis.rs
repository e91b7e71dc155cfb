//! What an NVH engineer reads from a run: amplitude spectra with their peaks, and
//! time-frequency maps, computed from the sampled time histories.
//!
//! - Spectra (paper Fig. 5): one-sided amplitude spectra of the shaft displacements `x1, y1,
//!   x2, y2`, of every bearing force (the force passed to the housing) and of the wheel
//!   angular accelerations, over the whole recorded window as one Hann-windowed segment
//!   (resolution = 1 / recorded time). Conventions are those of [`crate::spectrum`]: mean
//!   removed, amplitude-normalised so a sine of amplitude A reads A. Peaks are found on the
//!   full-resolution spectra, and so are the resonances of the firing comb
//!   ([`crate::orders::group_resonances`]); the spectra in the result are max-pooled to at
//!   most [`MAX_SPECTRUM_POINTS`] points.
//! - Time-frequency maps (as the paper's wavelets of the housing response, Fig. 7): short-time
//!   FFT of the shaft accelerations and of the first bearing of each shaft, up to
//!   [`MAX_MAP_FREQUENCY_HZ`], pooled to at most 128 x 128 cells.

use crate::orders::{MAX_RESONANCES, Resonance, group_resonances};
use crate::spectrum::{Peak, PeakOptions, Spectra, SpectrumSettings, spectra};
use crate::timefreq::{StftSettings, TimeFrequencyMap, stft};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Sampled time histories after the transient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeHistories {
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Sample times, s (from the end of the transient).
    pub time_s: Vec<f64>,
    /// Channels by name, each as long as `time_s`.
    pub channels: BTreeMap<String, Vec<f64>>,
    /// Unit of each channel.
    pub units: BTreeMap<String, String>,
}

/// Largest number of points per spectrum channel in the result.
pub const MAX_SPECTRUM_POINTS: usize = 8192;
/// Highest frequency of the time-frequency maps, Hz (the paper's range of interest).
pub const MAX_MAP_FREQUENCY_HZ: f64 = 3000.0;

/// Spectra, peaks and maps of a run.
#[derive(Debug, Clone, Default)]
pub struct Analysis {
    /// Spectra for plotting.
    pub spectra: Spectra,
    /// Peaks per spectrum channel, largest first.
    pub peaks: BTreeMap<String, Vec<Peak>>,
    /// The firing comb of each spectrum grouped into resonances, strongest first
    /// ([`crate::orders::group_resonances`]).
    pub resonances: BTreeMap<String, Vec<Resonance>>,
    /// Time-frequency maps per channel.
    pub time_frequency: BTreeMap<String, TimeFrequencyMap>,
    /// What could not be computed (too short a record).
    pub warnings: Vec<String>,
}

/// Whether a time-history channel gets a spectrum.
pub fn is_spectrum_channel(name: &str) -> bool {
    matches!(name, "x1" | "y1" | "x2" | "y2")
        || name.starts_with("bearing_")
        || (name.starts_with("accel_phi_"))
}

/// Computes spectra, peaks, and the maps of the shaft accelerations and `map_channels`; with
/// `comb` (engine and firing frequency, Hz), the resonances of the firing comb too.
pub fn analyse(
    histories: &TimeHistories,
    map_channels: &[String],
    comb: Option<(f64, f64)>,
) -> Analysis {
    let mut out = Analysis::default();
    let fs = histories.sample_rate_hz;
    let n = histories.time_s.len();
    if n < 16 {
        out.warnings.push(format!(
            "no spectra: the recorded window has {n} samples, at least 16 are needed"
        ));
        return out;
    }
    let channels = histories
        .channels
        .iter()
        .filter(|(name, _)| is_spectrum_channel(name))
        .map(|(name, x)| (name.clone(), x.as_slice()));
    match spectra(fs, channels, &SpectrumSettings::default()) {
        Ok(full) => {
            out.peaks = full.peaks(&PeakOptions::default());
            if let Some((engine_hz, firing_hz)) = comb {
                out.resonances = full
                    .channels
                    .iter()
                    .map(|(name, a)| {
                        let r = group_resonances(
                            &full.frequency_hz,
                            a,
                            engine_hz,
                            firing_hz,
                            MAX_RESONANCES,
                        );
                        (name.clone(), r)
                    })
                    .collect();
            }
            out.spectra = full.decimated(MAX_SPECTRUM_POINTS, f64::INFINITY);
        }
        Err(e) => out.warnings.push(format!("no spectra: {e}")),
    }
    let window_len = (n / 4).next_power_of_two().clamp(16, 512).min(n);
    let settings = StftSettings {
        window_len,
        hop: (window_len / 4).max(1),
        max_frequency_hz: Some(MAX_MAP_FREQUENCY_HZ.min(fs / 2.0)),
        max_times: 128,
        max_frequencies: 128,
    };
    let shafts = ["accel_x1", "accel_y1", "accel_x2", "accel_y2"].map(String::from);
    for name in shafts.iter().chain(map_channels) {
        let Some(x) = histories.channels.get(name) else {
            continue;
        };
        match stft(x, fs, &settings) {
            Ok(map) => {
                out.time_frequency.insert(name.clone(), map);
            }
            Err(e) => out
                .warnings
                .push(format!("no time-frequency map of {name}: {e}")),
        }
    }
    out
}
