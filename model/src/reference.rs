//! The reference gearbox: a 6-speed front-wheel-drive manual transmission consistent with the
//! paper (MODEL.md section 9). Where each number comes from is in `docs/reference-gearbox.md`.

use crate::Gearbox;
use crate::config::{GearboxConfig, MeshId};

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

/// Mesh frequencies of the paper's Table 1, Hz.
pub const PAPER_TABLE_1: [(MeshId, f64); 7] = [
    (MeshId::First, 172.0),
    (MeshId::Second, 291.0),
    (MeshId::Third, 384.0),
    (MeshId::Fourth, 504.0),
    (MeshId::Fifth, 464.0),
    (MeshId::Sixth, 504.0),
    (MeshId::Reverse, 107.0),
];

/// The largest FFT peaks of the shaft displacements between 1 and 3 kHz in the paper's
/// Fig. 5 (nonlinear response), as (channel, Hz).
pub const PAPER_PEAKS: [(&str, f64); 4] = [
    ("x1", 1771.0),
    ("y1", 1798.0),
    ("x2", 1990.0),
    ("y2", 2137.0),
];

/// The band in which the shaft modes' spectral peaks are sought, Hz.
pub const SHAFT_PEAK_BAND_HZ: (f64, f64) = (1000.0, 3000.0);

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
