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
const FIRST_BAND: i32 = -20;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::cos;
    use crate::spectrum::spectra;
    use std::f64::consts::PI;

    /// IEC 61672-1:2013 Table 3, A-weighting at the nominal frequencies 10 Hz .. 20 kHz, dB
    /// (the standard computes them at the exact base-10 mid-band frequencies and rounds to
    /// 0.1 dB).
    const IEC_61672_A: [f64; 34] = [
        -70.4, -63.4, -56.7, -50.5, -44.7, -39.4, -34.6, -30.2, -26.2, -22.5, -19.1, -16.1, -13.4,
        -10.9, -8.6, -6.6, -4.8, -3.2, -1.9, -0.8, 0.0, 0.6, 1.0, 1.2, 1.3, 1.2, 1.0, 0.5, -0.1,
        -1.1, -2.5, -4.3, -6.6, -9.3,
    ];

    #[test]
    fn a_weighting_matches_the_iec_61672_table_within_0_1_db() {
        // Pole frequencies as printed in IEC 61672-1 (E.1-E.5 rounded): 1e-6 relative.
        let printed = [20.598997, 107.65265, 737.86223, 12194.217];
        for (f, p) in a_weighting_poles().iter().zip(printed) {
            assert!((f / p - 1.0).abs() < 1e-6, "{f} vs {p}");
        }
        for (x, table) in (FIRST_BAND..).zip(IEC_61672_A) {
            let band = ThirdOctave::new(x).unwrap();
            let a = a_weighting_db(band.centre_hz);
            assert!(
                (a - table).abs() <= 0.1,
                "{} Hz: {a:.3} dB vs {table}",
                band.nominal_hz
            );
        }
        assert!(a_weighting_db(1000.0).abs() < 1e-3);
        assert_eq!(a_weighting_gain(0.0), 0.0);
    }

    #[test]
    fn third_octave_centres_match_the_iec_61260_nominal_table() {
        // IEC 61260-1:2014 Annex E, nominal mid-band frequencies (an independent copy).
        let nominal = [
            "10", "12.5", "16", "20", "25", "31.5", "40", "50", "63", "80", "100", "125", "160",
            "200", "250", "315", "400", "500", "630", "800", "1k", "1.25k", "1.6k", "2k", "2.5k",
            "3.15k", "4k", "5k", "6.3k", "8k", "10k", "12.5k", "16k", "20k",
        ];
        let bands = third_octaves_up_to(f64::INFINITY);
        assert_eq!(bands.len(), nominal.len());
        for (b, label) in bands.iter().zip(nominal) {
            assert_eq!(b.label(), label);
            // The nominal value is the exact one rounded (Annex E): within 1.3 %.
            assert!(
                (b.centre_hz / b.nominal_hz - 1.0).abs() < 0.013,
                "{b:?} vs {label}"
            );
            // Edges a tenth of a decade apart (base-10 1/3 octave), touching the neighbours.
            assert!((b.upper_hz / b.lower_hz - powf(10.0, 0.1)).abs() < 1e-12);
        }
        for w in bands.windows(2) {
            assert!((w[0].upper_hz - w[1].lower_hz).abs() < 1e-9 * w[1].lower_hz);
        }
        assert_eq!(ThirdOctave::new(0).unwrap().centre_hz, 1000.0);
        assert!((ThirdOctave::new(-10).unwrap().centre_hz - 100.0).abs() < 1e-12);
        assert!(ThirdOctave::new(14).is_none() && ThirdOctave::new(-21).is_none());
    }

    #[test]
    fn levels_round_trip_and_use_the_iso_references() {
        for q in [
            Quantity::Acceleration,
            Quantity::Velocity,
            Quantity::Displacement,
            Quantity::Force,
            Quantity::AngularAcceleration,
        ] {
            assert_eq!(Quantity::from_unit(q.unit()), Some(q));
            for a in [1e-9, 3.7e-4, 1.0, 250.0] {
                for kind in [Amplitude::Peak, Amplitude::Rms] {
                    let db = level_db(a, q.reference(), kind);
                    let back = amplitude_of_level(db, q.reference(), kind);
                    assert!((back / a - 1.0).abs() < 1e-12, "{q:?} {a} {kind:?}");
                }
            }
        }
        // 1 m/s^2 peak = 120 dB re 1e-6 m/s^2; its RMS 3.01 dB lower.
        assert!((level_db(1.0, 1e-6, Amplitude::Peak) - 120.0).abs() < 1e-12);
        let rms = level_db(1.0, 1e-6, Amplitude::Rms);
        assert!((rms - (120.0 - 20.0 * log10(2f64.sqrt()))).abs() < 1e-12);
        assert_eq!(Quantity::Displacement.reference(), 1e-12);
        assert_eq!(Quantity::Force.label(), "dB re 1e-6 N");
        assert_eq!(Quantity::from_unit("Pa"), None);
    }

    fn tone(n: usize, fs: f64, f: f64, a: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * cos(2.0 * PI * f * i as f64 / fs + 0.3))
            .collect()
    }

    #[test]
    fn one_axis_serves_every_spectrum_on_it_as_a_band_by_band_sum_would() {
        // Two spectra on one 0.5 Hz axis to 6 kHz, and a third one shorter than the axis:
        // each band's mean square, summed here bin by bin over [lower, upper) with the
        // A-weighting computed at each bin, equals what one `ThirdOctaveBins` gives for all
        // three, to the bit (the same terms in the same order).
        let axis: Vec<f64> = (0..12_001).map(|k| 0.5 * f64::from(k)).collect();
        let a: Vec<f64> = axis.iter().map(|f| 1e-3 / (1.0 + f)).collect();
        let b: Vec<f64> = axis.iter().map(|f| cos(0.01 * f).abs()).collect();
        let short = &b[..3_000];
        for a_weighted in [false, true] {
            let bins = ThirdOctaveBins::new(&axis, a_weighted);
            for amplitude in [&a[..], &b[..], short] {
                let got = bins.levels(amplitude);
                let bands = third_octaves_up_to(6000.0);
                assert_eq!(got.len(), bands.len());
                for (level, band) in got.iter().zip(&bands) {
                    let (mut count, mut sum) = (0, 0.0);
                    for (&f, &x) in axis.iter().zip(amplitude) {
                        if f >= band.lower_hz && f < band.upper_hz {
                            let g = if a_weighted { a_weighting_gain(f) } else { 1.0 };
                            count += 1;
                            sum += 0.5 * (g * x).powi(2);
                        }
                    }
                    assert_eq!(level.band, *band);
                    assert_eq!(level.bins, count, "{}", band.label());
                    assert_eq!(
                        level.mean_square.to_bits(),
                        (sum / HANN_ENBW_BINS).to_bits()
                    );
                }
            }
        }
    }

    #[test]
    fn band_levels_sum_a_sines_power_with_the_hann_factor() {
        // A sine of amplitude 2 m/s^2 at 1010.3 Hz (off-bin), 1 s at 12 kHz: its mean square
        // 2 is all in the 1 kHz band (891-1122 Hz); Hann leakage outside it is below 1e-6.
        let (n, fs) = (12_000, 12_000.0);
        let x = tone(n, fs, 1010.3, 2.0);
        let s = spectra(fs, [("a", x.as_slice())]).unwrap();
        for a_weighted in [false, true] {
            let bands = ThirdOctaveBins::new(&s.frequency_hz, a_weighted).levels(&s.channels["a"]);
            let k = bands
                .iter()
                .position(|b| b.band.nominal_hz == 1000.0)
                .unwrap();
            let gain = if a_weighted {
                a_weighting_gain(1010.3)
            } else {
                1.0
            };
            let expected = 2.0 * gain * gain;
            assert!(
                (bands[k].mean_square / expected - 1.0).abs() < 1e-4,
                "{} vs {expected}",
                bands[k].mean_square
            );
            let total: f64 = bands.iter().map(|b| b.mean_square).sum();
            assert!((total / bands[k].mean_square - 1.0).abs() < 1e-4);
            // The band level is the sine's RMS level.
            let l = bands[k].level_db(1e-6).unwrap();
            let rms = level_db(2.0 * gain, 1e-6, Amplitude::Rms);
            assert!((l - rms).abs() < 1e-3, "{l} vs {rms}");
            assert!(bands[k].bins > 200);
        }
        // Two tones in two bands: each band has its own.
        let y: Vec<f64> = tone(n, fs, 200.0, 1.0)
            .iter()
            .zip(tone(n, fs, 3100.0, 0.1))
            .map(|(a, b)| a + b)
            .collect();
        let s = spectra(fs, [("y", y.as_slice())]).unwrap();
        let bands = ThirdOctaveBins::new(&s.frequency_hz, false).levels(&s.channels["y"]);
        let ms = |nominal: f64| {
            bands
                .iter()
                .find(|b| b.band.nominal_hz == nominal)
                .unwrap()
                .mean_square
        };
        assert!((ms(200.0) / 0.5 - 1.0).abs() < 1e-4);
        assert!((ms(3150.0) / 0.005 - 1.0).abs() < 1e-4);
        // Upper edges at most the last bin (6 kHz): the 5 kHz band is the last.
        assert_eq!(bands.last().unwrap().band.nominal_hz, 5000.0);
    }

    #[test]
    fn a_weighting_a_signal_scales_each_tone_by_its_gain() {
        // Tones on bins of a 1 s record: each keeps its frequency, scaled by A(f) (1e-9).
        let (n, fs) = (4800, 4800.0);
        let x: Vec<f64> = tone(n, fs, 100.0, 1.0)
            .iter()
            .zip(tone(n, fs, 1000.0, 1.0))
            .map(|(a, b)| a + b + 5.0)
            .collect();
        let y = a_weight_signal(&x, fs).unwrap();
        let expected: Vec<f64> = tone(n, fs, 100.0, a_weighting_gain(100.0))
            .iter()
            .zip(tone(n, fs, 1000.0, a_weighting_gain(1000.0)))
            .map(|(a, b)| a + b)
            .collect();
        for (a, b) in y.iter().zip(&expected) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        assert!(a_weight_signal(&[1.0, f64::NAN], fs).is_err());
        assert!(a_weight_signal(&[1.0], 0.0).is_err());
    }
}
