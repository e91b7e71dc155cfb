//! Studies: one gearbox run over many values of its parameters (issue 11).
//!
//! A study is a base configuration and a list of parameters, each a field path into the
//! configuration (the paths of the validation errors: `gear_pairs.3rd.backlash_um`,
//! `excitation.orders[0].amplitude_rpm`). Its design is either
//! - a **grid**: each parameter with a list of values (or `start`, `stop`, `count`), the full
//!   product, the first parameter varying slowest; or
//! - a **Monte Carlo** sample: each parameter with a distribution, `samples` members drawn
//!   with a seed, by Latin hypercube sampling (the default: each parameter's range is cut into
//!   `samples` strata of equal probability and each stratum is drawn once, in a random
//!   order per parameter; McKay, Beckman and Conover, Technometrics 21 (1979) 239-245) or by
//!   plain random sampling.
//!
//! Distributions: `uniform {low, high}`; `normal {mean, sd, low?, high?}`, truncated to the
//! bounds when given; `tolerance {nominal, plus_minus}`, production scatter of a toleranced
//! dimension: normal with 3 sd = the tolerance, truncated at the tolerance limits.
//!
//! This module expands a study into its members (every member validated before anything
//! runs), runs them ([`run_members`]), and reduces their metrics ([`summarize`]): for a grid
//! the metric tables over the parameters (a map for two parameters), for a Monte Carlo sample
//! each metric's mean, standard deviation and 5/50/95 percentiles, the probability that each
//! gear rattles and each metric's Spearman rank correlation with each parameter. The rattle
//! ratio needs no integration, so [`margins`] gives it for every member at once.
//! Random numbers come from ChaCha8 seeded with the study's seed: the same study gives
//! bit-identical members and statistics.

use crate::Gearbox;
use crate::config::{FieldError, GearboxConfig, MeshId};
use crate::error::SimulationError;
use crate::metrics::Metrics;
use crate::simulate::{gear_data, simulate};
use crate::system::System;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use statrs::distribution::{ContinuousCDF, Normal};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Most values one grid parameter may have.
pub const MAX_GRID_VALUES: usize = 1000;
/// Most parameters a study may have.
pub const MAX_PARAMETERS: usize = 8;

/// A study request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StudySpec {
    /// The full product of the parameters' values.
    Grid {
        /// A name for people.
        #[serde(default)]
        name: String,
        /// The gearbox every member starts from.
        base: Value,
        /// The parameters and their values.
        parameters: Vec<GridParameter>,
    },
    /// `samples` members drawn from the parameters' distributions.
    MonteCarlo {
        /// A name for people.
        #[serde(default)]
        name: String,
        /// The gearbox every member starts from.
        base: Value,
        /// The parameters and their distributions.
        parameters: Vec<RandomParameter>,
        /// Number of members (at least 2).
        #[serde(deserialize_with = "crate::whole::number")]
        samples: usize,
        /// Seed of the random numbers (same seed, same members).
        #[serde(default = "default_seed", deserialize_with = "crate::whole::number")]
        seed: u64,
        /// How the members are drawn.
        #[serde(default)]
        sampling: Sampling,
    },
}

fn default_seed() -> u64 {
    1
}

/// One grid parameter: `values`, or `start`, `stop` and `count` (evenly spaced, ends
/// included).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridParameter {
    /// Field path into the configuration.
    pub path: String,
    /// The values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// First value of an even spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// Last value of an even spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop: Option<f64>,
    /// Number of evenly spaced values (at least 1).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::whole::option"
    )]
    pub count: Option<usize>,
}

/// One Monte Carlo parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomParameter {
    /// Field path into the configuration.
    pub path: String,
    /// Its distribution.
    pub distribution: Distribution,
}

/// A parameter's distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on [low, high].
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end.
        high: f64,
    },
    /// Normal, truncated to [low, high] when given.
    Normal {
        /// Mean (of the untruncated distribution).
        mean: f64,
        /// Standard deviation (of the untruncated distribution), above 0.
        sd: f64,
        /// Lower truncation bound.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        low: Option<f64>,
        /// Upper truncation bound.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        high: Option<f64>,
    },
    /// A toleranced value: normal about `nominal` with 3 sd = `plus_minus`, truncated to
    /// nominal +- plus_minus.
    Tolerance {
        /// Nominal value.
        nominal: f64,
        /// Half the tolerance band, above 0.
        plus_minus: f64,
    },
}

/// How the Monte Carlo members are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    /// Latin hypercube: each parameter's probability range in `samples` equal strata, each
    /// drawn once.
    #[default]
    LatinHypercube,
    /// Independent uniform draws of each probability.
    Random,
}

impl Distribution {
    /// The value at probability `u` in (0, 1) (the inverse of the distribution function).
    fn quantile(&self, u: f64) -> f64 {
        let standard = Normal::standard();
        let truncated = |mean: f64, sd: f64, low: f64, high: f64| {
            let (a, b) = (
                standard.cdf((low - mean) / sd),
                standard.cdf((high - mean) / sd),
            );
            let p = a + u * (b - a);
            if p.is_nan() {
                // A window too narrow for its sd to be a number (`plus_minus` = 5e-324 gives
                // sd = 0 and 0/0): the distribution is the point it sits on.
                return mean.clamp(low, high);
            }
            (mean + sd * standard.inverse_cdf(p.clamp(0.0, 1.0))).clamp(low, high)
        };
        match *self {
            Distribution::Uniform { low, high } => low + u * (high - low),
            Distribution::Normal {
                mean,
                sd,
                low,
                high,
            } => truncated(
                mean,
                sd,
                low.unwrap_or(f64::NEG_INFINITY),
                high.unwrap_or(f64::INFINITY),
            ),
            Distribution::Tolerance {
                nominal,
                plus_minus,
            } => truncated(
                nominal,
                plus_minus / 3.0,
                nominal - plus_minus,
                nominal + plus_minus,
            ),
        }
    }

    /// Problems with the distribution's numbers, as (field, message).
    fn problems(&self) -> Vec<(&'static str, String)> {
        let finite = |x: f64| x.is_finite();
        match *self {
            Distribution::Uniform { low, high } => {
                if finite(low) && finite(high) && low < high {
                    vec![]
                } else {
                    vec![(
                        "uniform",
                        format!(
                            "low and high must be finite with low < high, got {low} and {high}"
                        ),
                    )]
                }
            }
            Distribution::Normal {
                mean,
                sd,
                low,
                high,
            } => {
                let mut p = vec![];
                if !(finite(mean) && finite(sd) && sd > 0.0) {
                    p.push((
                        "normal",
                        format!("mean must be finite and sd above 0, got {mean} and {sd}"),
                    ));
                }
                let (lo, hi) = (low.unwrap_or(f64::MIN), high.unwrap_or(f64::MAX));
                if low.is_some_and(|x| !finite(x)) || high.is_some_and(|x| !finite(x)) || lo >= hi {
                    p.push((
                        "normal",
                        format!("the bounds must be finite with low < high, got {lo} and {hi}"),
                    ));
                }
                p
            }
            Distribution::Tolerance {
                nominal,
                plus_minus,
            } => {
                if finite(nominal) && finite(plus_minus) && plus_minus > 0.0 {
                    vec![]
                } else {
                    vec![(
                        "tolerance",
                        format!(
                            "nominal must be finite and plus_minus above 0, got {nominal} and \
                             {plus_minus}"
                        ),
                    )]
                }
            }
        }
    }
}

impl GridParameter {
    /// The parameter's values, or what is wrong with them.
    fn values(&self) -> Result<Vec<f64>, String> {
        let values = match (&self.values, self.start, self.stop, self.count) {
            (Some(v), None, None, None) => v.clone(),
            (None, Some(a), Some(b), Some(n)) => {
                if n == 0 || n > MAX_GRID_VALUES {
                    return Err(format!(
                        "count must be from 1 to {MAX_GRID_VALUES}, got {n}"
                    ));
                }
                if n == 1 {
                    vec![a]
                } else {
                    // a (1 - t) + b t, not a + (b - a) t: the ends are then exactly start and
                    // stop (2 + (1e-4 - 2) is 9.9999999999989e-5, below a range's 1e-4).
                    (0..n)
                        .map(|i| {
                            let t = i as f64 / (n - 1) as f64;
                            a * (1.0 - t) + b * t
                        })
                        .collect()
                }
            }
            _ => {
                return Err(
                    "give either values (a list of numbers) or start, stop and count".into(),
                );
            }
        };
        if values.is_empty() || values.len() > MAX_GRID_VALUES {
            return Err(format!(
                "needs 1 to {MAX_GRID_VALUES} values, got {}",
                values.len()
            ));
        }
        if let Some(x) = values.iter().find(|x| !x.is_finite()) {
            return Err(format!("values must be finite numbers, got {x}"));
        }
        Ok(values)
    }
}

/// One member of a study: its parameter values and its validated gearbox.
#[derive(Debug, Clone)]
pub struct Member {
    /// Parameter path -> value.
    pub parameters: BTreeMap<String, f64>,
    /// The gearbox.
    pub gearbox: Gearbox,
}

/// A member whose configuration is invalid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InvalidMember {
    /// Position of the member in the study.
    pub index: usize,
    /// Its parameter values.
    pub parameters: BTreeMap<String, f64>,
    /// What is wrong with its configuration.
    pub errors: Vec<FieldError>,
}

/// Why a study cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// The study request itself is wrong (fields of the request: `parameters[0].values`,
    /// `base.gear_pairs.3rd.backlash_um`).
    #[error("the study has {} problem(s): {}", .0.len(), describe(.0))]
    Spec(Vec<FieldError>),
    /// More members than allowed.
    #[error("the study has {members} members; the limit is {limit}")]
    TooManyMembers {
        /// Members the study would have.
        members: usize,
        /// The limit.
        limit: usize,
    },
    /// Some members' configurations are invalid.
    #[error("{} member(s) have invalid configurations, the first: {}", .0.len(), describe_member(&.0[0]))]
    InvalidMembers(Vec<InvalidMember>),
}

fn describe(errors: &[FieldError]) -> String {
    errors
        .iter()
        .map(|e| format!("{}: {}", e.field, e.message))
        .collect::<Vec<_>>()
        .join("; ")
}

fn describe_member(m: &InvalidMember) -> String {
    let values: Vec<String> = m
        .parameters
        .iter()
        .map(|(p, v)| format!("{p} = {v}"))
        .collect();
    format!(
        "member {} ({}): {}",
        m.index,
        values.join(", "),
        describe(&m.errors)
    )
}

impl StudySpec {
    /// The study's name.
    pub fn name(&self) -> &str {
        match self {
            StudySpec::Grid { name, .. } | StudySpec::MonteCarlo { name, .. } => name,
        }
    }

    /// The parameters' paths, in order.
    pub fn paths(&self) -> Vec<String> {
        match self {
            StudySpec::Grid { parameters, .. } => {
                parameters.iter().map(|p| p.path.clone()).collect()
            }
            StudySpec::MonteCarlo { parameters, .. } => {
                parameters.iter().map(|p| p.path.clone()).collect()
            }
        }
    }

    /// The base configuration.
    pub fn base(&self) -> &Value {
        match self {
            StudySpec::Grid { base, .. } | StudySpec::MonteCarlo { base, .. } => base,
        }
    }

    /// Number of members, or the problems of the design (not of the configurations); more
    /// than `limit` is `TooManyMembers` (counted, not built).
    pub fn member_count(&self, limit: usize) -> Result<usize, StudyError> {
        Ok(self.design(limit)?.len())
    }

    /// The parameter values of every member, checked for form; refused with
    /// `TooManyMembers` before any member is built when there would be more than `limit`
    /// (a grid of 8 parameters of 1000 values each has 1e24 members).
    fn design(&self, limit: usize) -> Result<Vec<Vec<f64>>, StudyError> {
        let mut errors = Vec::new();
        let paths = self.paths();
        if paths.is_empty() || paths.len() > MAX_PARAMETERS {
            errors.push(FieldError::new(
                "parameters",
                format!(
                    "needs 1 to {MAX_PARAMETERS} parameters, got {}",
                    paths.len()
                ),
            ));
        }
        for (i, p) in paths.iter().enumerate() {
            if paths[..i].contains(p) {
                errors.push(FieldError::new(
                    format!("parameters[{i}].path"),
                    format!("{p} is given twice"),
                ));
            }
        }
        let design = match self {
            StudySpec::Grid { parameters, .. } => {
                let mut axes = Vec::new();
                for (i, p) in parameters.iter().enumerate() {
                    match p.values() {
                        Ok(v) => axes.push(v),
                        Err(m) => errors.push(FieldError::new(format!("parameters[{i}]"), m)),
                    }
                }
                if !errors.is_empty() {
                    return Err(StudyError::Spec(errors));
                }
                let total = axes
                    .iter()
                    .try_fold(1usize, |n, axis| n.checked_mul(axis.len()))
                    .unwrap_or(usize::MAX);
                if total > limit {
                    return Err(StudyError::TooManyMembers {
                        members: total,
                        limit,
                    });
                }
                let mut design = Vec::with_capacity(total);
                for k in 0..total {
                    // Row-major: the first parameter varies slowest.
                    let mut rest = k;
                    let mut row = vec![0.0; axes.len()];
                    for (a, axis) in axes.iter().enumerate().rev() {
                        row[a] = axis[rest % axis.len()];
                        rest /= axis.len();
                    }
                    design.push(row);
                }
                design
            }
            StudySpec::MonteCarlo {
                parameters,
                samples,
                seed,
                sampling,
                ..
            } => {
                if *samples < 2 {
                    errors.push(FieldError::new(
                        "samples",
                        format!("needs at least 2 samples, got {samples}"),
                    ));
                }
                for (i, p) in parameters.iter().enumerate() {
                    for (kind, m) in p.distribution.problems() {
                        errors.push(FieldError::new(
                            format!("parameters[{i}].distribution.{kind}"),
                            m,
                        ));
                    }
                }
                if !errors.is_empty() {
                    return Err(StudyError::Spec(errors));
                }
                if *samples > limit {
                    return Err(StudyError::TooManyMembers {
                        members: *samples,
                        limit,
                    });
                }
                draw(parameters, *samples, *seed, *sampling)
            }
        };
        if errors.is_empty() {
            Ok(design)
        } else {
            Err(StudyError::Spec(errors))
        }
    }

    /// Every member, each validated; refused when there are more than `limit`.
    pub fn members(&self, limit: usize) -> Result<Vec<Member>, StudyError> {
        let design = self.design(limit)?;
        let base = self.base();
        if let Err(e) = GearboxConfig::from_json(&base.to_string()).and_then(|c| c.validate()) {
            return Err(StudyError::Spec(
                e.0.into_iter()
                    .map(|f| FieldError::new(format!("base.{}", f.field), f.message))
                    .collect(),
            ));
        }
        let paths = self.paths();
        let mut path_errors = Vec::new();
        for (i, path) in paths.iter().enumerate() {
            // The path must lead to a field of the configuration: set it to 1 and let the
            // configuration's parser say whether the field exists (it refuses unknown ones).
            let mut probe = base.clone();
            let known =
                set_path(&mut probe, path, 1.0).and_then(|()| {
                    match GearboxConfig::from_json(&probe.to_string()) {
                        Err(e) if e.0.iter().any(|f| f.message.contains("unknown field")) => {
                            Err(format!(
                                "{path}: the configuration has no such field ({})",
                                e.0[0].message
                            ))
                        }
                        _ => Ok(()),
                    }
                });
            if let Err(m) = known {
                path_errors.push(FieldError::new(format!("parameters[{i}].path"), m));
            }
        }
        if !path_errors.is_empty() {
            return Err(StudyError::Spec(path_errors));
        }
        let mut members = Vec::with_capacity(design.len());
        let mut invalid = Vec::new();
        for (index, row) in design.into_iter().enumerate() {
            let mut config = base.clone();
            for (path, &x) in paths.iter().zip(&row) {
                set_path(&mut config, path, x).expect("paths checked above");
            }
            let parameters: BTreeMap<String, f64> = paths.iter().cloned().zip(row).collect();
            match GearboxConfig::from_json(&config.to_string()).and_then(|c| c.validate()) {
                Ok(gearbox) => members.push(Member {
                    parameters,
                    gearbox,
                }),
                Err(e) => invalid.push(InvalidMember {
                    index,
                    parameters,
                    errors: e.0,
                }),
            }
        }
        if invalid.is_empty() {
            Ok(members)
        } else {
            Err(StudyError::InvalidMembers(invalid))
        }
    }
}

/// The Monte Carlo design: `samples` rows of parameter values.
fn draw(
    parameters: &[RandomParameter],
    samples: usize,
    seed: u64,
    sampling: Sampling,
) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut columns = Vec::with_capacity(parameters.len());
    for p in parameters {
        let probabilities: Vec<f64> = match sampling {
            Sampling::Random => (0..samples).map(|_| rng.r#gen::<f64>()).collect(),
            Sampling::LatinHypercube => {
                // A random permutation of the strata (Fisher-Yates), one draw in each.
                let mut strata: Vec<usize> = (0..samples).collect();
                for i in (1..samples).rev() {
                    strata.swap(i, rng.gen_range(0..=i));
                }
                strata
                    .into_iter()
                    .map(|s| (s as f64 + rng.r#gen::<f64>()) / samples as f64)
                    .collect()
            }
        };
        // Keep the probabilities inside (0, 1) for the inverse distribution functions.
        let column = probabilities
            .into_iter()
            .map(|u| p.distribution.quantile(u.clamp(1e-12, 1.0 - 1e-12)))
            .collect::<Vec<f64>>();
        columns.push(column);
    }
    (0..samples)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// Sets the number at `path` (`a.b[2].c`) in a JSON document: the path must lead through
/// existing objects and arrays; its last key may be new (an optional field), and then the
/// configuration's own parsing decides whether it exists. Whole numbers are written as JSON
/// integers, so that integer fields (`pinion_teeth`) accept them.
pub fn set_path(doc: &mut Value, path: &str, x: f64) -> Result<(), String> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() {
            return Err(format!("{path} is not a field path (empty name)"));
        }
        steps.push(Err(key));
        while let Some(r) = rest.strip_prefix('[') {
            let close = r
                .find(']')
                .ok_or_else(|| format!("{path} is not a field path (unclosed ['"))?;
            let index: usize = r[..close]
                .parse()
                .map_err(|_| format!("{path} is not a field path (index {})", &r[..close]))?;
            steps.push(Ok(index));
            rest = &r[close + 1..];
        }
        if !rest.is_empty() {
            return Err(format!("{path} is not a field path"));
        }
    }
    let number = if x.fract() == 0.0 && x.abs() < 9.0e15 {
        Value::from(x as i64)
    } else {
        serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| format!("{x} is not a finite number"))?
    };
    let last = steps.len() - 1;
    let mut here = doc;
    for (i, step) in steps.into_iter().enumerate() {
        here = match step {
            Err(key) => {
                let obj = here
                    .as_object_mut()
                    .ok_or_else(|| format!("{path}: {key} is not inside an object"))?;
                if i == last {
                    obj.insert(key.to_string(), number);
                    return Ok(());
                }
                obj.get_mut(key)
                    .ok_or_else(|| format!("{path}: the configuration has no field {key} there"))?
            }
            Ok(index) => {
                let arr = here
                    .as_array_mut()
                    .ok_or_else(|| format!("{path}: [{index}] is not inside a list"))?;
                let len = arr.len();
                let slot = arr.get_mut(index).ok_or_else(|| {
                    format!("{path}: index {index} is beyond the list's {len} entries")
                })?;
                if i == last {
                    *slot = number;
                    return Ok(());
                }
                slot
            }
        };
    }
    Ok(())
}

/// Runs every member on rayon's pool; `progress(done, total)` after each. Only the metrics
/// are kept.
pub fn run_members(
    members: &[Member],
    progress: impl Fn(usize, usize) + Sync,
) -> Vec<Result<Metrics, SimulationError>> {
    let done = AtomicUsize::new(0);
    members
        .par_iter()
        .map(|m| {
            let r = simulate(&m.gearbox).map(|r| r.metrics);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, members.len());
            r
        })
        .collect()
}

/// The rattle ratio of every gear of every member, computed without integration (the
/// drag a wheel carries against its inertia torque at the largest input acceleration).
pub fn margins(members: &[Member]) -> Vec<BTreeMap<MeshId, Option<f64>>> {
    members
        .iter()
        .map(|m| {
            let system = System::gearbox(&m.gearbox);
            let s = &m.gearbox.config().simulation;
            gear_data(&system, s.discard_s, s.duration_s)
                .into_iter()
                .map(|g| (g.id, g.rattle_ratio))
                .collect()
        })
        .collect()
}

/// The metrics a study reduces, per gear (`3rd.impacts_per_cycle`) and in total
/// (`total.rattle_power_w`, `total.rattling_gears`), as name -> value (rattles as 0 or 1;
/// absent rattle ratios are left out).
pub fn study_metrics(m: &Metrics) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for (id, g) in &m.gears {
        out.insert(
            format!("{id}.impacts_per_cycle"),
            g.impacts_per_cycle_drive + g.impacts_per_cycle_coast,
        );
        out.insert(format!("{id}.rattle_power_w"), g.rattle_power_w);
        if let Some(r) = g.rattle_ratio {
            out.insert(format!("{id}.rattle_ratio"), r);
        }
        out.insert(
            format!("{id}.min_film_m"),
            g.min_film_drive_m.min(g.min_film_coast_m),
        );
        out.insert(
            format!("{id}.rms_acceleration_rad_s2"),
            g.rms_acceleration_rad_s2,
        );
        out.insert(format!("{id}.rattles"), f64::from(u8::from(g.rattles)));
    }
    out.insert("total.rattle_power_w".into(), m.total_rattle_power_w);
    out.insert("total.rattling_gears".into(), m.rattling_gears.len() as f64);
    out
}

/// Statistics of one metric over a Monte Carlo sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricStatistics {
    /// Members with a value.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// 5th percentile (linear interpolation between order statistics).
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Spearman rank correlation with each parameter (path -> rho; 0 for a constant column).
    pub sensitivity: BTreeMap<String, f64>,
}

/// What a study returns, from its members' metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudySummary {
    /// `grid` or `monte_carlo`.
    pub kind: String,
    /// The parameters' paths.
    pub parameters: Vec<String>,
    /// Members done (with metrics) and in all.
    pub done: usize,
    /// Members in all.
    pub total: usize,
    /// Grid: the axes (path, values), in parameter order; member k is at the row-major index
    /// of its values (the first parameter varies slowest).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axes: Option<Vec<(String, Vec<f64>)>>,
    /// Grid: each metric over the members in member order (null where not done): with two
    /// parameters a map of shape [values of the first, values of the second].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tables: Option<BTreeMap<String, Vec<Option<f64>>>>,
    /// Grid: the rattle ratio of each gear over the members, without integration.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub margins: Option<BTreeMap<String, Vec<Option<f64>>>>,
    /// Monte Carlo: statistics of each metric over the members done.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub statistics: Option<BTreeMap<String, MetricStatistics>>,
    /// Monte Carlo: the probability that each gear rattles (fraction of members done).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rattle_probability: Option<BTreeMap<MeshId, f64>>,
}

/// Reduces a study's members: `parameters` and `metrics` per member in member order
/// (`None` for members not done or failed).
pub fn summarize(
    spec: &StudySpec,
    parameters: &[BTreeMap<String, f64>],
    metrics: &[Option<Metrics>],
    margins: &[BTreeMap<MeshId, Option<f64>>],
) -> StudySummary {
    let paths = spec.paths();
    let values: Vec<Option<BTreeMap<String, f64>>> = metrics
        .iter()
        .map(|m| m.as_ref().map(study_metrics))
        .collect();
    let names: Vec<String> = values
        .iter()
        .flatten()
        .flat_map(|m| m.keys().cloned())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let column = |name: &str| -> Vec<Option<f64>> {
        values
            .iter()
            .map(|m| m.as_ref().and_then(|m| m.get(name).copied()))
            .collect()
    };
    let done = values.iter().filter(|m| m.is_some()).count();
    let mut summary = StudySummary {
        kind: match spec {
            StudySpec::Grid { .. } => "grid",
            StudySpec::MonteCarlo { .. } => "monte_carlo",
        }
        .into(),
        parameters: paths.clone(),
        done,
        total: metrics.len(),
        axes: None,
        tables: None,
        margins: None,
        statistics: None,
        rattle_probability: None,
    };
    match spec {
        StudySpec::Grid { parameters: p, .. } => {
            summary.axes = Some(
                p.iter()
                    .map(|g| (g.path.clone(), g.values().unwrap_or_default()))
                    .collect(),
            );
            summary.tables = Some(names.iter().map(|n| (n.clone(), column(n))).collect());
            summary.margins = Some(
                MeshId::ALL
                    .iter()
                    .map(|id| {
                        (
                            id.to_string(),
                            margins
                                .iter()
                                .map(|m| m.get(id).copied().flatten())
                                .collect(),
                        )
                    })
                    .collect(),
            );
        }
        StudySpec::MonteCarlo { .. } => {
            let mut stats = BTreeMap::new();
            for n in &names {
                let pairs: Vec<(usize, f64)> = column(n)
                    .into_iter()
                    .enumerate()
                    .filter_map(|(i, v)| v.map(|v| (i, v)))
                    .collect();
                let xs: Vec<f64> = pairs.iter().map(|p| p.1).collect();
                if xs.is_empty() {
                    continue;
                }
                let sensitivity = paths
                    .iter()
                    .map(|path| {
                        let ps: Vec<f64> =
                            pairs.iter().map(|(i, _)| parameters[*i][path]).collect();
                        (path.clone(), spearman(&ps, &xs))
                    })
                    .collect();
                stats.insert(n.clone(), describe_sample(&xs, sensitivity));
            }
            summary.statistics = Some(stats);
            summary.rattle_probability = Some(
                MeshId::ALL
                    .iter()
                    .filter_map(|id| {
                        let c: Vec<f64> = column(&format!("{id}.rattles"))
                            .into_iter()
                            .flatten()
                            .collect();
                        (!c.is_empty()).then(|| (*id, c.iter().sum::<f64>() / c.len() as f64))
                    })
                    .collect(),
            );
        }
    }
    summary
}

fn describe_sample(xs: &[f64], sensitivity: BTreeMap<String, f64>) -> MetricStatistics {
    let n = xs.len();
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n as f64 - 1.0).max(1.0);
    let mut sorted = xs.to_vec();
    sorted.sort_by(f64::total_cmp);
    MetricStatistics {
        count: n,
        mean,
        sd: var.sqrt(),
        p5: percentile(&sorted, 0.05),
        p50: percentile(&sorted, 0.5),
        p95: percentile(&sorted, 0.95),
        sensitivity,
    }
}

/// Percentile `p` (0..1) of sorted values, linear between order statistics (Hyndman and
/// Fan's type 7, the default of R and NumPy).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Ranks (1-based) with ties given their mean rank.
fn ranks(xs: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..xs.len()).collect();
    order.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]));
    let mut r = vec![0.0; xs.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && xs[order[j + 1]] == xs[order[i]] {
            j += 1;
        }
        let mean_rank = (i + j) as f64 / 2.0 + 1.0;
        for k in i..=j {
            r[order[k]] = mean_rank;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation: Pearson's correlation of the ranks (ties by mean rank); 0
/// when either column is constant.
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    let (ra, rb) = (ranks(a), ranks(b));
    let n = ra.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in ra.iter().zip(&rb) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa == 0.0 || sbb == 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// A pass/fail criterion on a run's metrics, `METRIC OP VALUE` (`total_rattle_power_w >
/// 0.05`, `gears.3rd.impacts_per_cycle_drive > 2`): METRIC is a path into the result's
/// `metrics`, OP one of `>`, `>=`, `<`, `<=`, `==`, `!=`. A member **fails** the gate when
/// the comparison holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    /// Path into `metrics`.
    pub metric: String,
    /// The comparison.
    pub op: String,
    /// The threshold.
    pub value: f64,
}

impl std::str::FromStr for Criterion {
    type Err = String;

    fn from_str(s: &str) -> Result<Criterion, String> {
        let parts: Vec<&str> = s.split_whitespace().collect();
        let [metric, op, value] = parts[..] else {
            return Err(format!(
                "expected METRIC OP VALUE (e.g. 'total_rattle_power_w > 0.05'), got '{s}'"
            ));
        };
        if !["<", "<=", ">", ">=", "==", "!="].contains(&op) {
            return Err(format!(
                "the comparison must be one of <, <=, >, >=, ==, !=, got '{op}'"
            ));
        }
        let value: f64 = value
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| format!("the threshold must be a finite number, got '{value}'"))?;
        Ok(Criterion {
            metric: metric.to_string(),
            op: op.to_string(),
            value,
        })
    }
}

impl std::fmt::Display for Criterion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} {}", self.metric, self.op, self.value)
    }
}

impl Criterion {
    /// The metric's value in `metrics` (booleans as 0 and 1), or why there is none.
    pub fn value_in(&self, metrics: &Metrics) -> Result<f64, String> {
        let doc = serde_json::to_value(metrics).map_err(|e| e.to_string())?;
        let mut here = &doc;
        for key in self.metric.split('.') {
            here = here.get(key).ok_or_else(|| {
                format!(
                    "the metrics have no {} (e.g. total_rattle_power_w, \
                     gears.3rd.impacts_per_cycle_drive, gears.1st.rattle_ratio)",
                    self.metric
                )
            })?;
        }
        match here {
            Value::Number(n) => n.as_f64().ok_or_else(|| "not a number".to_string()),
            Value::Bool(b) => Ok(f64::from(u8::from(*b))),
            _ => Err(format!("{} is not a number", self.metric)),
        }
    }

    /// Whether `metrics` fail the gate (the comparison holds).
    pub fn fails(&self, metrics: &Metrics) -> Result<bool, String> {
        let x = self.value_in(metrics)?;
        Ok(match self.op.as_str() {
            "<" => x < self.value,
            "<=" => x <= self.value,
            ">" => x > self.value,
            ">=" => x >= self.value,
            "==" => x == self.value,
            _ => x != self.value,
        })
    }
}

/// A study template: a name, what it is for, and the study (editable before it is run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Preset {
    /// Short name.
    pub name: String,
    /// What it studies, and where its conditions come from.
    pub description: String,
    /// The study.
    pub spec: StudySpec,
}

/// Oil temperatures of the idle-rattle test conditions, C: cold (ambient), intermediate and
/// hot. SAE J2555 (Vehicle Idle Gear Rattle Evaluation Procedure) evaluates rattle with the
/// transmission oil cold (ambient), at an intermediate temperature of about 100-110 F and hot
/// (maximum stabilised); 20, 40 and 80 C are this project's values for them.
pub const J2555_OIL_TEMPERATURES_C: [f64; 3] = [20.0, 40.0, 80.0];

/// The reference gearbox with its lubricant given as a viscosity-temperature line, so that
/// the oil temperature is a parameter: an SAE 75W-80 manual-transmission oil (SAE J306: 7.0
/// to below 11.0 cSt at 100 C) through the paper's 0.05122 Pa s at 39.4 C (58.8736 cSt at
/// 870 kg/m^3; the line gives 0.0512200 Pa s there) and 9.6 cSt at 100 C, at 39.4 C.
pub fn reference_with_oil_line() -> Value {
    let mut base = serde_json::to_value(crate::reference_config()).expect("serialises");
    base["lubricant"] = serde_json::json!({
        "viscosity_temperature": {
            "points": [
                {"temperature_c": 39.4, "kinematic_viscosity_cst": 58.8736},
                {"temperature_c": 100.0, "kinematic_viscosity_cst": 9.6}
            ],
            "density_kg_m3": 870.0,
            "oil_temperature_c": 39.4
        }
    });
    base
}

/// The study templates of the idle-rattle test conditions (SAE J2555's cold, intermediate
/// and hot oil; idle speed low and high; the engine's irregularity with and without
/// accessory load) and of production scatter, on the reference gearbox.
pub fn presets() -> Vec<Preset> {
    let base = reference_with_oil_line();
    let oil = "lubricant.viscosity_temperature.oil_temperature_c";
    let grid = |name: &str, parameters: Vec<GridParameter>| StudySpec::Grid {
        name: name.to_string(),
        base: base.clone(),
        parameters,
    };
    let values = |path: &str, values: &[f64]| GridParameter {
        path: path.to_string(),
        values: Some(values.to_vec()),
        start: None,
        stop: None,
        count: None,
    };
    vec![
        Preset {
            name: "oil-temperature".into(),
            description: "Cold, intermediate and hot transmission oil (SAE J2555's three oil \
                          conditions: 20, 40, 80 C here) at the reference idle."
                .into(),
            spec: grid(
                "oil temperature",
                vec![values(oil, &J2555_OIL_TEMPERATURES_C)],
            ),
        },
        Preset {
            name: "operating-envelope".into(),
            description: "Oil temperature (cold, intermediate, hot) against idle speed (low \
                          700, nominal 794.4, high 900 rpm): does the gearbox rattle anywhere \
                          in its idle envelope?"
                .into(),
            spec: grid(
                "operating envelope",
                vec![
                    values(oil, &J2555_OIL_TEMPERATURES_C),
                    values("excitation.mean_speed_rpm", &[700.0, 794.4, 900.0]),
                ],
            ),
        },
        Preset {
            name: "accessory-load".into(),
            description: "The engine's firing irregularity without and with accessory load \
                          (SAE J2555 evaluates with accessories off and on; the load raises \
                          the 2nd-order speed fluctuation, here by 30 %: 28.7 and 37.3 rpm) \
                          against oil temperature."
                .into(),
            spec: grid(
                "accessory load",
                vec![
                    values("excitation.orders[0].amplitude_rpm", &[28.7, 37.3]),
                    values(oil, &J2555_OIL_TEMPERATURES_C),
                ],
            ),
        },
        Preset {
            name: "production-scatter".into(),
            description: "Production scatter of the 3rd pair: backlash 110 +- 20 um, needle \
                          clearance 20 +- 5 um (toleranced: normal, 3 sd = tolerance) and wheel \
                          inertia 7e-4 kg m^2 +- 10 % (uniform); 200 Latin hypercube members."
                .into(),
            spec: StudySpec::MonteCarlo {
                name: "production scatter".into(),
                base: base.clone(),
                parameters: vec![
                    RandomParameter {
                        path: "gear_pairs.3rd.backlash_um".into(),
                        distribution: Distribution::Tolerance {
                            nominal: 110.0,
                            plus_minus: 20.0,
                        },
                    },
                    RandomParameter {
                        path: "gear_pairs.3rd.needle_bearing.radial_clearance_um".into(),
                        distribution: Distribution::Tolerance {
                            nominal: 20.0,
                            plus_minus: 5.0,
                        },
                    },
                    RandomParameter {
                        path: "gear_pairs.3rd.wheel_inertia_kg_m2".into(),
                        distribution: Distribution::Uniform {
                            low: 6.3e-4,
                            high: 7.7e-4,
                        },
                    },
                ],
                samples: 200,
                seed: 1,
                sampling: Sampling::LatinHypercube,
            },
        },
    ]
}
