//! The reference gearbox: a 6-speed front-wheel-drive manual transmission consistent with the
//! paper (MODEL.md section 9). Where each number comes from is in `docs/reference-gearbox.md`.

use crate::config::{Gearbox, GearboxConfig};

/// The reference gearbox as JSON, shipped with the crate.
pub const REFERENCE_JSON: &str = include_str!("../data/reference_gearbox.json");

/// Linearised natural frequencies reported in the paper's section 4 (Tangasawi et al. 2007),
/// as (what, dominant coordinate, Hz): the targets the reference gearbox is calibrated to
/// (`model/examples/calibrate.rs`).
pub const PAPER_MODES: [(&str, &str, f64); 6] = [
    ("3rd gear pair", "phi_3", 367.0),
    ("6th gear pair", "phi_6", 436.0),
    ("shaft 1, x", "x1", 1775.0),
    ("shaft 1, y", "y1", 1800.0),
    ("shaft 2, x", "x2", 1989.0),
    ("shaft 2, y", "y2", 2146.0),
];

/// The reference configuration.
pub fn reference_config() -> GearboxConfig {
    GearboxConfig::from_json(REFERENCE_JSON).expect("the shipped reference gearbox parses")
}

/// The reference gearbox, validated.
pub fn reference_gearbox() -> Gearbox {
    reference_config()
        .validate()
        .expect("the shipped reference gearbox is valid")
}
