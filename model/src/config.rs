//! The user's gearbox configuration (JSON) and its validation.
//!
//! [`GearboxConfig`] mirrors the JSON document one to one. It is checked once, at the edge,
//! by [`GearboxConfig::validate`] (module [`crate::validate`]), which returns a [`Gearbox`]: the only type the rest of the
//! model accepts. Every problem found is reported with its field path (for example
//! `gear_pairs.3rd.backlash_um`), the value and the allowed range.
//!
//! Fields are SI unless the unit is in the name (`_mm`, `_um`, `_deg`, `_rpm`, `_c`, `_cst`).
//! Each field's doc comment gives its meaning and a typical range; the allowed ranges checked
//! by the validation are wider than the typical ones and are listed in `docs/configuration.md`.

use crate::math::{log10, powf};
pub use crate::ranges::Allowed;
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
    #[serde(deserialize_with = "crate::whole::number")]
    pub pinion_teeth: u32,
    /// Idle wheel tooth number.
    #[serde(deserialize_with = "crate::whole::number")]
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
    #[serde(deserialize_with = "two_points")]
    pub points: [ViscosityPoint; 2],
    /// Density, kg/m^3 (typical 850-900), taken constant.
    pub density_kg_m3: f64,
    /// Bulk oil temperature of the run, C (typical -20 to 120).
    pub oil_temperature_c: f64,
}

/// Reads `points`, refusing any other count than two with the count given (serde_json's own
/// error for a third point of a two-element array is "trailing characters").
fn two_points<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<[ViscosityPoint; 2], D::Error> {
    let points = Vec::<ViscosityPoint>::deserialize(deserializer)?;
    let count = points.len();
    <[ViscosityPoint; 2]>::try_from(points).map_err(|_| {
        serde::de::Error::invalid_length(
            count,
            &"exactly 2 points of the viscosity-temperature line",
        )
    })
}

impl ViscosityTemperatureConfig {
    /// Dynamic viscosity (Pa s) at the oil temperature from the ASTM D341 (Walther) line
    /// log10(log10(nu + 0.7)) = A - B log10(T) through the two points (nu in cSt, T in K).
    pub fn dynamic_viscosity_pa_s(&self) -> f64 {
        let ll = |nu: f64| log10(log10(nu + 0.7));
        let lt = |t_c: f64| log10(t_c + 273.15);
        let [p1, p2] = &self.points;
        let (x1, y1) = (lt(p1.temperature_c), ll(p1.kinematic_viscosity_cst));
        let (x2, y2) = (lt(p2.temperature_c), ll(p2.kinematic_viscosity_cst));
        let slope = (y2 - y1) / (x2 - x1);
        let y = y1 + slope * (lt(self.oil_temperature_c) - x1);
        let nu_cst = powf(10.0, powf(10.0, y)) - 0.7;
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

impl SimulationConfig {
    /// Output samples per channel: every 1 / `sample_rate_hz` from `discard_s` to
    /// `duration_s`, both ends included (a relative 1e-12 keeps an end that rounding would
    /// drop). The one count used by the recorder, validation and the service's size limit.
    pub fn output_samples(&self) -> f64 {
        let kept = self.duration_s - self.discard_s.clamp(0.0, self.duration_s);
        (kept * self.sample_rate_hz * (1.0 + 1e-12)).floor() + 1.0
    }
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
    /// Dormand and Prince's 8th-order pair DOP853 with Hairer's 7th-order continuous
    /// extension, in the same step loop, error norm and tolerance as `dopri5`
    /// (`model::integrate::dop853`): 12 evaluations a step and 3 more for the output of an
    /// accepted one, against longer steps; which pair is cheaper at which tolerance is
    /// measured in `docs/performance.md` ("Integrator choice").
    Dop853,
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldError {
    /// Path of the offending field, e.g. `gear_pairs.3rd.backlash_um`.
    pub field: String,
    /// What is wrong, with the value and the allowed range.
    pub message: String,
    /// The allowed range or values, machine-readable, where the message states them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allowed: Option<Box<Allowed>>,
}

impl FieldError {
    /// The problem `message` of `field` (a path; empty for the document as a whole).
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> FieldError {
        FieldError {
            field: field.into(),
            message: message.into(),
            allowed: None,
        }
    }

    /// The same problem, with what is allowed in machine-readable form.
    pub fn allowing(self, allowed: impl Into<Allowed>) -> FieldError {
        FieldError {
            allowed: Some(Box::new(allowed.into())),
            ..self
        }
    }
}

/// Every problem found in a configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[error("invalid configuration: {}", display_errors(.0))]
pub struct ValidationErrors(pub Vec<FieldError>);

fn display_errors(errors: &[FieldError]) -> String {
    errors
        .iter()
        .map(|e| format!("{}: {}", e.field, e.message))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Largest number of output samples per channel a run may produce.
pub const MAX_OUTPUT_SAMPLES: f64 = 2.0e6;

impl GearboxConfig {
    /// Parses a JSON document; a syntax or type error is reported with its field path.
    pub fn from_json(json: &str) -> Result<GearboxConfig, ValidationErrors> {
        let de = &mut serde_json::Deserializer::from_str(json);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let field = if path == "." { String::new() } else { path };
            let choices = crate::ranges::choices(&field);
            let error = FieldError::new(field, e.into_inner().to_string());
            ValidationErrors(vec![match choices {
                Some(values) => error.allowing(Allowed::one_of(values)),
                None => error,
            }])
        })
    }
}
