//! The user's gearbox configuration (JSON) and its validation.
//!
//! [`GearboxConfig`] mirrors the JSON document one to one. It is checked once, at the edge,
//! by [`GearboxConfig::validate`], which returns a [`Gearbox`]: the only type the rest of the
//! model accepts. Every problem found is reported with its field path (for example
//! `gear_pairs.3rd.backlash_um`), the value and the allowed range.
//!
//! Fields are SI unless the unit is in the name (`_mm`, `_um`, `_deg`, `_rpm`, `_c`, `_cst`).
//! Each field's doc comment gives its meaning and a typical range; the allowed ranges checked
//! by the validation are wider than the typical ones and are listed in `docs/configuration.md`.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A complete gearbox configuration as the user writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearboxConfig {
    /// Free text naming the configuration.
    #[serde(default)]
    pub name: String,
    /// The seven idle gear pairs, keyed `1st` .. `6th` and `reverse`.
    pub gear_pairs: GearPairs,
    /// The input shaft (its motion is prescribed by `excitation`).
    pub input_shaft: InputShaftConfig,
    /// The two output shafts and their rolling bearings.
    pub output_shafts: OutputShafts,
    /// The lubricant between the teeth and in the needle bearings.
    pub lubricant: LubricantConfig,
    /// The prescribed input-shaft motion.
    pub excitation: ExcitationConfig,
    /// Switches and levels of the physical model.
    #[serde(default)]
    pub physics: PhysicsOptions,
    /// Run settings.
    pub simulation: SimulationConfig,
    /// Settings of the linearised (modal) analysis.
    #[serde(default)]
    pub modal: ModalConfig,
}

/// Identifies one of the seven gear pairs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum MeshId {
    /// 1st speed: input pinion to wheel 1 on shaft 1.
    #[serde(rename = "1st")]
    First,
    /// 2nd speed: input pinion to wheel 2 on shaft 1.
    #[serde(rename = "2nd")]
    Second,
    /// 3rd speed: input pinion to wheel 3 on shaft 1.
    #[serde(rename = "3rd")]
    Third,
    /// 4th speed: input pinion to wheel 4 on shaft 1.
    #[serde(rename = "4th")]
    Fourth,
    /// 5th speed: input pinion to wheel 5 on shaft 2.
    #[serde(rename = "5th")]
    Fifth,
    /// 6th speed: input pinion to wheel 6 on shaft 2.
    #[serde(rename = "6th")]
    Sixth,
    /// Reverse: the reverse pinion (joined to wheel 1, shaft 1) to the reverse wheel (shaft 2).
    #[serde(rename = "reverse")]
    Reverse,
}

impl MeshId {
    /// All meshes in the order used for degrees of freedom and output channels.
    pub const ALL: [MeshId; 7] = [
        MeshId::First,
        MeshId::Second,
        MeshId::Third,
        MeshId::Fourth,
        MeshId::Fifth,
        MeshId::Sixth,
        MeshId::Reverse,
    ];

    /// The JSON key of this pair (`1st` .. `6th`, `reverse`).
    pub fn key(self) -> &'static str {
        match self {
            MeshId::First => "1st",
            MeshId::Second => "2nd",
            MeshId::Third => "3rd",
            MeshId::Fourth => "4th",
            MeshId::Fifth => "5th",
            MeshId::Sixth => "6th",
            MeshId::Reverse => "reverse",
        }
    }

    /// Position in [`MeshId::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The output shaft (1 or 2) that carries this pair's idle wheel.
    pub fn wheel_shaft(self) -> usize {
        match self {
            MeshId::First | MeshId::Second | MeshId::Third | MeshId::Fourth => 1,
            MeshId::Fifth | MeshId::Sixth | MeshId::Reverse => 2,
        }
    }
}

impl fmt::Display for MeshId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

/// The seven gear pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearPairs {
    /// 1st speed pair.
    #[serde(rename = "1st")]
    pub first: GearPairConfig,
    /// 2nd speed pair.
    #[serde(rename = "2nd")]
    pub second: GearPairConfig,
    /// 3rd speed pair.
    #[serde(rename = "3rd")]
    pub third: GearPairConfig,
    /// 4th speed pair.
    #[serde(rename = "4th")]
    pub fourth: GearPairConfig,
    /// 5th speed pair.
    #[serde(rename = "5th")]
    pub fifth: GearPairConfig,
    /// 6th speed pair.
    #[serde(rename = "6th")]
    pub sixth: GearPairConfig,
    /// Reverse pair.
    pub reverse: GearPairConfig,
}

impl GearPairs {
    /// The pair with the given id.
    pub fn get(&self, id: MeshId) -> &GearPairConfig {
        match id {
            MeshId::First => &self.first,
            MeshId::Second => &self.second,
            MeshId::Third => &self.third,
            MeshId::Fourth => &self.fourth,
            MeshId::Fifth => &self.fifth,
            MeshId::Sixth => &self.sixth,
            MeshId::Reverse => &self.reverse,
        }
    }

    /// Mutable access to the pair with the given id.
    pub fn get_mut(&mut self, id: MeshId) -> &mut GearPairConfig {
        match id {
            MeshId::First => &mut self.first,
            MeshId::Second => &mut self.second,
            MeshId::Third => &mut self.third,
            MeshId::Fourth => &mut self.fourth,
            MeshId::Fifth => &mut self.fifth,
            MeshId::Sixth => &mut self.sixth,
            MeshId::Reverse => &mut self.reverse,
        }
    }
}

/// One idle gear pair: involute helical geometry, backlash, the idle wheel's inertia and its
/// needle bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearPairConfig {
    /// Normal module, mm (typical 1.5-2.5).
    pub normal_module_mm: f64,
    /// Pinion tooth number (the driving member: on the input shaft, or the reverse pinion).
    pub pinion_teeth: u32,
    /// Idle wheel tooth number.
    pub wheel_teeth: u32,
    /// Normal pressure angle, degrees (typical 17.5-22.5, standard 20).
    pub normal_pressure_angle_deg: f64,
    /// Helix angle at the reference circle, degrees (typical 25-35).
    pub helix_angle_deg: f64,
    /// Face width, mm (typical 12-20).
    pub face_width_mm: f64,
    /// Pinion profile shift coefficient (typical -0.5 to 0.6).
    #[serde(default)]
    pub pinion_profile_shift: f64,
    /// Wheel profile shift coefficient (typical -0.5 to 0.6).
    #[serde(default)]
    pub wheel_profile_shift: f64,
    /// Addendum coefficient h_a* (tip radius = r + m_n (h_a* + x)), typical 1.0.
    #[serde(default = "default_addendum")]
    pub addendum_coefficient: f64,
    /// Working centre distance, mm. Pairs on the same shaft must share it; the reverse pair's
    /// is the distance between the two output shafts.
    pub centre_distance_mm: f64,
    /// Normal backlash, um (paper: 80-150, larger for the heavier pairs).
    pub backlash_um: f64,
    /// Polar moment of inertia of the idle wheel, kg m^2 (typical 2e-4 to 4e-3).
    pub wheel_inertia_kg_m2: f64,
    /// Polar moment of inertia of the pinion, kg m^2. Only the reverse pinion's enters the
    /// model (it turns with wheel 1); the input pinions are driven kinematically.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pinion_inertia_kg_m2: Option<f64>,
    /// The needle bearing of the idle wheel on its shaft.
    pub needle_bearing: NeedleBearingConfig,
    /// Reference film thickness of this mesh for the linearised model, um (used when
    /// `modal.reference_film` is `per_mesh`; typical 1-10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_film_um: Option<f64>,
    /// Coast-flank reference film of this mesh for the linearised model, um (used with
    /// `reference_film_um`; absent: the rest of the backlash, backlash - reference_film_um,
    /// the static position of a wheel resting on its drive flank). With both films taken from
    /// a rattling run's time-mean stiffness of each flank, the per-mesh linearisation is the
    /// run's (the reference gearbox's are: `docs/reference-gearbox.md`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_coast_film_um: Option<f64>,
    /// Clocking of the pinion's teeth on the body that carries it, degrees of pinion angle in
    /// its driving sense: at zero angle of that body (the input shaft, or for the reverse
    /// pinion wheel 1) the pinion tooth nearest the pair's line of centres sits this far past
    /// it (default 0: a tooth centred on the line of centres). Geometry does not fix it where
    /// a pinion is a body of its own (the input pinions of the 1st, 2nd, 3rd, 4th and 5th
    /// pairs, the reverse pinion on wheel 1); the 6th pair has none, since its wheel meshes
    /// with the 4th pair's pinion, whose tooth phase at the 6th mesh follows from the angle
    /// between the two output shafts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pinion_clocking_deg: Option<f64>,
}

fn default_addendum() -> f64 {
    1.0
}

/// The needle bearing between an idle wheel and its (non-rotating) shaft, Petrov model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeedleBearingConfig {
    /// Shaft radius under the wheel r_os, mm (typical 15-25).
    pub shaft_radius_mm: f64,
    /// Bearing length l1, mm (typical 15-25).
    pub length_mm: f64,
    /// Radial clearance C, um (typical 10-30).
    pub radial_clearance_um: f64,
}

/// The input shaft. Its motion is prescribed; the inertia enters only the linearised model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputShaftConfig {
    /// Polar moment of inertia of the input shaft with its pinions and the clutch disc,
    /// kg m^2 (typical 5e-3 to 2e-2).
    pub inertia_kg_m2: f64,
}

/// The two output shafts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputShafts {
    /// Output shaft 1 (wheels 1-4 and the reverse pinion).
    pub shaft_1: OutputShaftConfig,
    /// Output shaft 2 (wheels 5, 6 and the reverse wheel).
    pub shaft_2: OutputShaftConfig,
}

/// One output shaft: its translating mass and its rolling bearings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputShaftConfig {
    /// Mass of the shaft assembly that moves laterally, kg (typical 2-5).
    pub mass_kg: f64,
    /// The rolling bearings (1 to 4; the paper has two per shaft: a, b and c, d).
    pub bearings: Vec<RollingBearingConfig>,
}

/// A rolling bearing of an output shaft, eq 18, one law per lateral axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RollingBearingConfig {
    /// Name used for output channels (`a`, `b`, `c`, `d` in the paper).
    pub name: String,
    /// Law along the shaft's local x axis (from the input-shaft axis to this shaft's axis).
    pub x: BearingAxisConfig,
    /// Law along the shaft's local y axis.
    pub y: BearingAxisConfig,
}

/// Eq 18: A = K sign(x) (|x| - b)^n outside the clearance b; a negative clearance is a
/// preload p = -b with A = K [(x + p)^n - (p - x)^n], each bracket zero when negative.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingAxisConfig {
    /// Stiffness coefficient K, N/m^n (typical 1e8 to 3e9 for n = 1.11).
    pub stiffness: f64,
    /// Load-deflection exponent n (1.11 for line contact, 1.5 for point contact, 1 linear).
    #[serde(default = "default_bearing_exponent")]
    pub exponent: f64,
    /// Radial clearance b, um; negative for a preload (typical -20 to 20).
    pub clearance_um: f64,
}

fn default_bearing_exponent() -> f64 {
    1.11
}

/// The lubricant: give the viscosity directly, or by two points of the viscosity-temperature
/// line plus the oil temperature (exactly one of the two).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LubricantConfig {
    /// Dynamic viscosity at atmospheric pressure eta0, Pa s (paper: 0.05122 at 39.4 C).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity_pa_s: Option<f64>,
    /// Viscosity from the ASTM D341 (Walther) line through two measured points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity_temperature: Option<ViscosityTemperatureConfig>,
}

/// Two kinematic-viscosity points, the density and the oil temperature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscosityTemperatureConfig {
    /// Two points of (temperature, kinematic viscosity), usually 40 C and 100 C from the
    /// oil's data sheet.
    pub points: [ViscosityPoint; 2],
    /// Density, kg/m^3 (typical 850-900), taken constant.
    pub density_kg_m3: f64,
    /// Bulk oil temperature of the run, C (typical -20 to 120).
    pub oil_temperature_c: f64,
}

impl ViscosityTemperatureConfig {
    /// Dynamic viscosity (Pa s) at the oil temperature from the ASTM D341 (Walther) line
    /// log10(log10(nu + 0.7)) = A - B log10(T) through the two points (nu in cSt, T in K).
    pub fn dynamic_viscosity_pa_s(&self) -> f64 {
        let ll = |nu: f64| (nu + 0.7).log10().log10();
        let lt = |t_c: f64| (t_c + 273.15).log10();
        let [p1, p2] = &self.points;
        let (x1, y1) = (lt(p1.temperature_c), ll(p1.kinematic_viscosity_cst));
        let (x2, y2) = (lt(p2.temperature_c), ll(p2.kinematic_viscosity_cst));
        let slope = (y2 - y1) / (x2 - x1);
        let y = y1 + slope * (lt(self.oil_temperature_c) - x1);
        let nu_cst = 10f64.powf(10f64.powf(y)) - 0.7;
        nu_cst * 1e-6 * self.density_kg_m3
    }
}

/// One point of the viscosity-temperature line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscosityPoint {
    /// Temperature, C.
    pub temperature_c: f64,
    /// Kinematic viscosity, cSt (mm^2/s).
    pub kinematic_viscosity_cst: f64,
}

/// The prescribed input-shaft motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExcitationConfig {
    /// omega_in(t) = Omega0 + sum_k A_k cos(k omega_e t + psi_k), orders of the crankshaft
    /// rotation (4-cylinder four-stroke: firing is order 2).
    Fourier {
        /// Mean input-shaft (= engine) speed, rpm (idle: 600-1000).
        mean_speed_rpm: f64,
        /// The engine orders of the speed fluctuation.
        orders: Vec<OrderConfig>,
    },
    /// Measured samples of speed or angle against time, interpolated by a cubic spline and
    /// repeated (or truncated) to the run length.
    Measured {
        /// Sample times, s, strictly increasing (at least 4 samples).
        time_s: Vec<f64>,
        /// Input-shaft speed at each sample, rpm (give this or `angle_rad`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        speed_rpm: Option<Vec<f64>>,
        /// Input-shaft angle at each sample, rad (give this or `speed_rpm`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        angle_rad: Option<Vec<f64>>,
    },
}

/// One engine order of the input-speed fluctuation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrderConfig {
    /// Order relative to the crankshaft rotation (0.5 steps for a four-stroke; firing of a
    /// 4-cylinder is 2).
    pub order: f64,
    /// Amplitude of the speed fluctuation, rpm (diesel idle, 2nd order: 10-50).
    pub amplitude_rpm: f64,
    /// Phase psi_k, degrees.
    #[serde(default)]
    pub phase_deg: f64,
}

/// Switches and levels of the physical model. The defaults are the paper's model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsOptions {
    /// Include the squeeze term of eq 12.
    pub squeeze_film: bool,
    /// Include the flank friction torque of eqs 14-15.
    pub flank_friction: bool,
    /// Include the needle-bearing traction of eqs 16-17.
    pub needle_drag: bool,
    /// Contact length of each tooth pair.
    pub contact_length: ContactLength,
    /// Moment arm of the flank friction force in eq 15.
    pub friction_arm: FrictionArm,
    /// Extent of the film that carries the squeeze load of eq 12.
    pub squeeze_load: SqueezeLoad,
    /// Film floor, nm: the film is never evaluated below this (a few nm). Reaching it is
    /// counted and reported.
    pub film_floor_nm: f64,
    /// An impact is counted when a flank's film falls below this level, um (default 5) ...
    pub impact_level_um: f64,
    /// ... after having risen above this re-arm level since the last impact, um (default 10).
    pub rearm_level_um: f64,
}

impl Default for PhysicsOptions {
    fn default() -> Self {
        PhysicsOptions {
            squeeze_film: true,
            flank_friction: true,
            needle_drag: true,
            contact_length: ContactLength::Helical,
            friction_arm: FrictionArm::ContactRadius,
            squeeze_load: SqueezeLoad::InletHalf,
            film_floor_nm: 2.0,
            impact_level_um: 5.0,
            rearm_level_um: 10.0,
        }
    }
}

/// How the contact length of one tooth pair is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ContactLength {
    /// The length of the pair's helical contact line on the face width: grows and shrinks
    /// continuously as the pair passes through the plane of action.
    #[default]
    Helical,
    /// b / cos(beta_b) for every pair in the transverse path of contact (jumps at entry
    /// and exit; limits every integrator to first order).
    Constant,
}

/// The moment arm of the flank friction force about a member's axis (eq 15; see
/// `docs/model.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FrictionArm {
    /// The radial distance of the contact point from the axis, sqrt(r_b^2 + rho^2): the
    /// paper's "contact radius" and MODEL.md's reading (the default).
    #[default]
    ContactRadius,
    /// The involute's radius of curvature rho at the contact point (its distance along the
    /// line of action from the base-circle tangency): the lever arm of a force that acts
    /// normal to the line of action there.
    CurvatureRadius,
}

/// Which part of the film carries the squeeze load of eq 12 (see `docs/model.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SqueezeLoad {
    /// The inlet half, as eq 12 is printed (the default): (3 pi / sqrt 2) eta V L (R/h)^1.5.
    #[default]
    InletHalf,
    /// The whole film of a pure approach, both halves: twice the inlet-half load.
    WholeFilm,
}

/// Run settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Total simulated time, s (typical 0.5-5; at most 60).
    pub duration_s: f64,
    /// Initial part dropped as start-up transient, s (typical 0.1-0.5; less than duration).
    pub discard_s: f64,
    /// Output sample rate of the time histories, Hz (the paper's measurements: 12 000).
    #[serde(default = "default_sample_rate")]
    pub sample_rate_hz: f64,
    /// Time integrator.
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Largest step of the linear acceleration method, s (about 1e-6 near impacts).
    #[serde(default = "default_step")]
    pub step_s: f64,
    /// Relative tolerance of the error-controlled integrator (`dopri5`; typical 1e-8 to 1e-5,
    /// default 1e-6).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Largest relative change of any film thickness in one step (step control).
    #[serde(default = "default_film_change")]
    pub max_film_change: f64,
}

fn default_sample_rate() -> f64 {
    12_000.0
}
fn default_step() -> f64 {
    1e-6
}
fn default_tolerance() -> f64 {
    1e-6
}
fn default_film_change() -> f64 {
    0.1
}

/// The time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// The paper's linear acceleration method (Newmark gamma = 1/2, beta = 1/6) with Newton
    /// iterations, step limited by `step_s` and `max_film_change`. Fixed order 2: about
    /// 0.4 us steps for 1 nm over 20 ms on the reference gearbox (`docs/performance.md`).
    Newmark,
    /// The default: error-controlled explicit Dormand-Prince 5(4) with its continuous
    /// extension for the output samples; `tolerance` is its relative tolerance (errors of
    /// displacements measured against tolerance x 50 um, `model::integrate::adaptive`).
    /// At the default 1e-6 the first 20 ms of the reference gearbox are within the accuracy
    /// targets (1 nm along every line of action, 0.1 nm laterally) of a converged reference,
    /// at a small fraction of the linear acceleration method's cost for the same accuracy
    /// (the measured figures: `docs/performance.md`).
    #[default]
    Dopri5,
}

/// Settings of the linearised model (paper eqs 19-32).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ModalConfig {
    /// Which film thickness the mean film stiffness K0 of each mesh is evaluated at.
    pub reference_film: ReferenceFilm,
}

/// The reference film thickness h_ref of the linearised model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceFilm {
    /// `reference_film_um` of each gear pair.
    #[default]
    PerMesh,
    /// The static film at which the rolling reaction balances the wheel's drag.
    DragBalance,
}

// ---------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------

/// One problem found in a configuration.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FieldError {
    /// Path of the offending field, e.g. `gear_pairs.3rd.backlash_um`.
    pub field: String,
    /// What is wrong, with the value and the allowed range.
    pub message: String,
}

/// Every problem found in a configuration.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
#[error("invalid configuration: {}", display_errors(.0))]
pub struct ValidationErrors(pub Vec<FieldError>);

fn display_errors(errors: &[FieldError]) -> String {
    errors
        .iter()
        .map(|e| format!("{}: {}", e.field, e.message))
        .collect::<Vec<_>>()
        .join("; ")
}

/// A configuration that has passed validation: the only form the model accepts.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Gearbox {
    config: GearboxConfig,
    /// What validation derived from `config.lubricant`.
    #[serde(skip)]
    lubricant: Lubricant,
}

/// A validated lubricant: its dynamic viscosity at the run's oil temperature, given or from
/// the viscosity-temperature line (evaluated once, in validation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lubricant {
    /// Dynamic viscosity eta0, Pa s.
    pub eta0: f64,
}

impl Gearbox {
    /// Parses and validates a JSON document.
    pub fn from_json(json: &str) -> Result<Gearbox, ValidationErrors> {
        GearboxConfig::from_json(json)?.validate()
    }

    /// The validated configuration.
    pub fn config(&self) -> &GearboxConfig {
        &self.config
    }

    /// The validated lubricant.
    pub fn lubricant(&self) -> Lubricant {
        self.lubricant
    }

    /// Gives back the configuration (for editing and validating again).
    pub fn into_config(self) -> GearboxConfig {
        self.config
    }
}

impl TryFrom<GearboxConfig> for Gearbox {
    type Error = ValidationErrors;
    fn try_from(config: GearboxConfig) -> Result<Self, Self::Error> {
        config.validate()
    }
}

/// Largest number of output samples per channel a run may produce.
pub const MAX_OUTPUT_SAMPLES: f64 = 2.0e6;

struct Checker {
    errors: Vec<FieldError>,
}

impl Checker {
    fn push(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.errors.push(FieldError {
            field: field.into(),
            message: message.into(),
        });
    }

    /// Checks `min <= value <= max` (and finiteness); returns whether it holds.
    fn range(&mut self, field: &str, value: f64, min: f64, max: f64, unit: &str) -> bool {
        let ok = value.is_finite() && value >= min && value <= max;
        if !ok {
            self.push(
                field,
                format!("must be a finite number from {min} to {max}{unit}, got {value}"),
            );
        }
        ok
    }

    /// Checks `min < value <= max`.
    fn positive_range(&mut self, field: &str, value: f64, min: f64, max: f64, unit: &str) {
        if !(value.is_finite() && value > min && value <= max) {
            self.push(
                field,
                format!("must be a finite number above {min} and at most {max}{unit}, got {value}"),
            );
        }
    }
}

impl GearboxConfig {
    /// Parses a JSON document; a syntax or type error is reported with its field path.
    pub fn from_json(json: &str) -> Result<GearboxConfig, ValidationErrors> {
        let de = &mut serde_json::Deserializer::from_str(json);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let field = if path == "." { String::new() } else { path };
            ValidationErrors(vec![FieldError {
                field,
                message: e.into_inner().to_string(),
            }])
        })
    }

    /// Checks every field and the relations between them; returns all problems at once.
    pub fn validate(self) -> Result<Gearbox, ValidationErrors> {
        let mut c = Checker { errors: Vec::new() };
        for id in MeshId::ALL {
            check_pair(&mut c, id, self.gear_pairs.get(id));
        }
        check_layout(&mut c, &self.gear_pairs);
        c.positive_range(
            "input_shaft.inertia_kg_m2",
            self.input_shaft.inertia_kg_m2,
            0.0,
            10.0,
            " kg m^2",
        );
        for (key, shaft) in [
            ("shaft_1", &self.output_shafts.shaft_1),
            ("shaft_2", &self.output_shafts.shaft_2),
        ] {
            check_shaft(&mut c, &format!("output_shafts.{key}"), shaft);
        }
        let eta0 = check_lubricant(&mut c, &self.lubricant);
        check_excitation(&mut c, &self.excitation);
        check_physics(&mut c, &self.physics);
        check_simulation(&mut c, &self.simulation);
        if self.modal.reference_film == ReferenceFilm::PerMesh {
            for id in MeshId::ALL {
                let field = format!("gear_pairs.{id}.reference_film_um");
                if self.gear_pairs.get(id).reference_film_um.is_none()
                    && !c.errors.iter().any(|e| e.field == field)
                {
                    c.push(
                        field,
                        "is required when modal.reference_film is \"per_mesh\" (a film \
                         thickness from 0.01 to 1000 um)",
                    );
                }
            }
        }
        match eta0 {
            Some(eta0) if c.errors.is_empty() => Ok(Gearbox {
                config: self,
                lubricant: Lubricant { eta0 },
            }),
            _ => Err(ValidationErrors(c.errors)),
        }
    }
}

fn check_pair(c: &mut Checker, id: MeshId, p: &GearPairConfig) {
    let f = |name: &str| format!("gear_pairs.{id}.{name}");
    c.range(&f("normal_module_mm"), p.normal_module_mm, 0.5, 10.0, " mm");
    for (name, z) in [
        ("pinion_teeth", p.pinion_teeth),
        ("wheel_teeth", p.wheel_teeth),
    ] {
        if !(8..=200).contains(&z) {
            c.push(
                f(name),
                format!("must be a whole number from 8 to 200, got {z}"),
            );
        }
    }
    c.range(
        &f("normal_pressure_angle_deg"),
        p.normal_pressure_angle_deg,
        10.0,
        30.0,
        " deg",
    );
    c.range(&f("helix_angle_deg"), p.helix_angle_deg, 0.0, 45.0, " deg");
    c.range(&f("face_width_mm"), p.face_width_mm, 2.0, 100.0, " mm");
    c.range(
        &f("pinion_profile_shift"),
        p.pinion_profile_shift,
        -1.0,
        1.5,
        "",
    );
    c.range(
        &f("wheel_profile_shift"),
        p.wheel_profile_shift,
        -1.0,
        1.5,
        "",
    );
    c.range(
        &f("addendum_coefficient"),
        p.addendum_coefficient,
        0.5,
        1.5,
        "",
    );
    c.range(
        &f("centre_distance_mm"),
        p.centre_distance_mm,
        10.0,
        1000.0,
        " mm",
    );
    c.positive_range(&f("backlash_um"), p.backlash_um, 0.0, 2000.0, " um");
    c.positive_range(
        &f("wheel_inertia_kg_m2"),
        p.wheel_inertia_kg_m2,
        0.0,
        1.0,
        " kg m^2",
    );
    match (id, p.pinion_inertia_kg_m2) {
        (MeshId::Reverse, None) => c.push(
            f("pinion_inertia_kg_m2"),
            "is required for the reverse pair (the reverse pinion turns with wheel 1), \
             above 0 and at most 1 kg m^2",
        ),
        (_, Some(i)) => c.positive_range(&f("pinion_inertia_kg_m2"), i, 0.0, 1.0, " kg m^2"),
        _ => {}
    }
    let n = &p.needle_bearing;
    c.positive_range(
        &f("needle_bearing.shaft_radius_mm"),
        n.shaft_radius_mm,
        0.0,
        200.0,
        " mm",
    );
    c.positive_range(
        &f("needle_bearing.length_mm"),
        n.length_mm,
        0.0,
        200.0,
        " mm",
    );
    c.positive_range(
        &f("needle_bearing.radial_clearance_um"),
        n.radial_clearance_um,
        0.0,
        1000.0,
        " um",
    );
    for (name, film) in [
        ("reference_film_um", p.reference_film_um),
        ("reference_coast_film_um", p.reference_coast_film_um),
    ] {
        let Some(h) = film else { continue };
        c.range(&f(name), h, 0.01, 1000.0, " um");
        if h.is_finite() && p.backlash_um.is_finite() && h >= p.backlash_um {
            c.push(
                f(name),
                format!(
                    "must be less than the backlash ({} um), got {h}",
                    p.backlash_um
                ),
            );
        }
    }
    if p.reference_coast_film_um.is_some() && p.reference_film_um.is_none() {
        c.push(
            f("reference_film_um"),
            "is required with reference_coast_film_um (the drive-flank film, a film thickness \
             from 0.01 to 1000 um)",
        );
    }
    match (id, p.pinion_clocking_deg) {
        (MeshId::Sixth, Some(x)) => c.push(
            f("pinion_clocking_deg"),
            format!(
                "is not a setting of the 6th pair, whose wheel meshes with the 4th pair's \
                 pinion: its tooth phase follows from the angle between the output shafts (set \
                 gear_pairs.4th.pinion_clocking_deg to clock that pinion), got {x}"
            ),
        ),
        (_, Some(x)) => {
            c.range(&f("pinion_clocking_deg"), x, -360.0, 360.0, " deg");
        }
        _ => {}
    }
    if c.errors
        .iter()
        .any(|e| e.field.starts_with(&format!("gear_pairs.{id}.")))
    {
        return; // geometry checks need sane numbers
    }
    if let Err(message) = crate::gear::MeshGeometry::new(p) {
        c.push(f("centre_distance_mm"), message);
    }
}

fn check_layout(c: &mut Checker, pairs: &GearPairs) {
    let tol = 1e-3; // mm
    let a1 = pairs.first.centre_distance_mm;
    for id in [MeshId::Second, MeshId::Third, MeshId::Fourth] {
        let a = pairs.get(id).centre_distance_mm;
        if (a - a1).abs() > tol {
            c.push(
                format!("gear_pairs.{id}.centre_distance_mm"),
                format!(
                    "pairs on output shaft 1 share one centre distance: must equal that of the \
                     1st pair ({a1} mm) within {tol} mm, got {a}"
                ),
            );
        }
    }
    let a2 = pairs.fifth.centre_distance_mm;
    let a6 = pairs.sixth.centre_distance_mm;
    if (a6 - a2).abs() > tol {
        c.push(
            "gear_pairs.6th.centre_distance_mm",
            format!(
                "pairs on output shaft 2 share one centre distance: must equal that of the 5th \
                 pair ({a2} mm) within {tol} mm, got {a6}"
            ),
        );
    }
    // The 4th and 6th wheels mesh with one input pinion.
    let (p4, p6) = (&pairs.fourth, &pairs.sixth);
    for (name, v4, v6) in [
        (
            "pinion_teeth",
            f64::from(p4.pinion_teeth),
            f64::from(p6.pinion_teeth),
        ),
        ("normal_module_mm", p4.normal_module_mm, p6.normal_module_mm),
        ("helix_angle_deg", p4.helix_angle_deg, p6.helix_angle_deg),
        (
            "normal_pressure_angle_deg",
            p4.normal_pressure_angle_deg,
            p6.normal_pressure_angle_deg,
        ),
        (
            "pinion_profile_shift",
            p4.pinion_profile_shift,
            p6.pinion_profile_shift,
        ),
    ] {
        if v4.is_finite() && v6.is_finite() && v4 != v6 {
            c.push(
                format!("gear_pairs.6th.{name}"),
                format!(
                    "the 6th wheel meshes with the 4th pair's input pinion: must equal the 4th \
                     pair's {name} ({v4}), got {v6}"
                ),
            );
        }
    }
    let ar = pairs.reverse.centre_distance_mm;
    if a1.is_finite() && a2.is_finite() && ar.is_finite() && !(ar > (a1 - a2).abs() && ar < a1 + a2)
    {
        c.push(
            "gear_pairs.reverse.centre_distance_mm",
            format!(
                "is the distance between the output shafts and must close the triangle with the \
                 input-shaft centre distances: from {} to {} mm (exclusive), got {ar}",
                (a1 - a2).abs(),
                a1 + a2
            ),
        );
    }
}

fn check_shaft(c: &mut Checker, path: &str, s: &OutputShaftConfig) {
    c.positive_range(&format!("{path}.mass_kg"), s.mass_kg, 0.0, 1000.0, " kg");
    if s.bearings.is_empty() || s.bearings.len() > 4 {
        c.push(
            format!("{path}.bearings"),
            format!("must list 1 to 4 bearings, got {}", s.bearings.len()),
        );
    }
    for (i, b) in s.bearings.iter().enumerate() {
        if b.name.is_empty() || b.name.len() > 16 {
            c.push(
                format!("{path}.bearings[{i}].name"),
                "must be 1 to 16 characters",
            );
        }
        for (axis, a) in [("x", &b.x), ("y", &b.y)] {
            let p = format!("{path}.bearings[{i}].{axis}");
            c.positive_range(&format!("{p}.stiffness"), a.stiffness, 0.0, 1e13, " N/m^n");
            c.range(&format!("{p}.exponent"), a.exponent, 1.0, 2.0, "");
            c.range(
                &format!("{p}.clearance_um"),
                a.clearance_um,
                -500.0,
                500.0,
                " um",
            );
        }
    }
}

/// Checks the lubricant; its dynamic viscosity, Pa s, if it is valid.
fn check_lubricant(c: &mut Checker, l: &LubricantConfig) -> Option<f64> {
    match (&l.viscosity_pa_s, &l.viscosity_temperature) {
        (Some(eta), None) => c
            .range("lubricant.viscosity_pa_s", *eta, 1e-4, 10.0, " Pa s")
            .then_some(*eta),
        (None, Some(vt)) => {
            let mut ok = true;
            for (i, p) in vt.points.iter().enumerate() {
                let f = format!("lubricant.viscosity_temperature.points[{i}]");
                ok &= c.range(
                    &format!("{f}.temperature_c"),
                    p.temperature_c,
                    -60.0,
                    250.0,
                    " C",
                );
                ok &= c.range(
                    &format!("{f}.kinematic_viscosity_cst"),
                    p.kinematic_viscosity_cst,
                    1.0,
                    1e5,
                    " cSt",
                );
            }
            c.range(
                "lubricant.viscosity_temperature.density_kg_m3",
                vt.density_kg_m3,
                500.0,
                1500.0,
                " kg/m^3",
            );
            ok &= c.range(
                "lubricant.viscosity_temperature.oil_temperature_c",
                vt.oil_temperature_c,
                -60.0,
                250.0,
                " C",
            );
            if !ok {
                return None;
            }
            let [a, b] = &vt.points;
            if (a.temperature_c - b.temperature_c).abs() < 5.0 {
                c.push(
                    "lubricant.viscosity_temperature.points",
                    "the two temperatures must differ by at least 5 C",
                );
                return None;
            }
            if (a.kinematic_viscosity_cst > b.kinematic_viscosity_cst)
                != (a.temperature_c < b.temperature_c)
            {
                c.push(
                    "lubricant.viscosity_temperature.points",
                    "viscosity must fall as temperature rises",
                );
                return None;
            }
            let eta = vt.dynamic_viscosity_pa_s();
            if !(1e-4..=10.0).contains(&eta) {
                c.push(
                    "lubricant.viscosity_temperature.oil_temperature_c",
                    format!("gives a dynamic viscosity of {eta:.3e} Pa s, outside 1e-4 to 10 Pa s"),
                );
                return None;
            }
            Some(eta)
        }
        _ => {
            c.push(
                "lubricant",
                "give exactly one of viscosity_pa_s or viscosity_temperature",
            );
            None
        }
    }
}

fn check_excitation(c: &mut Checker, e: &ExcitationConfig) {
    match e {
        ExcitationConfig::Fourier {
            mean_speed_rpm,
            orders,
        } => {
            c.range(
                "excitation.mean_speed_rpm",
                *mean_speed_rpm,
                100.0,
                10_000.0,
                " rpm",
            );
            if orders.len() > 32 {
                c.push(
                    "excitation.orders",
                    format!("at most 32 orders, got {}", orders.len()),
                );
            }
            let mut total = 0.0;
            for (i, o) in orders.iter().enumerate() {
                c.range(
                    &format!("excitation.orders[{i}].order"),
                    o.order,
                    0.5,
                    24.0,
                    "",
                );
                c.range(
                    &format!("excitation.orders[{i}].amplitude_rpm"),
                    o.amplitude_rpm,
                    0.0,
                    5000.0,
                    " rpm",
                );
                c.range(
                    &format!("excitation.orders[{i}].phase_deg"),
                    o.phase_deg,
                    -3600.0,
                    3600.0,
                    " deg",
                );
                total += o.amplitude_rpm.abs();
            }
            if total.is_finite() && mean_speed_rpm.is_finite() && total >= *mean_speed_rpm {
                c.push(
                    "excitation.orders",
                    format!(
                        "the sum of the amplitudes ({total} rpm) must stay below the mean speed \
                         ({mean_speed_rpm} rpm) so the input never turns backwards"
                    ),
                );
            }
        }
        ExcitationConfig::Measured {
            time_s,
            speed_rpm,
            angle_rad,
        } => {
            let n = time_s.len();
            if !(4..=1_000_000).contains(&n) {
                c.push(
                    "excitation.time_s",
                    format!("needs 4 to 1000000 samples, got {n}"),
                );
            }
            for (i, w) in time_s.windows(2).enumerate() {
                if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater)
                    || !w[1].is_finite()
                    || !w[0].is_finite()
                {
                    c.push(
                        format!("excitation.time_s[{}]", i + 1),
                        format!(
                            "times must be finite and strictly increasing, got {} after {}",
                            w[1], w[0]
                        ),
                    );
                    break;
                }
            }
            let values = match (speed_rpm, angle_rad) {
                (Some(v), None) => Some(("speed_rpm", v)),
                (None, Some(v)) => Some(("angle_rad", v)),
                _ => {
                    c.push("excitation", "give exactly one of speed_rpm or angle_rad");
                    None
                }
            };
            if let Some((name, v)) = values {
                if v.len() != n {
                    c.push(
                        format!("excitation.{name}"),
                        format!("must have as many samples as time_s ({n}), got {}", v.len()),
                    );
                }
                if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                    c.push(format!("excitation.{name}[{i}]"), "must be a finite number");
                }
                if name == "speed_rpm" {
                    if let Some(i) = v.iter().position(|&x| !(x > 0.0 && x <= 10_000.0)) {
                        c.push(
                            format!("excitation.speed_rpm[{i}]"),
                            format!("must be above 0 and at most 10000 rpm, got {}", v[i]),
                        );
                    } else if let (Some(first), Some(last)) = (v.first(), v.last()) {
                        // The record repeats: its last sample is the next period's first.
                        let (lo, hi) = v
                            .iter()
                            .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
                        let allowed = 0.02 * (hi - lo) + 0.01;
                        if (last - first).abs() > allowed {
                            c.push(
                                format!("excitation.speed_rpm[{}]", v.len() - 1),
                                format!(
                                    "the record is repeated, so its last sample starts the next \
                                     period and must equal the first ({first} rpm) within \
                                     {allowed:.3} rpm (2 % of the record's fluctuation + \
                                     0.01 rpm), got {last}: give a whole number of periods"
                                ),
                            );
                        }
                    }
                } else if let Some(i) = v
                    .windows(2)
                    .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
                {
                    c.push(
                        format!("excitation.angle_rad[{}]", i + 1),
                        "the angle must increase (the input shaft turns forwards)",
                    );
                }
            }
        }
    }
}

fn check_physics(c: &mut Checker, p: &PhysicsOptions) {
    c.range("physics.film_floor_nm", p.film_floor_nm, 0.01, 100.0, " nm");
    let a = c.range(
        "physics.impact_level_um",
        p.impact_level_um,
        0.01,
        1000.0,
        " um",
    );
    let b = c.range(
        "physics.rearm_level_um",
        p.rearm_level_um,
        0.01,
        1000.0,
        " um",
    );
    if a && b && p.rearm_level_um <= p.impact_level_um {
        c.push(
            "physics.rearm_level_um",
            format!(
                "must be above the impact level ({} um), got {}",
                p.impact_level_um, p.rearm_level_um
            ),
        );
    }
}

fn check_simulation(c: &mut Checker, s: &SimulationConfig) {
    let d = c.range("simulation.duration_s", s.duration_s, 1e-3, 60.0, " s");
    let r = c.range(
        "simulation.sample_rate_hz",
        s.sample_rate_hz,
        100.0,
        1e6,
        " Hz",
    );
    if d && c.range("simulation.discard_s", s.discard_s, 0.0, 60.0, " s")
        && s.discard_s >= s.duration_s
    {
        c.push(
            "simulation.discard_s",
            format!(
                "must be less than duration_s ({} s), got {}",
                s.duration_s, s.discard_s
            ),
        );
    }
    if d && r {
        let samples = (s.duration_s - s.discard_s.clamp(0.0, s.duration_s)) * s.sample_rate_hz;
        if samples > MAX_OUTPUT_SAMPLES {
            c.push(
                "simulation.sample_rate_hz",
                format!(
                    "(duration_s - discard_s) x sample_rate_hz gives {samples:.0} samples per \
                     channel, at most {MAX_OUTPUT_SAMPLES:.0} are allowed"
                ),
            );
        }
    }
    c.range("simulation.step_s", s.step_s, 1e-9, 1e-4, " s");
    c.range("simulation.tolerance", s.tolerance, 1e-12, 1e-2, "");
    c.range(
        "simulation.max_film_change",
        s.max_film_change,
        1e-3,
        0.9,
        "",
    );
}
