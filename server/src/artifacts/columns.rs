//! Tables of float columns as Apache Parquet files: written once per run, read back by
//! column and row range (a channel window decodes only that column's row groups), and
//! streamed row group by row group (CSV export) in bounded memory.
//!
//! Layout of a file: the axis column first (`time_s` or `frequency_hz`), then one `DOUBLE`
//! column per channel in name order, every column required (no nulls); each field carries
//! its unit in the Arrow field metadata (`unit`), the file its `rattle.*` key-value metadata.
//! Row groups of [`ROWS_PER_GROUP`] rows; plain encoding (readable by every Parquet reader,
//! MATLAB's included), **uncompressed**: the doubles of a chaotic response hardly compress
//! (zstd level 1 made the reference run's time histories 6 % smaller and took about half
//! of the writing, which is on the path from a finished run to its result;
//! `docs/performance.md`, "Writing each format"). Files written by earlier versions, zstd
//! level 1, are read as before (the reader keeps the codec).

use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::{
    ArrowReaderMetadata, ArrowReaderOptions, ParquetRecordBatchReaderBuilder, RowSelection,
    RowSelector,
};
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::Write;
use std::ops::Range;
use std::path::Path;
use std::sync::Arc;

/// Rows per row group: the unit a window read decodes (4096 doubles = 32 kB per column).
pub const ROWS_PER_GROUP: usize = 4096;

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
    Parquet(#[from] parquet::errors::ParquetError),
    /// Arrow refused the columns.
    #[error("{0}")]
    Arrow(#[from] arrow_schema::ArrowError),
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
    /// Unit of the axis.
    pub axis_unit: &'a str,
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
    let field = |name: &str, unit: &str| {
        Field::new(name, DataType::Float64, false)
            .with_metadata(HashMap::from([("unit".to_string(), unit.to_string())]))
    };
    let mut fields = vec![field(table.axis_name, table.axis_unit)];
    fields.extend(
        table
            .channels
            .keys()
            .map(|name| field(name, table.units.get(name).map_or("", String::as_str))),
    );
    let schema = Arc::new(Schema::new(fields));
    let props = WriterProperties::builder()
        .set_compression(compression)
        .set_dictionary_enabled(false)
        .set_max_row_group_row_count(Some(ROWS_PER_GROUP))
        .set_key_value_metadata(Some(
            metadata
                .into_iter()
                .map(|(k, v)| KeyValue::new(k, v))
                .collect(),
        ))
        .build();
    let mut writer = ArrowWriter::try_new(out, schema.clone(), Some(props))?;
    // One row group at a time: only its encoded pages are buffered.
    let rows = table.axis.len();
    let mut start = 0;
    while start < rows {
        let end = (start + ROWS_PER_GROUP).min(rows);
        let mut columns: Vec<ArrayRef> = vec![Arc::new(Float64Array::from(
            table.axis[start..end].to_vec(),
        ))];
        columns.extend(
            table
                .channels
                .values()
                .map(|v| Arc::new(Float64Array::from(v[start..end].to_vec())) as ArrayRef),
        );
        writer.write(&RecordBatch::try_new(schema.clone(), columns)?)?;
        writer.flush()?;
        start = end;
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
    meta: ArrowReaderMetadata,
}

impl TableFile {
    /// Opens the table at `path` and reads its footer.
    pub fn open(path: &Path) -> Result<TableFile, ColumnsError> {
        let meta = ArrowReaderMetadata::load(&File::open(path)?, ArrowReaderOptions::default())?;
        Ok(TableFile {
            path: path.to_path_buf(),
            meta,
        })
    }

    fn builder(&self) -> Result<ParquetRecordBatchReaderBuilder<File>, ColumnsError> {
        Ok(ParquetRecordBatchReaderBuilder::new_with_metadata(
            File::open(&self.path)?,
            self.meta.clone(),
        ))
    }

    /// A key-value entry of the file metadata (`rattle.sample_rate_hz`).
    pub fn key_value(&self, key: &str) -> Option<String> {
        self.meta
            .metadata()
            .file_metadata()
            .key_value_metadata()?
            .iter()
            .find(|kv| kv.key == key)
            .and_then(|kv| kv.value.clone())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.meta.metadata().file_metadata().num_rows().max(0) as usize
    }

    /// The column names, in file order (the axis first).
    pub fn names(&self) -> Vec<String> {
        self.meta
            .schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect()
    }

    /// The unit of `column` (from its field metadata).
    pub fn unit(&self, column: &str) -> Option<String> {
        let schema = self.meta.schema();
        let field = schema.field_with_name(column).ok()?;
        field.metadata().get("unit").cloned()
    }

    fn index_of(&self, name: &str) -> Result<usize, ColumnsError> {
        self.meta
            .schema()
            .index_of(name)
            .map_err(|_| ColumnsError::NoColumn(name.to_string()))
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
        let total = self.rows();
        let (lo, hi) = (rows.start.min(total), rows.end.min(total));
        let (ia, ic) = (self.index_of(axis)?, self.index_of(column)?);
        if lo >= hi {
            return Ok(());
        }
        // The row groups holding [lo, hi), and the rows wanted inside them.
        let mut groups = Vec::new();
        let mut group_start = 0;
        let mut first_start = None;
        for (g, rg) in self.meta.metadata().row_groups().iter().enumerate() {
            let n = rg.num_rows().max(0) as usize;
            if group_start < hi && group_start + n > lo {
                groups.push(g);
                first_start.get_or_insert(group_start);
            }
            group_start += n;
        }
        let skip = lo - first_start.unwrap_or(lo);
        let selection =
            RowSelection::from(vec![RowSelector::skip(skip), RowSelector::select(hi - lo)]);
        let builder = self.builder()?;
        let mask = ProjectionMask::roots(builder.parquet_schema(), [ia, ic]);
        let reader = builder
            .with_projection(mask)
            .with_row_groups(groups)
            .with_row_selection(selection)
            .with_batch_size(ROWS_PER_GROUP)
            .build()?;
        // Projected columns come in file order.
        let (pa, pc) = match ia.cmp(&ic) {
            std::cmp::Ordering::Equal => (0, 0),
            std::cmp::Ordering::Less => (0, 1),
            std::cmp::Ordering::Greater => (1, 0),
        };
        for batch in reader {
            let batch = batch?;
            each(
                floats(batch.column(pa))?.values(),
                floats(batch.column(pc))?.values(),
            );
        }
        Ok(())
    }

    /// Calls `each` with consecutive batches (about [`ROWS_PER_GROUP`] rows) of the columns
    /// `names` (in that order); stops early when `each` returns false.
    pub fn for_each_batch(
        &self,
        names: &[String],
        mut each: impl FnMut(&[&[f64]]) -> bool,
    ) -> Result<(), ColumnsError> {
        let indices = names
            .iter()
            .map(|n| self.index_of(n))
            .collect::<Result<Vec<_>, _>>()?;
        let builder = self.builder()?;
        let mask = ProjectionMask::roots(builder.parquet_schema(), indices.iter().copied());
        let reader = builder
            .with_projection(mask)
            .with_batch_size(ROWS_PER_GROUP)
            .build()?;
        for batch in reader {
            let batch = batch?;
            let columns = names
                .iter()
                .map(|n| {
                    let array = batch
                        .column_by_name(n)
                        .ok_or_else(|| ColumnsError::NoColumn(n.clone()))?;
                    Ok(floats(array)?.values().as_ref())
                })
                .collect::<Result<Vec<&[f64]>, ColumnsError>>()?;
            if !each(&columns) {
                break;
            }
        }
        Ok(())
    }
}

fn floats(array: &ArrayRef) -> Result<&Float64Array, ColumnsError> {
    array
        .as_any()
        .downcast_ref::<Float64Array>()
        .ok_or_else(|| {
            ColumnsError::Arrow(arrow_schema::ArrowError::CastError(format!(
                "expected DOUBLE, found {}",
                array.data_type()
            )))
        })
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
            axis_unit: "s",
        };
        write(&path, table, vec![("k".into(), "v".into())]);
        let file = TableFile::open(&path).unwrap();
        let chunks = file
            .meta
            .metadata()
            .row_groups()
            .iter()
            .flat_map(|g| g.columns());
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
}
