//! The kinematic chain of the gearbox (issue 14, items 1 and 2): the drag a wheel carries in
//! its rattle ratio, and the tooth phase of the pinion shared by the 4th and 6th meshes.

use model::excitation::Excitation;
use model::gear::{ContactModel, Flank, MeshGeometry};
use model::math::acos;
use model::simulate::gear_data;
use model::system::{Dynamics, Evaluation, GEARBOX_DOF, System};
use model::{MeshId, reference_config, reference_gearbox};
use nalgebra::SVector;
use std::f64::consts::PI;

/// Petrov drag coefficient of a pair's needle bearing, paper eqs 16-17 (with the paper's pi):
/// T = pi eta0 l1 r_os^3 omega / C, N m s.
fn petrov(pair: &model::config::GearPairConfig, eta0: f64) -> f64 {
    let n = &pair.needle_bearing;
    PI * eta0 * n.length_mm * 1e-3 * (n.shaft_radius_mm * 1e-3).powi(3)
        / (n.radial_clearance_um * 1e-6)
}

#[test]
fn the_first_wheel_carries_the_reverse_wheels_drag_in_its_rattle_ratio() {
    let c = reference_config();
    let eta0 = c.lubricant.viscosity_pa_s.unwrap();
    let (p1, pr) = (&c.gear_pairs.first, &c.gear_pairs.reverse);
    let omega_in = 794.4 * 2.0 * PI / 60.0;
    // Base-radius ratios are tooth ratios.
    let omega_1 = omega_in * f64::from(p1.pinion_teeth) / f64::from(p1.wheel_teeth);
    let rev_ratio = f64::from(pr.pinion_teeth) / f64::from(pr.wheel_teeth);
    let omega_rev = omega_1 * rev_ratio;
    // Drag at wheel 1: its own, plus the reverse wheel's reflected through the reverse mesh.
    let own = petrov(p1, eta0) * omega_1;
    let carried = own + petrov(pr, eta0) * omega_rev * rev_ratio;
    let inertia = p1.wheel_inertia_kg_m2 + pr.pinion_inertia_kg_m2.unwrap();
    let (t0, t1) = (c.simulation.discard_s, c.simulation.duration_s);
    let alpha = Excitation::from_config(&c.excitation)
        .expect("an excitation")
        .max_abs_accel(t0, t1);
    let expected = inertia * (omega_1 / omega_in) * alpha / carried;

    let system = System::gearbox(&reference_gearbox());
    let data = gear_data(&system, t0, t1);
    let first = data.iter().find(|g| g.id == MeshId::First).unwrap();
    let r = first.rattle_ratio.unwrap();
    assert!(
        (r - expected).abs() < 1e-9 * expected,
        "1st rattle ratio {r}, expected {expected}"
    );
    assert!((first.drag_torque - carried).abs() < 1e-12 * carried);
    // The wheel's own drag alone would give a ratio about 1.5 times larger (15.9 against
    // 10.7 on the gearbox as shipped before issue 14).
    let own_only = inertia * (omega_1 / omega_in) * alpha / own;
    assert!(own_only / r > 1.2, "own-drag ratio {own_only}, carried {r}");
    // The reverse wheel drives nothing: its ratio has its own drag only.
    let rev = data.iter().find(|g| g.id == MeshId::Reverse).unwrap();
    let expected_rev =
        pr.wheel_inertia_kg_m2 * (omega_rev / omega_in) * alpha / (petrov(pr, eta0) * omega_rev);
    assert!((rev.rattle_ratio.unwrap() - expected_rev).abs() < 1e-9 * expected_rev);
}

/// Angle of output shaft 2 from shaft 1 about the input axis, from the three centre
/// distances (law of cosines), rad.
fn shaft_angle(c: &model::GearboxConfig) -> f64 {
    let (a1, a2, ar) = (
        c.gear_pairs.first.centre_distance_mm,
        c.gear_pairs.fifth.centre_distance_mm,
        c.gear_pairs.reverse.centre_distance_mm,
    );
    acos((a1 * a1 + a2 * a2 - ar * ar) / (2.0 * a1 * a2))
}

#[test]
fn the_sixth_mesh_sees_the_shared_pinion_at_the_phase_the_layout_gives() {
    let c = reference_config();
    let gamma = shaft_angle(&c);
    let z = c.gear_pairs.fourth.pinion_teeth;
    assert_eq!(z, c.gear_pairs.sixth.pinion_teeth);
    // 38 teeth, shafts 50.4 deg apart: the 6th mesh is 0.32 of a tooth pitch out of phase
    // with the 4th (MODEL.md 11: frac(z gamma / 2 pi)).
    let offset = (f64::from(z) * gamma / (2.0 * PI)).fract();
    assert!((gamma.to_degrees() - 50.4).abs() < 0.05, "gamma {gamma}");
    assert!((offset - 0.32).abs() < 0.01, "offset {offset} pitches");

    let system = System::gearbox(&reference_gearbox());
    let pitch = 2.0 * PI / f64::from(z);
    let phase_of = |id: MeshId| system.meshes()[id.index()].pinion_phase();
    let wrapped = |x: f64| x.rem_euclid(pitch) / pitch;
    assert_eq!(phase_of(MeshId::Fourth), 0.0);
    assert!((wrapped(phase_of(MeshId::Sixth)) - wrapped(-gamma)).abs() < 1e-12);
    assert!((wrapped(phase_of(MeshId::Sixth)) - (1.0 - offset)).abs() < 1e-9);

    // The phase reaches the forces: at the kinematic speeds (no squeeze) the 6th drive film
    // carries the rolling load of eq 12 with the contact sums at the input angle minus gamma.
    let geometry = MeshGeometry::new(&c.gear_pairs.sixth).unwrap();
    let contact = ContactModel::new(geometry, c.physics.contact_length);
    let eta0 = c.lubricant.viscosity_pa_s.unwrap();
    for t in [0.0, 0.0123, 0.0371] {
        let input = system.excitation().eval(t);
        let mut v = SVector::<f64, GEARBOX_DOF>::zeros();
        let speeds = system.kinematic_speeds(input.speed);
        for (m, (_, w)) in system.meshes().iter().zip(&speeds) {
            v[m.wheel()] = *w;
        }
        // Wheels turned with the input, so that every film keeps its centred gap.
        let mut q = SVector::<f64, GEARBOX_DOF>::zeros();
        for (m, (_, w)) in system.meshes().iter().zip(&speeds) {
            q[m.wheel()] = input.angle * w / input.speed;
        }
        let mut e = Evaluation::default();
        system.evaluate(t, &q, &v, false, &mut e);
        let film = e.films[2 * MeshId::Sixth.index()];
        let s = contact.flank_sums(Flank::Drive, input.angle - gamma);
        let (wp, ww) = speeds[MeshId::Sixth.index()];
        let expected = 2.0 * eta0 * (wp * s.s_up + ww * s.s_uw) / film.h;
        assert!(
            (film.load - expected).abs() < 1e-6 * expected,
            "t = {t}: 6th drive load {} N, expected {expected} N",
            film.load
        );
    }
}

#[test]
fn pinion_clocking_is_a_setting_except_on_the_shared_pinions_second_mesh() {
    let mut c = reference_config();
    c.gear_pairs.reverse.pinion_clocking_deg = Some(4.0);
    c.gear_pairs.fourth.pinion_clocking_deg = Some(2.0);
    let system = System::gearbox(&c.clone().validate().unwrap());
    let phase_of = |id: MeshId| system.meshes()[id.index()].pinion_phase();
    assert!((phase_of(MeshId::Reverse) - 4f64.to_radians()).abs() < 1e-15);
    assert!(
        (phase_of(MeshId::Sixth) - (2f64.to_radians() - shaft_angle(&c))).abs() < 1e-12,
        "the 6th mesh follows the 4th pinion's clocking"
    );
    c.gear_pairs.sixth.pinion_clocking_deg = Some(1.0);
    let errors = c.clone().validate().unwrap_err();
    assert!(
        errors
            .0
            .iter()
            .any(|e| e.field == "gear_pairs.6th.pinion_clocking_deg"),
        "{errors:?}"
    );
    c.gear_pairs.sixth.pinion_clocking_deg = None;
    c.gear_pairs.sixth.pinion_teeth = 37;
    let errors = c.validate().unwrap_err();
    assert!(
        errors
            .0
            .iter()
            .any(|e| e.field == "gear_pairs.6th.pinion_teeth"
                && e.message.contains("4th pair's input pinion")),
        "{errors:?}"
    );
}
