//! The nonlinear simulation and the linearised model of the reference gearbox agree: the
//! spectral peaks of the shaft motions lie at the linearised shaft frequencies (and so near
//! the paper's Fig. 5 peaks 1771, 1798, 1990 and 2137 Hz).

use model::reference::{PAPER_MODES, PAPER_PEAKS, SHAFT_PEAK_BAND_HZ};
use model::{reference_gearbox, simulate};

/// The calibration bars of issue 14 on the reference gearbox's own run
/// (`docs/reference-gearbox.md`): the run-mean linearised gear-pair modes within 3 % of the
/// paper's 367 and 436 Hz, the shaft modes within 1 % of 1775, 1800, 1989 and 2146 Hz (run
/// mean and shipped linearisation alike), and the largest 1-3 kHz peak of each shaft
/// spectrum within 1.5 % of Fig. 5's 1771, 1798, 1990 and 2137 Hz.
#[test]
fn the_reference_run_reproduces_the_papers_frequencies() {
    let r = simulate(&reference_gearbox()).unwrap();
    let run_mean = r.modal_run_mean.as_ref().unwrap();
    let shipped = r.modal.as_ref().unwrap();
    for (what, dof, paper) in PAPER_MODES {
        let tolerance = if dof.starts_with("phi") { 0.03 } else { 0.01 };
        for (name, modes) in [("run mean", run_mean), ("shipped", shipped)] {
            let f = modes.frequency_of(dof).unwrap();
            assert!(
                (f - paper).abs() < tolerance * paper,
                "{what}, {name}: {f:.1} Hz vs the paper's {paper} Hz"
            );
        }
    }
    for (channel, paper) in PAPER_PEAKS {
        let f = r
            .largest_peak(channel, SHAFT_PEAK_BAND_HZ)
            .unwrap()
            .frequency_hz;
        assert!(
            (f - paper).abs() < 0.015 * paper,
            "{channel}: largest 1-3 kHz peak {f:.1} Hz vs Fig. 5's {paper} Hz"
        );
    }
}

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
        let main = r.largest_peak(channel, SHAFT_PEAK_BAND_HZ).unwrap();
        assert!(
            (main.frequency_hz - linear).abs() < 0.03 * linear,
            "{channel}: main peak {:.1} Hz vs linearised {linear:.1} Hz",
            main.frequency_hz
        );
        // ... and one of the listed peaks is the firing harmonic next to the channel's own
        // mode: the response is a comb at multiples of the firing frequency (26.48 Hz at
        // 794.4 rpm), so the nearest one lies within half a spacing (13.24 Hz, 0.73 % at
        // 1.8 kHz) plus the record's resolution (1.25 Hz).
        let half_spacing = 0.5 * 2.0 * 794.4 / 60.0 + 1.25;
        assert!(
            peaks
                .iter()
                .any(|p| (p.frequency_hz - linear).abs() < half_spacing),
            "{channel}: no peak within {half_spacing} Hz of {linear:.1} Hz in {peaks:?}"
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
        // over the spectra's range: the last row pools the bins up to the Nyquist frequency
        let top = *map.frequency_hz.last().unwrap();
        assert!(
            top > 0.95 * r.time_histories.sample_rate_hz / 2.0
                && top <= r.time_histories.sample_rate_hz / 2.0 + 1e-9,
            "{name}: top row at {top} Hz"
        );
    }
    // The run-mean linearisation is there too, with nothing fitted.
    assert!(r.modal_run_mean.is_some());
}
