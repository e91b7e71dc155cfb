//! The tests of `model::timefreq`.

use model::math::sin;
use model::spectrum::SpectrumError;
use model::timefreq::*;
use std::f64::consts::PI;

const FS: f64 = 8192.0;

fn sine(n: usize, f: f64, amplitude: f64) -> Vec<f64> {
    (0..n)
        .map(|i| amplitude * sin(2.0 * PI * f * i as f64 / FS))
        .collect()
}

/// Indices of the columns at least `margin` s from both ends of a `duration` s signal.
fn interior(map: &TimeFrequencyMap, duration: f64, margin: f64) -> Vec<usize> {
    (0..map.time_s.len())
        .filter(|&i| map.time_s[i] > margin && map.time_s[i] < duration - margin)
        .collect()
}

fn assert_browser_sized(map: &TimeFrequencyMap) {
    assert!(map.time_s.len() <= DEFAULT_MAX_CELLS);
    assert!(map.frequency_hz.len() <= DEFAULT_MAX_CELLS);
    assert_eq!(map.magnitude.len(), map.time_s.len());
    assert!(
        map.magnitude
            .iter()
            .all(|r| r.len() == map.frequency_hz.len())
    );
}

#[test]
fn fast_lengths() {
    assert_eq!(fast_len(1), 1);
    assert_eq!(fast_len(7), 8);
    assert_eq!(fast_len(1000), 1000);
    assert_eq!(fast_len(1001), 1024);
    assert_eq!(fast_len(16385), 16875);
}

#[test]
fn stft_sine_ridge_and_amplitude() {
    // 1000 Hz = bin 125 of 1024-sample frames (8 Hz bins): ridge within 0.5 bin (4 Hz,
    // the pooled-axis spacing is 8 Hz here) and magnitude 2.0 within 1e-9 relative.
    let n = 4 * 8192;
    let map = stft(
        &sine(n, 1000.0, 2.0),
        FS,
        &StftSettings {
            max_frequency_hz: Some(2000.0),
            ..Default::default()
        },
    )
    .unwrap();
    assert_browser_sized(&map);
    assert_eq!(map.method, "stft");
    for (t, f) in map.ridge().into_iter().enumerate() {
        assert!((f - 1000.0).abs() <= 4.0, "t {t}: {f}");
        let peak = map.magnitude[t].iter().copied().fold(0.0, f64::max);
        assert!((peak - 2.0).abs() < 2e-9, "{peak}");
    }
    // Frame centres pooled: the first column averages frames 0..size.
    assert!(map.time_s[0] > 0.0 && *map.time_s.last().unwrap() < n as f64 / FS);
}

#[test]
fn morlet_sine_ridge_and_amplitude() {
    // 437 Hz on a 5 Hz grid (100..1000 Hz, 181 rows): ridge within half a grid step
    // (2.5 Hz) and magnitude 1.5 within 1e-3 relative, away from the ends (0.1 s).
    let n = 2 * 8192;
    let settings = MorletSettings {
        n_frequencies: 181,
        ..MorletSettings::new(100.0, 1000.0)
    };
    let map = morlet_cwt(&sine(n, 437.0, 1.5), FS, &settings).unwrap();
    assert_browser_sized(&map);
    assert_eq!(map.method, "morlet");
    let ridge = map.ridge();
    let inner = interior(&map, n as f64 / FS, 0.1);
    assert!(inner.len() > 150);
    for &t in &inner {
        assert!((ridge[t] - 437.0).abs() <= 2.5, "t {t}: {}", ridge[t]);
        // Off the 5 Hz grid by 2 Hz: the row at 435 Hz sees exp(-18 (2/435)^2) of A.
        let peak = map.magnitude[t].iter().copied().fold(0.0, f64::max);
        assert!((peak - 1.5).abs() < 1.5e-3, "{peak}");
    }
}

#[test]
fn morlet_exact_frequency_gives_exact_amplitude() {
    // A sine on a row's centre frequency: |W| = A within 1e-6 relative in the interior.
    let n = 8192;
    let settings = MorletSettings {
        n_frequencies: 10,
        ..MorletSettings::new(100.0, 1000.0)
    };
    let mut cwt = MorletTransform::new(n, FS, &settings).unwrap();
    let f = cwt.frequencies()[3];
    assert!((f - 400.0).abs() < 1e-9);
    let map = cwt.map(&sine(n, f, 0.25)).unwrap();
    for &t in &interior(&map, 1.0, 0.1) {
        assert!(
            (map.magnitude[t][3] - 0.25).abs() < 2.5e-7,
            "{}",
            map.magnitude[t][3]
        );
    }
    // Reuse for a second channel of the same length.
    let again = cwt.map(&sine(n, f, 0.5)).unwrap();
    let t = map.time_s.len() / 2;
    assert!((again.magnitude[t][3] - 0.5).abs() < 5e-7);
}

fn chirp(n: usize, f0: f64, rate: f64) -> Vec<f64> {
    // Instantaneous frequency f0 + rate t.
    (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            sin(2.0 * PI * (f0 * t + 0.5 * rate * t * t))
        })
        .collect()
}

#[test]
fn morlet_ridge_follows_a_chirp() {
    // 200 -> 800 Hz over 2 s. Tolerance 7.5 Hz: half the 5 Hz grid, plus the 2.3 Hz swept
    // within a 64-sample pooled column, plus the ridge's bias under a sweep (~1 Hz).
    let n = 2 * 8192;
    let rate = 300.0;
    let settings = MorletSettings {
        n_frequencies: 181,
        ..MorletSettings::new(100.0, 1000.0)
    };
    let map = morlet_cwt(&chirp(n, 200.0, rate), FS, &settings).unwrap();
    let ridge = map.ridge();
    for &t in &interior(&map, 2.0, 0.05) {
        let expected = 200.0 + rate * map.time_s[t];
        assert!(
            (ridge[t] - expected).abs() <= 7.5,
            "t = {}: {} vs {expected}",
            map.time_s[t],
            ridge[t]
        );
    }
}

#[test]
fn stft_ridge_follows_a_chirp() {
    // 512-sample frames (16 Hz bins), 249 frames (not pooled): tolerance 24 Hz = 1.5 bins
    // (half a bin of grid plus the 19 Hz swept over a frame).
    let n = 2 * 8192;
    let rate = 300.0;
    let settings = StftSettings {
        window_len: 512,
        hop: 64,
        max_frequency_hz: Some(1500.0),
        ..Default::default()
    };
    let map = stft(&chirp(n, 200.0, rate), FS, &settings).unwrap();
    assert_browser_sized(&map);
    for (t, f) in map.ridge().into_iter().enumerate() {
        let expected = 200.0 + rate * map.time_s[t];
        assert!(
            (f - expected).abs() <= 24.0,
            "t = {}: {f} vs {expected}",
            map.time_s[t]
        );
    }
}

fn burst(n: usize, f: f64, from: f64, to: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            if (from..to).contains(&t) {
                sin(2.0 * PI * f * t)
            } else {
                0.0
            }
        })
        .collect()
}

#[test]
fn morlet_localises_a_tone_burst() {
    // 500 Hz between 0.9 and 1.1 s of 2 s; envelope deviation 1.9 ms at 500 Hz. Inside
    // [0.92, 1.08] s the 500 Hz row is within 2 % of 1, beyond 30 ms (~16 deviations) of
    // the burst it is below 1e-3.
    let n = 2 * 8192;
    let settings = MorletSettings {
        n_frequencies: 181,
        ..MorletSettings::new(100.0, 1000.0)
    };
    let map = morlet_cwt(&burst(n, 500.0, 0.9, 1.1), FS, &settings).unwrap();
    let row = map
        .frequency_hz
        .iter()
        .position(|&f| (f - 500.0).abs() < 1e-9)
        .unwrap();
    for (t, &time) in map.time_s.iter().enumerate() {
        let m = map.magnitude[t][row];
        if (0.92..=1.08).contains(&time) {
            assert!((m - 1.0).abs() < 0.02, "t = {time}: {m}");
        } else if !(0.87..=1.13).contains(&time) {
            assert!(m < 1e-3, "t = {time}: {m}");
        }
    }
}

#[test]
fn stft_localises_a_tone_burst() {
    // 512-sample frames (62.5 ms): frames that do not touch the burst are at round-off
    // (< 1e-9); those wholly inside show its 504 Hz bin near 1 (within the 0.85-1
    // scalloping band: 500 Hz is a quarter bin off, W(0.25) = 0.95).
    let n = 2 * 8192;
    let settings = StftSettings {
        window_len: 512,
        hop: 128,
        max_frequency_hz: Some(1500.0),
        max_times: 1000,
        ..Default::default()
    };
    let map = stft(&burst(n, 500.0, 0.9, 1.1), FS, &settings).unwrap();
    let half = 256.0 / FS;
    for (t, &time) in map.time_s.iter().enumerate() {
        let peak = map.magnitude[t].iter().copied().fold(0.0, f64::max);
        if time + half < 0.9 || time - half > 1.1 {
            assert!(peak < 1e-9, "t = {time}: {peak}");
        } else if time - half > 0.9 && time + half < 1.1 {
            assert!(peak > 0.85 && peak < 1.0, "t = {time}: {peak}");
        }
    }
}

#[test]
fn morlet_rows_evaluated_at_fewer_instants_keep_an_impulse_peak() {
    // A unit impulse at sample i0 (and -1 at i1, so the mean is zero and removing it
    // changes nothing; 19 envelope deviations of the lowest row away): |W(t, f_j)| peaks
    // at t = i0 at (1 / fs) integral of G_j df = 2 sqrt(2 pi) f_j / (w0 fs) (the discrete
    // sum over the 0.4 Hz bins equals the integral to far below 1e-9). Every row (the
    // low ones at a fraction of the samples) reads it within 0.15 % (0.013 dB: the
    // documented 0.012 dB sampling bound) in the column holding i0, and not above it
    // anywhere.
    let n = 2 * 8192;
    let (i0, i1) = (5000, 13000);
    let mut x = vec![0.0; n];
    x[i0] = 1.0;
    x[i1] = -1.0;
    let settings = MorletSettings {
        omega0: 16.0,
        n_frequencies: 64,
        spacing: FrequencySpacing::Logarithmic,
        ..MorletSettings::new(50.0, 3000.0)
    };
    let map = morlet_cwt(&x, FS, &settings).unwrap();
    let column = (0..map.time_s.len())
        .min_by(|&a, &b| {
            let d = |g: usize| (map.time_s[g] - i0 as f64 / FS).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    for (j, &f) in map.frequency_hz.iter().enumerate() {
        let expected = 2.0 * (2.0 * PI).sqrt() * f / (settings.omega0 * FS);
        let at = map.magnitude[column][j];
        assert!(
            (at / expected - 1.0).abs() < 1.5e-3,
            "{f} Hz: {at} vs {expected}"
        );
        for row in &map.magnitude {
            assert!(row[j] <= expected * (1.0 + 1e-9), "{f} Hz: {}", row[j]);
        }
    }
}

#[test]
fn invalid_settings_are_refused() {
    let mut s = MorletSettings::new(100.0, 5000.0);
    assert!(MorletTransform::new(1024, FS, &s).is_err());
    s.max_frequency_hz = 50.0;
    assert!(MorletTransform::new(1024, FS, &s).is_err());
    s = MorletSettings::new(100.0, 1000.0);
    s.omega0 = f64::NAN;
    assert!(MorletTransform::new(1024, FS, &s).is_err());
    let mut cwt = MorletTransform::new(1024, FS, &MorletSettings::new(100.0, 1000.0)).unwrap();
    assert!(matches!(
        cwt.map(&[0.0; 1000]),
        Err(SpectrumError::LengthMismatch { .. })
    ));
    let settings = StftSettings {
        hop: 0,
        ..Default::default()
    };
    assert!(Stft::new(FS, &settings).is_err());
    assert!(matches!(
        stft(&[0.0; 100], FS, &StftSettings::default()),
        Err(SpectrumError::TooShort { .. })
    ));
}

#[test]
fn map_round_trips_through_json() {
    let map = stft(&sine(2048, 1000.0, 1.0), FS, &StftSettings::default()).unwrap();
    // serde_json's default float parsing is within 1 ulp, not exact: tolerance 1e-15.
    let back: TimeFrequencyMap =
        serde_json::from_str(&serde_json::to_string(&map).unwrap()).unwrap();
    assert_eq!(back.method, map.method);
    assert_eq!(back.time_s, map.time_s);
    assert_eq!(back.frequency_hz, map.frequency_hz);
    for (r, s) in map.magnitude.iter().zip(&back.magnitude) {
        for (x, y) in r.iter().zip(s) {
            assert!((x - y).abs() <= 1e-15 * x.abs());
        }
    }
}
