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
use model::{MeshId, reference_config, simulate};
use std::collections::BTreeMap;

fn frequency_of(r: &ModalResult, dof: &str) -> f64 {
    r.modes
        .iter()
        .filter(|m| m.dominant_dof == dof && !m.rigid_body)
        .map(|m| m.frequency_hz)
        .next()
        .unwrap_or_else(|| panic!("no mode dominated by {dof}"))
}

fn main() {
    let mut config = reference_config();
    let gearbox = config.clone().validate().unwrap();
    let run = simulate(&gearbox).unwrap();
    let stiffness: BTreeMap<MeshId, [f64; 2]> = run
        .metrics
        .gears
        .iter()
        .map(|(id, g)| {
            (
                *id,
                [
                    g.mean_film_stiffness_drive_n_per_m,
                    g.mean_film_stiffness_coast_n_per_m,
                ],
            )
        })
        .collect();
    let mean = modal_with(&gearbox, &FilmSource::Stiffness(stiffness)).unwrap();
    println!("run-equivalent films (um):");
    for (id, f) in &mean.films {
        println!("  {id}: {:.4}", f.reference_film_um);
        if !matches!(id, MeshId::Third | MeshId::Sixth) {
            config.gear_pairs.get_mut(*id).reference_film_um =
                Some((f.reference_film_um * 1e4).round() / 1e4);
        }
    }
    let targets = [
        ("phi_3", 367.0),
        ("phi_6", 436.0),
        ("x1", 1775.0),
        ("y1", 1800.0),
        ("x2", 1989.0),
        ("y2", 2146.0),
    ];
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
