//! The film laws against independent answers, and a single idle gear pair against closed
//! forms: the drag-balance film, and the small-oscillation period set by the film stiffness.

use model::config::{GearPairConfig, PhysicsOptions};
use model::excitation::Excitation;
use model::film;
use model::gear::{ContactModel, Flank, MeshGeometry};
use model::integrate::newmark::{NewmarkSettings, integrate};
use model::integrate::{Step, StepObserver};
use model::math::{cos, powf};
use model::reference_config;
use model::system::{Dynamics, Evaluation, System};
use nalgebra::SVector;
use std::f64::consts::PI;
use std::ops::ControlFlow;

/// Squeeze load per unit length of a rigid cylinder (radius r) approaching a plane at gap h0
/// with speed v, from a finite-difference solution of Reynolds' equation
/// d/dx (h^3 dp/dx) = 12 eta dh/dt over the inlet half x in [-X, 0], p(-X) = 0, p'(0) = 0.
fn reynolds_squeeze_inlet_half(eta: f64, r: f64, h0: f64, v: f64) -> f64 {
    let x_max = 60.0 * (2.0 * r * h0).sqrt(); // far beyond the contact width
    let n = 200_000;
    let dx = x_max / n as f64;
    // Nodes x_i = -X + i dx, i = 0..=n (x_n = 0). Unknowns p_1..p_n (p_0 = 0).
    let h = |x: f64| h0 + x * x / (2.0 * r);
    let rhs = 12.0 * eta * (-v);
    let mut a = vec![0.0; n + 1]; // sub-diagonal
    let mut b = vec![0.0; n + 1]; // diagonal
    let mut c = vec![0.0; n + 1]; // super-diagonal
    let mut d = vec![0.0; n + 1];
    for i in 1..=n {
        let x = -x_max + i as f64 * dx;
        let hw = h(x - 0.5 * dx).powi(3);
        // Symmetry at x = 0: the ghost node mirrors p_{n-1}.
        let he = h(x + 0.5 * dx).powi(3);
        if i < n {
            a[i] = hw;
            b[i] = -(hw + he);
            c[i] = he;
        } else {
            a[i] = hw + he;
            b[i] = -(hw + he);
        }
        d[i] = rhs * dx * dx;
    }
    // Thomas algorithm (p_0 = 0 drops out of row 1).
    for i in 2..=n {
        let w = a[i] / b[i - 1];
        b[i] -= w * c[i - 1];
        d[i] -= w * d[i - 1];
    }
    let mut p = vec![0.0; n + 1];
    p[n] = d[n] / b[n];
    for i in (1..n).rev() {
        p[i] = (d[i] - c[i] * p[i + 1]) / b[i];
    }
    // Trapezoidal load.
    (0..n).map(|i| 0.5 * (p[i] + p[i + 1]) * dx).sum()
}

/// Rigid-cylinder squeeze load per unit length for a cylinder of radius `r` approaching a
/// plane at gap `h` with speed `v` (> 0 closing), integrated over the inlet half: the closed
/// form behind eq 12's squeeze term, (3 pi / sqrt 2) eta v (r / h)^1.5.
fn squeeze_load_per_length(eta0: f64, r: f64, h: f64, v: f64) -> f64 {
    3.0 * PI / 2f64.sqrt() * eta0 * v * powf(r / h, 1.5)
}

#[test]
fn squeeze_term_of_eq12_matches_numerical_reynolds_integration() {
    // Tolerance 0.5 %: the truncated domain and the grid each cost well under 0.1 %.
    let (eta, r, v) = (0.05122, 8e-3, 0.05);
    for h0 in [50e-9, 1e-6, 10e-6] {
        let numerical = reynolds_squeeze_inlet_half(eta, r, h0, v);
        let closed = squeeze_load_per_length(eta, r, h0, v);
        // eq 12 as the model evaluates it, for one pair of unit length: s_sq = L r^1.5.
        let eq12 = film::squeeze_reaction(eta, powf(r, 1.5), h0, -v).load;
        let rel = |x: f64| (x - numerical).abs() / numerical;
        assert!(
            rel(closed) < 5e-3,
            "h0 {h0}: closed {closed} vs Reynolds {numerical}"
        );
        assert!(
            rel(eq12) < 5e-3,
            "h0 {h0}: eq 12 {eq12} vs Reynolds {numerical}"
        );
    }
    // No squeeze load while the film opens.
    assert_eq!(film::squeeze_reaction(eta, 1e-4, 1e-6, 0.01).load, 0.0);
}

#[test]
fn film_derivatives_match_finite_differences() {
    let (eta, s_up, s_uw, s_sq) = (0.05, 2e-7, 3e-7, 1e-5);
    let (wp, ww, h, hd) = (80.0, 30.0, 2e-6, -0.02);
    let w = |h: f64, hd: f64, wp: f64, ww: f64| {
        film::rolling_reaction(eta, s_up, s_uw, wp, ww, h).load
            + film::squeeze_reaction(eta, s_sq, h, hd).load
    };
    let r = film::rolling_reaction(eta, s_up, s_uw, wp, ww, h);
    let s = film::squeeze_reaction(eta, s_sq, h, hd);
    let fd = |f: &dyn Fn(f64) -> f64, x: f64| {
        let e = 1e-6 * x.abs();
        (f(x + e) - f(x - e)) / (2.0 * e)
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-5 * b.abs();
    assert!(close(r.d_h + s.d_h, fd(&|x| w(x, hd, wp, ww), h)));
    assert!(close(s.d_h_dot, fd(&|x| w(h, x, wp, ww), hd)));
    assert!(close(r.d_omega_p, fd(&|x| w(h, hd, x, ww), wp)));
    assert!(close(r.d_omega_w, fd(&|x| w(h, hd, wp, x), ww)));
}

#[test]
fn viscosity_temperature_line_reproduces_its_points() {
    use model::config::{ViscosityPoint, ViscosityTemperatureConfig};
    let mut vt = ViscosityTemperatureConfig {
        points: [
            ViscosityPoint {
                temperature_c: 40.0,
                kinematic_viscosity_cst: 60.0,
            },
            ViscosityPoint {
                temperature_c: 100.0,
                kinematic_viscosity_cst: 10.0,
            },
        ],
        density_kg_m3: 870.0,
        oil_temperature_c: 40.0,
    };
    assert!((vt.dynamic_viscosity_pa_s() - 60e-6 * 870.0).abs() < 1e-9);
    vt.oil_temperature_c = 100.0;
    assert!((vt.dynamic_viscosity_pa_s() - 10e-6 * 870.0).abs() < 1e-9);
    vt.oil_temperature_c = 0.0;
    assert!(
        vt.dynamic_viscosity_pa_s() > 60e-6 * 870.0 * 5.0,
        "cold oil is much thicker"
    );
}

/// The 3rd pair of the reference gearbox alone, at constant input speed.
struct Pair {
    config: GearPairConfig,
    eta: f64,
    omega_in: f64,
}

fn pair() -> Pair {
    Pair {
        config: reference_config().gear_pairs.third,
        eta: 0.05122,
        omega_in: 794.4 * 2.0 * PI / 60.0,
    }
}

/// Cycle means of the rolling sums of both flanks, by averaging over one mesh cycle.
fn cycle_means(p: &Pair) -> ([f64; 2], [f64; 2]) {
    let g = MeshGeometry::new(&p.config).unwrap();
    let c = ContactModel::new(g.clone(), Default::default());
    let n = 4000;
    let period = 2.0 * PI / f64::from(g.teeth.0);
    let (mut up, mut uw) = ([0.0; 2], [0.0; 2]);
    for i in 0..n {
        let theta = period * i as f64 / n as f64;
        for (k, f) in [(0, Flank::Drive), (1, Flank::Coast)] {
            let s = c.flank_sums(f, theta);
            up[k] += s.s_up / n as f64;
            uw[k] += s.s_uw / n as f64;
        }
    }
    (up, uw)
}

/// The drag-balance film from the closed form: cos(beta_b) r_bw (2 eta S_d / h - 2 eta S_c /
/// (j - h)) = c omega_w, a quadratic in h.
fn drag_balance_film(p: &Pair) -> f64 {
    let g = MeshGeometry::new(&p.config).unwrap();
    let (rbp, rbw) = g.base_radius;
    let omega_w = p.omega_in * rbp / rbw;
    let (up, uw) = cycle_means(p);
    let s = |k: usize| p.omega_in * up[k] + omega_w * uw[k];
    let n = &p.config.needle_bearing;
    let c = film::petrov_drag_coefficient(
        p.eta,
        n.shaft_radius_mm * 1e-3,
        n.length_mm * 1e-3,
        n.radial_clearance_um * 1e-6,
    );
    let torque = c * omega_w / (cos(g.beta_b) * rbw);
    let (a, b, j) = (
        2.0 * p.eta * s(0),
        2.0 * p.eta * s(1),
        p.config.backlash_um * 1e-6,
    );
    let bb = torque * j + a + b;
    (bb - (bb * bb - 4.0 * torque * a * j).sqrt()) / (2.0 * torque)
}

/// Records the drive-film gap at every accepted step.
struct FilmTrace {
    t: Vec<f64>,
    h: Vec<f64>,
}

impl StepObserver<1> for FilmTrace {
    fn accepted_step(&mut self, step: &Step<'_, 1>, e: &Evaluation<1>) -> ControlFlow<()> {
        let next = step.next;
        self.t.push(next.t);
        self.h.push(e.films[0].h);
        ControlFlow::Continue(())
    }
}

fn run_pair(p: &Pair, physics: &PhysicsOptions, h0: f64, t_end: f64, dt: f64) -> FilmTrace {
    let system = System::single_pair(&p.config, p.eta, physics, Excitation::constant(p.omega_in));
    let g = system.meshes()[0].gradient(0)[0]; // dh_drive / d(phi_w) = cos(beta_b) r_bw
    let (rbp, rbw) = system.meshes()[0].contact().geometry().base_radius;
    let q0 = SVector::<f64, 1>::new((h0 - system.meshes()[0].half_backlash()) / g);
    let v0 = SVector::<f64, 1>::new(p.omega_in * rbp / rbw);
    let mut trace = FilmTrace {
        t: Vec::new(),
        h: Vec::new(),
    };
    integrate(
        &system,
        0.0,
        t_end,
        q0,
        v0,
        &NewmarkSettings::new(dt, 0.1),
        &mut trace,
    )
    .unwrap();
    assert_eq!(system.mass()[0], p.config.wheel_inertia_kg_m2);
    trace
}

#[test]
fn single_pair_settles_at_the_drag_balance_film() {
    let p = pair();
    let h_star = drag_balance_film(&p);
    assert!(
        h_star > 1e-6 && h_star < 50e-6,
        "drag-balance film {h_star}"
    );
    let physics = PhysicsOptions {
        flank_friction: false,
        ..PhysicsOptions::default()
    };
    // Start centred in the backlash; the squeeze film and the drag bring it to rest.
    let trace = run_pair(&p, &physics, 0.5 * p.config.backlash_um * 1e-6, 0.6, 5e-6);
    let tail: Vec<f64> = trace
        .t
        .iter()
        .zip(&trace.h)
        .filter(|(t, _)| **t > 0.5)
        .map(|(_, h)| *h)
        .collect();
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    // Tolerance 1 %: the mesh-cycle ripple of the sums averages out to well below that.
    assert!(
        (mean - h_star).abs() < 0.01 * h_star,
        "settled film {mean:.4e} m vs closed form {h_star:.4e} m"
    );
    let ripple = tail.iter().cloned().fold(f64::MIN, f64::max)
        - tail.iter().cloned().fold(f64::MAX, f64::min);
    assert!(
        ripple < 0.05 * h_star,
        "settled, not still oscillating: ripple {ripple:.3e}"
    );
}

#[test]
fn small_oscillations_about_the_drag_balance_film_have_the_film_stiffness_period() {
    let p = pair();
    let h_star = drag_balance_film(&p);
    let g = MeshGeometry::new(&p.config).unwrap();
    let (_, rbw) = g.base_radius;
    let (rbp, _) = g.base_radius;
    let omega_w = p.omega_in * rbp / rbw;
    let (up, uw) = cycle_means(&p);
    let s = |k: usize| p.omega_in * up[k] + omega_w * uw[k];
    let j = p.config.backlash_um * 1e-6;
    // K = |dW/dh| of both films (rolling term): 2 eta S / h^2.
    let k_film = 2.0 * p.eta * (s(0) / (h_star * h_star) + s(1) / ((j - h_star) * (j - h_star)));
    let k_torsion = k_film * (cos(g.beta_b) * rbw).powi(2);
    let period = 2.0 * PI * (p.config.wheel_inertia_kg_m2 / k_torsion).sqrt();
    let physics = PhysicsOptions {
        squeeze_film: false,
        flank_friction: false,
        ..PhysicsOptions::default()
    };
    let amplitude = 0.05 * h_star;
    let t_end = 40.0 * period;
    let trace = run_pair(&p, &physics, h_star + amplitude, t_end, period / 400.0);
    // Upward crossings of the mean.
    let mean = trace.h.iter().sum::<f64>() / trace.h.len() as f64;
    let mut crossings = Vec::new();
    for i in 1..trace.h.len() {
        let (a, b) = (trace.h[i - 1] - mean, trace.h[i] - mean);
        if a < 0.0 && b >= 0.0 {
            let f = a / (a - b);
            crossings.push(trace.t[i - 1] + f * (trace.t[i] - trace.t[i - 1]));
        }
    }
    assert!(crossings.len() >= 30, "{} crossings", crossings.len());
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    // Tolerance 1 %: the 5 % amplitude shifts the period of the 1/h law by ~0.1 %.
    assert!(
        (measured - period).abs() < 0.01 * period,
        "period {measured:.5e} s vs film stiffness {period:.5e} s"
    );
    // No energy gained: the swing over the last periods is not larger than over the first.
    let swing = |from: f64, to: f64| {
        let w: Vec<f64> = trace
            .t
            .iter()
            .zip(&trace.h)
            .filter(|(t, _)| **t >= from && **t < to)
            .map(|(_, h)| *h)
            .collect();
        w.iter().cloned().fold(f64::MIN, f64::max) - w.iter().cloned().fold(f64::MAX, f64::min)
    };
    let first = swing(0.0, 3.0 * period);
    let last = swing(t_end - 3.0 * period, t_end);
    assert!(
        last <= first * 1.001,
        "swing grew from {first:.4e} to {last:.4e}"
    );
    assert!(
        first > 1.5 * amplitude,
        "it did oscillate: swing {first:.3e}"
    );
}

#[test]
fn film_options_change_only_their_own_sums() {
    use model::config::{FrictionArm, SqueezeLoad};
    let c = reference_config();
    let g = MeshGeometry::new(&c.gear_pairs.third).unwrap();
    let (rbp, rbw) = g.base_radius;
    let base = ContactModel::new(g.clone(), Default::default());
    let options = base
        .clone()
        .with_film_options(FrictionArm::CurvatureRadius, SqueezeLoad::WholeFilm);
    // The arm rho / sqrt(r_b^2 + rho^2) of each contact point lies between its values at the
    // ends of the path of contact, so each friction sum's ratio does too.
    let arm_ratio = |rb: f64, rho: f64| rho / (rb * rb + rho * rho).sqrt();
    let (rho_w_a, rho_w_e) = (g.line_of_action - g.rho_a, g.line_of_action - g.rho_e);
    let pinion = (arm_ratio(rbp, g.rho_a), arm_ratio(rbp, g.rho_e));
    let wheel = (arm_ratio(rbw, rho_w_e), arm_ratio(rbw, rho_w_a));
    let period = 2.0 * PI / f64::from(g.teeth.0);
    for i in 0..200 {
        let theta = period * i as f64 / 200.0;
        for flank in [Flank::Drive, Flank::Coast] {
            let (a, b) = (
                base.flank_sums(flank, theta),
                options.flank_sums(flank, theta),
            );
            assert_eq!((a.s_up, a.s_uw, a.length), (b.s_up, b.s_uw, b.length));
            // The whole film carries twice the inlet half's squeeze load.
            assert!((b.s_sq - 2.0 * a.s_sq).abs() <= 1e-15 * a.s_sq);
            for (ratio, (lo, hi)) in [
                (b.f_pp / a.f_pp, pinion),
                (b.f_pw / a.f_pw, pinion),
                (b.f_wp / a.f_wp, wheel),
                (b.f_ww / a.f_ww, wheel),
            ] {
                assert!(
                    ratio >= lo * (1.0 - 1e-12) && ratio <= hi * (1.0 + 1e-12),
                    "theta {theta}: arm ratio {ratio} outside [{lo}, {hi}]"
                );
            }
        }
    }
}
