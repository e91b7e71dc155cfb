//! The tests of `model::resample`.

use model::math::sin;
use model::resample::*;
use model::spectrum::SpectrumAnalyser;
use std::f64::consts::PI;

fn sine(n: usize, fs: f64, f: f64) -> Vec<f64> {
    (0..n)
        .map(|i| sin(2.0 * PI * f * i as f64 / fs + 0.4))
        .collect()
}

#[test]
fn bessel_i0_known_values() {
    assert!((bessel_i0(0.0) - 1.0).abs() < 1e-15);
    assert!((bessel_i0(1.0) - 1.266_065_877_752_008_4).abs() < 1e-14);
    assert!((bessel_i0(8.0) - 427.564_115_721_804_7).abs() < 1e-9);
}

#[test]
fn a_sine_resampled_is_the_sine_at_the_new_rate() {
    // 1 kHz from 12 to 48 kHz (and to 44.1 kHz, a ratio that is not whole): away from the
    // ends (one kernel), within 2e-4 of the exact sine at the output times.
    for fs_out in [48_000.0, 44_100.0] {
        let (n, fs) = (12_000, 12_000.0);
        let y = resample(&sine(n, fs, 1000.0), fs, fs_out);
        let expected_len = ((n - 1) as f64 * fs_out / fs).floor() as usize + 1;
        assert_eq!(y.len(), expected_len);
        let edge = (2 * HALF_WIDTH) as f64 * fs_out / fs;
        let mut worst = 0.0f64;
        for (j, v) in y.iter().enumerate() {
            let t = j as f64 / fs_out;
            if (j as f64) < edge || (j as f64) > y.len() as f64 - edge {
                continue;
            }
            let exact = sin(2.0 * PI * 1000.0 * t + 0.4);
            worst = worst.max((v - exact).abs());
        }
        assert!(worst < 2e-4, "{fs_out}: {worst}");
    }
    // Downsampling keeps a tone below the new Nyquist frequency.
    let y = resample(&sine(48_000, 48_000.0, 1000.0), 48_000.0, 12_000.0);
    let x = sine(12_000, 12_000.0, 1000.0);
    let err = y[200..11_800]
        .iter()
        .zip(&x[200..11_800])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(err < 2e-4, "{err}");
}

#[test]
fn no_images_when_upsampling_and_no_aliases_when_downsampling() {
    // 5 kHz from 12 to 48 kHz: the image at 7 kHz stays below -70 dB of the tone.
    let y = resample(&sine(12_000, 12_000.0, 5000.0), 12_000.0, 48_000.0);
    let len = 28_800; // 5, 7, 17 and 19 kHz on bins
    let mut analyser = SpectrumAnalyser::new(len).unwrap();
    let a = analyser.amplitude(&y[4000..4000 + len]).unwrap();
    let bin = |f: f64| (f * len as f64 / 48_000.0).round() as usize;
    let near = |f: f64| {
        a[bin(f) - 3..=bin(f) + 3]
            .iter()
            .copied()
            .fold(0.0, f64::max)
    };
    // The tone is kept within 1 % (the cut-off's 90 % rolloff starts above it)...
    assert!((near(5000.0) - 1.0).abs() < 0.02, "{}", near(5000.0));
    // ... and its images at 12 kHz -/+ 5 kHz are gone.
    for image in [7000.0, 17_000.0, 19_000.0] {
        assert!(near(image) < 3e-4, "{image}: {}", near(image));
    }
    // 7 kHz at 48 kHz down to 12 kHz (Nyquist 6 kHz): no alias at 5 kHz.
    let y = resample(&sine(48_000, 48_000.0, 7000.0), 48_000.0, 12_000.0);
    let mut analyser = SpectrumAnalyser::new(8192).unwrap();
    let a = analyser.amplitude(&y[1000..1000 + 8192]).unwrap();
    let peak = a.iter().copied().fold(0.0, f64::max);
    assert!(peak < 3e-4, "{peak}");
    assert!(resample(&[], 1.0, 2.0).is_empty());
    assert!(resample(&[1.0], 0.0, 2.0).is_empty());
}
