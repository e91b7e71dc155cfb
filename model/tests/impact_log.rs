//! The impact log (issue 13) against the metrics it is recorded with, and the order marks and
//! resonances of a real run.

use model::metrics::{Flank, Impact};
use model::{MeshId, SimulationResult, reference_config, simulate};
use std::collections::BTreeMap;

fn run(adjust: impl FnOnce(&mut model::GearboxConfig)) -> SimulationResult {
    let mut c = reference_config();
    adjust(&mut c);
    simulate(&c.validate().unwrap()).unwrap()
}

/// Checks that the log has, per gear and flank, exactly the metrics' impact count, and that
/// every record is consistent with the metrics' definitions; returns the total count.
fn check_log(r: &SimulationResult, impact_level: f64) -> usize {
    let mut counts: BTreeMap<(MeshId, Flank), u64> = BTreeMap::new();
    for i in &r.impacts {
        *counts.entry((i.gear, i.flank)).or_default() += 1;
    }
    for (id, g) in &r.metrics.gears {
        let drive = counts.get(&(*id, Flank::Drive)).copied().unwrap_or(0);
        let coast = counts.get(&(*id, Flank::Coast)).copied().unwrap_or(0);
        assert_eq!((drive, coast), (g.impacts_drive, g.impacts_coast), "{id}");
        let of_gear: Vec<&Impact> = r.impacts.iter().filter(|i| i.gear == *id).collect();
        if let Some(max) = of_gear
            .iter()
            .map(|i| i.approach_velocity_m_s)
            .max_by(f64::total_cmp)
        {
            assert_eq!(max, g.max_impact_velocity_m_s, "{id}");
        }
        let smallest = |flank: Flank| {
            of_gear
                .iter()
                .filter(|i| i.flank == flank)
                .map(|i| i.min_film_m)
                .fold(f64::INFINITY, f64::min)
        };
        // No logged film below the run's smallest film.
        assert!(smallest(Flank::Drive) >= g.min_film_drive_m, "{id} drive");
        assert!(smallest(Flank::Coast) >= g.min_film_coast_m, "{id} coast");
        // Rattle power = the impacts' energy per recorded second, but for an impact cut by
        // the end of the record (the metrics leave out one still closing).
        let energy = |only_cut: bool| -> f64 {
            of_gear
                .iter()
                .filter(|i| !only_cut || i.truncated)
                .map(|i| i.energy_j)
                .sum()
        };
        let t = r.metrics.recorded_s;
        assert!(
            (energy(false) / t - g.rattle_power_w).abs()
                <= energy(true) / t + 1e-9 * g.rattle_power_w,
            "{id}: {} vs {}",
            energy(false) / t,
            g.rattle_power_w
        );
    }
    let end = r.metrics.recorded_s;
    for w in r.impacts.windows(2) {
        assert!(w[0].time_s <= w[1].time_s);
    }
    for i in &r.impacts {
        assert!(i.time_s >= 0.0 && i.time_s <= end + 1e-12, "{i:?}");
        assert!(i.min_film_m < impact_level && i.min_film_m > 0.0, "{i:?}");
        assert!(i.peak_load_n > 0.0 && i.energy_j >= 0.0 && i.duration_s >= 0.0);
    }
    r.impacts.len()
}

#[test]
fn the_log_matches_the_metrics_on_the_reference_run_and_on_a_faster_one() {
    let reference = run(|_| {});
    let n = check_log(&reference, 5e-6);
    assert!(n > 100, "{n} impacts");
    // At 900 rpm (0.6 s, 0.4 s recorded): more impacts per second (measured 655 against
    // 570; twice the firing-order amplitude gives fewer, harder ones).
    let faster = run(|c| {
        c.simulation.duration_s = 0.6;
        if let model::config::ExcitationConfig::Fourier { mean_speed_rpm, .. } = &mut c.excitation {
            *mean_speed_rpm = 900.0;
        }
    });
    let m = check_log(&faster, 5e-6);
    let rate = |r: &SimulationResult, n: usize| n as f64 / r.metrics.recorded_s;
    assert!(
        rate(&faster, m) > 1.1 * rate(&reference, n),
        "{m} vs {n} impacts"
    );
    assert_eq!(faster.orders.as_ref().unwrap().firing_frequency_hz, 30.0);

    // The order marks of the reference run: firing order 2 at 794.4 rpm (26.48 Hz), the 4th
    // and 6th pairs one mesh mark.
    let o = reference.orders.as_ref().unwrap();
    assert_eq!(o.firing_order, 2.0);
    assert!((o.firing_frequency_hz - 2.0 * 794.4 / 60.0).abs() < 1e-9);
    let labels: Vec<&str> = o.mesh.iter().map(|m| m.label.as_str()).collect();
    assert_eq!(labels, ["reverse", "1st", "2nd", "3rd", "5th", "4th, 6th"]);
    assert!((o.mesh[5].order - 38.0).abs() < 1e-9, "{:?}", o.mesh[5]);
    // Resonances: each spectrum's strongest one holds several firing harmonics, and none of
    // a channel's resonances overlap.
    for (channel, rs) in &reference.resonances {
        for (a, b) in rs.iter().zip(rs.iter().skip(1)) {
            assert!(a.strongest.amplitude >= b.strongest.amplitude, "{channel}");
        }
        for (i, a) in rs.iter().enumerate() {
            for b in &rs[i + 1..] {
                assert!(a.band_hz[1] < b.band_hz[0] || b.band_hz[1] < a.band_hz[0]);
            }
        }
    }
    let x1 = &reference.resonances["x1"][0];
    assert!(x1.lines >= 3, "{x1:?}");
}
