//! CSV export of a run's table, made from its Parquet file batch by batch and handed out in
//! pieces: memory stays bounded by one batch however long the run, and the (optional) gzip
//! compression runs on the blocking thread that writes it, never on the async threads.

use super::columns::{self, ColumnsError};
use bytes::Bytes;
use flate2::Compression;
use flate2::write::GzEncoder;
use std::io::Write;
use std::path::PathBuf;

/// Bytes handed out at a time.
const PIECE: usize = 64 * 1024;

/// Where a piece goes; returns false when the reader has gone away.
pub trait Sink {
    /// Sends one piece.
    fn send(&mut self, piece: Bytes) -> bool;
}

impl<F: FnMut(Bytes) -> bool> Sink for F {
    fn send(&mut self, piece: Bytes) -> bool {
        self(piece)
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

/// Writes `columns` (the axis first) of the table at `path` as CSV: a header line, then one
/// line per row, numbers as in the result JSON. With `gzip`, the pieces are one gzip stream.
pub fn write_csv(
    path: PathBuf,
    columns: Vec<String>,
    gzip: bool,
    mut sink: impl Sink,
) -> Result<(), ColumnsError> {
    let header = columns
        .iter()
        .map(|c| field(c))
        .collect::<Vec<_>>()
        .join(",")
        + "\n";
    let mut text = Vec::with_capacity(2 * PIECE);
    text.extend_from_slice(header.as_bytes());
    let mut gz = gzip.then(|| GzEncoder::new(Vec::with_capacity(PIECE), Compression::new(6)));
    let mut open = true;
    // Moves `text` on (through the encoder): a piece to the sink once enough is there.
    let mut flush = |text: &mut Vec<u8>,
                     last: bool,
                     sink: &mut dyn FnMut(Bytes) -> bool|
     -> Result<bool, ColumnsError> {
        let out = match gz.as_mut() {
            Some(enc) => {
                enc.write_all(text).map_err(ColumnsError::Io)?;
                text.clear();
                if last {
                    enc.try_finish().map_err(ColumnsError::Io)?;
                }
                enc.get_mut()
            }
            None => text,
        };
        if (out.len() >= PIECE || last) && !out.is_empty() {
            return Ok(sink(Bytes::from(std::mem::take(out))));
        }
        Ok(true)
    };
    let mut send = |b: Bytes| sink.send(b);
    columns::TableFile::open(&path)?.for_each_batch(&columns, |cols| {
        let rows = cols.first().map_or(0, |c| c.len());
        for i in 0..rows {
            for (j, c) in cols.iter().enumerate() {
                if j > 0 {
                    text.push(b',');
                }
                // Finite by construction; the JSON writer gives the shortest exact form.
                let _ = serde_json::to_writer(&mut text, &c[i]);
            }
            text.push(b'\n');
            if text.len() >= PIECE {
                match flush(&mut text, false, &mut send) {
                    Ok(true) => {}
                    _ => {
                        open = false;
                        return false;
                    }
                }
            }
        }
        true
    })?;
    if open {
        flush(&mut text, true, &mut send)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[test]
    fn rows_in_order_plain_and_gzip() {
        let n = 3 * columns::ROWS_PER_GROUP + 1;
        let axis: Vec<f64> = (0..n).map(|i| i as f64 * 0.5).collect();
        let channels = BTreeMap::from([("a,b".to_string(), vec![-4e-7; n])]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        let table = columns::Table {
            axis_name: "time_s",
            axis: &axis,
            channels: &channels,
            units: &BTreeMap::new(),
        };
        columns::write_file(&path, table, vec![]).unwrap();
        let cols = vec!["time_s".to_string(), "a,b".to_string()];
        let mut plain = Vec::new();
        write_csv(path.clone(), cols.clone(), false, |b: Bytes| {
            plain.extend_from_slice(&b);
            true
        })
        .unwrap();
        let text = String::from_utf8(plain).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time_s,\"a,b\"");
        assert_eq!(lines[1], "0.0,-4e-7");
        assert_eq!(lines.len(), n + 1);
        let mut packed = Vec::new();
        write_csv(path, cols, true, |b: Bytes| {
            packed.extend_from_slice(&b);
            true
        })
        .unwrap();
        assert_eq!(super::super::gunzip(&packed).unwrap(), text.as_bytes());
    }
}
