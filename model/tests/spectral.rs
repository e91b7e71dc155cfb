//! The spectral tools against the eigen solver: the free response of a linear system, built
//! from its own modes, must show spectral peaks and time-frequency ridges at the natural
//! frequencies (the same agreement the project asks of the nonlinear run and the linearised
//! model).

use model::eigen::natural_modes;
use model::math::cos;
use model::spectrum::{PeakOptions, spectra};
use model::timefreq::{MorletSettings, StftSettings, morlet_cwt, stft};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

const FS: f64 = 16384.0;

/// A grounded three-mass chain with modes between a few hundred and ~2000 Hz, and its free
/// undamped response from a unit modal amplitude in every mode: x(t) = sum phi_i cos(w_i t).
fn chain_response(n: usize) -> (Vec<f64>, Vec<[f64; 3]>) {
    let (m, k) = (1.0, 4.0e7);
    let stiffness = Matrix3::new(2.0 * k, -k, 0.0, -k, 2.0 * k, -k, 0.0, -k, 2.0 * k);
    let mass = Matrix3::from_diagonal(&Vector3::new(m, 2.0 * m, 0.5 * m));
    let modes = natural_modes(&stiffness, &mass).unwrap();
    let f: Vec<f64> = modes.iter().map(|m| m.frequency_hz).collect();
    let x = (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            let mut v = [0.0; 3];
            for mode in &modes {
                let c = cos(2.0 * PI * mode.frequency_hz * t);
                for (d, vd) in v.iter_mut().enumerate() {
                    *vd += mode.shape[d] * c;
                }
            }
            v
        })
        .collect();
    (f, x)
}

#[test]
fn spectral_peaks_of_a_free_response_are_the_natural_frequencies() {
    // 1 s at 16384 Hz: 1 Hz bins; modes near 643, 1517 and 2093 Hz. Tolerance 0.01 Hz (the
    // peaks are > 500 bins apart, so the Hann leakage between them is far below that).
    let n = 16384;
    let (freqs, x) = chain_response(n);
    let channels: Vec<(String, Vec<f64>)> = (0..3)
        .map(|d| (format!("x{d}"), x.iter().map(|v| v[d]).collect()))
        .collect();
    let s = spectra(FS, channels.iter().map(|(n, v)| (n.as_str(), v.as_slice()))).unwrap();
    let peaks = s.peaks(&PeakOptions {
        max_peaks: 3,
        min_separation_hz: 50.0,
        frequency_range_hz: Some((10.0, 4000.0)),
    });
    let mut found: Vec<f64> = peaks["x0"].iter().map(|p| p.frequency_hz).collect();
    found.sort_by(f64::total_cmp);
    assert_eq!(found.len(), 3);
    for (f, e) in found.iter().zip(&freqs) {
        assert!((f - e).abs() < 0.01, "{f} vs {e} Hz");
    }
    // The browser copy keeps the peaks' amplitudes.
    let d = s.decimated(400, 4000.0);
    let max_full = s.channels["x1"].iter().copied().fold(0.0, f64::max);
    let max_dec = d.channels["x1"].iter().copied().fold(0.0, f64::max);
    assert_eq!(max_full, max_dec);
}

#[test]
fn time_frequency_maps_show_the_modes_as_steady_ridges() {
    // The strongest row at mid-time lies within one row spacing of a natural frequency
    // (Morlet: 10 Hz rows; STFT: 8 Hz bins of 2048-sample frames, pooled 2 to 1 below
    // 4096 Hz -> 16 Hz rows).
    let n = 16384;
    let (freqs, x) = chain_response(n);
    let x0: Vec<f64> = x.iter().map(|v| v[0]).collect();
    let near_a_mode = |f: f64, tol: f64| freqs.iter().any(|e| (f - e).abs() <= tol);

    let settings = MorletSettings {
        n_frequencies: 251,
        ..MorletSettings::new(100.0, 2600.0)
    };
    let morlet = morlet_cwt(&x0, FS, &settings).unwrap();
    let mid = morlet.time_s.len() / 2;
    assert!(near_a_mode(morlet.ridge()[mid], 10.0));

    let short = stft(
        &x0,
        FS,
        &StftSettings {
            window_len: 2048,
            hop: 512,
            max_frequency_hz: Some(4096.0),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(short.frequency_hz.len() <= 256 && short.time_s.len() <= 256);
    for f in short.ridge() {
        assert!(near_a_mode(f, 16.0), "{f}");
    }
}
