//! Effect of the two film options of issue 14 on the reference gearbox (docs/model.md):
//! `cargo run --release -p rattle-model --example physics_options`.
//!
//! For the default physics and each option (`friction_arm = curvature_radius`,
//! `squeeze_load = whole_film`), the mean over the nominal run and 8 perturbed starts
//! (`model::ensemble`) of each gear's impacts per engine cycle (both flanks), smallest film
//! and RMS wheel acceleration, and the nominal run's total rattle power.

use model::config::{FrictionArm, GearboxConfig, SqueezeLoad};
use model::ensemble::{mean_sd, run_many};
use model::{MeshId, reference_config, simulate};

const MEMBERS: usize = 8;

fn main() {
    let base = reference_config();
    let mut arm = base.clone();
    arm.physics.friction_arm = FrictionArm::CurvatureRadius;
    let mut squeeze = base.clone();
    squeeze.physics.squeeze_load = SqueezeLoad::WholeFilm;
    let variants: [(&str, GearboxConfig); 3] = [
        ("default", base),
        ("friction_arm = curvature_radius", arm),
        ("squeeze_load = whole_film", squeeze),
    ];
    for (name, config) in variants {
        let gearbox = config.validate().expect("valid");
        let cases: Vec<(f64, Option<usize>)> = std::iter::once((1e-6, None))
            .chain((0..MEMBERS).map(|j| (1e-6, Some(j))))
            .collect();
        let runs = run_many(&gearbox, &cases).expect("every run completes");
        let power = simulate(&gearbox)
            .expect("runs")
            .metrics
            .total_rattle_power_w;
        println!("\n{name}: total rattle power {power:.4e} W (nominal run)\n");
        println!("| gear | impacts per cycle | smallest film, um | RMS acceleration, rad/s^2 |");
        println!("|---|---|---|---|");
        let mean_of = |name: String| {
            let values: Vec<f64> = runs
                .iter()
                .map(|r| r.iter().find(|(n, _)| *n == name).unwrap().1)
                .collect();
            mean_sd(&values)
        };
        for id in MeshId::ALL {
            let (d, sd_d) = mean_of(format!("{id} impacts/cycle drive"));
            let (c, sd_c) = mean_of(format!("{id} impacts/cycle coast"));
            let (fd, _) = mean_of(format!("{id} min film drive, m"));
            let (fc, _) = mean_of(format!("{id} min film coast, m"));
            let (a, sd_a) = mean_of(format!("{id} rms acceleration, rad/s^2"));
            println!(
                "| {id} | {:.2} ± {:.2} | {:.3} | {a:.0} ± {sd_a:.0} |",
                d + c,
                (sd_d * sd_d + sd_c * sd_c).sqrt(),
                fd.min(fc) * 1e6
            );
        }
    }
}
