//! The tests of `model::metrics`.

use model::config::MeshId;
use model::metrics::*;
use model::system::FilmState;

/// An accumulator for one gear (the 3rd), impact level 5 um, re-arm level 10 um.
fn one_gear() -> MetricsAccumulator {
    let gear = GearData {
        id: MeshId::Third,
        wheel: 0,
        inertia: 1e-3,
        base_radius_wheel: 0.05,
        cos_beta_b: 1.0,
        drag_torque: 0.0,
        rattle_ratio: None,
    };
    MetricsAccumulator::new(vec![gear], 5e-6, 10e-6)
}

/// The accumulator after a sequence of drive films (um, steps of 0.1 ms; load 100 N / h
/// in um), coast film held at 50 um, closing where the film falls and opening where it
/// rises.
fn after_drive_films(films_um: &[f64]) -> MetricsAccumulator {
    let mut acc = one_gear();
    let film = |i: usize| {
        let h = films_um[i] * 1e-6;
        let next = films_um.get(i + 1).copied().unwrap_or(films_um[i]) * 1e-6;
        FilmState {
            h,
            h_dot: (next - h) / 1e-4,
            load: 100.0 / films_um[i],
            rolling_stiffness: 0.0,
        }
    };
    let coast = FilmState {
        h: 50e-6,
        ..FilmState::default()
    };
    acc.start(&[film(0), coast]);
    for i in 1..films_um.len() {
        acc.step(1e-4, &[film(i), coast], &[0.0], &[0.0], 1e-9);
    }
    acc
}

/// Drive-flank impacts counted over a sequence of drive films (um).
fn drive_impacts(films_um: &[f64]) -> u64 {
    after_drive_films(films_um).finish(1.0).gears[&MeshId::Third].impacts_drive
}

#[test]
fn a_flank_starting_between_the_levels_is_not_armed() {
    // Starts at 7 um (between the 5 um impact and 10 um re-arm levels) and falls to 3 um:
    // no rise above the re-arm level, so no impact (the old rule armed it and counted one).
    assert_eq!(drive_impacts(&[7.0, 6.0, 4.0, 3.0, 4.0]), 0);
    // It counts once it has risen above the re-arm level.
    assert_eq!(drive_impacts(&[7.0, 4.0, 3.0, 8.0, 12.0, 6.0, 3.0, 4.0]), 1);
    // A flank that starts above the re-arm level is armed at once.
    assert_eq!(drive_impacts(&[12.0, 6.0, 3.0, 4.0]), 1);
}

#[test]
fn the_log_records_each_counted_impact_with_its_crossing_minimum_and_load() {
    // Drive film (um) at steps of 0.1 ms: falls through 5 um between 8 and 4 (crossing at
    // 3/4 of the step), reaches 2, rises; a second dip without re-arm is not logged; after
    // rising above 10 um the next fall is logged and the record ends inside it.
    let acc = after_drive_films(&[12.0, 8.0, 4.0, 2.0, 3.0, 6.0, 4.0, 7.0, 11.0, 9.0, 3.0, 2.5]);
    let log = acc.impacts();
    let m = acc.finish(1.0);
    let g = &m.gears[&MeshId::Third];
    assert_eq!(log.len() as u64, g.impacts_drive + g.impacts_coast);
    assert_eq!(log.len(), 2);
    let first = log[0];
    assert_eq!((first.gear, first.flank), (MeshId::Third, Flank::Drive));
    assert!((first.time_s - 1.75e-4).abs() < 1e-12, "{first:?}");
    assert!((first.min_film_m - 2e-6).abs() < 1e-15);
    assert!((first.peak_load_n - 50.0).abs() < 1e-12);
    // From the crossing on, the film closes at 2 um per 0.1 ms (0.02 m/s, cos(beta_b) = 1)
    // until it opens: the same velocity as the metrics'.
    assert!((first.approach_velocity_m_s - 0.02).abs() < 1e-12);
    assert!((g.max_impact_velocity_m_s - 0.02).abs() < 1e-12);
    let m_eq = 1e-3 / (0.05 * 0.05);
    assert!((first.energy_j - 0.5 * m_eq * 0.02 * 0.02).abs() < 1e-15);
    // Below 5 um from 1.75e-4 to the step ending at 5e-4.
    assert!((first.duration_s - 3.25e-4).abs() < 1e-12);
    assert!(!first.truncated);
    assert!(log[1].truncated && (log[1].min_film_m - 2.5e-6).abs() < 1e-15);
    assert!(log[1].time_s > first.time_s);
}

#[test]
fn the_time_mean_stiffness_is_exact_for_a_linear_history_on_uneven_steps() {
    // K(t) = 1e6 (1 + t / 1 ms) over 1 ms in steps of 0.1, 0.01 and 0.001 ms, as an
    // adaptive integrator takes them towards an impact: the mean is 1.5e6 N/m. The
    // right-end rectangle rule used before gives 1.527e6 here, 1.8 % high (each step
    // counts its end value for its whole length; the long steps weigh that most).
    let mut acc = one_gear();
    let film = |t: f64| FilmState {
        h: 50e-6,
        rolling_stiffness: 1e6 * (1.0 + t / 1e-3),
        ..FilmState::default()
    };
    acc.start(&[film(0.0), film(0.0)]);
    let mut steps = vec![1e-4; 5];
    steps.extend([1e-5; 40]);
    steps.extend([1e-6; 100]);
    let mut t = 0.0;
    // The first step starts from the state the record starts with.
    acc.step(0.0, &[film(0.0), film(0.0)], &[0.0], &[0.0], 1e-9);
    for dt in steps {
        t += dt;
        acc.step(dt, &[film(t), film(t)], &[0.0], &[0.0], 1e-9);
    }
    assert!((t - 1e-3).abs() < 1e-15);
    let m = acc.finish(1.0).gears[&MeshId::Third].mean_film_stiffness_drive_n_per_m;
    assert!((m - 1.5e6).abs() < 1e-6 * 1.5e6, "mean stiffness {m}");
}
