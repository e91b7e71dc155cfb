//! The tests of `model::levels`.

use model::levels::*;
use model::math::{cos, log10, powf};
use model::spectrum::spectra;
use std::f64::consts::PI;

/// IEC 61672-1:2013 Table 3, A-weighting at the nominal frequencies 10 Hz .. 20 kHz, dB
/// (the standard computes them at the exact base-10 mid-band frequencies and rounds to
/// 0.1 dB).
const IEC_61672_A: [f64; 34] = [
    -70.4, -63.4, -56.7, -50.5, -44.7, -39.4, -34.6, -30.2, -26.2, -22.5, -19.1, -16.1, -13.4,
    -10.9, -8.6, -6.6, -4.8, -3.2, -1.9, -0.8, 0.0, 0.6, 1.0, 1.2, 1.3, 1.2, 1.0, 0.5, -0.1, -1.1,
    -2.5, -4.3, -6.6, -9.3,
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
        "10", "12.5", "16", "20", "25", "31.5", "40", "50", "63", "80", "100", "125", "160", "200",
        "250", "315", "400", "500", "630", "800", "1k", "1.25k", "1.6k", "2k", "2.5k", "3.15k",
        "4k", "5k", "6.3k", "8k", "10k", "12.5k", "16k", "20k",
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
