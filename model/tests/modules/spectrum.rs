//! The tests of `model::spectrum`.

use model::math::{cos, sin};
use model::spectrum::*;
use std::f64::consts::PI;

fn sine(n: usize, fs: f64, f: f64, amplitude: f64, phase: f64) -> Vec<f64> {
    (0..n)
        .map(|i| amplitude * cos(2.0 * PI * f * i as f64 / fs + phase))
        .collect()
}

fn argmax(a: &[f64]) -> usize {
    (0..a.len()).max_by(|&i, &j| a[i].total_cmp(&a[j])).unwrap()
}

#[test]
fn bin_centred_sine_gives_its_amplitude_exactly() {
    // Tolerance 1e-12 of the signal's scale (amplitude + |offset|): only round-off, the
    // normalisation is exact on a bin.
    let (n, fs) = (4096, 8192.0);
    let mut analyser = SpectrumAnalyser::new(n).unwrap();
    let f_axis = analyser.frequencies(fs);
    for &(bin, amplitude, phase, offset) in &[
        (200, 1.0, 0.0, 0.0),
        (731, 2.5e-6, 1.1, 3.0),
        (1500, 40.0, -2.0, -7.0),
    ] {
        let f = bin as f64 * fs / n as f64;
        let x: Vec<f64> = sine(n, fs, f, amplitude, phase)
            .iter()
            .map(|v| v + offset)
            .collect();
        let a = analyser.amplitude(&x).unwrap();
        let k = argmax(&a);
        let tol = 1e-12 * (amplitude + f64::abs(offset));
        assert_eq!(k, bin);
        assert!((f_axis[k] - f).abs() < 1e-12);
        assert!((a[k] - amplitude).abs() < tol, "{} vs {amplitude}", a[k]);
        // Hann main lobe: half in each neighbour, nothing elsewhere (mean removed).
        assert!((a[k - 1] - 0.5 * amplitude).abs() < tol);
        assert!((a[k + 1] - 0.5 * amplitude).abs() < tol);
        assert!(a[0] < tol);
        assert!(a[k + 5] < tol);
    }
}

#[test]
fn non_power_of_two_length_and_nyquist_bin() {
    // Tolerance 1e-12 relative. Length 3000 = 2^3 3 5^3; the Nyquist bin is one-sided.
    let (n, fs) = (3000, 3000.0);
    let mut analyser = SpectrumAnalyser::new(n).unwrap();
    let a = analyser.amplitude(&sine(n, fs, 123.0, 0.7, 0.3)).unwrap();
    assert_eq!(a.len(), 1501);
    assert!((a[123] - 0.7).abs() < 1e-12);
    let alternating: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let a = analyser.amplitude(&alternating).unwrap();
    assert!((a[1500] - 1.0).abs() < 1e-12);
}

#[test]
fn scalloping_at_half_a_bin_is_the_hann_value() {
    // The raw bin at half a bin off is W(0.5) = 8/(3 pi) = 0.8488 A; tolerance 1e-3
    // (finite-length correction of the large-L kernel).
    let (n, fs) = (8192, 8192.0);
    let mut analyser = SpectrumAnalyser::new(n).unwrap();
    let a = analyser.amplitude(&sine(n, fs, 1000.5, 1.0, 0.2)).unwrap();
    let top = a[argmax(&a)];
    assert!((top - 8.0 / (3.0 * PI)).abs() < 1e-3, "{top}");
    assert!((hann_kernel(0.5) - 8.0 / (3.0 * PI)).abs() < 1e-12);
}

#[test]
fn peak_refinement_recovers_off_bin_sines() {
    // Tolerances: frequency 1e-6 bins, amplitude 1e-6 relative, over offsets in
    // [-0.5, 0.5] bins at L = 4096, 800 bins from DC (observed: 2e-13 bins, 7e-11; the
    // residual is the finite-L kernel error and the negative-frequency image's leakage).
    let (n, fs) = (4096, 4096.0);
    let mut analyser = SpectrumAnalyser::new(n).unwrap();
    let f_axis = analyser.frequencies(fs);
    let options = PeakOptions {
        max_peaks: 1,
        ..PeakOptions::default()
    };
    for i in 0..=20 {
        let f = 800.0 + (i as f64 - 10.0) / 20.0;
        let a = analyser
            .amplitude(&sine(n, fs, f, 3.0, 0.4 * i as f64))
            .unwrap();
        let p = find_peaks(&f_axis, &a, &options)[0];
        assert!((p.frequency_hz - f).abs() < 1e-6, "{f}: {p:?}");
        assert!((p.amplitude - 3.0).abs() < 3e-6, "{f}: {p:?}");
    }
}

#[test]
fn peak_refinement_near_dc() {
    // 5.3 bins from DC the negative-frequency image leaks into the three bins: tolerance
    // 5e-4 bins and 1e-3 relative (observed up to 1.0e-4 and 2.9e-4 over the phases).
    let (n, fs) = (4096, 4096.0);
    let mut analyser = SpectrumAnalyser::new(n).unwrap();
    let f_axis = analyser.frequencies(fs);
    for &phase in &[0.0, 0.7, 1.4, 2.1] {
        let a = analyser.amplitude(&sine(n, fs, 5.3, 1.0, phase)).unwrap();
        let p = find_peaks(&f_axis, &a, &PeakOptions::default())[0];
        assert!((p.frequency_hz - 5.3).abs() < 5e-4, "{p:?}");
        assert!((p.amplitude - 1.0).abs() < 1e-3, "{p:?}");
    }
}

#[test]
fn peaks_are_sorted_separated_and_in_range() {
    // Three sines; tolerance 0.01 Hz on frequency and 1e-3 relative on amplitude
    // (bins of 0.5 Hz, the sines 40+ Hz apart barely leak into each other with Hann).
    let (n, fs) = (16384, 8192.0);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            0.5 * sin(2.0 * PI * 367.3 * t)
                + 2.0 * sin(2.0 * PI * 1775.1 * t)
                + 1.0 * sin(2.0 * PI * 1820.0 * t)
        })
        .collect();
    let s = spectra(fs, [("x1", x.as_slice())]).unwrap();
    let peaks = &s.peaks(&PeakOptions {
        max_peaks: 3,
        min_separation_hz: 5.0,
        frequency_range_hz: None,
    })["x1"];
    let expected = [(1775.1, 2.0), (1820.0, 1.0), (367.3, 0.5)];
    assert_eq!(peaks.len(), 3);
    for (p, (f, a)) in peaks.iter().zip(expected) {
        assert!((p.frequency_hz - f).abs() < 0.01, "{p:?}");
        assert!((p.amplitude - a).abs() < 1e-3 * a, "{p:?}");
    }
    // Range filter keeps the small low peak only; separation 100 Hz drops 1820.
    let low = find_peaks(
        &s.frequency_hz,
        &s.channels["x1"],
        &PeakOptions {
            max_peaks: 5,
            min_separation_hz: 0.0,
            frequency_range_hz: Some((100.0, 1000.0)),
        },
    );
    assert!((low[0].frequency_hz - 367.3).abs() < 0.01);
    let sep = find_peaks(
        &s.frequency_hz,
        &s.channels["x1"],
        &PeakOptions {
            max_peaks: 2,
            min_separation_hz: 100.0,
            frequency_range_hz: None,
        },
    );
    assert!((sep[0].frequency_hz - 1775.1).abs() < 0.01);
    assert!((sep[1].frequency_hz - 367.3).abs() < 0.01);
}

#[test]
fn decimation_keeps_peak_amplitudes() {
    // The pooled maximum equals the full-resolution peak bin exactly; its frequency is
    // within half a group (the tolerance).
    let (n, fs) = (65536, 16384.0);
    let x = sine(n, fs, 1775.0, 1.3, 0.0);
    let s = spectra(fs, [("y1", x.as_slice())]).unwrap();
    let d = s.decimated(500, 4000.0);
    assert!(d.frequency_hz.len() <= 500);
    assert!(*d.frequency_hz.last().unwrap() <= 4000.0);
    let a = &d.channels["y1"];
    let k = argmax(a);
    assert!((a[k] - 1.3).abs() < 1e-12);
    let group_width = (d.frequency_hz[1] - d.frequency_hz[0]).abs();
    assert!((d.frequency_hz[k] - 1775.0).abs() <= 0.5 * group_width);
    // Small enough spectra pass through unchanged.
    let same = s.decimated(usize::MAX, f64::INFINITY);
    assert_eq!(same, s);
}

#[test]
fn spectra_round_trip_through_json() {
    let x = sine(64, 64.0, 4.0, 1.0, 0.0);
    let s = spectra(64.0, [("x1", x.as_slice()), ("x2", x.as_slice())]).unwrap();
    // serde_json's default float parsing is within 1 ulp, not exact: tolerance 1e-15.
    let back: Spectra = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back.frequency_hz, s.frequency_hz);
    for (name, a) in &s.channels {
        for (x, y) in a.iter().zip(&back.channels[name]) {
            assert!((x - y).abs() <= 1e-15 * x.abs());
        }
    }
    let p = Peak {
        frequency_hz: 1.5,
        amplitude: 2.0,
    };
    let json = serde_json::to_string(&p).unwrap();
    assert_eq!(json, r#"{"frequency_hz":1.5,"amplitude":2.0}"#);
}

#[test]
fn errors_name_the_problem() {
    assert!(matches!(
        SpectrumAnalyser::new(4),
        Err(SpectrumError::TooShort { len: 4, .. })
    ));
    let mut analyser = SpectrumAnalyser::new(16).unwrap();
    assert!(matches!(
        analyser.amplitude(&[0.0; 15]),
        Err(SpectrumError::LengthMismatch { .. })
    ));
    let mut x = vec![0.0; 16];
    x[3] = f64::NAN;
    assert!(matches!(
        analyser.amplitude(&x),
        Err(SpectrumError::NonFinite { index: 3, .. })
    ));
    let a = [0.0; 32];
    let b = [0.0; 31];
    let err = spectra(10.0, [("a", &a[..]), ("b", &b[..])]).unwrap_err();
    assert!(matches!(err, SpectrumError::LengthMismatch { ref what, .. } if what == "b"));
    let mut c = [0.0; 32];
    c[5] = f64::INFINITY;
    let err = spectra(10.0, [("c", &c[..])]).unwrap_err();
    assert!(matches!(err, SpectrumError::NonFinite { ref what, index: 5 } if what == "c"));
    assert!(spectra(0.0, [("a", &a[..])]).is_err());
}
