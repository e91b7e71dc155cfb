//! Tables of float columns as Apache Parquet files: written once per run, read back by
//! column and row range (a channel window decodes only that column's row groups), and
//! streamed row group by row group (CSV export) in bounded memory.
//!
//! Layout of a file: the axis column first (`time_s` or `frequency_hz`), then one `DOUBLE`
//! column per channel in name order, every column required (no nulls); the file's key-value
//! metadata holds the units (`rattle.units`, a JSON object from column name to unit) and the
//! run's other `rattle.*` entries. Key-value metadata is what every Parquet reader shows
//! (pyarrow's `metadata`, polars, DuckDB's `parquet_kv_metadata`); files written before
//! 2026-12-24 carried the units in Arrow field metadata instead, and their units are read
//! from the channel names (`model::simulate::channel_unit`).
//! Row groups of [`ROWS_PER_GROUP`] rows; plain encoding (readable by every Parquet reader,
//! MATLAB's included), **uncompressed**: the doubles of a chaotic response hardly compress
//! (zstd level 1 made the reference run's time histories 6 % smaller and took about half
//! of the writing, which is on the path from a finished run to its result;
//! `docs/performance.md`, "Writing each format"). Files written by earlier versions, zstd
//! level 1, are read as before (the reader keeps the codec).

use parquet::basic::{Compression, Repetition, Type as PhysicalType};
use parquet::column::reader::ColumnReader;
use parquet::data_type::DoubleType;
use parquet::errors::ParquetError;
use parquet::file::metadata::{KeyValue, ParquetMetaData, ParquetMetaDataReader};
use parquet::file::properties::{ReaderProperties, ReaderPropertiesPtr, WriterProperties};
use parquet::file::reader::RowGroupReader;
use parquet::file::serialized_reader::SerializedRowGroupReader;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::ops::Range;
use std::path::Path;
use std::sync::Arc;

/// Rows per row group: the unit a window read decodes (4096 doubles = 32 kB per column).
pub const ROWS_PER_GROUP: usize = 4096;

/// The file metadata key of the units: a JSON object from column name to unit.
pub const UNITS_KEY: &str = "rattle.units";

/// The buffer between the Parquet writer and its file, bytes.
const WRITE_BUFFER_BYTES: usize = 1 << 20;

/// Errors reading or writing a table.
#[derive(Debug, thiserror::Error)]
pub enum ColumnsError {
    /// The file could not be opened, read or written.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The Parquet layer failed.
    #[error("{0}")]
    Parquet(#[from] ParquetError),
    /// A column is not of `DOUBLE`s.
    #[error("column {0:?} is not of DOUBLE values")]
    NotDouble(String),
    /// The file does not hold the column asked for.
    #[error("no column {0:?} in the table")]
    NoColumn(String),
}

/// One table to write: an axis and named channels of the same length.
#[derive(Debug, Clone, Copy)]
pub struct Table<'a> {
    /// Name of the axis column (`time_s`, `frequency_hz`).
    pub axis_name: &'a str,
    /// The axis.
    pub axis: &'a [f64],
    /// Channels by name.
    pub channels: &'a BTreeMap<String, Vec<f64>>,
    /// Unit per channel (missing: none).
    pub units: &'a BTreeMap<String, String>,
}

/// The unit of an axis column: `time_s` in s, `frequency_hz` in Hz.
fn axis_unit(name: &str) -> Option<&'static str> {
    match name {
        "time_s" => Some("s"),
        "frequency_hz" => Some("Hz"),
        _ => None,
    }
}

impl Table<'_> {
    /// The columns in file order: the axis, then the channels by name.
    fn columns(&self) -> impl Iterator<Item = (&str, &[f64])> {
        std::iter::once((self.axis_name, self.axis)).chain(
            self.channels
                .iter()
                .map(|(name, values)| (name.as_str(), values.as_slice())),
        )
    }

    /// The `rattle.units` entry: every column's unit (an empty string for none).
    fn units_entry(&self) -> KeyValue {
        let units: serde_json::Map<String, serde_json::Value> = self
            .columns()
            .map(|(name, _)| {
                let unit = if name == self.axis_name {
                    axis_unit(name).unwrap_or_default()
                } else {
                    self.units.get(name).map_or("", String::as_str)
                };
                (name.to_string(), unit.into())
            })
            .collect();
        KeyValue::new(
            UNITS_KEY.to_string(),
            serde_json::Value::from(units).to_string(),
        )
    }
}

/// Writes `table` as Parquet to `out` with the file metadata `metadata`, followed by what
/// `late` gives once the rows are written (so that it can be computed meanwhile); returns the
/// writer's sink (flushed).
pub fn write<W: Write + Send>(
    table: Table<'_>,
    metadata: Vec<(String, String)>,
    late: impl FnOnce() -> Vec<(String, String)>,
    out: W,
) -> Result<W, ColumnsError> {
    write_compressed(table, metadata, late, out, Compression::UNCOMPRESSED)
}

/// [`write`] with the column chunks compressed by `compression` (earlier versions' zstd, for
/// the tests that read such files).
fn write_compressed<W: Write + Send>(
    table: Table<'_>,
    metadata: Vec<(String, String)>,
    late: impl FnOnce() -> Vec<(String, String)>,
    out: W,
    compression: Compression,
) -> Result<W, ColumnsError> {
    let fields = table
        .columns()
        .map(|(name, _)| {
            Type::primitive_type_builder(name, PhysicalType::DOUBLE)
                .with_repetition(Repetition::REQUIRED)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let schema = Type::group_type_builder("rattle")
        .with_fields(fields)
        .build()?;
    let mut key_values: Vec<KeyValue> = metadata
        .into_iter()
        .map(|(k, v)| KeyValue::new(k, v))
        .collect();
    key_values.push(table.units_entry());
    let props = WriterProperties::builder()
        .set_compression(compression)
        .set_dictionary_enabled(false)
        .set_key_value_metadata(Some(key_values))
        .build();
    let mut writer = SerializedFileWriter::new(out, Arc::new(schema), Arc::new(props))?;
    // One row group at a time: only its encoded pages are buffered.
    let rows = table.axis.len();
    for start in (0..rows).step_by(ROWS_PER_GROUP) {
        let end = (start + ROWS_PER_GROUP).min(rows);
        let mut group = writer.next_row_group()?;
        for (name, values) in table.columns() {
            let mut column = group
                .next_column()?
                .ok_or_else(|| ParquetError::General(format!("no column writer for {name:?}")))?;
            column
                .typed::<DoubleType>()
                .write_batch(&values[start..end], None, None)?;
            column.close()?;
        }
        group.close()?;
    }
    for (k, v) in late() {
        writer.append_key_value_metadata(KeyValue::new(k, v));
    }
    Ok(writer.into_inner()?)
}

/// Writes `table` to the file `path`; returns its size in bytes.
pub fn write_file(
    path: &Path,
    table: Table<'_>,
    metadata: Vec<(String, String)>,
) -> Result<u64, ColumnsError> {
    write_file_then(path, table, metadata, Vec::new)
}

/// [`write_file`] with metadata from `late` after the rows (see [`write`]).
pub fn write_file_then(
    path: &Path,
    table: Table<'_>,
    metadata: Vec<(String, String)>,
    late: impl FnOnce() -> Vec<(String, String)>,
) -> Result<u64, ColumnsError> {
    // A large buffer: the writer's pieces reach the file in a few calls, not hundreds.
    let file = std::io::BufWriter::with_capacity(WRITE_BUFFER_BYTES, File::create(path)?);
    let file = write(table, metadata, late, file)?
        .into_inner()
        .map_err(|e| e.into_error())?;
    file.sync_all()?;
    Ok(file.metadata()?.len())
}

/// Rows of two columns, the axis and one channel, in `rows` (clamped to the table).
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnWindow {
    /// First row of the window.
    pub first: usize,
    /// Axis values.
    pub axis: Vec<f64>,
    /// Channel values.
    pub values: Vec<f64>,
}

/// The uniform axis of a table: row count, first and last value, step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// Rows.
    pub count: usize,
    /// First value.
    pub first: f64,
    /// Last value.
    pub last: f64,
    /// Difference of the first two values (0 with fewer than two rows).
    pub step: f64,
}

/// A table file whose footer has been read once: the reads that follow decode only the
/// column chunks they need.
#[derive(Debug, Clone)]
pub struct TableFile {
    path: std::path::PathBuf,
    meta: Arc<ParquetMetaData>,
    names: Vec<String>,
    units: Option<BTreeMap<String, String>>,
}

impl TableFile {
    /// Opens the table at `path` and reads its footer.
    pub fn open(path: &Path) -> Result<TableFile, ColumnsError> {
        let meta = ParquetMetaDataReader::new().parse_and_finish(&File::open(path)?)?;
        let names = meta
            .file_metadata()
            .schema_descr()
            .columns()
            .iter()
            .map(|c| c.name().to_string())
            .collect();
        let mut table = TableFile {
            path: path.to_path_buf(),
            meta: Arc::new(meta),
            names,
            units: None,
        };
        table.units = match table.key_value(UNITS_KEY) {
            Some(json) => Some(serde_json::from_str(&json).map_err(|e| {
                ParquetError::General(format!("{UNITS_KEY} is not an object of units: {e}"))
            })?),
            None => None,
        };
        Ok(table)
    }

    /// A key-value entry of the file metadata (`rattle.sample_rate_hz`).
    pub fn key_value(&self, key: &str) -> Option<String> {
        self.meta
            .file_metadata()
            .key_value_metadata()?
            .iter()
            .find(|kv| kv.key == key)
            .and_then(|kv| kv.value.clone())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.meta.file_metadata().num_rows().max(0) as usize
    }

    /// The column names, in file order (the axis first).
    pub fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The unit of `column`: from the file's `rattle.units`, or for a file written before it
    /// carried them, the unit of the channel of that name (`s` and `Hz` for the axes).
    pub fn unit(&self, column: &str) -> Option<String> {
        match &self.units {
            Some(units) => units.get(column).cloned(),
            None => axis_unit(column)
                .or_else(|| model::simulate::channel_unit(column))
                .map(str::to_string),
        }
    }

    fn index_of(&self, name: &str) -> Result<usize, ColumnsError> {
        self.names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| ColumnsError::NoColumn(name.to_string()))
    }

    /// The rows `rows` (counted from the group's first) of column `index` of a row group.
    fn read_chunk(
        &self,
        group: &SerializedRowGroupReader<'_, File>,
        index: usize,
        rows: Range<usize>,
    ) -> Result<Vec<f64>, ColumnsError> {
        let ColumnReader::DoubleColumnReader(mut column) = group.get_column_reader(index)? else {
            return Err(ColumnsError::NotDouble(self.names[index].clone()));
        };
        column.skip_records(rows.start)?;
        let mut values = Vec::with_capacity(rows.len());
        while values.len() < rows.len() {
            let (records, _, _) =
                column.read_records(rows.len() - values.len(), None, None, &mut values)?;
            if records == 0 {
                break;
            }
        }
        Ok(values)
    }

    /// Calls `each` with the rows of the columns `indices` that lie in `rows` (clamped to the
    /// table), one row group at a time, decoding only the row groups the rows touch; stops
    /// early when `each` returns false.
    fn for_each_group(
        &self,
        indices: &[usize],
        rows: Range<usize>,
        mut each: impl FnMut(&[Vec<f64>]) -> bool,
    ) -> Result<(), ColumnsError> {
        let total = self.rows();
        let (lo, hi) = (rows.start.min(total), rows.end.min(total));
        let file = Arc::new(File::open(&self.path)?);
        let props: ReaderPropertiesPtr = Arc::new(ReaderProperties::builder().build());
        let mut group_start = 0;
        for rg in self.meta.row_groups() {
            let n = rg.num_rows().max(0) as usize;
            let (from, to) = (lo.max(group_start), hi.min(group_start + n));
            if from < to {
                let local = from - group_start..to - group_start;
                let group =
                    SerializedRowGroupReader::new(Arc::clone(&file), rg, None, Arc::clone(&props))?;
                let columns = indices
                    .iter()
                    .map(|&i| self.read_chunk(&group, i, local.clone()))
                    .collect::<Result<Vec<_>, _>>()?;
                if !each(&columns) {
                    break;
                }
            }
            group_start += n;
            if group_start >= hi {
                break;
            }
        }
        Ok(())
    }

    /// The axis column `axis` (reads three values).
    pub fn axis(&self, axis: &str) -> Result<Axis, ColumnsError> {
        let n = self.rows();
        let head = self.read_window(axis, axis, 0..2)?;
        let tail = self.read_window(axis, axis, n.saturating_sub(1)..n)?;
        let first = head.axis.first().copied().unwrap_or(0.0);
        Ok(Axis {
            count: n,
            first,
            last: tail.axis.first().copied().unwrap_or(first),
            step: head.axis.get(1).map_or(0.0, |x| x - first),
        })
    }

    /// Reads the rows `rows` of `axis` and `column`, decoding only the row groups they touch.
    pub fn read_window(
        &self,
        axis: &str,
        column: &str,
        rows: Range<usize>,
    ) -> Result<ColumnWindow, ColumnsError> {
        let mut out = ColumnWindow {
            first: rows.start.min(self.rows()),
            axis: Vec::new(),
            values: Vec::new(),
        };
        self.for_each_in_window(axis, column, rows, |a, v| {
            out.axis.extend_from_slice(a);
            out.values.extend_from_slice(v);
        })?;
        Ok(out)
    }

    /// Calls `each` with consecutive batches of the rows `rows` (clamped to the table) of
    /// `axis` and `column`, decoding only the row groups they touch: memory stays that of a
    /// batch however long the window.
    pub fn for_each_in_window(
        &self,
        axis: &str,
        column: &str,
        rows: Range<usize>,
        mut each: impl FnMut(&[f64], &[f64]),
    ) -> Result<(), ColumnsError> {
        let (ia, ic) = (self.index_of(axis)?, self.index_of(column)?);
        self.for_each_group(&[ia, ic], rows, |columns| {
            each(&columns[0], &columns[1]);
            true
        })
    }

    /// Calls `each` with consecutive batches (a row group, [`ROWS_PER_GROUP`] rows in the
    /// files written here) of the columns `names` (in that order); stops early when `each`
    /// returns false.
    pub fn for_each_batch(
        &self,
        names: &[String],
        mut each: impl FnMut(&[&[f64]]) -> bool,
    ) -> Result<(), ColumnsError> {
        let indices = names
            .iter()
            .map(|n| self.index_of(n))
            .collect::<Result<Vec<_>, _>>()?;
        self.for_each_group(&indices, 0..self.rows(), |columns| {
            let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
            each(&slices)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis_values(n: usize) -> Vec<f64> {
        (0..n).map(|i| i as f64 / 12_000.0).collect()
    }

    /// Writes a table of three columns across row groups with `write`, and checks what
    /// reads it back: names, units, axis, windows across row groups and at the end, batches,
    /// and that the column chunks are compressed by `compression`.
    fn reads_back_exactly(
        write: fn(&Path, Table<'_>, Vec<(String, String)>),
        compression: Compression,
    ) {
        let n = 3 * ROWS_PER_GROUP + 17;
        let axis = axis_values(n);
        let channels = BTreeMap::from([
            (
                "b".to_string(),
                axis.iter().map(|t| t.sin() * 1e-7).collect(),
            ),
            ("a".to_string(), axis.iter().map(|t| -t).collect::<Vec<_>>()),
        ]);
        let units = BTreeMap::from([("a".to_string(), "m".to_string())]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        let table = Table {
            axis_name: "time_s",
            axis: &axis,
            channels: &channels,
            units: &units,
        };
        write(&path, table, vec![("k".into(), "v".into())]);
        let file = TableFile::open(&path).unwrap();
        let chunks = file.meta.row_groups().iter().flat_map(|g| g.columns());
        assert!(chunks.into_iter().all(|c| c.compression() == compression));
        assert_eq!(file.key_value("k").as_deref(), Some("v"));
        assert_eq!(file.rows(), n);
        assert_eq!(file.names(), ["time_s", "a", "b"]);
        assert_eq!(file.unit("a").as_deref(), Some("m"));
        let a = file.axis("time_s").unwrap();
        assert_eq!((a.count, a.first, a.last), (n, 0.0, axis[n - 1]));
        assert_eq!(a.step, axis[1]);
        let lo = ROWS_PER_GROUP - 5;
        let w = file
            .read_window("time_s", "b", lo..2 * ROWS_PER_GROUP + 3)
            .unwrap();
        assert_eq!(w.first, lo);
        assert_eq!(w.axis, axis[lo..2 * ROWS_PER_GROUP + 3]);
        assert_eq!(w.values, channels["b"][lo..2 * ROWS_PER_GROUP + 3]);
        let end = file.read_window("time_s", "a", n - 2..n + 10).unwrap();
        assert_eq!(end.values, channels["a"][n - 2..]);
        assert!(matches!(
            file.read_window("time_s", "c", 0..1),
            Err(ColumnsError::NoColumn(_))
        ));
        let mut rows = 0;
        file.for_each_batch(&["b".to_string(), "time_s".to_string()], |cols| {
            assert_eq!(cols[1][0], axis[rows]);
            rows += cols[0].len();
            true
        })
        .unwrap();
        assert_eq!(rows, n);
    }

    #[test]
    fn a_window_reads_back_exactly_across_row_groups() {
        fn write(path: &Path, table: Table<'_>, metadata: Vec<(String, String)>) {
            write_file(path, table, metadata).unwrap();
        }
        reads_back_exactly(write, Compression::UNCOMPRESSED);
    }

    #[test]
    fn files_of_earlier_versions_with_zstd_columns_read_back_exactly() {
        fn zstd() -> Compression {
            Compression::ZSTD(parquet::basic::ZstdLevel::try_new(1).unwrap())
        }
        fn write(path: &Path, table: Table<'_>, metadata: Vec<(String, String)>) {
            let file = File::create(path).unwrap();
            write_compressed(table, metadata, Vec::new, file, zstd()).unwrap();
        }
        reads_back_exactly(write, zstd());
    }

    /// Files that the earlier writer (parquet's `ArrowWriter`, until 2026-12-24) left in the
    /// artifact directories: zstd level 1 across three row groups, and uncompressed. Made by
    /// that writer (`server/tests/fixtures/`): 8 202 and 100 rows of `time_s` = i / 8, `x1` =
    /// -i and `accel_phi_3` = i mod 7, the units in Arrow field metadata only.
    #[test]
    fn files_of_the_arrow_writer_read_back_exactly_with_their_units() {
        let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
        for (name, n) in [
            ("arrow-zstd.parquet", 2 * ROWS_PER_GROUP + 10),
            ("arrow-plain.parquet", 100),
        ] {
            let file = TableFile::open(&fixtures.join(name)).unwrap();
            assert_eq!(file.rows(), n, "{name}");
            assert_eq!(file.names(), ["time_s", "accel_phi_3", "x1"], "{name}");
            assert_eq!(file.key_value(UNITS_KEY), None, "{name}");
            assert_eq!(
                file.key_value("rattle.sample_rate_hz").as_deref(),
                Some("8")
            );
            let units = ["time_s", "x1", "accel_phi_3"].map(|c| file.unit(c));
            assert_eq!(
                units,
                [Some("s"), Some("m"), Some("rad/s^2")].map(|u| u.map(String::from))
            );
            let a = file.axis("time_s").unwrap();
            assert_eq!(
                (a.count, a.first, a.last, a.step),
                (n, 0.0, (n - 1) as f64 / 8.0, 0.125)
            );
            let lo = n / 2 - 3;
            let w = file.read_window("time_s", "x1", lo..n).unwrap();
            let expected: Vec<f64> = (lo..n).map(|i| -(i as f64)).collect();
            assert_eq!((w.first, &w.values), (lo, &expected), "{name}");
            let mut rows = 0;
            file.for_each_batch(&["accel_phi_3".to_string()], |cols| {
                assert!(
                    cols[0]
                        .iter()
                        .enumerate()
                        .all(|(k, v)| *v == ((rows + k) % 7) as f64)
                );
                rows += cols[0].len();
                true
            })
            .unwrap();
            assert_eq!(rows, n, "{name}");
        }
    }
}
