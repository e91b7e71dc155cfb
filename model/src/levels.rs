//! Levels in decibels, A-weighting and 1/3-octave bands: how an NVH engineer reads a
//! spectrum.
//!
//! ## What the spectra hold
//! The spectra of [`crate::spectrum`] (and so of every result) are **one-sided peak
//! amplitudes of a Hann-windowed segment**: a sine `A cos(2 pi f t)` on a bin reads `A` (not
//! its RMS `A / sqrt 2`), and its power is spread over the Hann main lobe (`A`, `A/2`, `A/2`
//! on a bin). Levels are therefore computed here from peak amplitudes, and [`Amplitude`]
//! says whether a level is of the peak or of the RMS value of the sine.
//!
//! ## Reference values (ISO 1683:2015, Table 1, the preferred references)
//! | quantity | reference |
//! |---|---|
//! | acceleration | 1e-6 m/s^2 |
//! | velocity | 1e-9 m/s |
//! | displacement | 1e-12 m |
//! | force | 1e-6 N |
//!
//! ISO 1683 gives no reference for angular quantities. **Decision:** the same numbers in rad:
//! angular acceleration 1e-6 rad/s^2, angular velocity 1e-9 rad/s, angle 1e-12 rad (so a
//! wheel's tangential acceleration at 1 m radius has the level of its angular acceleration).
//! The reference is always printed with the level (`dB re 1e-6 m/s^2`).
//!
//! A level is `L = 20 log10(a / a_ref)` with `a` the peak amplitude ([`Amplitude::Peak`])
//! or the RMS value `a / sqrt 2` of the sine ([`Amplitude::Rms`], the convention of ISO 1683
//! and of band levels).
//!
//! ## A-weighting (IEC 61672-1:2013, Annex E)
//! `A(f) = 20 log10[f4^2 f^4 / ((f^2 + f1^2) (f^2 + f2^2)^(1/2) (f^2 + f3^2)^(1/2)
//! (f^2 + f4^2))] - A1000`, with the pole frequencies of eqs E.1-E.5 (computed here from the
//! standard's closed forms: f1 = 20.598997 Hz, f2 = 107.65265 Hz, f3 = 737.86223 Hz,
//! f4 = 12194.217 Hz) and `A1000 = -2.000 dB` (so that `A(1 kHz) = 0`). It is a weighting of
//! sound pressure; applied here to structural accelerations it says which parts of their
//! spectrum the ear would stress if they were radiated as they are (no transfer path).
//!
//! ## 1/3-octave bands (IEC 61260-1:2014, base-10)
//! Exact mid-band frequencies `f_m = 1000 Hz x 10^(x/10)` (G = 10^(3/10), b = 3), band
//! edges `f_m x 10^(-1/20)` and `f_m x 10^(1/20)`, labelled by the nominal frequencies of
//! IEC 61260-1 Annex E (10 Hz ... 20 kHz, x = -20 ... 13). A band level sums the power of
//! the bins whose frequency lies in `[lower, upper)`: a bin of peak amplitude `a_k` holds the
//! mean square `a_k^2 / 2`, and the Hann window spreads a sine's power over its equivalent
//! noise bandwidth of exactly 1.5 bins ([`HANN_ENBW_BINS`]), so the band's mean square is
//! `sum(a_k^2 / 2) / 1.5` (Parseval). Bands narrower than a few bins are coarse (a sine
//! near an edge leaks into the neighbour band); each band reports its bin count.

use crate::math::{log10, powf};
use crate::spectrum::SpectrumError;
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

/// Equivalent noise bandwidth of the periodic Hann window, bins: `L sum(w^2) / sum(w)^2 =
/// 1.5` exactly.
pub const HANN_ENBW_BINS: f64 = 1.5;

/// The normalisation constant of the A-weighting, dB (IEC 61672-1, eq E.6).
pub const A1000_DB: f64 = -2.0;

/// Nominal mid-band frequencies of the 1/3-octave bands of IEC 61260-1 Annex E, 10 Hz to
/// 20 kHz (band numbers x = -20 .. 13 relative to 1 kHz).
pub const NOMINAL_THIRD_OCTAVES_HZ: [f64; 34] = [
    10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0,
    315.0, 400.0, 500.0, 630.0, 800.0, 1000.0, 1250.0, 1600.0, 2000.0, 2500.0, 3150.0, 4000.0,
    5000.0, 6300.0, 8000.0, 10000.0, 12500.0, 16000.0, 20000.0,
];

/// Band number (relative to 1 kHz) of the first entry of [`NOMINAL_THIRD_OCTAVES_HZ`].
pub const FIRST_BAND: i32 = -20;

/// Whether a level is of the peak amplitude or of the RMS value of the sine it stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Amplitude {
    /// The peak amplitude `a` (what the spectra hold).
    Peak,
    /// The RMS value `a / sqrt 2` (ISO 1683's levels, band levels).
    Rms,
}

/// A physical quantity with its reference value for levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// m/s^2, re 1e-6 m/s^2 (ISO 1683).
    Acceleration,
    /// m/s, re 1e-9 m/s (ISO 1683).
    Velocity,
    /// m, re 1e-12 m (ISO 1683).
    Displacement,
    /// N, re 1e-6 N (ISO 1683).
    Force,
    /// rad/s^2, re 1e-6 rad/s^2 (decision, see the module docs).
    AngularAcceleration,
    /// rad/s, re 1e-9 rad/s (decision).
    AngularVelocity,
    /// rad, re 1e-12 rad (decision).
    Angle,
}

impl Quantity {
    /// The quantity measured in `unit` (as the result's channels write it: `m/s^2`, `m`,
    /// `N`, `rad/s^2`, `rad/s`, `rad`, `m/s`); `None` for other units.
    pub fn from_unit(unit: &str) -> Option<Quantity> {
        Some(match unit {
            "m/s^2" => Quantity::Acceleration,
            "m/s" => Quantity::Velocity,
            "m" => Quantity::Displacement,
            "N" => Quantity::Force,
            "rad/s^2" => Quantity::AngularAcceleration,
            "rad/s" => Quantity::AngularVelocity,
            "rad" => Quantity::Angle,
            _ => return None,
        })
    }

    /// The reference value, in the quantity's SI unit.
    pub fn reference(self) -> f64 {
        match self {
            Quantity::Acceleration | Quantity::AngularAcceleration | Quantity::Force => 1e-6,
            Quantity::Velocity | Quantity::AngularVelocity => 1e-9,
            Quantity::Displacement | Quantity::Angle => 1e-12,
        }
    }

    /// The SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Acceleration => "m/s^2",
            Quantity::Velocity => "m/s",
            Quantity::Displacement => "m",
            Quantity::Force => "N",
            Quantity::AngularAcceleration => "rad/s^2",
            Quantity::AngularVelocity => "rad/s",
            Quantity::Angle => "rad",
        }
    }

    /// Whether A-weighting is offered for it (accelerations, linear or angular).
    pub fn is_acceleration(self) -> bool {
        matches!(self, Quantity::Acceleration | Quantity::AngularAcceleration)
    }

    /// Where the reference comes from.
    pub fn reference_source(self) -> &'static str {
        match self {
            Quantity::Acceleration
            | Quantity::Velocity
            | Quantity::Displacement
            | Quantity::Force => "ISO 1683:2015",
            _ => "rattle (no ISO 1683 reference for angular quantities)",
        }
    }

    /// The axis label of a level, e.g. `dB re 1e-6 m/s^2`.
    pub fn label(self) -> String {
        format!("dB re {:e} {}", self.reference(), self.unit())
    }
}

/// The level of amplitude `a` (peak amplitude of a sine, as the spectra hold) re
/// `reference`, dB: `20 log10(a / reference)` for [`Amplitude::Peak`], of `a / sqrt 2` for
/// [`Amplitude::Rms`]. `-inf` for `a = 0`.
pub fn level_db(a: f64, reference: f64, amplitude: Amplitude) -> f64 {
    let a = match amplitude {
        Amplitude::Peak => a,
        Amplitude::Rms => a / std::f64::consts::SQRT_2,
    };
    20.0 * log10(a / reference)
}

/// The peak amplitude of level `db` re `reference` (the inverse of [`level_db`]).
pub fn amplitude_of_level(db: f64, reference: f64, amplitude: Amplitude) -> f64 {
    let a = reference * powf(10.0, db / 20.0);
    match amplitude {
        Amplitude::Peak => a,
        Amplitude::Rms => a * std::f64::consts::SQRT_2,
    }
}

/// The level of a mean square `ms` re `reference`: `10 log10(ms / reference^2)`, dB.
pub fn mean_square_level_db(ms: f64, reference: f64) -> f64 {
    10.0 * log10(ms / (reference * reference))
}

/// The pole frequencies f1, f2, f3, f4 of the A-weighting, Hz, from IEC 61672-1 eqs E.1-E.5:
/// f_r = 1 kHz, f_L = 10^1.5 Hz, f_H = 10^3.9 Hz, D^2 = 1/2, f_A = 10^2.45 Hz.
pub fn a_weighting_poles() -> [f64; 4] {
    let (fr, fl, fh) = (1000.0f64, powf(10.0, 1.5), powf(10.0, 3.9));
    // eq E.3: D^2 = 1/2, b = (1 / (1 - D)) [f_r^2 + f_L^2 f_H^2 / f_r^2 - D (f_L^2 + f_H^2)],
    // c = f_L^2 f_H^2.
    let d = 0.5f64.sqrt();
    let c = fl * fl * fh * fh;
    let b = (fr * fr + fl * fl * fh * fh / (fr * fr) - d * (fl * fl + fh * fh)) / (1.0 - d);
    let root = (b * b - 4.0 * c).sqrt();
    // eqs E.1, E.2
    let f1 = ((-b - root) / 2.0).sqrt();
    let f4 = ((-b + root) / 2.0).sqrt();
    // eqs E.4, E.5
    let fa = powf(10.0, 2.45);
    let f2 = (3.0 - 5f64.sqrt()) / 2.0 * fa;
    let f3 = (3.0 + 5f64.sqrt()) / 2.0 * fa;
    [f1, f2, f3, f4]
}

/// The A-weighting at `f` (Hz), dB (IEC 61672-1 eq E.6); `-inf` at 0 Hz.
pub fn a_weighting_db(f: f64) -> f64 {
    // The poles are constants: computed once (the same operations, so the same bits).
    static POLES: std::sync::LazyLock<[f64; 4]> = std::sync::LazyLock::new(a_weighting_poles);
    let [f1, f2, f3, f4] = *POLES;
    let f2_ = f * f;
    let num = f4 * f4 * f2_ * f2_;
    let den = (f2_ + f1 * f1) * (f2_ + f2 * f2).sqrt() * (f2_ + f3 * f3).sqrt() * (f2_ + f4 * f4);
    20.0 * log10(num / den) - A1000_DB
}

/// The A-weighting at `f` as an amplitude gain, `10^(A(f) / 20)` (0 at 0 Hz).
pub fn a_weighting_gain(f: f64) -> f64 {
    if f <= 0.0 {
        0.0
    } else {
        powf(10.0, a_weighting_db(f) / 20.0)
    }
}

/// One 1/3-octave band of IEC 61260-1 (base-10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThirdOctave {
    /// Band number relative to 1 kHz (x: f_m = 1000 Hz 10^(x/10)).
    pub index: i32,
    /// Nominal mid-band frequency (the label), Hz.
    pub nominal_hz: f64,
    /// Exact mid-band frequency, Hz.
    pub centre_hz: f64,
    /// Lower band edge, Hz.
    pub lower_hz: f64,
    /// Upper band edge, Hz.
    pub upper_hz: f64,
}

impl ThirdOctave {
    /// Band `x` (relative to 1 kHz), for x in -20 ..= 13 (10 Hz to 20 kHz).
    pub fn new(x: i32) -> Option<ThirdOctave> {
        let nominal = *NOMINAL_THIRD_OCTAVES_HZ.get(usize::try_from(x - FIRST_BAND).ok()?)?;
        let centre = 1000.0 * powf(10.0, f64::from(x) / 10.0);
        let half = powf(10.0, 1.0 / 20.0);
        Some(ThirdOctave {
            index: x,
            nominal_hz: nominal,
            centre_hz: centre,
            lower_hz: centre / half,
            upper_hz: centre * half,
        })
    }

    /// The nominal label: `31.5`, `1k`, `12.5k`.
    pub fn label(&self) -> String {
        let f = self.nominal_hz;
        if f >= 1000.0 {
            format!("{}k", f / 1000.0)
        } else {
            format!("{f}")
        }
    }
}

/// Every band of 10 Hz .. 20 kHz whose upper edge is at most `max_hz`.
pub fn third_octaves_up_to(max_hz: f64) -> Vec<ThirdOctave> {
    (FIRST_BAND..FIRST_BAND + NOMINAL_THIRD_OCTAVES_HZ.len() as i32)
        .filter_map(ThirdOctave::new)
        .filter(|b| b.upper_hz <= max_hz)
        .collect()
}

/// The level of one band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandLevel {
    /// The band.
    pub band: ThirdOctave,
    /// Bins summed (those with frequency in `[lower, upper)`).
    pub bins: usize,
    /// Mean square in the band, in the signal's unit squared.
    pub mean_square: f64,
}

impl BandLevel {
    /// The band level re `reference`, dB (`None` when the band holds no power).
    pub fn level_db(&self, reference: f64) -> Option<f64> {
        (self.mean_square > 0.0).then(|| mean_square_level_db(self.mean_square, reference))
    }
}

/// The 1/3-octave bands of one frequency axis, for the band mean squares of one-sided Hann
/// peak-amplitude spectra on it (see the module docs): per band `sum(g_k^2 a_k^2 / 2) / 1.5`
/// over its bins, `g_k` the A-weighting gain where weighted, else 1. Only bands whose upper
/// edge lies below the last bin's frequency. Each band's bins and each bin's gain are found
/// once, for every spectrum on the axis.
#[derive(Debug, Clone)]
pub struct ThirdOctaveBins {
    /// The bands whose upper edge lies below the last bin, with their bins.
    bands: Vec<(ThirdOctave, std::ops::Range<usize>)>,
    /// `g_k` of every bin: the A-weighting gain, or empty when unweighted (all 1).
    gains: Vec<f64>,
}

impl ThirdOctaveBins {
    /// The bands of the ascending axis `frequency_hz` (as a spectrum's axis is), A-weighted
    /// or not.
    pub fn new(frequency_hz: &[f64], a_weighted: bool) -> ThirdOctaveBins {
        let last = frequency_hz.last().copied().unwrap_or(0.0);
        let bands = third_octaves_up_to(last)
            .into_iter()
            .map(|band| {
                // The band's bins, found on the ascending axis (not by scanning it per band).
                let lo = frequency_hz.partition_point(|&f| f < band.lower_hz);
                let hi = lo + frequency_hz[lo..].partition_point(|&f| f < band.upper_hz);
                (band, lo..hi)
            })
            .collect();
        let gains = if a_weighted {
            frequency_hz.iter().map(|&f| a_weighting_gain(f)).collect()
        } else {
            Vec::new()
        };
        ThirdOctaveBins { bands, gains }
    }

    /// The bands, in ascending order: those of [`third_octaves_up_to`] the axis's last bin.
    pub fn bands(&self) -> impl Iterator<Item = &ThirdOctave> {
        self.bands.iter().map(|(band, _)| band)
    }

    /// The band levels of the peak amplitudes `amplitude` on this axis (a shorter
    /// `amplitude` ends the bands there).
    pub fn levels(&self, amplitude: &[f64]) -> Vec<BandLevel> {
        self.bands
            .iter()
            .map(|(band, bins)| {
                let bins = bins.start.min(amplitude.len())..bins.end.min(amplitude.len());
                let mut sum = 0.0;
                for k in bins.clone() {
                    let g = self.gains.get(k).copied().unwrap_or(1.0);
                    sum += 0.5 * (g * amplitude[k]).powi(2);
                }
                BandLevel {
                    band: *band,
                    bins: bins.len(),
                    mean_square: sum / HANN_ENBW_BINS,
                }
            })
            .collect()
    }
}

/// `signal` (sampled at `sample_rate_hz`) A-weighted: zero-phase, in the frequency domain
/// over the whole record (each FFT bin multiplied by [`a_weighting_gain`], the record taken
/// as periodic). The magnitude response is the standard's exactly; the phase of the
/// standard's analogue filter is left out. The mean is removed (A(0) = -inf).
pub fn a_weight_signal(signal: &[f64], sample_rate_hz: f64) -> Result<Vec<f64>, SpectrumError> {
    crate::spectrum::check_sample_rate(sample_rate_hz)?;
    if let Some(index) = crate::spectrum::first_non_finite(signal) {
        return Err(SpectrumError::NonFinite {
            what: "signal".into(),
            index,
        });
    }
    let n = signal.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let mut planner = FftPlanner::new();
    let (forward, inverse) = (planner.plan_fft_forward(n), planner.plan_fft_inverse(n));
    let mut buf: Vec<Complex<f64>> = signal.iter().map(|&x| Complex::new(x, 0.0)).collect();
    forward.process(&mut buf);
    for (k, b) in buf.iter_mut().enumerate() {
        // Bin k and its mirror n - k are at the same |frequency|.
        let kk = k.min(n - k);
        *b *= a_weighting_gain(kk as f64 * sample_rate_hz / n as f64);
    }
    inverse.process(&mut buf);
    Ok(buf.iter().map(|c| c.re / n as f64).collect())
}
