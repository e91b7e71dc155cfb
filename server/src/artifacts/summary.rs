//! The summary of a run: what a person reads first, small enough to load at once (about
//! 412 kB of JSON for the reference run, at most 500 kB, against 14 MB for the full result).
//!
//! It holds the result's small sections unchanged (`model_version`, `metrics`, `solver`,
//! `geometry`, `peaks`, `modal`, `modal_run_mean`, `warnings`), and instead of the sampled
//! data:
//! - `time_histories`: sample rate, sample count and time span (no samples);
//! - `channels`: the index of the data available from the channel endpoint (name, unit,
//!   kind, group, sample rate or resolution, sample count, first and last axis value);
//! - `spectra`: every spectrum at plot resolution, max-pooled to at most
//!   [`SPECTRUM_POINTS`] points (each point the largest bin of its group, so no peak is lost)
//!   and rounded to [`SIGNIFICANT_DIGITS`] significant digits;
//! - `time_frequency`: the maps, over the spectra's range, max-pooled to at most
//!   [`MAP_CELLS`] x [`MAP_CELLS`] cells (a coarse overview: the fine map is served on demand
//!   by `GET .../time-frequency/{name}`), rounded likewise, with the magnitude's `unit` and
//!   its level `reference` and `label`;
//! - `levels` ([`levels()`]): what the page needs to draw every spectrum as a level in dB: the
//!   ISO 1683 reference of each spectrum channel, each plot-resolution spectrum as a peak
//!   level in dB re that reference (`spectra_db`), the RMS offset (`rms_offset_db`), the
//!   A-weighting at each plot frequency, and the 1/3-octave band levels (IEC 61260-1) of
//!   every spectrum, A-weighted too for accelerations, all computed by `model::levels`
//!   (the band levels from the full-resolution spectra);
//! - in `channels`, besides the stored channels, the derived ones the channel endpoint
//!   computes: `vibration:phi_*`, each wheel angle about its mean rotation
//!   (`model::analysis::about_mean_rotation`).
//!
//! The model's `orders` (order axis, firing harmonics, deduplicated mesh orders) and
//! `resonances` (the firing comb grouped per spectrum) come with the small sections.

use super::RunData;
use model::levels::{self, Amplitude, Quantity};
use model::spectrum::Spectra;
use model::timefreq::TimeFrequencyMap;
use serde_json::{Map, Value, json};
use std::ops::Range;

/// Version of the summary layout (`summary_format`).
pub const SUMMARY_FORMAT: u32 = 1;
/// Most points per spectrum in the summary.
pub const SPECTRUM_POINTS: usize = 1024;
/// Most cells along each axis of a time-frequency map in the summary: a coarse overview
/// (the page draws the fine map of `GET .../time-frequency/{name}`, about 37 000 cells a
/// channel for the reference run, too large for a summary of at most 500 kB).
pub const MAP_CELLS: usize = 32;
/// Significant digits of the plot-resolution numbers (the pooled spectra and maps).
pub const SIGNIFICANT_DIGITS: usize = 5;
/// Prefix of spectrum channel names in the index (`spectrum:x1`).
pub const SPECTRUM_PREFIX: &str = "spectrum:";
/// Prefix of the derived channels of the angles about their mean rotation (`vibration:phi_3`).
pub const VIBRATION_PREFIX: &str = "vibration:";

/// The stored angle a derived channel name refers to (`vibration:phi_3` -> `phi_3`).
pub fn vibration_of(name: &str) -> Option<&str> {
    name.strip_prefix(VIBRATION_PREFIX)
        .filter(|n| n.starts_with("phi_"))
}

/// The group a channel belongs to, from its name (the page's plot groups).
pub fn group_of(name: &str) -> &'static str {
    if vibration_of(name).is_some() {
        return "angle_vibration";
    }
    let name = name.strip_prefix(SPECTRUM_PREFIX).unwrap_or(name);
    if matches!(name, "x1" | "y1" | "x2" | "y2") {
        "displacement"
    } else if name.starts_with("accel_phi") {
        "wheel_acceleration"
    } else if name.starts_with("accel_") {
        "shaft_acceleration"
    } else if name.starts_with("film_") {
        "film"
    } else if name.starts_with("load_") {
        "load"
    } else if name.starts_with("bearing_") {
        "bearing"
    } else if name.starts_with("phi_") {
        "angle"
    } else {
        "speed"
    }
}

/// `x` rounded to `digits` significant digits (plot resolution); non-finite stays as is.
///
/// The value is the double nearest to the decimal that `format!("{:.*e}")` writes, i.e.
/// [`round_sig_by_text`]'s, bit for bit (tested), without the text where that is certain: a
/// summary rounds about 10^5 values (the pooled maps and spectra), and the text took most of
/// its time.
pub fn round_sig(x: f64, digits: usize) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    round_sig_by_arithmetic(x, digits).unwrap_or_else(|| round_sig_by_text(x, digits))
}

/// [`round_sig`] through the decimal text.
fn round_sig_by_text(x: f64, digits: usize) -> f64 {
    format!("{:.*e}", digits.saturating_sub(1), x)
        .parse()
        .unwrap_or(x)
}

/// [`round_sig`] by scaling with an exact power of ten, where that gives the same double:
/// `m = x 10^k` (one rounding: with at most 9 digits within 1e9 * 2^-53 = 1.1e-7 of the
/// exact product) has its leading digit in the right place and is not within 1e-6 of a half
/// (where the text's rounding could go the other way), and `round(m) / 10^k` is one correctly
/// rounded operation on exact operands, so it is the double nearest to the decimal. `None`
/// where that is not certain.
fn round_sig_by_arithmetic(x: f64, digits: usize) -> Option<f64> {
    /// 10^0 to 10^22: the powers of ten that a double holds exactly.
    const POW10: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
        1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
    ];
    if !(1..=9).contains(&digits) {
        return None;
    }
    let exponent = x.abs().log10().floor() as i64;
    let k = digits as i64 - 1 - exponent;
    let power = *POW10.get(usize::try_from(k.unsigned_abs()).ok()?)?;
    let m = if k >= 0 { x * power } else { x / power };
    let whole = m.round();
    let lowest = POW10[digits - 1];
    if ((m - m.trunc()).abs() - 0.5).abs() < 1e-6
        || whole.abs() < lowest
        || whole.abs() > 10.0 * lowest
    {
        return None;
    }
    Some(if k >= 0 { whole / power } else { whole * power })
}

/// Consecutive ranges pooling `n` items into at most `max` groups of equal size (the last
/// may be shorter).
fn pools(n: usize, max: usize) -> Vec<Range<usize>> {
    let size = n.div_ceil(max.max(1)).max(1);
    (0..n.div_ceil(size))
        .map(|g| g * size..((g + 1) * size).min(n))
        .collect()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

fn rounded(values: impl IntoIterator<Item = f64>) -> Vec<f64> {
    values
        .into_iter()
        .map(|v| round_sig(v, SIGNIFICANT_DIGITS))
        .collect()
}

/// A map max-pooled to at most `cells` x `cells`.
pub fn pooled_map(map: &TimeFrequencyMap, cells: usize) -> Value {
    let tp = pools(map.time_s.len(), cells);
    let fp = pools(map.frequency_hz.len(), cells);
    let magnitude: Vec<Vec<f64>> = tp
        .iter()
        .map(|t| {
            rounded(fp.iter().map(|f| {
                map.magnitude[t.clone()]
                    .iter()
                    .flat_map(|row| row[f.clone()].iter().copied())
                    .fold(0.0, f64::max)
            }))
        })
        .collect();
    json!({
        "time_s": rounded(tp.iter().map(|r| mean(&map.time_s[r.clone()]))),
        "frequency_hz": rounded(fp.iter().map(|r| mean(&map.frequency_hz[r.clone()]))),
        "magnitude": magnitude,
        "method": map.method,
    })
}

/// A level for JSON: rounded to 0.01 dB, `null` when there is none (no power).
pub(crate) fn db(x: Option<f64>) -> Value {
    match x {
        Some(v) if v.is_finite() => json!((v * 100.0).round() / 100.0),
        _ => Value::Null,
    }
}

/// The `levels` section: per spectrum channel its reference (ISO 1683; angular quantities:
/// the decision of `model::levels`), the A-weighting at each plot frequency of `pooled_hz`,
/// and the 1/3-octave band levels (RMS, dB re the channel's reference) of the full-resolution
/// spectra `full`, A-weighted as well for accelerations.
pub fn levels(
    full: &Spectra,
    units: &std::collections::BTreeMap<String, String>,
    pooled: &Spectra,
    pooled_hz: &[f64],
) -> Value {
    // The bands' bins and the A-weighting gains of the axis, once for every channel.
    let plain_bins = levels::ThirdOctaveBins::new(&full.frequency_hz, false);
    let weighted_bins =
        std::cell::LazyCell::new(|| levels::ThirdOctaveBins::new(&full.frequency_hz, true));
    let mut references = Map::new();
    let mut third = Map::new();
    let mut spectra_db = Map::new();
    for (name, a) in &full.channels {
        let Some(q) = units.get(name).and_then(|u| Quantity::from_unit(u)) else {
            continue;
        };
        let reference = q.reference();
        references.insert(
            name.clone(),
            json!({
                "quantity": q,
                "reference": reference,
                "unit": q.unit(),
                "label": q.label(),
                "source": q.reference_source(),
                "a_weighting": q.is_acceleration(),
            }),
        );
        let band_db = |bands: &[levels::BandLevel]| -> Vec<Value> {
            bands.iter().map(|b| db(b.level_db(reference))).collect()
        };
        // the plot-resolution spectrum as shown, each point's level: the level of the
        // largest bin of its group (a level is monotonic in the amplitude)
        if let Some(p) = pooled.channels.get(name) {
            let peak = p.iter().map(|&v| {
                let v = round_sig(v, SIGNIFICANT_DIGITS);
                db((v > 0.0).then(|| levels::level_db(v, reference, Amplitude::Peak)))
            });
            spectra_db.insert(name.clone(), Value::Array(peak.collect()));
        }
        let plain = plain_bins.levels(a);
        let mut entry = Map::new();
        entry.insert("level_db".into(), json!(band_db(&plain)));
        if q.is_acceleration() {
            let weighted = weighted_bins.levels(a);
            entry.insert("a_weighted_level_db".into(), json!(band_db(&weighted)));
        }
        entry.insert(
            "bins".into(),
            json!(plain.iter().map(|b| b.bins).collect::<Vec<_>>()),
        );
        third.insert(name.clone(), Value::Object(entry));
    }
    json!({
        "amplitude": Amplitude::Peak,
        "window": "hann",
        "enbw_bins": levels::HANN_ENBW_BINS,
        "references": references,
        "spectra_db": spectra_db,
        "rms_offset_db": levels::level_db(1.0, 1.0, Amplitude::Rms),
        "a_weighting_db": pooled_hz
            .iter()
            .map(|&f| db((f > 0.0).then(|| levels::a_weighting_db(f))))
            .collect::<Vec<_>>(),
        "third_octave": {
            "amplitude": Amplitude::Rms,
            "bands": plain_bins.bands().map(|b| json!({
                "nominal_hz": b.nominal_hz,
                "label": b.label(),
                "centre_hz": round_sig(b.centre_hz, SIGNIFICANT_DIGITS),
                "lower_hz": round_sig(b.lower_hz, SIGNIFICANT_DIGITS),
                "upper_hz": round_sig(b.upper_hz, SIGNIFICANT_DIGITS),
            })).collect::<Vec<_>>(),
            "channels": third,
        },
    })
}

/// The summary document of a run.
pub fn summary(data: &RunData) -> Value {
    let mut out: Map<String, Value> = data.light.clone();
    out.insert("summary_format".into(), json!(SUMMARY_FORMAT));
    out.insert("data_sha256".into(), json!(data.data_sha256()));
    let th = &data.time_histories;
    let n = th.time_s.len();
    let first = th.time_s.first().copied().unwrap_or(0.0);
    let last = th.time_s.last().copied().unwrap_or(0.0);
    out.insert(
        "time_histories".into(),
        json!({
            "sample_rate_hz": th.sample_rate_hz,
            "sample_count": n,
            "start_s": first,
            "end_s": last,
        }),
    );
    let mut channels: Vec<Value> = th
        .channels
        .keys()
        .map(|name| {
            json!({
                "name": name,
                "unit": th.units.get(name).cloned().unwrap_or_default(),
                "kind": "time_history",
                "group": group_of(name),
                "axis": "time_s",
                "sample_rate_hz": th.sample_rate_hz,
                "sample_count": n,
                "first": first,
                "last": last,
            })
        })
        .collect();
    // each wheel angle about its mean rotation, computed by the channel endpoint
    channels.extend(
        th.channels
            .keys()
            .filter(|n| n.starts_with("phi_"))
            .map(|name| {
                json!({
                    "name": format!("{VIBRATION_PREFIX}{name}"),
                    "unit": th.units.get(name).cloned().unwrap_or_default(),
                    "kind": "derived_time_history",
                    "group": "angle_vibration",
                    "derived_from": name,
                    "axis": "time_s",
                    "sample_rate_hz": th.sample_rate_hz,
                    "sample_count": n,
                    "first": first,
                    "last": last,
                })
            }),
    );
    let sp = &data.spectra;
    let bins = sp.frequency_hz.len();
    let resolution = if bins > 1 {
        sp.frequency_hz[1] - sp.frequency_hz[0]
    } else {
        0.0
    };
    channels.extend(sp.channels.keys().map(|name| {
        json!({
            "name": format!("{SPECTRUM_PREFIX}{name}"),
            "unit": th.units.get(name).cloned().unwrap_or_default(),
            "kind": "spectrum",
            "group": group_of(name),
            "axis": "frequency_hz",
            "resolution_hz": resolution,
            "sample_count": bins,
            "first": sp.frequency_hz.first().copied().unwrap_or(0.0),
            "last": sp.frequency_hz.last().copied().unwrap_or(0.0),
        })
    }));
    out.insert("channels".into(), Value::Array(channels));
    if bins > 0 {
        let pooled = sp.decimated(SPECTRUM_POINTS, f64::INFINITY);
        let pooled_hz = rounded(pooled.frequency_hz.iter().copied());
        out.insert("levels".into(), levels(sp, &th.units, &pooled, &pooled_hz));
        out.insert(
            "spectra".into(),
            json!({
                "frequency_hz": pooled_hz,
                "channels": pooled
                    .channels
                    .iter()
                    .map(|(k, v)| (k.clone(), json!(rounded(v.iter().copied()))))
                    .collect::<Map<_, _>>(),
                "bins": bins,
                "resolution_hz": resolution,
            }),
        );
    }
    out.insert(
        "time_frequency".into(),
        data.time_frequency
            .iter()
            .map(|(k, m)| {
                let mut map = pooled_map(m, MAP_CELLS);
                // The magnitude's unit and level reference, for the map's readout.
                let unit = th.units.get(k).cloned().unwrap_or_default();
                if let Some(q) = Quantity::from_unit(&unit) {
                    map["reference"] = json!(q.reference());
                    map["label"] = json!(q.label());
                }
                map["unit"] = json!(unit);
                (k.clone(), map)
            })
            .collect::<Map<_, _>>()
            .into(),
    );
    Value::Object(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_keeps_five_digits() {
        assert_eq!(round_sig(1.234_567_89e-7, 5), 1.2346e-7);
        assert_eq!(round_sig(-98_765.432_1, 5), -98_765.0);
        assert_eq!(round_sig(0.0, 5), 0.0);
        assert!(round_sig(f64::NAN, 5).is_nan());
    }

    #[test]
    fn rounding_by_arithmetic_gives_the_text_s_double() {
        // Log-uniform magnitudes from 1e-30 to 1e30, both signs, and values near halves and
        // near powers of ten, where the arithmetic must give way to the text.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut by_arithmetic = 0;
        for i in 0..200_000 {
            let u = next();
            let x = match i % 4 {
                0 | 1 => 10f64.powf(60.0 * u - 30.0),
                2 => (12_345.0 + (u * 1e4).round() + 0.5) * 10f64.powi((i % 41) - 20),
                _ => 10f64.powi((i % 41) - 20) * (1.0 + (u - 0.5) * 1e-12),
            };
            let x = if i % 3 == 0 { -x } else { x };
            for digits in [3, 5, 7] {
                let text = round_sig_by_text(x, digits);
                assert_eq!(
                    round_sig(x, digits).to_bits(),
                    text.to_bits(),
                    "{x:e}, {digits}"
                );
                by_arithmetic += usize::from(round_sig_by_arithmetic(x, digits).is_some());
            }
        }
        // The arithmetic answers most values (else it would not be worth having).
        assert!(by_arithmetic > 400_000, "{by_arithmetic} of 600 000");
    }

    #[test]
    fn pools_cover_every_item() {
        let p = pools(10, 4);
        assert_eq!(p, vec![0..3, 3..6, 6..9, 9..10]);
        assert!(pools(0, 4).is_empty());
        assert_eq!(pools(3, 64).len(), 3);
    }
}
