//! A measured input record is one period of a repeated signal (issue 14, item 3): sampled
//! from a Fourier input, it must reproduce that input across every repetition, and a run
//! driven by it must reproduce the Fourier run.

use model::config::ExcitationConfig;
use model::excitation::Excitation;
use model::{GearboxConfig, reference_config, simulate};

/// The reference gearbox with its orders shifted in phase, so that the input's acceleration
/// is not zero where the record joins (with zero phases it is, and a natural spline's zero
/// end acceleration would be right by chance).
fn phased_config() -> GearboxConfig {
    let mut c = reference_config();
    if let ExcitationConfig::Fourier { orders, .. } = &mut c.excitation {
        for (o, phase) in orders.iter_mut().zip([40.0, 75.0]) {
            o.phase_deg = phase;
        }
    }
    c
}

/// One period of the reference excitation (orders 2 and 4 of the crank: half a crank
/// revolution) sampled at `rate` Hz, as speed or as angle, the last sample closing the period.
fn sampled_reference(rate: f64, as_angle: bool) -> (f64, ExcitationConfig) {
    let fourier = Excitation::from_config(&phased_config().excitation).expect("an excitation");
    let period = std::f64::consts::PI / fourier.mean_speed();
    let n = (period * rate).round() as usize;
    let time_s: Vec<f64> = (0..=n).map(|i| period * i as f64 / n as f64).collect();
    let states: Vec<_> = time_s.iter().map(|&t| fourier.eval(t)).collect();
    let rpm = 60.0 / (2.0 * std::f64::consts::PI);
    let cfg = if as_angle {
        ExcitationConfig::Measured {
            time_s,
            speed_rpm: None,
            angle_rad: Some(states.iter().map(|s| s.angle).collect()),
        }
    } else {
        ExcitationConfig::Measured {
            time_s,
            speed_rpm: Some(states.iter().map(|s| s.speed * rpm).collect()),
            angle_rad: None,
        }
    };
    (period, cfg)
}

#[test]
fn a_sampled_fourier_input_is_reproduced_across_its_repetitions() {
    let fourier = Excitation::from_config(&phased_config().excitation).expect("an excitation");
    for as_angle in [false, true] {
        let (period, cfg) = sampled_reference(12_000.0, as_angle);
        let measured = Excitation::from_config(&cfg).expect("a record");
        // Around the first three joins and inside the periods, 1 us apart.
        let mut worst = [0.0f64; 3];
        for join in 0..4 {
            for i in -2000..2000 {
                let t = join as f64 * period + i as f64 * 1e-6;
                if t < 0.0 {
                    continue;
                }
                let (a, b) = (fourier.eval(t), measured.eval(t));
                worst[0] = worst[0].max((a.angle - b.angle).abs());
                worst[1] = worst[1].max((a.speed - b.speed).abs());
                worst[2] = worst[2].max((a.accel - b.accel).abs());
            }
        }
        // Spline errors at 12 kHz: (omega h)^4 for the angle, (omega h)^2 for the
        // acceleration, omega = 2 x 83.2 rad/s, h = 1/12000 s. A natural spline would force
        // the angle record's acceleration to 0 at every join (an error of about 500 rad/s^2)
        // and give the speed record's acceleration a jump there.
        let kind = if as_angle { "angle" } else { "speed" };
        assert!(
            worst[0] < 1e-8,
            "{kind} record: angle error {} rad",
            worst[0]
        );
        assert!(
            worst[1] < 1e-5,
            "{kind} record: speed error {} rad/s",
            worst[1]
        );
        assert!(
            worst[2] < 0.05,
            "{kind} record: acceleration error {} rad/s^2 (of 500)",
            worst[2]
        );
        assert!((measured.mean_speed() - fourier.mean_speed()).abs() < 1e-9);
    }
}

#[test]
fn a_run_driven_by_the_sampled_record_reproduces_the_fourier_run() {
    let mut base = phased_config();
    base.simulation.duration_s = 0.045; // crosses the join at 37.8 ms
    base.simulation.discard_s = 0.0;
    base.simulation.tolerance = 1e-10;
    let (_, measured_cfg) = sampled_reference(12_000.0, true);
    let mut measured = base.clone();
    measured.excitation = measured_cfg;
    let a = simulate(&base.validate().unwrap()).unwrap();
    let b = simulate(&measured.validate().unwrap()).unwrap();
    let (films, lateral) = a.max_trajectory_difference(&b);
    // The two inputs differ by the spline error only (under 0.05 rad/s^2): the films agree
    // to well under a nanometre over 45 ms (a 500 rad/s^2 error at the join, as a natural
    // spline of the angle gives, moves them by microns).
    println!("films differ by {films:e} m, shafts by {lateral:e} m");
    assert!(films < 1e-9, "films differ by {films} m");
    assert!(lateral < 1e-10, "shafts differ by {lateral} m");
}

#[test]
fn a_speed_record_whose_ends_disagree_is_refused() {
    let (_, cfg) = sampled_reference(12_000.0, false);
    let mut c = reference_config();
    c.excitation = match cfg {
        ExcitationConfig::Measured {
            time_s,
            speed_rpm: Some(mut v),
            ..
        } => {
            let last = v.len() - 1;
            v[last] += 5.0; // rpm, against a fluctuation of about 65 rpm
            ExcitationConfig::Measured {
                time_s,
                speed_rpm: Some(v),
                angle_rad: None,
            }
        }
        _ => unreachable!(),
    };
    let errors = c.validate().unwrap_err();
    let e = errors
        .0
        .iter()
        .find(|e| e.field.starts_with("excitation.speed_rpm["))
        .unwrap_or_else(|| panic!("no speed_rpm error in {errors:?}"));
    assert!(e.message.contains("must equal the first"), "{}", e.message);
}

#[test]
fn a_record_without_a_signal_builds_no_excitation_and_does_not_validate() {
    let record = ExcitationConfig::Measured {
        time_s: vec![0.0, 0.01, 0.02],
        speed_rpm: None,
        angle_rad: None,
    };
    assert!(Excitation::from_config(&record).is_none());
    let mut c = reference_config();
    c.excitation = record;
    let errors = c
        .validate()
        .expect_err("a record without a signal is refused");
    assert!(
        errors
            .0
            .iter()
            .any(|e| e.field == "excitation" && e.message.contains("speed_rpm or angle_rad")),
        "{errors:?}"
    );
}

/// A record sampled too coarsely for its changes: a speed that steps from 800 to 5 rpm and
/// back. Every sample turns forwards, but the cubic spline through them undershoots below
/// zero after the step down (between samples), and a run would turn the input backwards.
/// Validation computes the spline's extremes in closed form; here they are checked against
/// the spline sampled every 0.1 us, and the record is refused naming the segment.
#[test]
fn a_spline_that_turns_the_input_backwards_between_samples_is_refused() {
    let n = 40;
    let time_s: Vec<f64> = (0..=n).map(|i| i as f64 * 1e-3).collect();
    let speed_rpm: Vec<f64> = (0..=n)
        .map(|i| if (10..30).contains(&i) { 5.0 } else { 800.0 })
        .collect();
    let cfg = ExcitationConfig::Measured {
        time_s: time_s.clone(),
        speed_rpm: Some(speed_rpm),
        angle_rad: None,
    };
    let Excitation::Measured(m) = Excitation::from_config(&cfg).expect("a record") else {
        panic!("a measured record");
    };
    let ((slow_at, slowest), (fast_at, fastest)) = m.speed_extremes();
    let measured = Excitation::Measured(m);
    let (mut lo, mut hi) = ((0, f64::INFINITY), (0, f64::NEG_INFINITY));
    for k in 0..=400_000 {
        let t = k as f64 * 1e-7;
        let v = measured.eval(t).speed;
        let segment = ((t / 1e-3) as usize).min(n - 1);
        if v < lo.1 {
            lo = (segment, v);
        }
        if v > hi.1 {
            hi = (segment, v);
        }
    }
    // The dense minimum can only be at or above the exact one; 0.1 us from a stationary point
    // of a speed with curvature below 1e9 rad/s^3 is within 1e-5 rad/s.
    assert_eq!((slow_at, fast_at), (lo.0, hi.0), "segments");
    assert!(
        slowest <= lo.1 && lo.1 - slowest < 1e-5,
        "{slowest} against {}",
        lo.1
    );
    assert!(
        fastest >= hi.1 && fastest - hi.1 < 1e-5,
        "{fastest} against {}",
        hi.1
    );
    assert!(slowest < 0.0, "the spline turns backwards: {slowest} rad/s");

    let mut c = reference_config();
    c.excitation = cfg;
    let errors = c.validate().unwrap_err().0;
    let field = format!("excitation.speed_rpm[{slow_at}]");
    let e = errors
        .iter()
        .find(|e| e.field == field)
        .unwrap_or_else(|| panic!("{field}: {errors:?}"));
    assert!(e.message.contains("between samples"), "{e:?}");
    let allowed = e.allowed.as_deref().expect("the range");
    assert_eq!((allowed.min, allowed.max), (Some(0.0), Some(10_000.0)));

    // Speeds so small that they round to zero in rad/s (the fuzzer's 5e-324 rpm) leave a
    // spline at rest, not backwards: accepted, as the samples' own range accepts them.
    let mut c = reference_config();
    c.excitation = ExcitationConfig::Measured {
        time_s: time_s[..4].to_vec(),
        speed_rpm: Some(vec![5e-324; 4]),
        angle_rad: None,
    };
    let accepted = c.validate();
    assert!(accepted.is_ok(), "{:?}", accepted.err());

    // A fluctuation the sampling resolves (one cosine over the 40 samples, from 800 down to
    // 20 rpm) keeps the spline forwards.
    let mut c = reference_config();
    let speed_rpm: Vec<f64> = (0..=n)
        .map(|i| 410.0 + 390.0 * model::math::cos(2.0 * std::f64::consts::PI * i as f64 / n as f64))
        .collect();
    c.excitation = ExcitationConfig::Measured {
        time_s,
        speed_rpm: Some(speed_rpm),
        angle_rad: None,
    };
    let accepted = c.validate();
    assert!(accepted.is_ok(), "{:?}", accepted.err());
}
