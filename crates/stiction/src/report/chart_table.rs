//! The streamed output of a chart: rows go to the CSV (and Parquet) as they come, chunk by
//! chunk, and only what the summary and the heat map need stays in memory — the class counts
//! and one value per grid point (8 bytes a point: a 10^7-point chart held every row, about
//! 4.6 GB, before). Files are written under a temporary name and renamed when complete, so an
//! interrupted sweep or merge leaves no file that looks finished.

use super::{io, ReportError};
use crate::scenario::chart::Chart;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Columns holding counts or class codes, written as integers (`class` 0/1/2, `samples`).
const INTEGER_COLUMNS: [&str; 2] = ["class", "samples"];

/// One CSV row: the index and the integer columns (`integer[k]`) as integers, the values in
/// shortest round-trip form (so a row read back and written again is byte-identical).
pub(super) fn format_row(row: &[f64], integer: &[bool]) -> String {
    let mut s = format!("{}", row[0] as u64);
    for (&v, &int) in row[1..].iter().zip(&integer[1..]) {
        s.push(',');
        super::cells::push_cell(&mut s, v, int);
    }
    s
}

/// `path` + `.partial`: where a file is written until it is complete.
pub(super) fn partial(path: &Path) -> PathBuf {
    let mut p = path.as_os_str().to_owned();
    p.push(".partial");
    PathBuf::from(p)
}

/// What the summary and the plots need of the rows.
pub(super) struct Kept {
    /// Rows written.
    pub rows: usize,
    /// Points settled / bounded / diverged (friction charts).
    pub classes: [usize; 3],
    /// The heat map's value (`class` or `spectral_radius`) per grid point, `NaN` where the
    /// point is not in this file (another shard's); single precision, a colour needs no
    /// more (a 4096² chart keeps 67 MB).
    pub heat: Vec<f32>,
}

/// A chart table being written.
pub(super) struct TableOut {
    csv: (PathBuf, std::io::BufWriter<std::fs::File>),
    #[cfg(feature = "parquet")]
    parquet: Option<(PathBuf, super::parquet_out::ParquetRecorder)>,
    integer: Vec<bool>,
    class_col: Option<usize>,
    heat_col: usize,
    kept: Kept,
}

impl TableOut {
    /// Start `csv` (and `parquet` when given) with the chart's header; `heat` keeps one value
    /// per grid point when plots will be drawn.
    pub fn create(
        chart: &Chart,
        csv: &Path,
        parquet: Option<&Path>,
        heat: bool,
    ) -> Result<Self, ReportError> {
        let columns = chart.columns();
        let tmp = partial(csv);
        let file = std::fs::File::create(&tmp).map_err(io(&tmp))?;
        let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
        writeln!(w, "{}", chart.header().join(",")).map_err(io(&tmp))?;
        #[cfg(feature = "parquet")]
        let parquet = match parquet {
            Some(p) => {
                let mut r = super::parquet_out::ParquetRecorder::create(&partial(p), Default::default())
                    .map_err(io(p))?;
                let units: Vec<&str> = columns.iter().map(|c| crate::scenario::chart::unit(c)).collect();
                let integer: Vec<bool> = columns
                    .iter()
                    .enumerate()
                    .map(|(k, c)| k == 0 || INTEGER_COLUMNS.contains(&c.as_str()))
                    .collect();
                r.begin_columns_with_units(&columns, &units, &integer);
                Some((p.to_path_buf(), r))
            }
            None => None,
        };
        #[cfg(not(feature = "parquet"))]
        if parquet.is_some() {
            return Err(ReportError::Unsupported(
                "this build has no Parquet support: rebuild with `--features parquet`".into(),
            ));
        }
        let find = |name: &str| columns.iter().position(|c| c == name);
        let total = chart.x.values.len() * chart.y.values.len();
        Ok(TableOut {
            csv: (csv.to_path_buf(), w),
            #[cfg(feature = "parquet")]
            parquet,
            integer: columns.iter().map(|c| INTEGER_COLUMNS.contains(&c.as_str())).collect(),
            class_col: chart.friction.then(|| find("class")).flatten(),
            heat_col: find(if chart.friction { "class" } else { "spectral_radius" }).unwrap_or(0),
            kept: Kept {
                rows: 0,
                classes: [0; 3],
                heat: if heat { vec![f32::NAN; total] } else { Vec::new() },
            },
        })
    }

    /// Write one row (`row[0]` is the point index).
    pub fn push(&mut self, row: &[f64]) -> Result<(), ReportError> {
        let (path, w) = &mut self.csv;
        writeln!(w, "{}", format_row(row, &self.integer)).map_err(io(&partial(path)))?;
        #[cfg(feature = "parquet")]
        if let Some((p, r)) = self.parquet.as_mut() {
            r.push_row(row).map_err(io(&partial(p)))?;
        }
        if let Some(c) = self.class_col {
            if let Some(n) = self.kept.classes.get_mut(row[c] as usize).filter(|_| row[c] >= 0.0) {
                *n += 1;
            }
        }
        if let Some(h) = self.kept.heat.get_mut(row[0] as usize) {
            *h = row[self.heat_col] as f32;
        }
        self.kept.rows += 1;
        Ok(())
    }

    /// Flush, rename the files to their names; the files written and what was kept.
    pub fn finish(self) -> Result<(Vec<PathBuf>, Kept), ReportError> {
        let (path, mut w) = self.csv;
        let tmp = partial(&path);
        w.flush().map_err(io(&tmp))?;
        drop(w);
        std::fs::rename(&tmp, &path).map_err(io(&path))?;
        #[cfg_attr(not(feature = "parquet"), allow(unused_mut))]
        let mut files = vec![path];
        #[cfg(feature = "parquet")]
        if let Some((p, r)) = self.parquet {
            r.finish().map_err(io(&partial(&p)))?;
            std::fs::rename(partial(&p), &p).map_err(io(&p))?;
            files.push(p);
        }
        Ok((files, self.kept))
    }
}
