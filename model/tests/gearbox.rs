//! The assembled gearbox: tangents, excitation, bearings, geometry, convergence and films.

use model::bearing::BearingLaw;
use model::config::{ContactLength, ExcitationConfig};
use model::excitation::Excitation;
use model::gear::{ContactModel, Flank, MeshGeometry};
use model::math::{cos, powf, sin};
use model::system::{Dynamics, Evaluation, GEARBOX_DOF, System};
use model::{MeshId, reference_config, reference_gearbox, simulate};
use nalgebra::SVector;

fn short(duration: f64, step: f64, film_change: f64) -> model::Gearbox {
    let mut c = reference_config();
    c.simulation.duration_s = duration;
    c.simulation.discard_s = 0.0;
    c.simulation.integrator = model::config::IntegratorKind::Newmark;
    c.simulation.step_s = step;
    c.simulation.max_film_change = film_change;
    c.simulation.sample_rate_hz = 48_000.0;
    c.validate().unwrap()
}

#[test]
fn linear_acceleration_method_converges_at_second_order() {
    // 20 ms of the reference gearbox; the error of each step size is measured against a run
    // at 0.0625 us. Second order: halving the step divides the error by about 4 (accepted: 3
    // to 6) from 1 us on (from 2 us to 1 us the lighter 6th wheel of issue 14's calibration
    // gives 2.9: not yet asymptotic). At 1 us the films are within 5 nm of the converged
    // answer.
    let steps = [2e-6, 1e-6, 0.5e-6, 0.25e-6, 0.0625e-6];
    let runs: Vec<_> = steps
        .iter()
        .map(|&dt| simulate(&short(0.02, dt, 0.1 * dt / 1e-6)).unwrap())
        .collect();
    let finest = runs.last().unwrap();
    let errors: Vec<(f64, f64)> = runs[..4]
        .iter()
        .map(|r| r.max_trajectory_difference(finest))
        .collect();
    for w in errors.windows(2).skip(1) {
        let ratio = w[0].0 / w[1].0;
        assert!(
            (3.0..6.0).contains(&ratio),
            "error ratio {ratio} in {errors:?}"
        );
    }
    assert!(
        errors[1].0 < 5e-9,
        "line-of-action error at 1 us: {:?}",
        errors[1]
    );
    assert!(
        errors[1].1 < 0.5e-9,
        "lateral error at 1 us: {:?}",
        errors[1]
    );
}

#[test]
fn the_wheels_never_pass_through_the_oil_film() {
    let mut c = reference_config();
    c.simulation.duration_s = 0.5;
    c.simulation.discard_s = 0.1;
    let r = simulate(&c.validate().unwrap()).unwrap();
    for (id, g) in &r.metrics.gears {
        assert!(
            g.min_film_drive_m > 0.0 && g.min_film_coast_m > 0.0,
            "{id}: {g:?}"
        );
    }
    assert_eq!(r.metrics.film_floor_steps, 0, "films reached the floor");
    // Every channel has its unit, the one `channel_unit` gives its name.
    let th = &r.time_histories;
    assert_eq!(th.units.len(), th.channels.len());
    for name in th.channels.keys() {
        let unit = model::simulate::channel_unit(name);
        assert!(unit.is_some_and(|u| !u.is_empty()), "{name}: no unit");
        assert_eq!(th.units.get(name).map(String::as_str), unit, "{name}");
    }
    for (name, x) in &r.time_histories.channels {
        if name.starts_with("film_") {
            assert!(x.iter().all(|h| *h > 0.0), "{name} not positive");
        }
    }
    // Every gear of the reference rattles, as its rattle ratio > 1 predicts.
    for (id, g) in &r.metrics.gears {
        let ratio = g.rattle_ratio.unwrap();
        assert_eq!(
            g.rattles,
            ratio > 1.0,
            "{id}: ratio {ratio}, rattles {}",
            g.rattles
        );
        assert!(g.impacts_drive + g.impacts_coast > 0, "{id}");
    }
}

#[test]
fn a_channel_unit_follows_from_its_name() {
    use model::simulate::channel_unit;
    let cases = [
        ("phi_3", Some("rad")),
        ("phi_rev", Some("rad")),
        ("y2", Some("m")),
        ("accel_phi_1", Some("rad/s^2")),
        ("accel_x1", Some("m/s^2")),
        ("film_5th_coast", Some("m")),
        ("load_2nd_drive", Some("N")),
        ("bearing_out1_a_x", Some("N")),
        ("speed_in", Some("rad/s")),
        ("accel_speed_in", None),
        ("x3", None),
        ("time_s", None),
    ];
    for (name, unit) in cases {
        assert_eq!(channel_unit(name), unit, "{name}");
    }
}

/// Tolerance 1e-4 relative (the central differences themselves are good to ~1e-7).
#[test]
fn newton_tangents_match_finite_differences_of_the_forces() {
    let gearbox = reference_gearbox();
    let system = System::gearbox(&gearbox);
    let (mut q, mut v) = system.initial_state();
    let t = 0.0123;
    // Wheels at their kinematic positions at time t ...
    let phi_in = system.excitation().eval(t).angle;
    for m in system.meshes() {
        let (rbp, rbw) = m.contact().geometry().base_radius;
        let pinion = match m.pinion() {
            model::system::Pinion::Input => phi_in,
            model::system::Pinion::Dof(p) => q[p],
        };
        q[m.wheel()] = pinion * rbp / rbw;
    }
    // ... then a state with every film well inside the backlash, some closing, shafts displaced.
    let offsets = [1.0e-4, -2.0e-4, 3.0e-4, -1.5e-4, 2.5e-4, -1.0e-4, 1.2e-4].map(|x| 0.3 * x);
    for (i, o) in offsets.iter().enumerate() {
        q[i] += o;
        v[i] += 10.0 * o;
    }
    for (i, x) in [3e-6, -2e-6, 4e-6, -1e-6].iter().enumerate() {
        q[7 + i] += x;
        v[7 + i] += 1e3 * x;
    }
    let mut e = Evaluation::<GEARBOX_DOF>::default();
    system.evaluate(t, &q, &v, true, &mut e);
    for f in &e.films[..e.film_count] {
        assert!(
            f.h > 5e-6 && f.h_dot.abs() > 1e-4,
            "state too close to a switch: {f:?}"
        );
    }
    let force = |q: &SVector<f64, GEARBOX_DOF>, v: &SVector<f64, GEARBOX_DOF>| {
        let mut e = Evaluation::<GEARBOX_DOF>::default();
        system.evaluate(t, q, v, false, &mut e);
        e.force
    };
    let scale = system.length_scale();
    for j in 0..GEARBOX_DOF {
        for (tangent, by_v) in [(&e.stiffness, false), (&e.damping, true)] {
            let step = if by_v { 1e-4 } else { 1e-9 } / scale[j];
            let (mut a, mut b) = ((q, v), (q, v));
            if by_v {
                a.1[j] += step;
                b.1[j] -= step;
            } else {
                a.0[j] += step;
                b.0[j] -= step;
            }
            let fd = -(force(&a.0, &a.1) - force(&b.0, &b.1)) / (2.0 * step);
            for i in 0..GEARBOX_DOF {
                let (x, y) = (tangent[(i, j)], fd[i]);
                let tol = 1e-4 * y.abs().max(1e-6 * tangent.column(j).amax()) + 1e-9;
                assert!(
                    (x - y).abs() <= tol,
                    "{} ({i},{j}): tangent {x:.6e} vs fd {y:.6e}",
                    if by_v { "damping" } else { "stiffness" }
                );
            }
        }
    }
}

#[test]
fn fourier_excitation_is_consistent_in_angle_speed_and_acceleration() {
    let c = reference_config();
    let ex = Excitation::from_config(&c.excitation).expect("an excitation");
    let dt = 1e-6;
    for t in [0.0137, 0.2, 0.71] {
        let (a, b, m) = (ex.eval(t - dt), ex.eval(t + dt), ex.eval(t));
        assert!(((b.angle - a.angle) / (2.0 * dt) - m.speed).abs() < 1e-6 * m.speed);
        assert!(((b.speed - a.speed) / (2.0 * dt) - m.accel).abs() < 1e-4 * m.accel.abs().max(1.0));
    }
    assert_eq!(ex.eval(0.0).angle, 0.0);
    // 28.7 rpm of 2nd order at 794.4 rpm: 2 x 83.19 x 3.005 = 500 rad/s^2, plus the 4th order.
    let peak = ex.max_abs_accel(0.0, 0.1);
    assert!(
        peak > 500.0 && peak < 500.0 + 140.0,
        "peak acceleration {peak}"
    );
}

#[test]
fn measured_excitation_reproduces_its_signal_and_repeats() {
    let omega0 = 80.0;
    let f = 26.5;
    let n = 400;
    let period = 1.0 / f;
    let time: Vec<f64> = (0..=n).map(|i| period * i as f64 / n as f64).collect();
    let speed_rpm: Vec<f64> = time
        .iter()
        .map(|t| {
            (omega0 + 3.0 * cos(2.0 * std::f64::consts::PI * f * t)) * 60.0
                / (2.0 * std::f64::consts::PI)
        })
        .collect();
    let cfg = ExcitationConfig::Measured {
        time_s: time.clone(),
        speed_rpm: Some(speed_rpm),
        angle_rad: None,
    };
    let ex = Excitation::from_config(&cfg).expect("a record");
    let w = 2.0 * std::f64::consts::PI * f;
    for t in [0.0011, 0.013, 0.5 * period, 3.3 * period] {
        let s = ex.eval(t);
        let exact_speed = omega0 + 3.0 * cos(w * t);
        let exact_angle = omega0 * t + 3.0 / w * sin(w * t);
        let exact_accel = -3.0 * w * sin(w * t);
        assert!(
            (s.speed - exact_speed).abs() < 1e-5,
            "speed at {t}: {} vs {exact_speed}",
            s.speed
        );
        assert!(
            (s.angle - exact_angle).abs() < 1e-6,
            "angle at {t}: {} vs {exact_angle}",
            s.angle
        );
        assert!(
            (s.accel - exact_accel).abs() < 0.01 * 3.0 * w,
            "accel at {t}"
        );
    }
    assert!((ex.mean_speed() - omega0).abs() < 1e-6);
}

#[test]
fn bearing_law_follows_eq18_with_clearance_and_preload() {
    let k = 3e8;
    let n = 1.11;
    let clear = BearingLaw {
        stiffness: k,
        exponent: n,
        clearance: 10e-6,
    };
    assert_eq!(clear.reaction(5e-6), (0.0, 0.0));
    let (a, da) = clear.reaction(-30e-6);
    assert!((a + k * powf(20e-6, n)).abs() < 1e-9 * a.abs());
    assert!((da - k * n * powf(20e-6, n - 1.0)).abs() < 1e-9 * da);
    let pre = BearingLaw {
        stiffness: k,
        exponent: n,
        clearance: -10e-6,
    };
    let (a0, k0) = pre.reaction(0.0);
    assert_eq!(a0, 0.0);
    assert!((k0 - 2.0 * n * k * powf(10e-6, n - 1.0)).abs() < 1e-9 * k0);
    // Beyond the preload only one side carries.
    let (a, _) = pre.reaction(15e-6);
    assert!((a - k * powf(25e-6, n)).abs() < 1e-9 * a);
    // n = 1, no clearance: a linear spring.
    let lin = BearingLaw {
        stiffness: k,
        exponent: 1.0,
        clearance: 0.0,
    };
    assert!((lin.reaction(-2e-6).0 + k * 2e-6).abs() < 1e-9);
}

#[test]
fn mesh_frequencies_match_table_1_of_the_paper() {
    // Paper Table 1 (model::reference::PAPER_TABLE_1), from the tooth numbers alone;
    // tolerance 0.3 %.
    let c = reference_config();
    let omega_in = match c.excitation {
        ExcitationConfig::Fourier { mean_speed_rpm, .. } => {
            mean_speed_rpm * std::f64::consts::PI / 30.0
        }
        _ => unreachable!(),
    };
    let wheel_1 = MeshGeometry::new(&c.gear_pairs.first).unwrap();
    for (id, expected) in model::reference::PAPER_TABLE_1 {
        let g = MeshGeometry::new(c.gear_pairs.get(id)).unwrap();
        let pinion_speed = if id == MeshId::Reverse {
            omega_in * f64::from(wheel_1.teeth.0) / f64::from(wheel_1.teeth.1)
        } else {
            omega_in
        };
        let f = g.mesh_frequency_hz(pinion_speed);
        assert!(
            (f - expected).abs() < 0.003 * expected,
            "{id}: {f} Hz vs {expected} Hz"
        );
    }
}

#[test]
fn helical_contact_length_is_continuous_and_constant_length_jumps() {
    let c = reference_config();
    let g = MeshGeometry::new(&c.gear_pairs.third).unwrap();
    let helical = ContactModel::new(g.clone(), ContactLength::Helical);
    let constant = ContactModel::new(g.clone(), ContactLength::Constant);
    let period = 2.0 * std::f64::consts::PI / f64::from(g.teeth.0);
    let n = 20_000;
    let mut worst = [0.0f64; 2];
    for (k, model) in [&helical, &constant].into_iter().enumerate() {
        for flank in [Flank::Drive, Flank::Coast] {
            let mut prev = model.flank_sums(flank, 0.0).length;
            for i in 1..=n {
                let l = model.flank_sums(flank, period * i as f64 / n as f64).length;
                worst[k] = worst[k].max((l - prev).abs());
                prev = l;
            }
        }
    }
    // Helical: the length changes by at most (b/sin beta_b) x (rho step) per sample.
    let rho_step = g.base_radius.0 * period / n as f64;
    assert!(
        worst[0] <= 2.0 * rho_step / sin(g.beta_b),
        "helical jump {}",
        worst[0]
    );
    // Constant: a whole pair length b / cos(beta_b) appears and disappears.
    assert!(
        worst[1] > 0.9 * g.face_width / cos(g.beta_b),
        "constant jump {}",
        worst[1]
    );
    // The mean contact length is (eps_alpha) b / cos(beta_b) either way (within 1 %).
    let mean = |m: &ContactModel| {
        (0..n)
            .map(|i| {
                m.flank_sums(Flank::Drive, period * i as f64 / n as f64)
                    .length
            })
            .sum::<f64>()
            / n as f64
    };
    let expected = g.transverse_contact_ratio() * g.face_width / cos(g.beta_b);
    assert!((mean(&helical) - expected).abs() < 0.01 * expected);
    assert!((mean(&constant) - expected).abs() < 0.01 * expected);
}
