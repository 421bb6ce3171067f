//! Parquet output (feature `parquet`): samples are buffered in row groups of 8192 rows and
//! written through arrow's `ArrowWriter`, so memory stays bounded on long runs. Columns are
//! `Float64` (mode codes `Int8`), named by the bare column name (`x`) with the unit and a
//! description in each field's metadata (`unit`, `description`); pandas and polars read the
//! file directly.

use crate::core::units::{describe, is_code, unit_of, UnitSystem};
use crate::sim::{Flow, Recorder};
use arrow_array::{ArrayRef, Float64Array, Int64Array, Int8Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use std::fs::File;
use std::path::Path;
use std::sync::Arc;

const BATCH: usize = 8192;

/// How a column is written.
#[derive(Debug, Clone, Copy)]
enum Kind {
    /// `Float64`.
    Float,
    /// A mode or side flag (−1..2): `Int8`.
    Code,
    /// A count, an index or a class code: `Int64`.
    Count,
}

/// Streams samples to a Parquet file.
pub struct ParquetRecorder {
    file: Option<File>,
    writer: Option<ArrowWriter<File>>,
    schema: Option<Arc<Schema>>,
    columns: Vec<Vec<f64>>,
    units: UnitSystem,
    /// Per column: how it is written.
    kind: Vec<Kind>,
    error: Option<std::io::Error>,
}

fn io_err(e: impl std::fmt::Display) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

impl ParquetRecorder {
    /// Create the file at `path`.
    pub fn create(path: &Path, units: UnitSystem) -> std::io::Result<Self> {
        Ok(ParquetRecorder {
            file: Some(File::create(path)?),
            writer: None,
            schema: None,
            columns: Vec::new(),
            units,
            kind: Vec::new(),
            error: None,
        })
    }

    fn flush_batch(&mut self) -> std::io::Result<()> {
        let (Some(w), Some(schema)) = (self.writer.as_mut(), self.schema.as_ref()) else { return Ok(()) };
        if self.columns.first().is_none_or(|c| c.is_empty()) {
            return Ok(());
        }
        let arrays: Vec<ArrayRef> = self
            .columns
            .iter_mut()
            .zip(&self.kind)
            .map(|(c, kind)| {
                let c = std::mem::take(c);
                // a value that is not an integer of the type (NaN after a numerical failure)
                // is written as null, not cast
                match kind {
                    Kind::Code => {
                        let ok = |v: f64| v.fract() == 0.0 && (-128.0..=127.0).contains(&v);
                        Arc::new(Int8Array::from(
                            c.iter().map(|&v| ok(v).then_some(v as i8)).collect::<Vec<_>>(),
                        )) as ArrayRef
                    }
                    Kind::Count => {
                        let ok = |v: f64| v.fract() == 0.0 && v.abs() < 9.0e15;
                        Arc::new(Int64Array::from(
                            c.iter().map(|&v| ok(v).then_some(v as i64)).collect::<Vec<_>>(),
                        ))
                    }
                    Kind::Float => Arc::new(Float64Array::from(c)),
                }
            })
            .collect();
        let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(io_err)?;
        w.write(&batch).map_err(io_err)
    }

    /// Write the last rows and the footer.
    pub fn finish(mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.flush_batch()?;
        if let Some(w) = self.writer.take() {
            w.close().map_err(io_err)?;
        }
        Ok(())
    }
}

impl ParquetRecorder {
    /// Start the file with these columns (a chart's table; a run's are `t`, states, outputs).
    pub fn begin_columns<S: AsRef<str>>(&mut self, names: &[S]) {
        let units: Vec<&str> = names.iter().map(|n| unit_of(n.as_ref(), self.units)).collect();
        self.begin_columns_with_units(names, &units, &vec![false; names.len()]);
    }

    /// [`begin_columns`](Self::begin_columns) with the unit of each column given, and which
    /// columns hold integers (counts, indices, class codes: written as `Int64`).
    pub fn begin_columns_with_units<S: AsRef<str>>(&mut self, names: &[S], units: &[&str], integer: &[bool]) {
        let names: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
        self.kind = names
            .iter()
            .zip(integer)
            .map(|(n, &int)| match (is_code(n), int) {
                (true, _) => Kind::Code,
                (false, true) => Kind::Count,
                _ => Kind::Float,
            })
            .collect();
        let schema = Arc::new(Schema::new(
            names
                .iter()
                .zip(&self.kind)
                .zip(units)
                .map(|((n, kind), unit)| {
                    let meta = [("unit", *unit), ("description", describe(n))]
                        .map(|(k, v)| (k.to_string(), v.to_string()));
                    let (t, null) = match kind {
                        Kind::Code => (DataType::Int8, true),
                        Kind::Count => (DataType::Int64, true),
                        Kind::Float => (DataType::Float64, false),
                    };
                    Field::new(*n, t, null)
                        .with_metadata(meta.into_iter().collect::<std::collections::HashMap<_, _>>())
                })
                .collect::<Vec<_>>(),
        ));
        self.columns = vec![Vec::with_capacity(BATCH); names.len()];
        match self.file.take().map(|f| ArrowWriter::try_new(f, schema.clone(), None)) {
            Some(Ok(w)) => {
                self.writer = Some(w);
                self.schema = Some(schema);
            }
            Some(Err(e)) => self.error = Some(io_err(e)),
            None => {}
        }
    }

    /// Append one row (one value per column, in order).
    pub fn push_row(&mut self, row: &[f64]) -> std::io::Result<()> {
        self.push_values(row.iter().copied())
    }

    fn push_values(&mut self, row: impl Iterator<Item = f64>) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        for (c, v) in self.columns.iter_mut().zip(row) {
            c.push(v);
        }
        if self.columns.first().is_some_and(|c| c.len() >= BATCH) {
            self.flush_batch()?;
        }
        Ok(())
    }
}

impl Recorder for ParquetRecorder {
    fn begin(&mut self, s: &[String], o: &[String]) {
        self.begin_columns(&crate::sim::column_names(s, o));
    }
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow {
        if self.error.is_some() {
            return Flow::Stop;
        }
        match self.push_values(std::iter::once(t).chain(x.iter().copied()).chain(y.iter().copied())) {
            Ok(()) => Flow::Continue,
            Err(e) => {
                self.error = Some(e);
                Flow::Stop
            }
        }
    }
}

/// Write a whole table of `f64` columns to a Parquet file in one row group (small tables:
/// test fixtures, data files; the sweeps stream instead).
pub fn write_table(path: &Path, names: &[String], columns: Vec<Vec<f64>>) -> std::io::Result<()> {
    let schema = Arc::new(Schema::new(
        names.iter().map(|n| Field::new(n.as_str(), DataType::Float64, true)).collect::<Vec<_>>(),
    ));
    let arrays: Vec<ArrayRef> =
        columns.into_iter().map(|c| Arc::new(Float64Array::from(c)) as ArrayRef).collect();
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(io_err)?;
    let mut w = ArrowWriter::try_new(File::create(path)?, schema, None).map_err(io_err)?;
    w.write(&batch).map_err(io_err)?;
    w.close().map_err(io_err)?;
    Ok(())
}
