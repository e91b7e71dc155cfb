//! The linearised model of the reference gearbox against the paper, and the linearisation
//! against finite differences of the nonlinear forces.

use model::MeshId;
use model::config::PhysicsOptions;
use model::math::cos;
use model::modal::{FilmSource, MODAL_DOF, ModalResult, linear_matrices, modal, modal_with};
use model::reference::PAPER_MODES;
use model::system::{Dynamics, Evaluation, GEARBOX_DOF, Pinion, System};
use model::{reference_config, reference_gearbox};

fn frequency_of(r: &ModalResult, dof: &str) -> f64 {
    let modes: Vec<_> = r.modes.iter().filter(|m| m.dominant_dof == dof).collect();
    assert_eq!(modes.len(), 1, "one mode dominated by {dof}: {modes:?}");
    modes[0].frequency_hz
}

#[test]
fn calibrated_reference_reproduces_the_papers_natural_frequencies() {
    // Paper section 4: 3rd pair 367 Hz, 6th pair 436 Hz, shaft 1 x 1775 / y 1800 Hz, shaft 2
    // x 1989 / y 2146 Hz. Tolerance 3 % (issue 3).
    let r = modal(&reference_gearbox()).unwrap();
    for (_, dof, paper) in PAPER_MODES {
        let f = frequency_of(&r, dof);
        assert!(
            (f - paper).abs() < 0.03 * paper,
            "{dof}: {f:.1} Hz vs paper {paper} Hz"
        );
    }
    // One rigid-body mode: everything turning together.
    let rigid: Vec<_> = r.modes.iter().filter(|m| m.rigid_body).collect();
    assert_eq!(rigid.len(), 1);
    assert!(rigid[0].frequency_hz.abs() < 1e-3);
    assert_eq!(r.modes.len(), MODAL_DOF);
    // Mass-normalised shapes: sum M_ii phi_i^2 = 1 (checked through the energy fractions).
    for m in &r.modes {
        assert!(m.dominant_energy_fraction > 0.0 && m.dominant_energy_fraction <= 1.0);
        assert_eq!(m.shape.len(), MODAL_DOF);
    }
}

#[test]
fn mesh_frequencies_of_the_modal_result_match_table_1() {
    let r = modal(&reference_gearbox()).unwrap();
    for (id, expected) in model::reference::PAPER_TABLE_1 {
        let f = r.mesh_frequencies_hz[&id];
        // Issue 14's bar: within 0.3 %.
        assert!(
            (f - expected).abs() < 0.003 * expected,
            "{id}: {f} vs {expected}"
        );
    }
}

#[test]
fn the_static_drag_balance_film_puts_the_pair_modes_far_below_the_papers() {
    // MODEL.md 10: at the drag-balance film (several um) the 3rd pair sits far below 367 Hz.
    let r = modal_with(&reference_gearbox(), &FilmSource::DragBalance).unwrap();
    let f3 = frequency_of(&r, "phi_3");
    assert!(f3 < 0.5 * 367.0, "3rd pair at {f3} Hz");
    let film = r.films[&MeshId::Third].reference_film_um;
    assert!(film > 3.0 && film < 30.0, "drag-balance film {film} um");
    // The shafts hardly notice the films.
    assert!((frequency_of(&r, "x1") - 1775.0).abs() < 0.03 * 1775.0);
    for (id, f) in &r.films {
        assert_eq!(f.source, "drag_balance", "{id}");
        assert_eq!(f.balance_film_um, None, "{id}");
    }
}

/// The reference with `modal.reference_film = "drag_balance"` and the 3rd wheel's needle
/// bearing at a radial clearance of `clearance_um` (the drag grows as 1 / clearance).
fn drag_balance_with_clearance(clearance_um: f64) -> ModalResult {
    let mut c = reference_config();
    c.modal.reference_film = model::config::ReferenceFilm::DragBalance;
    c.gear_pairs.third.needle_bearing.radial_clearance_um = clearance_um;
    modal(&c.validate().expect("a valid gearbox")).expect("modes")
}

/// Issue 15 (the fuzzer): a valid gearbox whose drag outweighs the rolling reaction by more
/// than about 1e16 (here a needle clearance of 1e-9 um) had a drag-balance film of exactly
/// 0 um from the cancellation of the textbook root, and `POST /api/v1/modal` answered 422
/// naming no field. The film is now the stable root, proportional to the clearance where it
/// is far below the backlash, and below the film floor the flank is taken at the floor (the
/// thinnest film the nonlinear model evaluates), reported as `film_floor` with the balance's
/// own film beside it.
#[test]
fn a_drag_balance_below_the_film_floor_takes_the_floor_and_says_so() {
    let floor_um = reference_config().physics.film_floor_nm * 1e-3;
    let (a, b) = (
        drag_balance_with_clearance(1e-15),
        drag_balance_with_clearance(0.5e-15),
    );
    let (fa, fb) = (&a.films[&MeshId::Third], &b.films[&MeshId::Third]);
    let balance = fa.balance_film_um.expect("the balance film is reported");
    let backlash_loa = fa.reference_film_um + fa.coast_film_um;
    // Positive, below 1e-16 of the backlash (where the textbook root gives 0), and the
    // drag halves it when the clearance halves.
    assert!(
        balance > 0.0 && balance < 1e-16 * backlash_loa,
        "{balance} um"
    );
    let ratio = fb.balance_film_um.unwrap() / balance;
    assert!((ratio - 0.5).abs() < 1e-6, "film ratio {ratio}");
    assert_eq!(fa.source, "film_floor");
    assert_eq!(fa.reference_film_um, floor_um);
    let reference = modal_with(&reference_gearbox(), &FilmSource::DragBalance).unwrap();
    let r3 = &reference.films[&MeshId::Third];
    assert!(
        (backlash_loa - (r3.reference_film_um + r3.coast_film_um)).abs() < 1e-9,
        "the coast film is the rest of the backlash"
    );
    // The other pairs keep their balance; every mode is a number.
    for (id, f) in a.films.iter().filter(|(id, _)| **id != MeshId::Third) {
        assert_eq!(f.source, "drag_balance", "{id}");
        assert!(
            (f.reference_film_um - reference.films[id].reference_film_um).abs() < 1e-9,
            "{id}"
        );
    }
    assert_eq!(a.modes.len(), MODAL_DOF);
    assert!(a.modes.iter().all(|m| m.frequency_hz.is_finite()));
    // The 3rd pair at the floor's stiffness: far above its reference mode.
    assert!(frequency_of(&a, "phi_3") > 3.0 * frequency_of(&reference, "phi_3"));
}

#[test]
fn balance_films_keep_each_flank_at_or_above_the_floor() {
    use model::modal::BalanceFilms;
    let (j, floor) = (100e-6, 2e-9);
    let inside = BalanceFilms::new(5e-6, j, floor);
    assert_eq!((inside.films, inside.raised_from), ([5e-6, j - 5e-6], None));
    let below = BalanceFilms::new(1e-20, j, floor);
    assert_eq!(
        (below.films, below.raised_from),
        ([floor, j - floor], Some(1e-20))
    );
    let coast_below = BalanceFilms::new(j - 1e-12, j, floor);
    assert_eq!(coast_below.films[0], j - floor);
    assert!(
        (coast_below.films[1] - floor).abs() < 1e-20,
        "{coast_below:?}"
    );
    // A backlash narrower than two floors: both flanks at the floor.
    let narrow = BalanceFilms::new(1e-9, 3e-9, floor);
    assert_eq!(narrow.films, [floor, floor]);
    let nan = BalanceFilms::new(f64::NAN, j, floor);
    assert_eq!(nan.films, [floor, j - floor]);
}

#[test]
fn linearisation_matches_a_finite_difference_jacobian_of_the_nonlinear_forces() {
    // The nonlinear forces with the rolling term only (no squeeze, no friction, no drag), at a
    // state with every drive film at its reference film and the wheels at nominal speed.
    let mut c = reference_config();
    c.physics = PhysicsOptions {
        squeeze_film: false,
        flank_friction: false,
        needle_drag: false,
        ..PhysicsOptions::default()
    };
    let gearbox = c.clone().validate().unwrap();
    let system = System::gearbox(&gearbox);
    let t = 0.01;
    let input = system.excitation().eval(t);
    let (mut q, mut v) = system.initial_state();
    for m in system.meshes() {
        let (rbp, rbw) = m.contact().geometry().base_radius;
        let (theta_p, omega_p) = match m.pinion() {
            Pinion::Input => (input.angle, input.speed),
            Pinion::Dof(p) => (q[p], v[p]),
        };
        // Place the wheel so that its drive film is the reference film.
        let h_ref = c.gear_pairs.get(m.id).reference_film_um.unwrap() * 1e-6;
        let cb = cos(m.contact().geometry().beta_b);
        q[m.wheel()] = (h_ref - m.half_backlash()) / (cb * rbw) + theta_p * rbp / rbw;
        v[m.wheel()] = omega_p * rbp / rbw;
    }
    let mut e = Evaluation::<GEARBOX_DOF>::default();
    system.evaluate(t, &q, &v, false, &mut e);
    // The linear stiffness with the films' instantaneous rolling stiffness.
    let k_now: Vec<[f64; 2]> = (0..7)
        .map(|i| {
            [
                e.films[2 * i].rolling_stiffness,
                e.films[2 * i + 1].rolling_stiffness,
            ]
        })
        .collect();
    let (_, k_lin) = linear_matrices(&gearbox, &system, &k_now);
    let scale = system.length_scale();
    for j in 0..GEARBOX_DOF {
        let step = 1e-10 / scale[j];
        let (mut qp, mut qm) = (q, q);
        qp[j] += step;
        qm[j] -= step;
        let (mut ep, mut em) = (Evaluation::default(), Evaluation::default());
        system.evaluate(t, &qp, &v, false, &mut ep);
        system.evaluate(t, &qm, &v, false, &mut em);
        let fd = -(ep.force - em.force) / (2.0 * step);
        let column_max = fd.amax();
        for i in 0..GEARBOX_DOF {
            let lin = k_lin[(i + 1, j + 1)];
            // Tolerance 0.5 % of the column: the linear model holds the contact sums fixed,
            // the nonlinear forces move them with the reverse pinion's angle (~0.3 %).
            assert!(
                (lin - fd[i]).abs() <= 5e-3 * column_max,
                "({i},{j}): linear {lin:.6e} vs finite difference {:.6e}",
                fd[i]
            );
        }
    }
}
