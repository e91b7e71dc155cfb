//! The impact log of a run as a file of its artifacts (`impacts.json`) and as CSV.
//!
//! The file is the JSON answer of `GET /api/v1/simulations/{id}/impacts` itself:
//! `{"count": n, "impacts": [{time_s, gear, flank, approach_velocity_m_s, energy_j,
//! min_film_m, peak_load_n, duration_s, truncated}, ...]}` (the model's
//! [`model::metrics::Impact`], in time order), so it is sent as stored.

use super::ArtifactError;
use model::metrics::Impact;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The stored document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactLog {
    /// Number of impacts.
    pub count: usize,
    /// The impacts, in time order.
    pub impacts: Vec<Impact>,
}

/// The CSV header: the fields of an impact, in this order.
pub const CSV_HEADER: &str = "time_s,gear,flank,approach_velocity_m_s,energy_j,min_film_m,\
                              peak_load_n,duration_s,truncated";

/// The JSON document of `log`.
pub fn to_json(log: &[Impact]) -> Result<String, ArtifactError> {
    Ok(serde_json::to_string(&ImpactLog {
        count: log.len(),
        impacts: log.to_vec(),
    })?)
}

/// Writes the log to `path`; returns the bytes written.
pub fn write_file(path: &Path, log: &[Impact]) -> Result<u64, ArtifactError> {
    let json = to_json(log)?;
    std::fs::write(path, &json)?;
    Ok(json.len() as u64)
}

/// Reads a stored log.
pub fn read_file(path: &Path) -> Result<ImpactLog, ArtifactError> {
    Ok(serde_json::from_slice(&std::fs::read(path)?)?)
}

/// The log as CSV: [`CSV_HEADER`], then one line per impact, numbers as in the JSON.
pub fn to_csv(log: &ImpactLog) -> String {
    let mut out = String::with_capacity(100 * (log.count + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    let num = |x: f64| serde_json::to_string(&x).unwrap_or_default();
    for i in &log.impacts {
        let fields = [
            num(i.time_s),
            i.gear.to_string(),
            i.flank.as_str().to_string(),
            num(i.approach_velocity_m_s),
            num(i.energy_j),
            num(i.min_film_m),
            num(i.peak_load_n),
            num(i.duration_s),
            i.truncated.to_string(),
        ];
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use model::MeshId;
    use model::metrics::Flank;

    #[test]
    fn json_and_csv_hold_every_field() {
        let impact = Impact {
            time_s: 0.0125,
            gear: MeshId::Sixth,
            flank: Flank::Coast,
            approach_velocity_m_s: 0.031,
            energy_j: 2.5e-6,
            min_film_m: 1.9e-7,
            peak_load_n: 812.5,
            duration_s: 1.2e-4,
            truncated: false,
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("impacts.json");
        let bytes = write_file(&path, &[impact, impact]).unwrap();
        assert_eq!(bytes, std::fs::metadata(&path).unwrap().len());
        let log = read_file(&path).unwrap();
        assert_eq!(log.count, 2);
        assert_eq!(log.impacts[1], impact);
        let csv = to_csv(&log);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0].split(',').count(), 9);
        assert_eq!(
            lines[1],
            "0.0125,6th,coast,0.031,2.5e-6,1.9e-7,812.5,0.00012,false"
        );
    }
}
