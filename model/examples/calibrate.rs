//! Calibration of the reference gearbox (docs/reference-gearbox.md):
//! `cargo run --release -p rattle-model --example calibrate`.
//!
//! 1. Simulates the reference gearbox and takes each film's time-mean rolling stiffness; the
//!    film whose cycle-mean stiffness equals it is that pair's run-equivalent film.
//! 2. Sets the reference film of the pairs without a published frequency (1st, 2nd, 4th,
//!    5th, reverse) to their run-equivalent film; iterates the reference films of the 3rd and
//!    6th pairs (f ~ 1/h) and the bearing stiffness per shaft and axis (f ~ sqrt(K)) until the
//!    linearised modes hit the paper's 367, 436, 1775, 1800, 1989 and 2146 Hz.
//!
//! Prints the calibrated values to copy into `model/data/reference_gearbox.json`.

use model::modal::{FilmSource, ModalResult, modal_with};
use model::reference::PAPER_MODES;
use model::{MeshId, reference_config, simulate};

fn frequency_of(r: &ModalResult, dof: &str) -> f64 {
    r.frequency_of(dof)
        .unwrap_or_else(|| panic!("no mode dominated by {dof}"))
}

fn main() {
    let mut config = reference_config();
    let gearbox = config.clone().validate().unwrap();
    // The run's modes with each film's time-mean stiffness (`FilmSource::Stiffness`).
    let mean = simulate(&gearbox)
        .unwrap()
        .modal_run_mean
        .expect("the reference run has run-mean modes");
    println!("run-equivalent films (um):");
    for (id, f) in &mean.films {
        println!("  {id}: {:.4}", f.reference_film_um);
        if !matches!(id, MeshId::Third | MeshId::Sixth) {
            config.gear_pairs.get_mut(*id).reference_film_um =
                Some((f.reference_film_um * 1e4).round() / 1e4);
        }
    }
    let targets = PAPER_MODES.map(|(_, dof, hz)| (dof, hz));
    for _ in 0..30 {
        let r = modal_with(&config.clone().validate().unwrap(), &FilmSource::PerMesh).unwrap();
        for (dof, target) in targets {
            let ratio = target / frequency_of(&r, dof);
            match dof {
                "phi_3" => {
                    let h = config.gear_pairs.third.reference_film_um.as_mut().unwrap();
                    *h /= ratio;
                }
                "phi_6" => {
                    let h = config.gear_pairs.sixth.reference_film_um.as_mut().unwrap();
                    *h /= ratio;
                }
                _ => {
                    let shaft = if dof.ends_with('1') {
                        &mut config.output_shafts.shaft_1
                    } else {
                        &mut config.output_shafts.shaft_2
                    };
                    for b in &mut shaft.bearings {
                        let axis = if dof.starts_with('x') {
                            &mut b.x
                        } else {
                            &mut b.y
                        };
                        axis.stiffness *= ratio * ratio;
                    }
                }
            }
        }
    }
    let r = modal_with(&config.clone().validate().unwrap(), &FilmSource::PerMesh).unwrap();
    for (dof, target) in targets {
        println!("{dof}: {:.2} Hz (paper {target})", frequency_of(&r, dof));
    }
    println!(
        "3rd reference film {:.4} um, 6th {:.4} um",
        config.gear_pairs.third.reference_film_um.unwrap(),
        config.gear_pairs.sixth.reference_film_um.unwrap()
    );
    for (name, s) in [
        ("shaft_1", &config.output_shafts.shaft_1),
        ("shaft_2", &config.output_shafts.shaft_2),
    ] {
        println!(
            "{name}: K_x {:.4e}, K_y {:.4e}",
            s.bearings[0].x.stiffness, s.bearings[0].y.stiffness
        );
    }
}
