//! The tabulated flank sums (`gear::FlankTable`) against the exact walk over the contact
//! lines (`ContactModel::flank_sums`), and the equations of motion evaluated with either.

use model::config::ContactLength;
use model::gear::{ContactModel, DEFAULT_TABLE_CELLS, Flank, FlankSums, FlankTable, MeshGeometry};
use model::math::{cos, sin};
use model::system::{Dynamics, Evaluation, GEARBOX_DOF, System};
use model::{MeshId, reference_config, reference_gearbox};
use nalgebra::SVector;

fn fields(s: &FlankSums) -> [f64; 8] {
    [
        s.s_up, s.s_uw, s.s_sq, s.f_wp, s.f_ww, s.f_pp, s.f_pw, s.length,
    ]
}

/// Largest error of the table over `n` angles spread over several cycles, relative to the
/// largest value of each sum over the cycle.
fn worst_relative_error(contact: &ContactModel, table: &FlankTable, flank: Flank, n: usize) -> f64 {
    let z = f64::from(contact.geometry().teeth.0);
    let period = 2.0 * std::f64::consts::PI / z;
    let mut peak = [0.0f64; 8];
    let mut worst = [0.0f64; 8];
    for i in 0..n {
        // An irrational stride, over 37 cycles, positive and negative angles.
        let theta = period * (37.0 * (i as f64 * 0.618_033_988_749_895).fract() - 18.0);
        let (e, t) = (
            fields(&contact.flank_sums(flank, theta)),
            fields(&table.sums(theta)),
        );
        for k in 0..8 {
            peak[k] = peak[k].max(e[k].abs());
            worst[k] = worst[k].max((e[k] - t[k]).abs());
        }
    }
    (0..8).map(|k| worst[k] / peak[k]).fold(0.0, f64::max)
}

#[test]
fn flank_tables_reproduce_the_exact_sums_within_1e_9_relative() {
    let c = reference_config();
    for mode in [ContactLength::Helical, ContactLength::Constant] {
        for id in MeshId::ALL {
            let contact = ContactModel::new(MeshGeometry::new(c.gear_pairs.get(id)).unwrap(), mode);
            for flank in [Flank::Drive, Flank::Coast] {
                let table = FlankTable::new(&contact, flank, DEFAULT_TABLE_CELLS);
                let err = worst_relative_error(&contact, &table, flank, 20_000);
                // Measured worst 9e-11 (helical, 64 cells per cycle) and 5.5e-10 (constant
                // length: the sums jump where a pair enters or leaves, and the table splits its
                // cells there, but the constant lengths' sums vary faster in between).
                let tol = match mode {
                    ContactLength::Helical => 2e-10,
                    ContactLength::Constant => 1e-9,
                };
                assert!(
                    err < tol,
                    "{id} {flank:?} {mode:?}: relative error {err:.3e}"
                );
                assert!(table.cell_count() >= DEFAULT_TABLE_CELLS);
            }
        }
    }
}

#[test]
fn flank_table_derivative_matches_finite_differences_of_the_exact_sums() {
    let c = reference_config();
    let contact = ContactModel::new(
        MeshGeometry::new(&c.gear_pairs.reverse).unwrap(),
        ContactLength::Helical,
    );
    let table = FlankTable::new(&contact, Flank::Coast, DEFAULT_TABLE_CELLS);
    let eps = 1e-7;
    let mut checked = 0;
    for i in 0..400 {
        let theta = 0.0123 * i as f64;
        let (_, d) = table.sums_and_derivative(theta);
        let (p, m) = (
            fields(&contact.flank_sums(Flank::Coast, theta + eps)),
            fields(&contact.flank_sums(Flank::Coast, theta - eps)),
        );
        let d = fields(&d);
        let scale = fields(&contact.flank_sums(Flank::Coast, theta)).map(f64::abs);
        for k in 0..8 {
            let fd = (p[k] - m[k]) / (2.0 * eps);
            // Relative to the sum per radian; a kink inside (theta +- eps) spoils a few.
            if (fd - d[k]).abs() <= 1e-5 * scale[k].max(1e-30) * 10.0 {
                checked += 1;
            }
        }
    }
    assert!(checked > 400 * 8 * 95 / 100, "only {checked} of 3200 agree");
}

/// State `q0` with the wheels at their kinematic angles at time `t` plus offsets inside the
/// backlash (varied by `i`), the reverse idler following its pinion.
fn inside_the_backlash(
    system: &System<GEARBOX_DOF>,
    mut q: SVector<f64, GEARBOX_DOF>,
    t: f64,
    i: usize,
) -> SVector<f64, GEARBOX_DOF> {
    let phi_in = system.excitation().eval(t).angle;
    for m in system.meshes() {
        let (rbp, rbw) = m.contact().geometry().base_radius;
        if m.pinion() == model::system::Pinion::Input {
            q[m.wheel()] = phi_in * rbp / rbw + 2e-4 * sin((i * 7 + m.wheel()) as f64) / rbw;
        }
    }
    let (rbp, rbw) = system.meshes()[6].contact().geometry().base_radius;
    q[6] = q[0] * rbp / rbw;
    q
}

#[test]
fn equations_of_motion_with_tables_match_the_exact_contact_sums() {
    let gearbox = reference_gearbox();
    let tabled = System::gearbox(&gearbox);
    let mut exact = System::gearbox(&gearbox);
    exact.use_exact_contact_sums(true);
    let (q0, v0) = tabled.initial_state();
    let mut worst: f64 = 0.0;
    for i in 0..200 {
        let t = 1e-4 * i as f64 + 0.003;
        let q = inside_the_backlash(&tabled, q0, t, i);
        let v = v0;
        let (mut a, mut b) = (Evaluation::<GEARBOX_DOF>::default(), Evaluation::default());
        tabled.evaluate(t, &q, &v, false, &mut a);
        exact.evaluate(t, &q, &v, false, &mut b);
        let scale: SVector<f64, GEARBOX_DOF> = b.force.map(f64::abs);
        for k in 0..GEARBOX_DOF {
            worst = worst.max((a.force[k] - b.force[k]).abs() / scale.amax());
        }
        for (fa, fb) in a.films.iter().zip(&b.films) {
            // The gap from the non-zero gradient entries only: equal to rounding.
            assert!((fa.h - fb.h).abs() <= 1e-17, "{} vs {}", fa.h, fb.h);
            assert!((fa.load - fb.load).abs() <= 1e-9 * fb.load.abs().max(1e-12));
        }
    }
    assert!(worst < 1e-9, "force difference {worst:.3e} relative");
}

/// The bits of every sum, for comparing two look-ups exactly.
fn bits(s: &FlankSums) -> [u64; 8] {
    fields(s).map(f64::to_bits)
}

#[test]
fn the_cell_hint_never_changes_the_sums() {
    // A table starts its look-up at the cell it found last (or a neighbour). Sweeping the
    // angle forwards and backwards in steps of about half a cell (the hint's own case, with
    // the wrap from the last cell to the first) must give exactly the sums of a table that
    // comes to each angle from far away (the bin search).
    let c = reference_config();
    for id in MeshId::ALL {
        let contact = ContactModel::new(
            MeshGeometry::new(c.gear_pairs.get(id)).unwrap(),
            ContactLength::Helical,
        );
        let z = f64::from(contact.geometry().teeth.0);
        let period = 2.0 * std::f64::consts::PI / z;
        for flank in [Flank::Drive, Flank::Coast] {
            let swept = FlankTable::new(&contact, flank, DEFAULT_TABLE_CELLS);
            let jumping = swept.clone();
            let step = period / (2.0 * swept.cell_count() as f64);
            let n = 6 * swept.cell_count();
            let sweep = (0..n)
                .chain((0..n).rev())
                .map(|i| -0.3 * period + step * i as f64);
            for (k, theta) in sweep.enumerate() {
                let far = period * (11.0 * (k as f64 * 0.618_033_988_749_895).fract() - 5.0);
                jumping.sums(far);
                assert_eq!(
                    bits(&swept.sums(theta)),
                    bits(&jumping.sums(theta)),
                    "{id} {flank:?} at theta = {theta}"
                );
            }
        }
    }
}

#[test]
fn the_wide_instructions_give_bit_identical_forces() {
    // The force-only path runs with AVX2 where the processor has it; the same operations in
    // the same order, so every force and film value must equal baseline x86-64's exactly (on
    // a processor without AVX2 both runs take the baseline path).
    let gearbox = reference_gearbox();
    let wide = System::gearbox(&gearbox);
    let mut narrow = System::gearbox(&gearbox);
    narrow.use_wide_instructions(false);
    let (q0, v0) = wide.initial_state();
    for i in 0..400 {
        let t = 7.3e-5 * i as f64;
        let (mut q, mut v) = (inside_the_backlash(&wide, q0, t, i), v0);
        for k in 0..GEARBOX_DOF {
            // Lateral offsets of a few um and speeds either way, so that films close (the
            // squeeze term) and open.
            q[k] += 3e-6 * cos((i * 3 + k) as f64);
            v[k] += 0.05 * sin((i * 5 + 2 * k) as f64);
        }
        let (mut a, mut b) = (Evaluation::<GEARBOX_DOF>::default(), Evaluation::default());
        wide.evaluate(t, &q, &v, false, &mut a);
        narrow.evaluate(t, &q, &v, false, &mut b);
        for k in 0..GEARBOX_DOF {
            assert_eq!(
                a.force[k].to_bits(),
                b.force[k].to_bits(),
                "force {k} at t = {t}"
            );
        }
        for (fa, fb) in a.films.iter().zip(&b.films) {
            assert_eq!(
                [fa.h, fa.h_dot, fa.load, fa.rolling_stiffness].map(f64::to_bits),
                [fb.h, fb.h_dot, fb.load, fb.rolling_stiffness].map(f64::to_bits)
            );
        }
        assert_eq!(
            a.bearing_forces.map(f64::to_bits),
            b.bearing_forces.map(f64::to_bits)
        );
    }
}
