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
pub fn bessel_i0(x: f64) -> f64 {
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
