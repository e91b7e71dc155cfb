//! # Rattle: the tribo-dynamic idle-rattle model of a manual transmission
//!
//! A pure library implementing the model of Tangasawi, Theodossiades and Rahnejat,
//! "Lightly loaded lubricated impacts: Idle gear rattle", J. Sound Vib. 308 (2007) 418-430,
//! as written out in the project's `MODEL.md`: seven idle gears on two laterally moving
//! output shafts, a hydrodynamic film on both flanks of every mesh, flank friction,
//! needle-bearing drag and nonlinear rolling bearings, driven by a prescribed input-shaft
//! motion.
//!
//! Data flows one way: JSON -> [`GearboxConfig`] -> (validate) -> [`Gearbox`] -> (prepare)
//! -> [`system::System`] -> (integrate) -> time histories and metrics -> [`SimulationResult`].
//!
//! ## Conventions
//! - SI units everywhere inside the model (m, kg, s, rad, N, Pa s). Configuration fields
//!   that are not SI carry their unit in the name (`backlash_um`, `speed_rpm`) and are
//!   converted once, when the system is assembled.
//! - Angles are measured in each gear's own driving sense: every idle wheel turns with
//!   positive speed at idle. At `phi_in = 0` a tooth of every input pinion sits its
//!   `pinion_clocking_deg` past its line of centres (default 0: centred); the 6th mesh sees
//!   the shared 4th/6th pinion at its angle minus the angle between the output shafts
//!   (`system::pinion_phase`).
//! - Lateral displacements are in each output shaft's local frame: x from the input-shaft
//!   axis to that shaft's axis, y = z x x with z the input's positive rotation axis.
//! - Film gaps are positive; dh/dt < 0 while a film closes. Drive flank: the pinion pushes
//!   the wheel forwards; coast flank: the other side of the backlash.
//! - The bearing reaction A (eq 18) is what the shaft passes to the housing; it acts on the
//!   shaft as -A.
//! - The model adds no dependence on the processor to its results (a stored run is
//!   recomputed and checked by its SHA-256): no fused multiply-add, and the AVX2 variant of
//!   the force evaluation does the baseline's operations in the same order
//!   (`system::System::use_wide_instructions`), and the elementary functions come from
//!   [`math`] (Rust's port of musl's libm), not from the C library, whose `sin`, `cos` and
//!   `pow` pick their own code per processor.

pub mod analysis;
pub mod batch;
pub mod bearing;
pub mod config;
pub mod eigen;
pub mod ensemble;
pub mod envelope;
pub mod error;
pub mod excitation;
pub mod film;
pub mod gear;
pub mod integrate;
pub mod levels;
pub mod math;
pub mod metrics;
pub mod modal;
pub mod orders;
pub mod ranges;
pub mod reference;
pub mod resample;
pub mod simulate;
pub mod spectrum;
pub mod study;
pub mod system;
pub mod timefreq;
pub mod validate;
pub mod whole;

pub use config::{FieldError, GearboxConfig, MeshId, ValidationErrors};
pub use error::SimulationError;
pub use reference::{reference_config, reference_gearbox};
pub use simulate::{MODEL_VERSION, SimulationResult, simulate, simulate_with};
pub use validate::Gearbox;
