//! The tests of `model::analysis`.

use model::analysis::*;
use model::math::sin;
use model::spectrum::SpectrumError;
use model::timefreq::stft;
use std::f64::consts::PI;

#[test]
fn an_angle_about_its_mean_rotation_is_its_vibration() {
    // a wheel turning at 50 rad/s from 3 rad with a 1 mrad vibration at 100 Hz
    let fs = 12_000.0;
    let t: Vec<f64> = (0..9601).map(|i| i as f64 / fs).collect();
    let vib = |t: f64| 1e-3 * sin(2.0 * PI * 100.0 * t);
    let phi: Vec<f64> = t.iter().map(|&t| 3.0 + 50.0 * t + vib(t)).collect();
    let v = about_mean_rotation(&t, &phi);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    assert!(mean.abs() < 1e-12, "mean {mean}");
    // the vibration is what is left (the line fitted to a whole number of periods, 80,
    // plus one sample: the fit takes a trace of it, far below its amplitude)
    let worst = t
        .iter()
        .zip(&v)
        .map(|(&t, &x)| (x - vib(t)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 2e-5, "largest difference {worst} rad");
    assert_eq!(about_mean_rotation(&[], &[]), Vec::<f64>::new());
    assert_eq!(about_mean_rotation(&[0.5], &[2.0]), vec![0.0]);
}

#[test]
fn the_fine_map_covers_the_spectra_on_a_finer_grid() {
    let fs = 12_000.0;
    let x: Vec<f64> = (0..9601)
        .map(|i| sin(2.0 * PI * 4500.0 * i as f64 / fs))
        .collect();
    let coarse = stft(&x, fs, &map_settings(x.len(), false)).unwrap();
    let fine = fine_map(&x, fs).unwrap();
    assert_eq!(*fine.frequency_hz.last().unwrap(), fs / 2.0);
    assert!(fine.time_s.len() > coarse.time_s.len());
    assert!(fine.frequency_hz.len() > coarse.frequency_hz.len());
    // every bin of a 512-sample frame (23.4 Hz apart), the sine on its ridge
    assert_eq!(fine.frequency_hz.len(), 257);
    for f in fine.ridge() {
        assert!((f - 4500.0).abs() <= fs / 512.0, "ridge at {f} Hz");
    }
}

#[test]
fn the_morlet_map_has_a_log_grid_inside_the_record_and_below_nyquist() {
    // 0.8 s at 12 kHz (the reference run): rows 50 Hz to 6000 / 1.125 Hz with equal
    // ratios, 256 x 256 cells at most; a 437 Hz sine (Fig. 7's 6th-pair line) lies on
    // the ridge within one row spacing in the interior (the ends see the zero padding).
    let fs = 12_000.0;
    let x: Vec<f64> = (0..9600)
        .map(|i| 0.3 * sin(2.0 * PI * 437.0 * i as f64 / fs))
        .collect();
    let map = morlet_map(&x, fs).unwrap();
    let f = &map.frequency_hz;
    assert_eq!(map.method, "morlet");
    assert_eq!(f.len(), MORLET_CELLS);
    assert!(map.time_s.len() <= MORLET_CELLS && map.time_s.len() > MORLET_CELLS / 2);
    assert!((f[0] - 50.0).abs() < 1e-9);
    assert!((f[f.len() - 1] - 6000.0 / 1.125).abs() < 1e-6);
    let ratio = f[1] / f[0];
    for w in f.windows(2) {
        assert!((w[1] / w[0] - ratio).abs() < 1e-9);
    }
    let ridge = map.ridge();
    for (t, r) in map.time_s.iter().zip(&ridge) {
        if (0.2..0.6).contains(t) {
            assert!(
                (r / 437.0 - 1.0).abs() <= ratio - 1.0,
                "t {t}: ridge {r} Hz"
            );
        }
    }
    // a short record: the lowest row's envelope deviation w0 / (2 pi f) is T / 8
    let short = morlet_settings(2281, fs);
    let sigma = MORLET_OMEGA0 / (2.0 * PI * short.min_frequency_hz);
    assert!((sigma - 2281.0 / fs / 8.0).abs() < 1e-12, "{sigma}");
}

#[test]
fn too_short_a_record_or_too_low_a_rate_has_no_morlet_map() {
    let fs = 12_000.0;
    let x = vec![0.0; 46];
    match morlet_map(&x[..45], fs) {
        Err(SpectrumError::TooShort { len: 45, min, .. }) => {
            assert_eq!(min, 46);
            assert!(morlet_map(&x[..min], fs).is_ok());
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        morlet_map(&vec![0.0; 1000], 112.5),
        Err(SpectrumError::InvalidParameter {
            name: "sample_rate_hz",
            ..
        })
    ));
    assert!(morlet_map(&vec![0.0; 1000], 113.0).is_ok());
}
