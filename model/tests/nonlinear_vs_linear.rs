//! The nonlinear simulation and the linearised model of the reference gearbox agree: the
//! spectral peaks of the shaft motions lie at the linearised shaft frequencies (and so near
//! the paper's Fig. 5 peaks 1771, 1798, 1990 and 2137 Hz).

use model::{reference_gearbox, simulate};

#[test]
fn shaft_spectral_peaks_match_the_linearised_shaft_modes() {
    let r = simulate(&reference_gearbox()).unwrap();
    let modal = r.modal.as_ref().unwrap();
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    for channel in ["x1", "y1", "x2", "y2"] {
        let linear = modal
            .modes
            .iter()
            .find(|m| m.dominant_dof == channel)
            .unwrap()
            .frequency_hz;
        let peaks = &r.peaks[channel];
        // The largest peak between 1 and 3 kHz is the shaft mode: within 3 % (issue 3) ...
        let main = peaks
            .iter()
            .filter(|p| p.frequency_hz > 1000.0 && p.frequency_hz < 3000.0)
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
            .unwrap();
        assert!(
            (main.frequency_hz - linear).abs() < 0.03 * linear,
            "{channel}: main peak {:.1} Hz vs linearised {linear:.1} Hz",
            main.frequency_hz
        );
        // ... and one of the listed peaks sits within 0.5 % of the channel's own mode.
        assert!(
            peaks
                .iter()
                .any(|p| (p.frequency_hz - linear).abs() < 0.005 * linear),
            "{channel}: no peak within 0.5 % of {linear:.1} Hz in {peaks:?}"
        );
    }
    // Spectra of the shafts, bearings and wheels, and the maps, are in the result.
    let s = &r.spectra;
    assert!(s.frequency_hz.len() > 1000);
    for name in ["x1", "y2", "bearing_a_x", "bearing_d_y", "accel_phi_rev"] {
        let ch = &s.channels[name];
        assert_eq!(ch.len(), s.frequency_hz.len(), "{name}");
        assert!(ch.iter().all(|x| x.is_finite() && *x >= 0.0));
    }
    for name in ["accel_x1", "accel_y2", "bearing_a_y", "bearing_c_x"] {
        let map = &r.time_frequency[name];
        assert!(
            map.magnitude.len() <= 128 && map.magnitude[0].len() <= 128,
            "{name}"
        );
        assert!(map.frequency_hz.last().unwrap() <= &3000.0);
    }
    // The run-mean linearisation is there too, with nothing fitted.
    assert!(r.modal_run_mean.is_some());
}
