//! One-sided amplitude spectra of sampled time histories, with rustfft.
//!
//! ## Conventions
//! - **Mean removed** from every segment before windowing (the DC bin is then ~0).
//! - **Window:** periodic (DFT-even) Hann, `w[n] = 0.5 (1 - cos(2 pi n / L))`, `n = 0..L`,
//!   whose sum is exactly `L / 2`.
//! - **Normalisation: one-sided amplitude, coherent-gain corrected.** With
//!   `X[k] = sum_n w[n] x[n] exp(-2 pi i k n / L)` (rustfft's forward transform, which does
//!   not normalise), the amplitude is `a[k] = 2 |X[k]| / sum(w)` for `0 < k < L/2` and
//!   `|X[k]| / sum(w)` at `k = 0` and, for even `L`, at `k = L/2`. A sine
//!   `A cos(2 pi f t + p)` whose frequency `f` sits on a bin therefore gives a peak of
//!   exactly `A` at `f` (and `A / 2` in the two neighbouring bins, the Hann main lobe).
//!   Units: those of the signal (m for displacements, N for forces, rad/s^2 ...).
//! - **Scalloping:** off-bin, the highest bin underestimates the amplitude by the Hann
//!   kernel `W(d) = sinc(d) / (1 - d^2)`, `d` the offset in bins: up to 15.1 % (-1.42 dB) at
//!   half a bin. [`find_peaks`] corrects this (see there); the raw spectrum does not.
//! - **Frequency axis:** bin `k` is at `k fs / L`, `k = 0..=L/2` ([`frequency_axis`]).
//! - **One segment:** [`spectra`] analyses each channel whole (resolution `1 / T`); no
//!   Welch averaging (it had no caller, issue 16).
//!
//! The analyser holds the FFT plan, the window, the complex buffer and the scratch buffer, so
//! analysing a channel allocates nothing but the output (or nothing at all with the `_into`
//! forms).

use crate::math::{cos, sin};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::sync::Arc;

/// The shortest segment the analyser accepts, samples.
pub const MIN_SEGMENT_LEN: usize = 8;

/// Why a spectrum or a time-frequency map could not be computed. Shared by [`crate::timefreq`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    /// The signal (or the segment) has fewer samples than needed.
    #[error("{what} has {len} samples, at least {min} are needed")]
    TooShort {
        /// Which signal or segment.
        what: String,
        /// Its length, samples.
        len: usize,
        /// The smallest accepted length, samples.
        min: usize,
    },
    /// A slice does not have the length the analyser was built for.
    #[error("{what} has length {found}, expected {expected}")]
    LengthMismatch {
        /// Which slice.
        what: String,
        /// The length expected.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A sample is NaN or infinite.
    #[error("{what} has a non-finite sample at index {index}")]
    NonFinite {
        /// Which signal.
        what: String,
        /// Index of the first non-finite sample.
        index: usize,
    },
    /// A parameter is outside its allowed range.
    #[error("{name} = {value} is invalid: allowed {allowed}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
}

/// The frequency of every bin of a one-sided spectrum of `len` samples at `sample_rate_hz`:
/// `k fs / len` for `k = 0..=len/2`, Hz.
pub fn frequency_axis(len: usize, sample_rate_hz: f64) -> Vec<f64> {
    let df = sample_rate_hz / len as f64;
    (0..=len / 2).map(|k| k as f64 * df).collect()
}

/// The number of bins of a one-sided spectrum of `len` samples: `len / 2 + 1`.
pub fn bin_count(len: usize) -> usize {
    len / 2 + 1
}

/// Checks a sample rate: finite and positive.
pub(crate) fn check_sample_rate(sample_rate_hz: f64) -> Result<(), SpectrumError> {
    if sample_rate_hz.is_finite() && sample_rate_hz > 0.0 {
        Ok(())
    } else {
        Err(SpectrumError::InvalidParameter {
            name: "sample_rate_hz",
            value: sample_rate_hz,
            allowed: "finite and > 0",
        })
    }
}

/// Index of the first non-finite sample, if any.
pub(crate) fn first_non_finite(signal: &[f64]) -> Option<usize> {
    signal.iter().position(|v| !v.is_finite())
}

/// A reusable one-sided amplitude-spectrum analyser for segments of one length (see the
/// module docs for window and normalisation).
pub struct SpectrumAnalyser {
    len: usize,
    fft: Arc<dyn Fft<f64>>,
    window: Vec<f64>,
    buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for SpectrumAnalyser {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpectrumAnalyser")
            .field("len", &self.len)
            .finish_non_exhaustive()
    }
}

impl SpectrumAnalyser {
    /// An analyser for segments of `len` samples (at least [`MIN_SEGMENT_LEN`]); any length
    /// works, lengths with small prime factors are fastest.
    pub fn new(len: usize) -> Result<Self, SpectrumError> {
        if len < MIN_SEGMENT_LEN {
            return Err(SpectrumError::TooShort {
                what: "segment".into(),
                len,
                min: MIN_SEGMENT_LEN,
            });
        }
        let fft = FftPlanner::new().plan_fft_forward(len);
        // Periodic Hann: w[n] = 0.5 (1 - cos(2 pi n / L)); sum = L / 2 exactly.
        let window = (0..len)
            .map(|n| 0.5 * (1.0 - cos(2.0 * PI * n as f64 / len as f64)))
            .collect();
        let scratch = vec![Complex::default(); fft.get_inplace_scratch_len()];
        Ok(Self {
            len,
            fft,
            window,
            buffer: vec![Complex::default(); len],
            scratch,
        })
    }

    /// The segment length, samples.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: an analyser has at least [`MIN_SEGMENT_LEN`] samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The number of output bins, `len / 2 + 1`.
    pub fn bin_count(&self) -> usize {
        bin_count(self.len)
    }

    /// The frequency of every output bin at `sample_rate_hz`, Hz.
    pub fn frequencies(&self, sample_rate_hz: f64) -> Vec<f64> {
        frequency_axis(self.len, sample_rate_hz)
    }

    /// The amplitude spectrum of `signal` (exactly `len` samples).
    pub fn amplitude(&mut self, signal: &[f64]) -> Result<Vec<f64>, SpectrumError> {
        let mut out = vec![0.0; self.bin_count()];
        self.amplitude_into(signal, &mut out)?;
        Ok(out)
    }

    /// The amplitude spectrum of `signal` (exactly `len` samples) written into `out`
    /// (exactly `len / 2 + 1` bins). Allocates nothing.
    pub fn amplitude_into(&mut self, signal: &[f64], out: &mut [f64]) -> Result<(), SpectrumError> {
        self.check(signal, out, self.len)?;
        self.transform(signal);
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.bin_amplitude(k);
        }
        Ok(())
    }

    fn check(&self, signal: &[f64], out: &[f64], expected: usize) -> Result<(), SpectrumError> {
        if signal.len() != expected {
            return Err(SpectrumError::LengthMismatch {
                what: "signal".into(),
                expected,
                found: signal.len(),
            });
        }
        if out.len() != self.bin_count() {
            return Err(SpectrumError::LengthMismatch {
                what: "output".into(),
                expected: self.bin_count(),
                found: out.len(),
            });
        }
        if let Some(index) = first_non_finite(signal) {
            return Err(SpectrumError::NonFinite {
                what: "signal".into(),
                index,
            });
        }
        Ok(())
    }

    /// Mean removal, window and forward FFT of one segment into `self.buffer`.
    fn transform(&mut self, segment: &[f64]) {
        debug_assert_eq!(segment.len(), self.len);
        let mean = segment.iter().sum::<f64>() / self.len as f64;
        for ((b, &x), &w) in self.buffer.iter_mut().zip(segment).zip(&self.window) {
            *b = Complex::new((x - mean) * w, 0.0);
        }
        self.fft
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
    }

    /// One-sided, coherent-gain-corrected amplitude of bin `k` of `self.buffer`.
    fn bin_amplitude(&self, k: usize) -> f64 {
        // sum(w) = L/2 for the periodic Hann window.
        let gain = 0.5 * self.len as f64;
        let one_sided = if k == 0 || 2 * k == self.len {
            1.0
        } else {
            2.0
        };
        one_sided * self.buffer[k].norm() / gain
    }
}

/// A spectral peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Refined frequency, Hz.
    pub frequency_hz: f64,
    /// Refined amplitude, in the signal's unit.
    pub amplitude: f64,
}

/// Which peaks [`find_peaks`] returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeakOptions {
    /// At most this many peaks (typically 5-20).
    pub max_peaks: usize,
    /// Smallest distance between two returned peaks, Hz (0 for none); of two close
    /// maxima the larger is kept.
    pub min_separation_hz: f64,
    /// Only maxima whose bin frequency lies in `[low, high]`, Hz (`None`: all bins).
    pub frequency_range_hz: Option<(f64, f64)>,
}

impl Default for PeakOptions {
    /// Ten peaks, at least 10 Hz apart, over the whole spectrum.
    fn default() -> Self {
        Self {
            max_peaks: 10,
            min_separation_hz: 10.0,
            frequency_range_hz: None,
        }
    }
}

/// The Hann kernel magnitude at an offset of `d` bins, normalised to 1 at `d = 0`:
/// `|sinc(d) / (1 - d^2)|` (the large-`L` limit of the periodic Hann window's DFT).
pub fn hann_kernel(d: f64) -> f64 {
    let d = d.abs();
    if d < 1e-9 {
        1.0
    } else if (d - 1.0).abs() < 1e-9 {
        0.5
    } else {
        let x = PI * d;
        (sin(x) / (x * (1.0 - d * d))).abs()
    }
}

/// The largest local maxima of a Hann amplitude spectrum from this module, refined between
/// bins, sorted by decreasing amplitude.
///
/// A local maximum is a bin `k` (not the first or last) with `a[k-1] < a[k] >= a[k+1]`.
/// Maxima are taken in decreasing amplitude, skipping those within `min_separation_hz` of
/// one already taken, until `max_peaks`.
///
/// **Refinement.** For a sine `d` bins above bin `k` the three bins around the maximum are
/// in the ratios `a[k-1] : a[k] : a[k+1] = (1-d)/(2+d) : 1 : (1+d)/(2-d)` (Hann kernel), which
/// inverts exactly to `d = 2 (a[k+1] - a[k-1]) / (a[k-1] + 2 a[k] + a[k+1])`; the amplitude
/// is then `a[k] / W(d)` ([`hann_kernel`]). This is used instead of a parabola through the
/// log amplitudes, which on the Hann kernel is biased by up to 0.016 bins in frequency and
/// 0.7 % in amplitude; the closed form is exact for an isolated sine but for the leakage of
/// other components (tested: below 1e-6 bins and 1e-6 in amplitude 800 bins from DC; 1e-4
/// bins and 3e-4 at 5 bins from DC, where the negative-frequency image leaks in). `d` is
/// clamped to `[-0.5, 0.5]`.
///
/// `frequency_hz` must be the uniform axis of the spectrum (same length as `amplitude`).
/// Apply it to full-resolution spectra, not to [`Spectra::decimated`] ones.
pub fn find_peaks(frequency_hz: &[f64], amplitude: &[f64], options: &PeakOptions) -> Vec<Peak> {
    find_peaks_in_bins(frequency_hz, amplitude, 0..usize::MAX, options)
}

/// [`find_peaks`] among the bins `bins` only (clamped to the axis): the same peaks as over
/// the whole axis restricted to those bins, for a caller that looks at many small windows of
/// one long spectrum.
pub fn find_peaks_in_bins(
    frequency_hz: &[f64],
    amplitude: &[f64],
    bins: std::ops::Range<usize>,
    options: &PeakOptions,
) -> Vec<Peak> {
    let n = amplitude.len().min(frequency_hz.len());
    if n < 3 || options.max_peaks == 0 {
        return Vec::new();
    }
    let df = frequency_hz[1] - frequency_hz[0];
    let in_range = |f: f64| {
        options
            .frequency_range_hz
            .is_none_or(|(lo, hi)| f >= lo && f <= hi)
    };
    let mut maxima: Vec<usize> = (bins.start.max(1)..bins.end.min(n - 1))
        .filter(|&k| {
            amplitude[k] > amplitude[k - 1]
                && amplitude[k] >= amplitude[k + 1]
                && in_range(frequency_hz[k])
        })
        .collect();
    maxima.sort_by(|&a, &b| amplitude[b].total_cmp(&amplitude[a]));
    let mut peaks: Vec<Peak> = Vec::new();
    for k in maxima {
        let (am, a0, ap) = (amplitude[k - 1], amplitude[k], amplitude[k + 1]);
        // Exact 3-bin inversion of the Hann kernel (see the doc comment).
        let d = (2.0 * (ap - am) / (am + 2.0 * a0 + ap)).clamp(-0.5, 0.5);
        let peak = Peak {
            frequency_hz: frequency_hz[k] + d * df,
            amplitude: a0 / hann_kernel(d),
        };
        if peaks
            .iter()
            .all(|p| (p.frequency_hz - peak.frequency_hz).abs() >= options.min_separation_hz)
        {
            peaks.push(peak);
            if peaks.len() == options.max_peaks {
                break;
            }
        }
    }
    // Already in decreasing order of the bin amplitude; sort by the refined amplitude.
    peaks.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
    peaks
}

/// Amplitude spectra of named channels sampled at one rate (serialised into results).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Spectra {
    /// Frequency of every bin, Hz (uniform unless decimated).
    pub frequency_hz: Vec<f64>,
    /// One-sided amplitude of every channel at every frequency, in the channel's unit.
    pub channels: BTreeMap<String, Vec<f64>>,
}

/// The spectra of every channel (all the same length, sampled at `sample_rate_hz`), each
/// channel as one segment, with one analyser shared by all of them. An empty channel list
/// gives empty [`Spectra`].
pub fn spectra<'a, S: Into<String>>(
    sample_rate_hz: f64,
    channels: impl IntoIterator<Item = (S, &'a [f64])>,
) -> Result<Spectra, SpectrumError> {
    check_sample_rate(sample_rate_hz)?;
    let mut result = Spectra::default();
    let mut analyser: Option<SpectrumAnalyser> = None;
    for (name, signal) in channels {
        let name: String = name.into();
        let rename = |e: SpectrumError| match e {
            SpectrumError::NonFinite { index, .. } => SpectrumError::NonFinite {
                what: name.clone(),
                index,
            },
            SpectrumError::TooShort { len, min, .. } => SpectrumError::TooShort {
                what: name.clone(),
                len,
                min,
            },
            other => other,
        };
        let analyser = match &mut analyser {
            Some(a) => a,
            None => {
                let a = SpectrumAnalyser::new(signal.len()).map_err(rename)?;
                result.frequency_hz = a.frequencies(sample_rate_hz);
                analyser.insert(a)
            }
        };
        if signal.len() != analyser.len() {
            return Err(SpectrumError::LengthMismatch {
                what: name.clone(),
                expected: analyser.len(),
                found: signal.len(),
            });
        }
        let mut out = vec![0.0; analyser.bin_count()];
        analyser.amplitude_into(signal, &mut out).map_err(rename)?;
        result.channels.insert(name, out);
    }
    Ok(result)
}

/// Sizes of the consecutive groups that pool `n` items into at most `max` groups: every group
/// has `size` items except possibly the last. Shared with [`crate::timefreq`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pooling {
    /// Items per group.
    pub size: usize,
    /// Number of groups.
    pub count: usize,
}

impl Pooling {
    pub(crate) fn new(n: usize, max: usize) -> Self {
        let size = n.div_ceil(max.max(1)).max(1);
        Self {
            size,
            count: n.div_ceil(size),
        }
    }

    /// The item range of group `g`, for `n` items.
    pub(crate) fn range(&self, g: usize, n: usize) -> std::ops::Range<usize> {
        g * self.size..((g + 1) * self.size).min(n)
    }
}

impl Spectra {
    /// The peaks of every channel (see [`find_peaks`]); use on the full-resolution spectra.
    pub fn peaks(&self, options: &PeakOptions) -> BTreeMap<String, Vec<Peak>> {
        self.channels
            .iter()
            .map(|(name, a)| (name.clone(), find_peaks(&self.frequency_hz, a, options)))
            .collect()
    }

    /// A copy reduced for plotting: only bins up to `max_frequency_hz`, max-pooled into at
    /// most `max_points` (at least 1) groups of consecutive bins. Each group's frequency is
    /// the mean of its bins' and each channel's value the largest of its bins, so no peak is
    /// lost: a peak keeps its (bin) amplitude exactly and its frequency to within half a
    /// group width. Unchanged bins when they already fit.
    pub fn decimated(&self, max_points: usize, max_frequency_hz: f64) -> Spectra {
        let n = self
            .frequency_hz
            .iter()
            .take_while(|&&f| f <= max_frequency_hz)
            .count();
        let pool = Pooling::new(n, max_points);
        let frequency_hz = (0..pool.count)
            .map(|g| {
                let r = pool.range(g, n);
                let len = r.len() as f64;
                self.frequency_hz[r].iter().sum::<f64>() / len
            })
            .collect();
        let channels = self
            .channels
            .iter()
            .map(|(name, a)| {
                let pooled = (0..pool.count)
                    .map(|g| {
                        a[pool.range(g, n)]
                            .iter()
                            .copied()
                            .fold(f64::NEG_INFINITY, f64::max)
                    })
                    .collect();
                (name.clone(), pooled)
            })
            .collect();
        Spectra {
            frequency_hz,
            channels,
        }
    }
}
