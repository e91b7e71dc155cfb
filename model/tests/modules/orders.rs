//! The tests of `model::orders`.

use model::config::MeshId;
use model::math::cos;
use model::orders::*;
use model::spectrum::spectra;
use std::collections::BTreeMap;
use std::f64::consts::PI;

#[test]
fn orders_marks_and_mesh_labels() {
    assert!((order_of(26.48, 794.4) - 2.0).abs() < 1e-3);
    let mesh = BTreeMap::from([
        (MeshId::Third, 384.0),
        (MeshId::Fourth, 503.1),
        (MeshId::Sixth, 503.1),
        (MeshId::Fifth, 463.4),
    ]);
    let o = engine_orders(
        794.4,
        firing_order(FiringSource::Fourier(&[(2.0, 28.7), (4.0, 4.0)]), 13.24),
        &mesh,
        100.0,
    );
    assert_eq!(o.firing_order, 2.0);
    assert!((o.firing_frequency_hz - 26.48).abs() < 1e-12);
    let labels: Vec<&str> = o
        .firing_harmonics
        .iter()
        .map(|h| h.label.as_str())
        .collect();
    assert_eq!(labels, ["EO2", "EO4", "EO6"]);
    let mesh_labels: Vec<&str> = o.mesh.iter().map(|m| m.label.as_str()).collect();
    assert_eq!(mesh_labels, ["3rd", "5th", "4th, 6th"]);
    assert_eq!(o.mesh[2].pairs, [MeshId::Fourth, MeshId::Sixth]);
    assert!((o.mesh[2].order - 503.1 / 13.24).abs() < 1e-12);
    // A 3-cylinder engine's configuration: firing at order 1.5.
    let (f, _) = firing_order(FiringSource::Fourier(&[(1.5, 20.0), (3.0, 5.0)]), 13.0);
    assert_eq!(f, 1.5);
    assert_eq!(firing_order(FiringSource::Fourier(&[]), 13.0).0, 2.0);
    // A recorded speed fluctuating at order 2 (and weaker at order 4).
    let fs = 1000.0;
    let speed: Vec<f64> = (0..2000)
        .map(|i| {
            let t = i as f64 / fs;
            80.0 + 3.0 * cos(2.0 * PI * 26.0 * t) + 0.5 * cos(2.0 * PI * 52.0 * t)
        })
        .collect();
    assert_eq!(firing_order(FiringSource::Record(&speed, fs), 13.0).0, 2.0);
}

#[test]
fn a_firing_comb_on_one_resonance_is_one_resonance() {
    // Lines at every firing harmonic (26.5 Hz), their amplitudes shaped by a resonance at
    // 1760 Hz (Q = 40) and a weaker one at 600 Hz, plus a floor: the five strongest lines
    // near 1760 Hz are one resonance whose strongest line is the harmonic nearest 1760.
    let (fs, n, ff) = (12_000.0, 9601, 26.5);
    let response = |f: f64, f0: f64, q: f64| {
        let r = f / f0;
        1.0 / ((1.0 - r * r).powi(2) + (r / q).powi(2)).sqrt()
    };
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (1..220)
                .map(|k| {
                    let f = k as f64 * ff;
                    let a = 1e-3 * (response(f, 1760.0, 40.0) + 0.3 * response(f, 600.0, 20.0));
                    a * cos(2.0 * PI * f * t + 0.1 * k as f64)
                })
                .sum()
        })
        .collect();
    let s = spectra(fs, [("x", x.as_slice())]).unwrap();
    let r = group_resonances(&s.frequency_hz, &s.channels["x"], ff / 2.0, ff, 10);
    assert!(r.len() >= 2, "{r:?}");
    let top = r[0];
    // The strongest line: 66 x 26.5 = 1749 Hz (nearest 1760 from below, the larger).
    let expected = (1..220)
        .map(|k| k as f64 * ff)
        .max_by(|a, b| response(*a, 1760.0, 40.0).total_cmp(&response(*b, 1760.0, 40.0)))
        .unwrap();
    assert!(
        (top.strongest.frequency_hz - expected).abs() < 0.1,
        "{top:?}"
    );
    assert_eq!(top.strongest.harmonic, (expected / ff).round() as usize);
    assert!((top.strongest.order - 2.0 * top.strongest.harmonic as f64).abs() < 0.01);
    // Its band spans the lines standing out of the comb, on both sides of 1760 Hz.
    assert!(top.lines >= 3 && top.band_hz[0] < 1760.0 && top.band_hz[1] > 1760.0);
    assert!((top.centre_hz - 1760.0).abs() < ff, "{top:?}");
    // No second resonance inside the first's band; the 600 Hz one is found.
    assert!(
        r[1..]
            .iter()
            .all(|o| o.band_hz[1] < top.band_hz[0] || o.band_hz[0] > top.band_hz[1])
    );
    assert!(
        r.iter().any(|o| (o.centre_hz - 600.0).abs() < 2.0 * ff),
        "{r:?}"
    );
    // An unresolved comb gives nothing.
    assert!(group_resonances(&s.frequency_hz, &s.channels["x"], 1.0, 2.0, 10).is_empty());
}
