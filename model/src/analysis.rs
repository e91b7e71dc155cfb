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
//!   FFT of the shaft accelerations and of the first bearing of each shaft, over the range of
//!   the spectra (up to the Nyquist frequency), pooled to at most 128 x 128 cells in the
//!   result; [`fine_map`] is the same map on a finer grid (hop of an eighth of a frame, every
//!   bin), computed on demand from a time history.
//! - Angles about the mean rotation ([`about_mean_rotation`]): a rotation angle minus its
//!   least-squares straight line, so that a wheel's torsional vibration shows instead of the
//!   rising line of its rotation.

use crate::orders::{MAX_RESONANCES, Resonance, group_resonances};
use crate::spectrum::SpectrumError;
use crate::spectrum::{Peak, PeakOptions, Spectra, spectra};
use crate::timefreq::{
    FrequencySpacing, MorletSettings, StftSettings, TimeFrequencyMap, morlet_cwt, stft,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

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

impl TimeHistories {
    /// SHA-256 (hex) of the sampled data: sample rate, times and every channel's values
    /// (little-endian bytes, channels in name order). Equal for two runs exactly when their
    /// data are bit-identical; the service keeps it with every stored run (`data_sha256`)
    /// and checks a recomputed run against it.
    pub fn sha256(&self) -> String {
        use sha2::{Digest, Sha256};
        let mut h = Sha256::new();
        h.update(self.sample_rate_hz.to_le_bytes());
        let mut column = |name: &str, values: &[f64]| {
            h.update(name.as_bytes());
            h.update([0u8]);
            for v in values {
                h.update(v.to_le_bytes());
            }
        };
        column("time_s", &self.time_s);
        for (name, values) in &self.channels {
            column(name, values);
        }
        h.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// Largest number of points per spectrum channel in the result.
pub const MAX_SPECTRUM_POINTS: usize = 8192;
/// Most time columns and frequency rows of a [`fine_map`].
pub const FINE_MAP_CELLS: usize = 1024;

/// Spectra, peaks and maps of a run.
#[derive(Debug, Clone, Default)]
pub struct Analysis {
    /// Spectra for plotting (max-pooled to at most [`MAX_SPECTRUM_POINTS`] per channel).
    pub spectra: Spectra,
    /// The same spectra at full resolution (frequency step 1 / recorded time).
    pub full_spectra: Spectra,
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

/// Fewest samples of a recorded window that gets spectra and maps.
pub const MIN_ANALYSIS_SAMPLES: usize = 16;

/// The spectra of every spectrum channel of `histories` at full resolution (an error for a
/// window of fewer than [`MIN_ANALYSIS_SAMPLES`]).
pub fn full_spectra(histories: &TimeHistories) -> Result<Spectra, SpectrumError> {
    let n = histories.time_s.len();
    if n < MIN_ANALYSIS_SAMPLES {
        return Err(SpectrumError::TooShort {
            what: "the recorded window".into(),
            len: n,
            min: MIN_ANALYSIS_SAMPLES,
        });
    }
    let channels = histories
        .channels
        .iter()
        .filter(|(name, _)| is_spectrum_channel(name))
        .map(|(name, x)| (name.clone(), x.as_slice()));
    spectra(histories.sample_rate_hz, channels)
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
    if n < MIN_ANALYSIS_SAMPLES {
        out.warnings.push(format!(
            "no spectra: the recorded window has {n} samples, at least {MIN_ANALYSIS_SAMPLES} are \
             needed"
        ));
        return out;
    }
    match full_spectra(histories) {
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
            out.full_spectra = full;
        }
        Err(e) => out.warnings.push(format!("no spectra: {e}")),
    }
    let settings = map_settings(n, false);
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

/// The short-time FFT settings of the maps of a record of `n` samples: frames of a
/// quarter of the record rounded up to a power of two, 16 to 512 samples, up to the Nyquist
/// frequency (the range of the spectra). The result's maps (`fine = false`): hop of a quarter
/// frame, pooled to at most 128 x 128 cells; the fine map: hop of an eighth of a frame, at
/// most [`FINE_MAP_CELLS`] along each axis (every bin of a 512-sample frame).
pub fn map_settings(n: usize, fine: bool) -> StftSettings {
    let window_len = (n / 4).next_power_of_two().clamp(16, 512).min(n.max(1));
    let (hop, cells) = if fine {
        ((window_len / 8).max(1), FINE_MAP_CELLS)
    } else {
        ((window_len / 4).max(1), 128)
    };
    StftSettings {
        window_len,
        hop,
        max_frequency_hz: None,
        max_times: cells,
        max_frequencies: cells,
    }
}

/// The fine time-frequency map of `signal` sampled at `fs` ([`map_settings`] with `fine`).
pub fn fine_map(signal: &[f64], fs: f64) -> Result<TimeFrequencyMap, SpectrumError> {
    stft(signal, fs, &map_settings(signal.len(), true))
}

/// Non-dimensional centre frequency `w0` of the Morlet maps ([`morlet_map`]): the wavelet's
/// envelope has a deviation of `w0 / (2 pi f)` s and its filter of `f / w0` Hz.
pub const MORLET_OMEGA0: f64 = 16.0;
/// Lowest row of a Morlet map, Hz (higher for a short record, see [`morlet_settings`]).
pub const MORLET_MIN_FREQUENCY_HZ: f64 = 50.0;
/// Rows (logarithmically spaced) and at most this many time columns of a Morlet map.
pub const MORLET_CELLS: usize = 256;

/// The Morlet settings of the map of a record of `n` samples at `fs` (docs/model.md, "Spectra
/// and maps", says why): `w0` = [`MORLET_OMEGA0`]; [`MORLET_CELLS`] rows with equal ratios
/// from [`MORLET_MIN_FREQUENCY_HZ`], or from the frequency whose envelope deviation is an
/// eighth of the record if that is higher (`w0 / (2 pi f) <= T / 8`: four deviations of the
/// lowest row's wavelet fit in half the record), to `fs / 2 / (1 + 2 / w0)`, where two
/// deviations of the filter above the row reach the Nyquist frequency; at most
/// [`MORLET_CELLS`] time columns.
pub fn morlet_settings(n: usize, fs: f64) -> MorletSettings {
    let w0 = MORLET_OMEGA0;
    let record_s = n as f64 / fs;
    MorletSettings {
        omega0: w0,
        min_frequency_hz: MORLET_MIN_FREQUENCY_HZ.max(8.0 * w0 / (2.0 * PI * record_s)),
        max_frequency_hz: 0.5 * fs / (1.0 + 2.0 / w0),
        n_frequencies: MORLET_CELLS,
        spacing: FrequencySpacing::Logarithmic,
        max_times: MORLET_CELLS,
    }
}

/// The Morlet map of `signal` sampled at `fs` ([`morlet_settings`]). A record too short for
/// its lowest row to lie below its highest is refused as [`SpectrumError::TooShort`] (with
/// the samples needed), a sample rate too low for rows from [`MORLET_MIN_FREQUENCY_HZ`] as
/// [`SpectrumError::InvalidParameter`].
pub fn morlet_map(signal: &[f64], fs: f64) -> Result<TimeFrequencyMap, SpectrumError> {
    let settings = morlet_settings(signal.len(), fs);
    let top = settings.max_frequency_hz;
    if top <= MORLET_MIN_FREQUENCY_HZ {
        return Err(SpectrumError::InvalidParameter {
            name: "sample_rate_hz",
            value: fs,
            allowed: "above 112.5 Hz for a Morlet map (its rows start at 50 Hz)",
        });
    }
    if settings.min_frequency_hz >= top {
        // n / fs >= 8 w0 / (2 pi top)
        let min = (8.0 * MORLET_OMEGA0 * fs / (2.0 * PI * top)).floor() as usize + 1;
        return Err(SpectrumError::TooShort {
            what: "the record".into(),
            len: signal.len(),
            min,
        });
    }
    morlet_cwt(signal, fs, &settings)
}

/// `angle` (sampled at `time_s`) about its mean rotation: minus the least-squares line
/// `phi0 + omega t` through it (eq: omega = cov(t, phi) / var(t), phi0 = mean(phi) - omega
/// mean(t)), so a wheel turning at a steady mean speed reads its torsional vibration, of
/// mean zero. Records of fewer than two samples come back with their mean removed.
pub fn about_mean_rotation(time_s: &[f64], angle: &[f64]) -> Vec<f64> {
    let n = time_s.len().min(angle.len());
    if n == 0 {
        return Vec::new();
    }
    let nf = n as f64;
    let tm = time_s[..n].iter().sum::<f64>() / nf;
    let pm = angle[..n].iter().sum::<f64>() / nf;
    let (mut stp, mut stt) = (0.0, 0.0);
    for (t, p) in time_s[..n].iter().zip(&angle[..n]) {
        stp += (t - tm) * (p - pm);
        stt += (t - tm) * (t - tm);
    }
    let omega = if stt > 0.0 { stp / stt } else { 0.0 };
    time_s[..n]
        .iter()
        .zip(&angle[..n])
        .map(|(t, p)| p - pm - omega * (t - tm))
        .collect()
}
