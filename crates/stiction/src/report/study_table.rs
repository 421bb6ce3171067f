//! The streamed table of a study: rows go to the CSV as they come, chunk by chunk, under a
//! temporary name renamed when complete; what the summary and the plots need stays in memory
//! — the failure count, the first failures, and one value per point and metric (8 bytes; a
//! `Row` with its strings held ~200 before). The Parquet table is converted from the finished
//! CSV in row groups (two streaming passes: a column is Float64 when every cell of it is a
//! number, else UTF-8), so it holds exactly the CSV's cells and memory stays bounded.

use super::chart_table::partial;
use super::{io, ReportError};
use crate::experiment::study::{Metric, Row, Study};
use std::path::{Path, PathBuf};

/// Failures listed in the summary (all are counted).
const LISTED_FAILURES: usize = 100;

/// What the summary and the plots need of the rows.
pub(super) struct Kept {
    /// Rows written.
    pub rows: usize,
    /// Rows whose status is not `success`.
    pub failed: usize,
    /// The first failures: index, status, message.
    pub failures: Vec<serde_json::Value>,
    /// Per metric, the value of each row in order (a label as its class number), when kept.
    pub values: Vec<Vec<f64>>,
    /// Per metric, the labels met, in order of first appearance (empty: numeric).
    pub classes: Vec<Vec<String>>,
}

/// One CSV cell of a metric.
pub(super) fn cell(m: &Metric) -> String {
    match m {
        Metric::Num(v) => super::cells::format_cell(*v, false),
        Metric::Text(t) => t.clone(),
    }
}

/// A study table being written.
pub(super) struct StudyOut {
    path: PathBuf,
    w: csv::Writer<std::fs::File>,
    keep: bool,
    kept: Kept,
}

impl StudyOut {
    /// Start `csv` with the study's header; `keep` keeps the metric values for plots.
    pub fn create(study: &Study, csv: &Path, keep: bool) -> Result<Self, ReportError> {
        let tmp = partial(csv);
        let mut w = csv::Writer::from_path(&tmp)
            .map_err(|e| ReportError::Io { path: tmp.display().to_string(), source: e.into() })?;
        w.write_record(study.header())
            .map_err(|e| ReportError::Io { path: tmp.display().to_string(), source: e.into() })?;
        let nm = study.spec.study.metrics.len();
        let kept = Kept {
            rows: 0,
            failed: 0,
            failures: Vec::new(),
            values: vec![Vec::new(); if keep { nm } else { 0 }],
            classes: vec![Vec::new(); nm],
        };
        Ok(StudyOut { path: csv.to_path_buf(), w, keep, kept })
    }

    /// Write one row.
    pub fn push(&mut self, r: &Row) -> Result<(), ReportError> {
        let rec: Vec<String> = std::iter::once(r.index.to_string())
            .chain(r.x.iter().map(|&v| super::cells::format_cell(v, false)))
            .chain(r.metrics.iter().map(cell))
            .chain([r.status.clone()])
            .collect();
        let tmp = partial(&self.path);
        self.w
            .write_record(&rec)
            .map_err(|e| ReportError::Io { path: tmp.display().to_string(), source: e.into() })?;
        let k = &mut self.kept;
        k.rows += 1;
        if r.status != "success" {
            k.failed += 1;
            if k.failures.len() < LISTED_FAILURES {
                k.failures
                    .push(serde_json::json!({ "index": r.index, "status": r.status, "message": r.message }));
            }
        }
        if self.keep {
            for (m, v) in r.metrics.iter().enumerate() {
                let x = match v {
                    Metric::Num(x) => *x,
                    Metric::Text(t) => {
                        let c = &mut k.classes[m];
                        c.iter().position(|c| c == t).unwrap_or_else(|| {
                            c.push(t.clone());
                            c.len() - 1
                        }) as f64
                    }
                };
                k.values[m].push(x);
            }
        }
        Ok(())
    }

    /// Flush, rename the CSV to its name; the file and what was kept.
    pub fn finish(mut self) -> Result<(PathBuf, Kept), ReportError> {
        let tmp = partial(&self.path);
        self.w.flush().map_err(io(&tmp))?;
        drop(self.w);
        std::fs::rename(&tmp, &self.path).map_err(io(&self.path))?;
        Ok((self.path, self.kept))
    }
}

/// Rows per Parquet row group.
#[cfg(feature = "parquet")]
const GROUP: usize = 8192;

/// Convert the finished study CSV to Parquet: bare column names with each column's unit in
/// the field metadata, `index` as Int64, a column of numbers as Float64, any other as UTF-8.
#[cfg(feature = "parquet")]
pub(super) fn csv_to_parquet(study: &Study, csv: &Path, path: &Path) -> Result<PathBuf, ReportError> {
    use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch, StringArray};
    use arrow_schema::{DataType, Field, Schema};
    use std::sync::Arc;
    let bad = |e: String| ReportError::Unsupported(format!("{}: {e}", csv.display()));
    let reader = || csv::Reader::from_path(csv).map_err(|e| bad(e.to_string()));
    let names = study.columns();
    // pass 1: which columns hold only numbers
    let mut numeric = vec![true; names.len()];
    for rec in reader()?.records() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        for (n, c) in numeric.iter_mut().zip(rec.iter()) {
            *n = *n && c.parse::<f64>().is_ok();
        }
    }
    let schema = Arc::new(Schema::new(
        names
            .iter()
            .zip(&numeric)
            .zip(&study.units)
            .enumerate()
            .map(|(k, ((n, &num), u))| {
                let t = match (k, num) {
                    (0, _) => DataType::Int64,
                    (_, true) => DataType::Float64,
                    _ => DataType::Utf8,
                };
                let meta = [("unit".to_string(), if u.is_empty() { "-".into() } else { u.clone() })];
                Field::new(n.as_str(), t, k > 0)
                    .with_metadata(meta.into_iter().collect::<std::collections::HashMap<_, _>>())
            })
            .collect::<Vec<_>>(),
    ));
    let tmp = partial(path);
    let file = std::fs::File::create(&tmp).map_err(io(&tmp))?;
    let pq = |e: parquet::errors::ParquetError| ReportError::Unsupported(format!("{}: {e}", tmp.display()));
    let mut w = parquet::arrow::ArrowWriter::try_new(file, schema.clone(), None).map_err(pq)?;
    let mut cells: Vec<Vec<String>> = vec![Vec::with_capacity(GROUP); names.len()];
    let mut flush = |cells: &mut Vec<Vec<String>>| -> Result<(), ReportError> {
        if cells[0].is_empty() {
            return Ok(());
        }
        let arrays: Vec<ArrayRef> = cells
            .iter_mut()
            .zip(&numeric)
            .enumerate()
            .map(|(k, (c, &num))| {
                let c = std::mem::take(c);
                if k == 0 {
                    Arc::new(Int64Array::from_iter_values(c.iter().map(|s| s.parse().unwrap_or(-1))))
                        as ArrayRef
                } else if num {
                    Arc::new(Float64Array::from_iter_values(c.iter().map(|s| s.parse().unwrap_or(f64::NAN))))
                        as ArrayRef
                } else {
                    Arc::new(StringArray::from(c)) as ArrayRef
                }
            })
            .collect();
        let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| bad(e.to_string()))?;
        w.write(&batch).map_err(pq)
    };
    // pass 2: the row groups
    for rec in reader()?.records() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        for (c, s) in cells.iter_mut().zip(rec.iter()) {
            c.push(s.to_string());
        }
        if cells[0].len() == GROUP {
            flush(&mut cells)?;
        }
    }
    flush(&mut cells)?;
    w.close().map_err(pq)?;
    std::fs::rename(&tmp, path).map_err(io(path))?;
    Ok(path.to_path_buf())
}

#[cfg(not(feature = "parquet"))]
pub(super) fn csv_to_parquet(_: &Study, _: &Path, path: &Path) -> Result<PathBuf, ReportError> {
    Err(ReportError::Unsupported(format!("{}: this build has no Parquet support", path.display())))
}
