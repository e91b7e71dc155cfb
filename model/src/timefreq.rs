//! Time-frequency maps of a signal (as the paper's wavelet plots of the housing response,
//! Fig. 7): a short-time FFT ([`Stft`]) and a Morlet continuous wavelet transform
//! ([`MorletTransform`]), both with rustfft, both reduced to a browser-sized
//! [`TimeFrequencyMap`].
//!
//! The result's maps are STFT maps; the service computes both kinds on demand from a stored
//! time history (`crate::analysis::fine_map`, `crate::analysis::morlet_map`), the Morlet map
//! because the paper's measured maps (Fig. 7) are wavelet maps.
//!
//! ## Conventions
//! - Time is measured from the first sample of the signal (`t = i / fs`); add the signal's
//!   start time to place the map on the simulation clock.
//! - The mean is removed from the signal (STFT: from every frame) before the transform.
//! - **Magnitude is an amplitude** in the signal's unit: a steady sine of amplitude `A` shows
//!   `A` on its ridge, with both methods.
//!   - STFT: every frame is the one-sided, coherent-gain-corrected periodic-Hann amplitude
//!     spectrum of [`crate::spectrum`] (exactly `A` for a bin-centred sine, down to 0.85 `A`
//!     half a bin off); the frame's time is its centre, bins at `k fs / L`.
//!   - Morlet: the analytic Morlet daughter at centre frequency `f_j` is applied in the
//!     frequency domain as `G_j(f) = 2 exp(-(w0^2 / 2) (f / f_j - 1)^2)` for `f > 0` and 0 for
//!     `f <= 0` (the admissibility-corrected DC term is dropped: it is below `1e-7` for
//!     `w0 >= 6` and the mean is removed anyway). The factor 2 restores the negative-frequency
//!     half, so `|W(t, f_j)| = A` for `A cos(2 pi f_j t)`, and the ridge of a pure sine is
//!     exactly at its frequency. Time resolution: a Gaussian envelope of standard deviation
//!     `w0 / (2 pi f_j)`; frequency resolution: standard deviation `f_j / w0`.
//! - **Reduction for the browser:** the map is max-pooled over consecutive times (and STFT
//!   bins) into at most `max_times` x `max_frequencies` cells, so short impacts and ridges are
//!   not lost; each cell's coordinate is the mean of the pooled coordinates.
//!
//! The Morlet transform takes the FFT of the (zero-padded) signal once, multiplies it by every
//! scale's filter and inverse-transforms the filter's band alone, shifted to 0 Hz: a row is
//! then evaluated at a few instants per envelope deviation instead of at every sample
//! (exactly, by trigonometric interpolation; see [`MorletTransform::map`]), which makes the
//! low rows cheap. Plans and buffers are held by the transform and reused for every scale and
//! every channel of the same length.

use crate::math::{exp, powf};
use crate::spectrum::{
    Pooling, SpectrumAnalyser, SpectrumError, bin_count, check_sample_rate, first_non_finite,
    frequency_axis,
};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

/// A time-frequency magnitude map, ready to serialise for a heat-map plot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeFrequencyMap {
    /// Time of every column, s from the first sample.
    pub time_s: Vec<f64>,
    /// Frequency of every row, Hz (increasing).
    pub frequency_hz: Vec<f64>,
    /// Magnitude (an amplitude in the signal's unit), indexed `[time][frequency]`.
    pub magnitude: Vec<Vec<f64>>,
    /// How it was computed: `"stft"` (Hann short-time FFT) or `"morlet"` (CWT).
    pub method: String,
}

impl TimeFrequencyMap {
    /// The frequency of the largest magnitude at every time (the ridge), Hz.
    pub fn ridge(&self) -> Vec<f64> {
        self.magnitude
            .iter()
            .map(|row| {
                let j = (0..row.len())
                    .max_by(|&a, &b| row[a].total_cmp(&row[b]))
                    .unwrap_or(0);
                self.frequency_hz.get(j).copied().unwrap_or(f64::NAN)
            })
            .collect()
    }
}

/// Default size limit of a map along each axis (a browser plots 256 x 256 cells easily).
pub const DEFAULT_MAX_CELLS: usize = 256;

/// Settings of a short-time FFT.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StftSettings {
    /// Frame length, samples (>= 8; typically 256-4096). Resolution `fs / window_len` Hz.
    pub window_len: usize,
    /// Samples between consecutive frames (>= 1; typically `window_len / 4`).
    pub hop: usize,
    /// Highest frequency kept, Hz (`None`: up to Nyquist).
    pub max_frequency_hz: Option<f64>,
    /// At most this many time columns after pooling (>= 1).
    pub max_times: usize,
    /// At most this many frequency rows after pooling (>= 1).
    pub max_frequencies: usize,
}

impl Default for StftSettings {
    /// 1024-sample frames, hop 256, up to Nyquist, at most 256 x 256.
    fn default() -> Self {
        Self {
            window_len: 1024,
            hop: 256,
            max_frequency_hz: None,
            max_times: DEFAULT_MAX_CELLS,
            max_frequencies: DEFAULT_MAX_CELLS,
        }
    }
}

fn check_count(name: &'static str, value: usize) -> Result<(), SpectrumError> {
    if value == 0 {
        Err(SpectrumError::InvalidParameter {
            name,
            value: 0.0,
            allowed: ">= 1",
        })
    } else {
        Ok(())
    }
}

/// A reusable short-time FFT for one sample rate and frame length.
#[derive(Debug)]
pub struct Stft {
    settings: StftSettings,
    sample_rate_hz: f64,
    analyser: SpectrumAnalyser,
    frame: Vec<f64>,
    /// Bins kept (up to the maximum frequency).
    bins: usize,
    pooled_frequency_hz: Vec<f64>,
}

impl Stft {
    /// A short-time FFT with these settings at `sample_rate_hz`.
    pub fn new(sample_rate_hz: f64, settings: &StftSettings) -> Result<Self, SpectrumError> {
        check_sample_rate(sample_rate_hz)?;
        check_count("hop", settings.hop)?;
        check_count("max_times", settings.max_times)?;
        check_count("max_frequencies", settings.max_frequencies)?;
        let analyser = SpectrumAnalyser::new(settings.window_len)?;
        let axis = frequency_axis(settings.window_len, sample_rate_hz);
        let bins = match settings.max_frequency_hz {
            None => axis.len(),
            Some(f) if f.is_finite() && f > 0.0 => axis.iter().take_while(|&&v| v <= f).count(),
            Some(f) => {
                return Err(SpectrumError::InvalidParameter {
                    name: "max_frequency_hz",
                    value: f,
                    allowed: "finite and > 0",
                });
            }
        };
        let pool = Pooling::new(bins, settings.max_frequencies);
        let pooled_frequency_hz = (0..pool.count)
            .map(|g| {
                let r = pool.range(g, bins);
                let len = r.len() as f64;
                axis[r].iter().sum::<f64>() / len
            })
            .collect();
        Ok(Self {
            frame: vec![0.0; bin_count(settings.window_len)],
            settings: settings.clone(),
            sample_rate_hz,
            analyser,
            bins,
            pooled_frequency_hz,
        })
    }

    /// The map of `signal` (at least `window_len` samples). Frames start at `0, hop, 2 hop,
    /// ...` while they fit; trailing samples that do not fill a frame are not used.
    pub fn map(&mut self, signal: &[f64]) -> Result<TimeFrequencyMap, SpectrumError> {
        let len = self.settings.window_len;
        if signal.len() < len {
            return Err(SpectrumError::TooShort {
                what: "signal".into(),
                len: signal.len(),
                min: len,
            });
        }
        if let Some(index) = first_non_finite(signal) {
            return Err(SpectrumError::NonFinite {
                what: "signal".into(),
                index,
            });
        }
        let frames = 1 + (signal.len() - len) / self.settings.hop;
        let time_pool = Pooling::new(frames, self.settings.max_times);
        let freq_pool = Pooling::new(self.bins, self.settings.max_frequencies);
        let mut magnitude = vec![vec![0.0; freq_pool.count]; time_pool.count];
        let mut time_s = vec![0.0; time_pool.count];
        for i in 0..frames {
            let start = i * self.settings.hop;
            self.analyser
                .amplitude_into(&signal[start..start + len], &mut self.frame)?;
            let g = i / time_pool.size;
            // Frame centre; the column's time is the mean of its frames' centres.
            time_s[g] += (start as f64 + 0.5 * len as f64) / self.sample_rate_hz;
            for (j, cell) in magnitude[g].iter_mut().enumerate() {
                let m = self.frame[freq_pool.range(j, self.bins)]
                    .iter()
                    .copied()
                    .fold(0.0, f64::max);
                *cell = f64::max(*cell, m);
            }
        }
        for (g, t) in time_s.iter_mut().enumerate() {
            *t /= time_pool.range(g, frames).len() as f64;
        }
        Ok(TimeFrequencyMap {
            time_s,
            frequency_hz: self.pooled_frequency_hz.clone(),
            magnitude,
            method: "stft".into(),
        })
    }
}

/// The short-time FFT map of `signal` sampled at `sample_rate_hz` (see [`Stft`]).
pub fn stft(
    signal: &[f64],
    sample_rate_hz: f64,
    settings: &StftSettings,
) -> Result<TimeFrequencyMap, SpectrumError> {
    Stft::new(sample_rate_hz, settings)?.map(signal)
}

/// How the Morlet centre frequencies are spaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrequencySpacing {
    /// Equal steps in Hz (matches a linear plot axis).
    Linear,
    /// Equal ratios (constant relative resolution, the wavelet's natural grid).
    Logarithmic,
}

/// Settings of a Morlet continuous wavelet transform.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MorletSettings {
    /// Non-dimensional centre frequency `w0` of the mother wavelet (> 0; typically 6, larger
    /// for finer frequency and coarser time resolution).
    pub omega0: f64,
    /// Lowest centre frequency, Hz (> 0).
    pub min_frequency_hz: f64,
    /// Highest centre frequency, Hz (> `min_frequency_hz`, below Nyquist).
    pub max_frequency_hz: f64,
    /// Number of centre frequencies (>= 2; typically 128-256). One inverse FFT each.
    pub n_frequencies: usize,
    /// Spacing of the centre frequencies.
    pub spacing: FrequencySpacing,
    /// At most this many time columns after max-pooling (>= 1).
    pub max_times: usize,
}

impl MorletSettings {
    /// `w0 = 6`, 256 linearly spaced frequencies over `[min, max]` Hz, at most 256 times.
    pub fn new(min_frequency_hz: f64, max_frequency_hz: f64) -> Self {
        Self {
            omega0: 6.0,
            min_frequency_hz,
            max_frequency_hz,
            n_frequencies: DEFAULT_MAX_CELLS,
            spacing: FrequencySpacing::Linear,
            max_times: DEFAULT_MAX_CELLS,
        }
    }

    /// The centre frequencies, Hz.
    pub fn frequencies(&self) -> Vec<f64> {
        let n = self.n_frequencies;
        let (lo, hi) = (self.min_frequency_hz, self.max_frequency_hz);
        (0..n)
            .map(|j| {
                let s = j as f64 / (n - 1).max(1) as f64;
                match self.spacing {
                    FrequencySpacing::Linear => lo + s * (hi - lo),
                    FrequencySpacing::Logarithmic => lo * powf(hi / lo, s),
                }
            })
            .collect()
    }
}

/// The Gaussian filter is cut where it falls below `exp(-HALF_SUPPORT^2 / 2)` (~1e-12).
const HALF_SUPPORT: f64 = 7.4;

/// A Morlet row is evaluated at `OVERSAMPLE` times as many instants as its band has FFT bins
/// (and at least `OVERSAMPLE` per pooled column), fewer than the samples for all but the
/// highest rows. Its envelope is a Gaussian of deviation `padded / (2 pi sigma_k)` samples,
/// `sigma_k = band / (2 HALF_SUPPORT)` bins, so the instants are `2 pi / (2 HALF_SUPPORT
/// OVERSAMPLE)` = 0.11 deviations apart and the largest value of an isolated impulse's
/// envelope is missed by at most a factor `exp(-0.053^2 / 2)`, 0.012 dB.
const OVERSAMPLE: usize = 4;

/// The smallest `2^a 3^b 5^c >= n` (a fast FFT length).
pub fn fast_len(n: usize) -> usize {
    let mut best = n.next_power_of_two();
    let mut p5 = 1;
    while p5 < best {
        let mut p35 = p5;
        while p35 < best {
            let mut m = p35;
            while m < n {
                m *= 2;
            }
            best = best.min(m);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best
}

/// A reusable Morlet continuous wavelet transform for signals of one length and sample rate.
pub struct MorletTransform {
    settings: MorletSettings,
    sample_rate_hz: f64,
    signal_len: usize,
    frequencies: Vec<f64>,
    forward: Arc<dyn Fft<f64>>,
    /// Plans of the rows' inverse transforms (one per length, cached by the planner).
    planner: FftPlanner<f64>,
    spectrum: Vec<Complex<f64>>,
    work: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for MorletTransform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MorletTransform")
            .field("settings", &self.settings)
            .field("sample_rate_hz", &self.sample_rate_hz)
            .field("signal_len", &self.signal_len)
            .field("padded_len", &self.spectrum.len())
            .finish_non_exhaustive()
    }
}

impl MorletTransform {
    /// A transform for signals of `signal_len` samples at `sample_rate_hz`. The signal is
    /// zero-padded by four envelope deviations of the lowest frequency (at most `signal_len`)
    /// to a fast FFT length, so the circular convolution does not wrap one end onto the
    /// other; near both ends the map still sees zeros beyond the signal (the cone of
    /// influence, about `2 w0 / (2 pi f)` s wide).
    pub fn new(
        signal_len: usize,
        sample_rate_hz: f64,
        settings: &MorletSettings,
    ) -> Result<Self, SpectrumError> {
        check_sample_rate(sample_rate_hz)?;
        let w0 = settings.omega0;
        if !(w0.is_finite() && w0 > 0.0) {
            return Err(SpectrumError::InvalidParameter {
                name: "omega0",
                value: w0,
                allowed: "finite and > 0 (typically 6)",
            });
        }
        let (lo, hi) = (settings.min_frequency_hz, settings.max_frequency_hz);
        if !(lo.is_finite() && lo > 0.0) {
            return Err(SpectrumError::InvalidParameter {
                name: "min_frequency_hz",
                value: lo,
                allowed: "finite and > 0",
            });
        }
        if !(hi.is_finite() && hi > lo && hi < 0.5 * sample_rate_hz) {
            return Err(SpectrumError::InvalidParameter {
                name: "max_frequency_hz",
                value: hi,
                allowed: "above min_frequency_hz and below half the sample rate",
            });
        }
        if settings.n_frequencies < 2 {
            return Err(SpectrumError::InvalidParameter {
                name: "n_frequencies",
                value: settings.n_frequencies as f64,
                allowed: ">= 2",
            });
        }
        check_count("max_times", settings.max_times)?;
        if signal_len < 2 {
            return Err(SpectrumError::TooShort {
                what: "signal".into(),
                len: signal_len,
                min: 2,
            });
        }
        let sigma_t = w0 / (2.0 * PI * lo);
        let pad = ((4.0 * sigma_t * sample_rate_hz).ceil() as usize).min(signal_len);
        let padded = fast_len(signal_len + pad);
        let mut planner = FftPlanner::new();
        let forward = planner.plan_fft_forward(padded);
        let scratch_len = forward.get_inplace_scratch_len();
        Ok(Self {
            frequencies: settings.frequencies(),
            settings: settings.clone(),
            sample_rate_hz,
            signal_len,
            forward,
            planner,
            spectrum: vec![Complex::default(); padded],
            work: vec![Complex::default(); padded],
            scratch: vec![Complex::default(); scratch_len],
        })
    }

    /// The centre frequencies of the rows, Hz.
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// The map of `signal` (exactly the length given to [`Self::new`]). Each row is
    /// evaluated at `M` equally spaced instants of the padded record, `M` at least four times
    /// the filter's band in FFT bins and four per pooled column (all samples for the highest
    /// rows), and each column holds the largest magnitude at its instants: a steady sine's
    /// row is exact, an impulse's largest value is missed by at most 0.012 dB.
    pub fn map(&mut self, signal: &[f64]) -> Result<TimeFrequencyMap, SpectrumError> {
        let n = self.signal_len;
        if signal.len() != n {
            return Err(SpectrumError::LengthMismatch {
                what: "signal".into(),
                expected: n,
                found: signal.len(),
            });
        }
        if let Some(index) = first_non_finite(signal) {
            return Err(SpectrumError::NonFinite {
                what: "signal".into(),
                index,
            });
        }
        let padded = self.spectrum.len();
        // FFT of the mean-removed, zero-padded signal, once.
        let mean = signal.iter().sum::<f64>() / n as f64;
        for (s, &x) in self.spectrum.iter_mut().zip(signal) {
            *s = Complex::new(x - mean, 0.0);
        }
        self.spectrum[n..].fill(Complex::default());
        self.forward
            .process_with_scratch(&mut self.spectrum, &mut self.scratch);

        let pool = Pooling::new(n, self.settings.max_times);
        let time_s = (0..pool.count)
            .map(|g| {
                let r = pool.range(g, n);
                0.5 * (r.start + r.end - 1) as f64 / self.sample_rate_hz
            })
            .collect();
        let mut magnitude = vec![vec![0.0; self.frequencies.len()]; pool.count];
        let df = self.sample_rate_hz / padded as f64;
        // Positive frequencies strictly below Nyquist.
        let last_positive = (padded - 1) / 2;
        let w0 = self.settings.omega0;
        // The inverse FFT does not normalise: divide by the padded length.
        let scale = 1.0 / padded as f64;
        // Instants enough for OVERSAMPLE per pooled column.
        let min_instants = (OVERSAMPLE * padded * pool.count).div_ceil(n);
        for (j, &fj) in self.frequencies.iter().enumerate() {
            let k_lo = ((fj * (1.0 - HALF_SUPPORT / w0) / df).floor().max(1.0)) as usize;
            let k_hi = ((fj * (1.0 + HALF_SUPPORT / w0) / df).ceil() as usize).min(last_positive);
            if k_hi < k_lo {
                continue;
            }
            // The row is band-limited to bins k_lo..=k_hi: at the instants p_m = m padded / M
            // (m = 0..M, in samples) it is exactly (trigonometric interpolation)
            // W(p_m) = exp(2 pi i k_lo m / M) sum_k X_k G_j(k df) exp(2 pi i (k - k_lo) m / M)
            // / padded, an inverse FFT of length M >= the band over the band shifted to bin
            // 0; the phase factor does not change the magnitude.
            let band = k_hi - k_lo + 1;
            let m_len = fast_len((OVERSAMPLE * band).max(min_instants)).min(padded);
            let inverse = self.planner.plan_fft_inverse(m_len);
            let need = inverse.get_inplace_scratch_len();
            if self.scratch.len() < need {
                self.scratch.resize(need, Complex::default());
            }
            let work = &mut self.work[..m_len];
            work.fill(Complex::default());
            for k in k_lo..=k_hi {
                // G_j(f) = 2 exp(-(w0^2 / 2) (f / f_j - 1)^2), f > 0.
                let u = k as f64 * df / fj - 1.0;
                let g = 2.0 * exp(-0.5 * w0 * w0 * u * u) * scale;
                work[k - k_lo] = self.spectrum[k] * g;
            }
            inverse.process_with_scratch(work, &mut self.scratch);
            // Column g holds the instants with p_m in [start, end) samples of the signal;
            // a column narrower than the spacing takes the instant nearest its start.
            let ratio = m_len as f64 / padded as f64;
            for (g, row) in magnitude.iter_mut().enumerate() {
                let r = pool.range(g, n);
                let first = (r.start as f64 * ratio).ceil() as usize;
                let end = ((r.end as f64 * ratio).ceil() as usize).min(m_len);
                let instants = if first < end {
                    first..end
                } else {
                    let m = ((r.start as f64 * ratio).round() as usize).min(m_len - 1);
                    m..m + 1
                };
                row[j] = work[instants].iter().map(|z| z.norm()).fold(0.0, f64::max);
            }
        }
        Ok(TimeFrequencyMap {
            time_s,
            frequency_hz: self.frequencies.clone(),
            magnitude,
            method: "morlet".into(),
        })
    }
}

/// The Morlet CWT map of `signal` sampled at `sample_rate_hz` (see [`MorletTransform`]).
pub fn morlet_cwt(
    signal: &[f64],
    sample_rate_hz: f64,
    settings: &MorletSettings,
) -> Result<TimeFrequencyMap, SpectrumError> {
    MorletTransform::new(signal.len(), sample_rate_hz, settings)?.map(signal)
}
