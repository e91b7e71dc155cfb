//! CSV export of the tables in a result: the time histories (`time_s` and one column per
//! channel) and the spectra (`frequency_hz` and one column per channel).
//!
//! Works on the result JSON rather than the model's types, so a table the model adds later
//! with the same shape (`{axis: [...], "channels": {name: [...]}}`) exports unchanged.

use serde_json::Value;
use std::fmt::Write;

/// A table of a result that can be exported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Table {
    /// `time_histories`, rows by `time_s`.
    TimeHistories,
    /// `spectra`, rows by `frequency_hz`.
    Spectra,
}

impl Table {
    /// Key of the table in the result JSON.
    pub fn key(self) -> &'static str {
        match self {
            Table::TimeHistories => "time_histories",
            Table::Spectra => "spectra",
        }
    }

    /// Key of the row axis.
    pub fn axis(self) -> &'static str {
        match self {
            Table::TimeHistories => "time_s",
            Table::Spectra => "frequency_hz",
        }
    }

    /// File name stem.
    pub fn file_stem(self) -> &'static str {
        match self {
            Table::TimeHistories => "time-histories",
            Table::Spectra => "spectra",
        }
    }
}

/// Why a table could not be exported.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    /// The result has no such table (an older model version).
    #[error("this result has no `{0}` (computed by a model version without it)")]
    Missing(&'static str),
    /// A requested channel does not exist.
    #[error("unknown channel {name:?}; the channels are: {available}")]
    UnknownChannel {
        /// The requested name.
        name: String,
        /// The names there are, comma-separated.
        available: String,
    },
}

/// Writes `table` of `result` as CSV: a header line, then one row per axis value. `only`
/// selects channels (in the given order); `None` exports all in name order. Null values
/// (non-finite numbers) are left empty.
pub fn to_csv(
    result: &Value,
    table: Table,
    only: Option<&[String]>,
) -> Result<String, ExportError> {
    let section = result
        .get(table.key())
        .ok_or(ExportError::Missing(table.key()))?;
    let axis = section
        .get(table.axis())
        .and_then(Value::as_array)
        .ok_or(ExportError::Missing(table.key()))?;
    let channels = section
        .get("channels")
        .and_then(Value::as_object)
        .ok_or(ExportError::Missing(table.key()))?;
    let selected: Vec<(&str, &[Value])> = match only {
        None => channels
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_array().map_or(&[][..], Vec::as_slice)))
            .collect(),
        Some(names) => names
            .iter()
            .map(|name| match channels.get(name) {
                Some(v) => Ok((name.as_str(), v.as_array().map_or(&[][..], Vec::as_slice))),
                None => Err(ExportError::UnknownChannel {
                    name: name.clone(),
                    available: channels.keys().cloned().collect::<Vec<_>>().join(", "),
                }),
            })
            .collect::<Result<_, _>>()?,
    };
    let mut out = String::with_capacity(16 * axis.len() * (selected.len() + 1));
    out.push_str(&field(table.axis()));
    for (name, _) in &selected {
        out.push(',');
        out.push_str(&field(name));
    }
    out.push('\n');
    for (i, x) in axis.iter().enumerate() {
        cell(&mut out, Some(x));
        for (_, values) in &selected {
            out.push(',');
            cell(&mut out, values.get(i));
        }
        out.push('\n');
    }
    Ok(out)
}

fn cell(out: &mut String, value: Option<&Value>) {
    if let Some(Value::Number(n)) = value {
        let _ = write!(out, "{n}");
    }
}

/// A header field, quoted when it needs to be (RFC 4180).
fn field(name: &str) -> String {
    if name.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn result() -> Value {
        json!({
            "time_histories": {
                "sample_rate_hz": 2.0,
                "time_s": [0.0, 0.5],
                "channels": {"b": [1.5, null], "a": [3, -4e-7]},
                "units": {"a": "m", "b": "rad"}
            }
        })
    }

    #[test]
    fn all_channels_in_name_order() {
        let csv = to_csv(&result(), Table::TimeHistories, None).unwrap();
        assert_eq!(csv, "time_s,a,b\n0.0,3,1.5\n0.5,-4e-7,\n");
    }

    #[test]
    fn selected_channels_in_given_order() {
        let only = ["b".to_string()];
        let csv = to_csv(&result(), Table::TimeHistories, Some(&only)).unwrap();
        assert_eq!(csv, "time_s,b\n0.0,1.5\n0.5,\n");
        let bad = ["c".to_string()];
        let err = to_csv(&result(), Table::TimeHistories, Some(&bad)).unwrap_err();
        assert!(matches!(err, ExportError::UnknownChannel { ref name, .. } if name == "c"));
    }

    #[test]
    fn missing_table_is_reported() {
        assert_eq!(
            to_csv(&result(), Table::Spectra, None),
            Err(ExportError::Missing("spectra"))
        );
    }
}
