//! Validation of a [`GearboxConfig`] into a [`Gearbox`] (`GearboxConfig::validate`): every
//! field's range and the relations between fields, each problem reported with its field path
//! (for example `gear_pairs.3rd.backlash_um`), the value and the allowed range. It sits above
//! both the configuration types (`config`) and the physics it consults (`gear`'s involute
//! geometry), so that neither of those depends on the other. A [`Gearbox`] carries what
//! validation derived: the lubricant's viscosity and the built input-shaft motion.

use crate::config::{
    ExcitationConfig, FieldError, GearPairConfig, GearPairs, GearboxConfig, LubricantConfig,
    MAX_OUTPUT_SAMPLES, MeshId, OutputShaftConfig, PhysicsOptions, ReferenceFilm, SimulationConfig,
    ValidationErrors,
};
use crate::excitation::Excitation;
use crate::ranges::{self as t, Allowed, Kind, Range};
use serde::Serialize;
use std::f64::consts::PI;

#[derive(Default)]
struct Checker {
    errors: Vec<FieldError>,
}

impl Checker {
    fn push(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.errors.push(FieldError::new(field, message));
    }

    /// A problem of a field outside what is `allowed` (a row of the table, or a range of its
    /// own).
    fn push_outside(&mut self, field: &str, message: String, allowed: impl Into<Allowed>) {
        self.errors
            .push(FieldError::new(field, message).allowing(allowed));
    }

    /// Checks `value` against its row of the range table; returns whether it holds.
    fn range(&mut self, field: &str, value: f64, r: &Range) -> bool {
        let ok = r.contains(value);
        if !ok {
            let what = match r.kind {
                Kind::Integer => "a whole number",
                _ => "a finite number",
            };
            self.push_outside(
                field,
                format!("must be {what} {}, got {value}", r.describe()),
                r,
            );
        }
        ok
    }

    /// Checks a list's length or a name's against its row.
    fn count(&mut self, field: &str, n: usize, r: &Range, message: impl FnOnce() -> String) {
        if !r.contains(n as f64) {
            self.push_outside(field, message(), r);
        }
    }
}

impl GearboxConfig {
    /// Checks every field and the relations between them; returns all problems at once.
    pub fn validate(self) -> Result<Gearbox, ValidationErrors> {
        let mut c = Checker::default();
        let eta0 = check_all(&mut c, &self);
        // What validation derives, built only from a configuration without errors (the checks
        // refuse a measured record with neither speed_rpm nor angle_rad).
        let derived = eta0
            .filter(|_| c.errors.is_empty())
            .and_then(|eta0| Some((eta0, Excitation::from_config(&self.excitation)?)));
        if let Some((_, excitation)) = &derived {
            check_spline_speed(&mut c, &self.excitation, excitation);
        }
        let derived = derived.filter(|_| c.errors.is_empty());
        match derived {
            Some((eta0, excitation)) => Ok(Gearbox {
                config: self,
                lubricant: Lubricant { eta0 },
                excitation,
            }),
            None => Err(ValidationErrors(c.errors)),
        }
    }
}

/// A configuration that has passed validation: the only form the model accepts.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Gearbox {
    config: GearboxConfig,
    /// What validation derived from `config.lubricant`.
    #[serde(skip)]
    lubricant: Lubricant,
    /// The input-shaft motion, built from `config.excitation` in validation.
    #[serde(skip)]
    excitation: Excitation,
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

    /// The prescribed input-shaft motion.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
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

/// Every check of `validate`; the viscosity at the inlet when the lubricant is valid.
fn check_all(c: &mut Checker, cfg: &GearboxConfig) -> Option<f64> {
    for id in MeshId::ALL {
        check_pair(c, id, cfg.gear_pairs.get(id));
    }
    check_layout(c, &cfg.gear_pairs);
    c.range(
        "input_shaft.inertia_kg_m2",
        cfg.input_shaft.inertia_kg_m2,
        &t::INPUT_INERTIA,
    );
    for (key, shaft) in [
        ("shaft_1", &cfg.output_shafts.shaft_1),
        ("shaft_2", &cfg.output_shafts.shaft_2),
    ] {
        check_shaft(c, &format!("output_shafts.{key}"), shaft);
    }
    check_bearing_names(c, cfg);
    let eta0 = check_lubricant(c, &cfg.lubricant);
    check_excitation(c, &cfg.excitation);
    check_physics(c, &cfg.physics);
    check_simulation(c, &cfg.simulation);
    if cfg.modal.reference_film == ReferenceFilm::PerMesh {
        for id in MeshId::ALL {
            let field = format!("gear_pairs.{id}.reference_film_um");
            if cfg.gear_pairs.get(id).reference_film_um.is_none()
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
    eta0
}

fn check_pair(c: &mut Checker, id: MeshId, p: &GearPairConfig) {
    let f = |name: &str| format!("gear_pairs.{id}.{name}");
    c.range(
        &f("normal_module_mm"),
        p.normal_module_mm,
        &t::NORMAL_MODULE,
    );
    c.range(
        &f("pinion_teeth"),
        f64::from(p.pinion_teeth),
        &t::PINION_TEETH,
    );
    c.range(&f("wheel_teeth"), f64::from(p.wheel_teeth), &t::WHEEL_TEETH);
    c.range(
        &f("normal_pressure_angle_deg"),
        p.normal_pressure_angle_deg,
        &t::PRESSURE_ANGLE,
    );
    c.range(&f("helix_angle_deg"), p.helix_angle_deg, &t::HELIX_ANGLE);
    c.range(&f("face_width_mm"), p.face_width_mm, &t::FACE_WIDTH);
    c.range(
        &f("pinion_profile_shift"),
        p.pinion_profile_shift,
        &t::PINION_SHIFT,
    );
    c.range(
        &f("wheel_profile_shift"),
        p.wheel_profile_shift,
        &t::WHEEL_SHIFT,
    );
    c.range(
        &f("addendum_coefficient"),
        p.addendum_coefficient,
        &t::ADDENDUM,
    );
    c.range(
        &f("centre_distance_mm"),
        p.centre_distance_mm,
        &t::CENTRE_DISTANCE,
    );
    c.range(&f("backlash_um"), p.backlash_um, &t::BACKLASH);
    c.range(
        &f("wheel_inertia_kg_m2"),
        p.wheel_inertia_kg_m2,
        &t::WHEEL_INERTIA,
    );
    match (id, p.pinion_inertia_kg_m2) {
        (MeshId::Reverse, None) => c.push(
            f("pinion_inertia_kg_m2"),
            "is required for the reverse pair (the reverse pinion turns with wheel 1), \
             above 0 and at most 1 kg m^2",
        ),
        (_, Some(i)) => {
            c.range(&f("pinion_inertia_kg_m2"), i, &t::PINION_INERTIA);
        }
        _ => {}
    }
    let n = &p.needle_bearing;
    c.range(
        &f("needle_bearing.shaft_radius_mm"),
        n.shaft_radius_mm,
        &t::NEEDLE_RADIUS,
    );
    c.range(
        &f("needle_bearing.length_mm"),
        n.length_mm,
        &t::NEEDLE_LENGTH,
    );
    c.range(
        &f("needle_bearing.radial_clearance_um"),
        n.radial_clearance_um,
        &t::NEEDLE_CLEARANCE,
    );
    for (name, film, row) in [
        ("reference_film_um", p.reference_film_um, &t::REFERENCE_FILM),
        (
            "reference_coast_film_um",
            p.reference_coast_film_um,
            &t::REFERENCE_COAST_FILM,
        ),
    ] {
        let Some(h) = film else { continue };
        c.range(&f(name), h, row);
        // Only against a valid backlash: an invalid one is reported on its own field.
        if h.is_finite() && p.backlash_um.is_finite() && p.backlash_um > 0.0 && h >= p.backlash_um {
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
            c.range(&f("pinion_clocking_deg"), x, &t::PINION_CLOCKING);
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
    c.range(&format!("{path}.mass_kg"), s.mass_kg, &t::SHAFT_MASS);
    let n = s.bearings.len();
    c.count(&format!("{path}.bearings"), n, &t::BEARINGS, || {
        format!("must list 1 to 4 bearings, got {n}")
    });
    for (i, b) in s.bearings.iter().enumerate() {
        c.count(
            &format!("{path}.bearings[{i}].name"),
            b.name.chars().count(),
            &t::BEARING_NAME,
            || format!("must be 1 to 16 characters, got {}", b.name.chars().count()),
        );
        for (axis, a) in [("x", &b.x), ("y", &b.y)] {
            let p = format!("{path}.bearings[{i}].{axis}");
            c.range(
                &format!("{p}.stiffness"),
                a.stiffness,
                &t::BEARING_STIFFNESS,
            );
            c.range(&format!("{p}.exponent"), a.exponent, &t::BEARING_EXPONENT);
            c.range(
                &format!("{p}.clearance_um"),
                a.clearance_um,
                &t::BEARING_CLEARANCE,
            );
        }
    }
}

/// A bearing's name names its force channels (`bearing_{name}_x`), so no two bearings of the
/// gearbox may share one: before this check, the second one's channels were silently lost.
fn check_bearing_names(c: &mut Checker, cfg: &GearboxConfig) {
    let mut seen: Vec<(&str, String)> = Vec::new();
    for (key, shaft) in [
        ("shaft_1", &cfg.output_shafts.shaft_1),
        ("shaft_2", &cfg.output_shafts.shaft_2),
    ] {
        for (i, b) in shaft.bearings.iter().enumerate() {
            let field = format!("output_shafts.{key}.bearings[{i}].name");
            match seen.iter().find(|(name, _)| *name == b.name) {
                Some((_, first)) => c.push(
                    field,
                    format!(
                        "names the bearing's force channels, so it must differ from every other \
                         bearing's name: {:?} is also {first}",
                        b.name
                    ),
                ),
                None => seen.push((&b.name, field)),
            }
        }
    }
}

/// Checks the lubricant; its dynamic viscosity, Pa s, if it is valid.
fn check_lubricant(c: &mut Checker, l: &LubricantConfig) -> Option<f64> {
    match (&l.viscosity_pa_s, &l.viscosity_temperature) {
        (Some(eta), None) => c
            .range("lubricant.viscosity_pa_s", *eta, &t::VISCOSITY)
            .then_some(*eta),
        (None, Some(vt)) => {
            let mut ok = true;
            for (i, p) in vt.points.iter().enumerate() {
                let f = format!("lubricant.viscosity_temperature.points[{i}]");
                ok &= c.range(
                    &format!("{f}.temperature_c"),
                    p.temperature_c,
                    &t::VT_TEMPERATURE,
                );
                ok &= c.range(
                    &format!("{f}.kinematic_viscosity_cst"),
                    p.kinematic_viscosity_cst,
                    &t::VT_VISCOSITY,
                );
            }
            c.range(
                "lubricant.viscosity_temperature.density_kg_m3",
                vt.density_kg_m3,
                &t::VT_DENSITY,
            );
            ok &= c.range(
                "lubricant.viscosity_temperature.oil_temperature_c",
                vt.oil_temperature_c,
                &t::VT_OIL_TEMPERATURE,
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

/// Smallest interval between a measured record's samples, s: the finest output sampling
/// (`simulation.sample_rate_hz` at most 1 MHz). Closer samples made the record's spline
/// non-finite (the fuzzer's 5e-159 s, issue 15).
const MIN_SAMPLE_INTERVAL_S: f64 = 1e-6;
/// Longest measured record, s (a run is at most 60 s; a longer record is cut to the run).
const MAX_RECORD_S: f64 = 3600.0;

fn check_excitation(c: &mut Checker, e: &ExcitationConfig) {
    match e {
        ExcitationConfig::Fourier {
            mean_speed_rpm,
            orders,
        } => {
            c.range("excitation.mean_speed_rpm", *mean_speed_rpm, &t::MEAN_SPEED);
            c.count("excitation.orders", orders.len(), &t::ORDERS, || {
                format!("at most 32 orders, got {}", orders.len())
            });
            let mut total = 0.0;
            for (i, o) in orders.iter().enumerate() {
                c.range(&format!("excitation.orders[{i}].order"), o.order, &t::ORDER);
                c.range(
                    &format!("excitation.orders[{i}].amplitude_rpm"),
                    o.amplitude_rpm,
                    &t::ORDER_AMPLITUDE,
                );
                c.range(
                    &format!("excitation.orders[{i}].phase_deg"),
                    o.phase_deg,
                    &t::ORDER_PHASE,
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
            c.count("excitation.time_s", n, &t::MEASURED_SAMPLES, || {
                format!("needs 4 to 1000000 samples, got {n}")
            });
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
                if w[1] - w[0] < MIN_SAMPLE_INTERVAL_S {
                    c.push(
                        format!("excitation.time_s[{}]", i + 1),
                        format!(
                            "samples must be at least {MIN_SAMPLE_INTERVAL_S} s apart (the \
                             finest output sampling, 1 MHz), got {} after {}",
                            w[1], w[0]
                        ),
                    );
                    break;
                }
            }
            if let (Some(first), Some(last)) = (time_s.first(), time_s.last()) {
                if last - first > MAX_RECORD_S {
                    c.push(
                        "excitation.time_s",
                        format!(
                            "the record may span at most {MAX_RECORD_S} s, got {} s (from {first} \
                             to {last} s)",
                            last - first
                        ),
                    );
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
                    if let Some(i) = v.iter().position(|&x| !t::MEASURED_SPEED.contains(x)) {
                        c.push_outside(
                            &format!("excitation.speed_rpm[{i}]"),
                            format!("must be {}, got {}", t::MEASURED_SPEED.describe(), v[i]),
                            &t::MEASURED_SPEED,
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
                } else {
                    check_angle_record(c, time_s, v);
                }
            }
        }
    }
}

/// A measured angle record: every sample inside its range, the angle increasing (the input
/// shaft turns forwards), and no faster between two samples than the fastest speed a
/// measured speed record may give. Unbounded values (a fuzzer sent -1.8e308 rad) made the
/// input's spline overflow and the linearised model non-finite.
fn check_angle_record(c: &mut Checker, time_s: &[f64], angle: &[f64]) {
    for (i, &x) in angle.iter().enumerate() {
        if !c.range(&format!("excitation.angle_rad[{i}]"), x, &t::MEASURED_ANGLE) {
            return;
        }
    }
    if let Some(i) = angle
        .windows(2)
        .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        c.push(
            format!("excitation.angle_rad[{}]", i + 1),
            "the angle must increase (the input shaft turns forwards)",
        );
        return;
    }
    let fastest = t::MEASURED_SPEED.max * PI / 30.0;
    let intervals = angle.windows(2).zip(time_s.windows(2)).enumerate();
    for (i, (a, at)) in intervals {
        let speed = (a[1] - a[0]) / (at[1] - at[0]);
        if speed > fastest {
            c.push(
                format!("excitation.angle_rad[{}]", i + 1),
                format!(
                    "the input may turn at most {} rpm ({fastest:.1} rad/s) between two \
                     samples, got {:.6e} rad/s from {} rad at {} s to {} rad at {} s",
                    t::MEASURED_SPEED.max,
                    speed,
                    a[0],
                    at[0],
                    a[1],
                    at[1]
                ),
            );
            return;
        }
    }
}

/// The built spline of a measured record turns forwards, and no faster than a speed record
/// may, everywhere between its samples, not only at them: a cubic spline overshoots where
/// the record changes faster than its sampling resolves.
fn check_spline_speed(c: &mut Checker, config: &ExcitationConfig, excitation: &Excitation) {
    let (
        ExcitationConfig::Measured {
            time_s, speed_rpm, ..
        },
        Excitation::Measured(m),
    ) = (config, excitation)
    else {
        return;
    };
    let field = if speed_rpm.is_some() {
        "excitation.speed_rpm"
    } else {
        "excitation.angle_rad"
    };
    let ((slow_at, slowest), (fast_at, fastest)) = m.speed_extremes();
    // Forwards or at rest (a record of speeds near zero may round to a spline at exactly
    // zero), and no faster than a speed sample may be.
    let (lo, hi) = (0.0, t::MEASURED_SPEED.max);
    let rpm = 30.0 / PI;
    for (i, speed) in [(slow_at, slowest * rpm), (fast_at, fastest * rpm)] {
        if !(lo..=hi).contains(&speed) {
            c.push_outside(
                &format!("{field}[{i}]"),
                format!(
                    "the cubic spline through the record reaches {speed:.6e} rpm between samples \
                     {i} and {} ({} to {} s); the input's speed must stay from {lo} to {hi} rpm \
                     everywhere (it may not turn backwards): the record changes faster than its \
                     sampling resolves (sample it more finely or smooth it)",
                    i + 1,
                    time_s[i],
                    time_s[i + 1],
                ),
                Allowed::between(lo, hi, "rpm"),
            );
        }
    }
}

fn check_physics(c: &mut Checker, p: &PhysicsOptions) {
    c.range("physics.film_floor_nm", p.film_floor_nm, &t::FILM_FLOOR);
    let a = c.range(
        "physics.impact_level_um",
        p.impact_level_um,
        &t::IMPACT_LEVEL,
    );
    let b = c.range("physics.rearm_level_um", p.rearm_level_um, &t::REARM_LEVEL);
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
    let d = c.range("simulation.duration_s", s.duration_s, &t::DURATION);
    let r = c.range(
        "simulation.sample_rate_hz",
        s.sample_rate_hz,
        &t::SAMPLE_RATE,
    );
    if d && c.range("simulation.discard_s", s.discard_s, &t::DISCARD) && s.discard_s >= s.duration_s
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
        let samples = s.output_samples();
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
    c.range("simulation.step_s", s.step_s, &t::STEP);
    c.range("simulation.tolerance", s.tolerance, &t::TOLERANCE);
    c.range(
        "simulation.max_film_change",
        s.max_film_change,
        &t::MAX_FILM_CHANGE,
    );
}
