//! Band-limited resampling of a sampled signal to another rate (for listening at an audio
//! rate): **Kaiser-windowed sinc interpolation**.
//!
//! Output sample `j` at time `j / fs_out` is `sum_i x[i] h(p - i)`, `p = j fs_in / fs_out` the
//! position in input samples, with the low-pass kernel
//! `h(d) = g sinc(g d) kaiser(d / W)`, `g = 2 f_c / fs_in`, cut-off
//! `f_c = ROLLOFF min(fs_in, fs_out) / 2` (below both Nyquist frequencies, so upsampling
//! leaves no images and downsampling no aliases), half-width `W = HALF_WIDTH max(1, fs_in /
//! fs_out)` input samples and the Kaiser window of `BETA` (side lobes about -80 dB). The kernel
//! is tabulated at 1/[`TABLE_STEPS`] of a sample and interpolated linearly (error about
//! 1e-6). Samples beyond the ends count as 0 (the signal should have its mean removed).
//! Measured (tests): a 1 kHz sine from 12 to 48 kHz within 2e-4 of the exact sine, images of a
//! 5 kHz sine below -70 dB.

use crate::math::sin;
use std::f64::consts::PI;

/// Cut-off as a fraction of the lower Nyquist frequency.
pub const ROLLOFF: f64 = 0.9;
/// Half-width of the kernel, samples of the lower rate.
pub const HALF_WIDTH: usize = 32;
/// Kaiser window parameter.
pub const BETA: f64 = 8.0;
/// Kernel table steps per input sample.
pub const TABLE_STEPS: usize = 512;

/// The modified Bessel function I0 (power series; converged to 1e-16).
fn bessel_i0(x: f64) -> f64 {
    let (mut sum, mut term, mut k) = (1.0, 1.0, 1.0);
    let q = x * x / 4.0;
    while term > 1e-17 * sum {
        term *= q / (k * k);
        sum += term;
        k += 1.0;
    }
    sum
}

/// `signal` sampled at `fs_in` (Hz) resampled to `fs_out` (Hz): the samples at `j / fs_out`
/// for `j = 0 ..= floor((n - 1) fs_out / fs_in)` (the same time span). Empty for an empty
/// signal or a rate that is not finite and positive.
pub fn resample(signal: &[f64], fs_in: f64, fs_out: f64) -> Vec<f64> {
    let n = signal.len();
    if n == 0 || !(fs_in.is_finite() && fs_in > 0.0 && fs_out.is_finite() && fs_out > 0.0) {
        return Vec::new();
    }
    let ratio = fs_in / fs_out;
    let g = ROLLOFF * fs_out.min(fs_in) / fs_in;
    let w = HALF_WIDTH as f64 * ratio.max(1.0);
    // h(d) for d = 0, 1/TABLE_STEPS, ... , W (and one beyond, 0).
    let steps = (w * TABLE_STEPS as f64).ceil() as usize;
    let i0_beta = bessel_i0(BETA);
    let table: Vec<f64> = (0..=steps + 1)
        .map(|s| {
            let d = s as f64 / TABLE_STEPS as f64;
            if d >= w {
                return 0.0;
            }
            let x = PI * g * d;
            let sinc = if x.abs() < 1e-12 { 1.0 } else { sin(x) / x };
            let r = d / w;
            g * sinc * bessel_i0(BETA * (1.0 - r * r).max(0.0).sqrt()) / i0_beta
        })
        .collect();
    let kernel = |d: f64| {
        let pos = d.abs() * TABLE_STEPS as f64;
        let i = pos as usize;
        if i >= steps {
            return 0.0;
        }
        let f = pos - i as f64;
        table[i] * (1.0 - f) + table[i + 1] * f
    };
    let count = ((n - 1) as f64 / ratio * (1.0 + 1e-12)).floor() as usize + 1;
    (0..count)
        .map(|j| {
            let p = j as f64 * ratio;
            let lo = (p - w).floor().max(0.0) as usize;
            let hi = ((p + w).ceil() as usize).min(n - 1);
            (lo..=hi).map(|i| signal[i] * kernel(p - i as f64)).sum()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::SpectrumAnalyser;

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
}
