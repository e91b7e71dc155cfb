//! The range table: the allowed range of every numeric field of a configuration, the
//! lengths of its lists and names, and the values of its choice fields. One table, read by
//! validation (`validate`), by the OpenAPI schema of the service, by the page's form (through
//! that schema) and written into `docs/configuration.md` (`rattle_model::ranges::markdown`,
//! checked by a test), so that none of them can drift from the others.
//!
//! A field is named by its pattern: the configuration path with `*` for a gear pair
//! (`1st` ... `reverse`), an output shaft (`shaft_1`, `shaft_2`) or a bearing axis (`x`,
//! `y`), and `[]` for a list index (`output_shafts.*.bearings[].*.stiffness`).
//! [`pattern_of`] turns a concrete path into its pattern.

use serde::{Deserialize, Serialize};

/// What a [`Range`] bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A number (`f64`), finite.
    Number,
    /// A whole number.
    Integer,
    /// The number of entries of a list.
    Items,
    /// The number of characters of a string.
    Chars,
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    /// Field pattern (module docs).
    pub field: &'static str,
    /// What is bounded.
    pub kind: Kind,
    /// Smallest value allowed (excluded when `min_exclusive`).
    pub min: f64,
    /// Whether `min` itself is refused.
    pub min_exclusive: bool,
    /// Largest value allowed.
    pub max: f64,
    /// Unit (`mm`, `kg m^2`; empty when dimensionless or a count).
    pub unit: &'static str,
}

impl Range {
    /// Whether `value` is inside (and finite).
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite()
            && (if self.min_exclusive {
                value > self.min
            } else {
                value >= self.min
            })
            && value <= self.max
            && (self.kind == Kind::Number || value.fract() == 0.0)
    }

    /// The range in words, as the error messages and the docs give it: `from 0.5 to 10 mm`,
    /// `above 0 and at most 2000 um`.
    pub fn describe(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        if self.min_exclusive {
            format!("above {} and at most {}{unit}", self.min, self.max)
        } else {
            format!("from {} to {}{unit}", self.min, self.max)
        }
    }
}

/// The allowed values of a refused field in machine-readable form, as a problem body's field
/// error carries them beside its message (which says the same in words): a range (`min`, `max`,
/// `min_exclusive`, `integer`, `unit`) or a list of values (`one_of`). For a list or a name
/// the range bounds its number of entries or characters (`unit` `entries`, `characters`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Allowed {
    /// Smallest value allowed (excluded when `min_exclusive`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Whether `min` itself is refused.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub min_exclusive: bool,
    /// Largest value allowed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// Whether only whole numbers are allowed.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub integer: bool,
    /// Unit of `min` and `max`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// The values allowed, when the field is a choice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub one_of: Option<Vec<String>>,
}

impl Allowed {
    /// At most `max` in `unit` (empty: none).
    pub fn at_most(max: f64, unit: &str) -> Allowed {
        Allowed {
            max: Some(max),
            unit: (!unit.is_empty()).then(|| unit.to_string()),
            ..Allowed::default()
        }
    }

    /// From `min` to `max` (both allowed) in `unit` (empty: none).
    pub fn between(min: f64, max: f64, unit: &str) -> Allowed {
        Allowed {
            min: Some(min),
            ..Allowed::at_most(max, unit)
        }
    }

    /// One of `values`.
    pub fn one_of<S: ToString>(values: impl IntoIterator<Item = S>) -> Allowed {
        Allowed {
            one_of: Some(values.into_iter().map(|v| v.to_string()).collect()),
            ..Allowed::default()
        }
    }
}

impl From<&Range> for Allowed {
    fn from(r: &Range) -> Allowed {
        let unit = match r.kind {
            Kind::Number | Kind::Integer => r.unit,
            Kind::Items => "entries",
            Kind::Chars => "characters",
        };
        Allowed {
            min_exclusive: r.min_exclusive,
            integer: r.kind != Kind::Number,
            ..Allowed::between(r.min, r.max, unit)
        }
    }
}

const fn closed(field: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        field,
        kind: Kind::Number,
        min,
        min_exclusive: false,
        max,
        unit,
    }
}

const fn above(field: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        field,
        kind: Kind::Number,
        min,
        min_exclusive: true,
        max,
        unit,
    }
}

const fn count(field: &'static str, kind: Kind, min: f64, max: f64) -> Range {
    Range {
        field,
        kind,
        min,
        min_exclusive: false,
        max,
        unit: "",
    }
}

macro_rules! table {
    ($($name:ident = $row:expr;)*) => {
        $(pub(crate) const $name: Range = $row;)*
        /// Every row, in the order of `docs/configuration.md`.
        pub const RANGES: &[Range] = &[$($name),*];
    };
}

table! {
    NORMAL_MODULE = closed("gear_pairs.*.normal_module_mm", 0.5, 10.0, "mm");
    PINION_TEETH = count("gear_pairs.*.pinion_teeth", Kind::Integer, 8.0, 200.0);
    WHEEL_TEETH = count("gear_pairs.*.wheel_teeth", Kind::Integer, 8.0, 200.0);
    PRESSURE_ANGLE = closed("gear_pairs.*.normal_pressure_angle_deg", 10.0, 30.0, "deg");
    HELIX_ANGLE = closed("gear_pairs.*.helix_angle_deg", 0.0, 45.0, "deg");
    FACE_WIDTH = closed("gear_pairs.*.face_width_mm", 2.0, 100.0, "mm");
    PINION_SHIFT = closed("gear_pairs.*.pinion_profile_shift", -1.0, 1.5, "");
    WHEEL_SHIFT = closed("gear_pairs.*.wheel_profile_shift", -1.0, 1.5, "");
    ADDENDUM = closed("gear_pairs.*.addendum_coefficient", 0.5, 1.5, "");
    CENTRE_DISTANCE = closed("gear_pairs.*.centre_distance_mm", 10.0, 1000.0, "mm");
    BACKLASH = above("gear_pairs.*.backlash_um", 0.0, 2000.0, "um");
    WHEEL_INERTIA = above("gear_pairs.*.wheel_inertia_kg_m2", 0.0, 1.0, "kg m^2");
    PINION_INERTIA = above("gear_pairs.*.pinion_inertia_kg_m2", 0.0, 1.0, "kg m^2");
    NEEDLE_RADIUS = above("gear_pairs.*.needle_bearing.shaft_radius_mm", 0.0, 200.0, "mm");
    NEEDLE_LENGTH = above("gear_pairs.*.needle_bearing.length_mm", 0.0, 200.0, "mm");
    NEEDLE_CLEARANCE = above("gear_pairs.*.needle_bearing.radial_clearance_um", 0.0, 1000.0, "um");
    REFERENCE_FILM = closed("gear_pairs.*.reference_film_um", 0.01, 1000.0, "um");
    REFERENCE_COAST_FILM = closed("gear_pairs.*.reference_coast_film_um", 0.01, 1000.0, "um");
    PINION_CLOCKING = closed("gear_pairs.*.pinion_clocking_deg", -360.0, 360.0, "deg");
    INPUT_INERTIA = above("input_shaft.inertia_kg_m2", 0.0, 10.0, "kg m^2");
    SHAFT_MASS = above("output_shafts.*.mass_kg", 0.0, 1000.0, "kg");
    BEARINGS = count("output_shafts.*.bearings", Kind::Items, 1.0, 4.0);
    BEARING_NAME = count("output_shafts.*.bearings[].name", Kind::Chars, 1.0, 16.0);
    BEARING_STIFFNESS = above("output_shafts.*.bearings[].*.stiffness", 0.0, 1e13, "N/m^n");
    BEARING_EXPONENT = closed("output_shafts.*.bearings[].*.exponent", 1.0, 2.0, "");
    BEARING_CLEARANCE = closed("output_shafts.*.bearings[].*.clearance_um", -500.0, 500.0, "um");
    VISCOSITY = closed("lubricant.viscosity_pa_s", 1e-4, 10.0, "Pa s");
    // Exactly two: the type's (`[ViscosityPoint; 2]`), refused by the parser otherwise.
    VT_POINTS = count("lubricant.viscosity_temperature.points", Kind::Items, 2.0, 2.0);
    VT_TEMPERATURE = closed("lubricant.viscosity_temperature.points[].temperature_c", -60.0, 250.0, "C");
    VT_VISCOSITY = closed("lubricant.viscosity_temperature.points[].kinematic_viscosity_cst", 1.0, 1e5, "cSt");
    VT_DENSITY = closed("lubricant.viscosity_temperature.density_kg_m3", 500.0, 1500.0, "kg/m^3");
    VT_OIL_TEMPERATURE = closed("lubricant.viscosity_temperature.oil_temperature_c", -60.0, 250.0, "C");
    MEAN_SPEED = closed("excitation.mean_speed_rpm", 100.0, 10_000.0, "rpm");
    ORDERS = count("excitation.orders", Kind::Items, 0.0, 32.0);
    ORDER = closed("excitation.orders[].order", 0.5, 24.0, "");
    ORDER_AMPLITUDE = closed("excitation.orders[].amplitude_rpm", 0.0, 5000.0, "rpm");
    ORDER_PHASE = closed("excitation.orders[].phase_deg", -3600.0, 3600.0, "deg");
    MEASURED_SAMPLES = count("excitation.time_s", Kind::Items, 4.0, 1_000_000.0);
    MEASURED_SPEED = above("excitation.speed_rpm[]", 0.0, 10_000.0, "rpm");
    // An hour at the fastest speed is 3.8e6 rad.
    MEASURED_ANGLE = closed("excitation.angle_rad[]", -1e7, 1e7, "rad");
    FILM_FLOOR = closed("physics.film_floor_nm", 0.01, 100.0, "nm");
    IMPACT_LEVEL = closed("physics.impact_level_um", 0.01, 1000.0, "um");
    REARM_LEVEL = closed("physics.rearm_level_um", 0.01, 1000.0, "um");
    DURATION = closed("simulation.duration_s", 1e-3, 60.0, "s");
    SAMPLE_RATE = closed("simulation.sample_rate_hz", 100.0, 1e6, "Hz");
    DISCARD = closed("simulation.discard_s", 0.0, 60.0, "s");
    STEP = closed("simulation.step_s", 1e-9, 1e-4, "s");
    TOLERANCE = closed("simulation.tolerance", 1e-12, 1e-2, "");
    MAX_FILM_CHANGE = closed("simulation.max_film_change", 1e-3, 0.9, "");
}

/// The values a choice field takes, by field pattern (each is a serde enum of `config`).
pub const CHOICES: &[(&str, &[&str])] = &[
    ("excitation.kind", &["fourier", "measured"]),
    ("physics.contact_length", &["helical", "constant"]),
    (
        "physics.friction_arm",
        &["contact_radius", "curvature_radius"],
    ),
    ("physics.squeeze_load", &["inlet_half", "whole_film"]),
    ("simulation.integrator", &["newmark", "dopri5", "dop853"]),
    ("modal.reference_film", &["per_mesh", "drag_balance"]),
];

/// The row of a field, by its concrete path or its pattern.
pub fn lookup(path: &str) -> Option<&'static Range> {
    let pattern = pattern_of(path);
    RANGES.iter().find(|r| r.field == pattern)
}

/// The values of a choice field, by its concrete path or its pattern.
pub fn choices(path: &str) -> Option<&'static [&'static str]> {
    let pattern = pattern_of(path);
    CHOICES.iter().find(|(f, _)| *f == pattern).map(|(_, v)| *v)
}

/// The pattern of a concrete path: `gear_pairs.3rd.backlash_um` ->
/// `gear_pairs.*.backlash_um`, `output_shafts.shaft_1.bearings[0].x.stiffness` ->
/// `output_shafts.*.bearings[].*.stiffness`.
pub fn pattern_of(path: &str) -> String {
    let mut out: Vec<String> = Vec::new();
    for segment in path.split('.') {
        let (name, indexed) = match segment.find('[') {
            Some(i) => (&segment[..i], true),
            None => (segment, false),
        };
        let wild = match out.last().map(String::as_str) {
            Some("gear_pairs" | "output_shafts") => true,
            Some("bearings[]") => matches!(name, "x" | "y"),
            _ => false,
        };
        let name = if wild { "*" } else { name };
        out.push(if indexed {
            format!("{name}[]")
        } else {
            name.to_string()
        });
    }
    out.join(".")
}

/// The table as the Markdown of `docs/configuration.md`'s "Allowed ranges" section (between
/// its `<!-- ranges -->` markers).
pub fn markdown() -> String {
    let mut out = String::from("| field | unit | allowed |\n|---|---|---|\n");
    for r in RANGES {
        let what = match r.kind {
            Kind::Number => r.describe(),
            Kind::Integer => format!("a whole number {}", r.describe()),
            Kind::Items if r.min == r.max => format!("exactly {} entries", r.min),
            Kind::Items => format!("{} to {} entries", r.min, r.max),
            Kind::Chars => format!("{} to {} characters", r.min, r.max),
        };
        let unit = if r.unit.is_empty() { "-" } else { r.unit };
        out.push_str(&format!("| `{}` | {unit} | {what} |\n", r.field));
    }
    for (field, values) in CHOICES {
        let values: Vec<String> = values.iter().map(|v| format!("`{v}`")).collect();
        out.push_str(&format!(
            "| `{field}` | - | one of {} |\n",
            values.join(", ")
        ));
    }
    out
}
