//! The reference gearbox: a 6-speed front-wheel-drive manual transmission consistent with the
//! paper (MODEL.md section 9). Where each number comes from is in `docs/reference-gearbox.md`.

use crate::config::{Gearbox, GearboxConfig};

/// The reference gearbox as JSON, shipped with the crate.
pub const REFERENCE_JSON: &str = include_str!("../data/reference_gearbox.json");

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
