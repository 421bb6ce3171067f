//! `stiction plot DATA`: draw columns of a saved CSV/TSV (or Parquet) file — a run's output,
//! a study's table, a measurement — without writing an experiment. Columns are named as in
//! the header; a run's `x [m]` is found as `x` too. Long monotone series are decimated by the
//! same per-slot minimum/maximum as a run's own plots, so extremes stay in the picture.

use super::recorders::PlotBuffer;
use super::{plot, ReportError};
use crate::scenario::data_file::{delimiter, header_is, read_columns_with_gaps};
use crate::sim::Recorder;
use std::path::{Path, PathBuf};

/// What to draw.
#[derive(Debug, Clone, Default)]
pub struct Replot {
    /// Horizontal column (default: the first column).
    pub x: Option<String>,
    /// Panels: each entry a column, or several separated by commas drawn in one panel
    /// (default: every other numeric column, one panel each, at most [`MAX_PANELS`]).
    pub y: Vec<String>,
    /// Logarithmic horizontal axis.
    pub logx: bool,
    /// Logarithmic vertical axes.
    pub logy: bool,
    /// The figure (`.png` or `.svg`; default `<DATA stem>-plot.png` beside the data).
    pub out: Option<PathBuf>,
}

/// At most this many panels when `y` is not given.
pub const MAX_PANELS: usize = 8;

/// Rows above which a monotone series is decimated (per-slot min/max over 4000 slots).
const DECIMATE_ABOVE: usize = 20_000;

/// The columns of one `--y` panel: split at the commas outside parentheses, so that a MATLAB
/// column `M(:,2)` stays one name.
fn panel_columns(y: &str) -> Vec<&str> {
    let (mut out, mut depth, mut start) = (Vec::new(), 0i32, 0);
    for (i, ch) in y.char_indices() {
        match ch {
            '(' => depth += 1,
            ')' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&y[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&y[start..]);
    out
}

fn refuse(m: String) -> ReportError {
    ReportError::Unsupported(m)
}

/// The header of `path` (CSV/TSV first line, the Parquet schema, or a MATLAB file's columns)
/// and, for CSV, which columns hold a number in the first data row.
fn header(path: &Path, delim: u8) -> Result<(Vec<String>, Vec<bool>), ReportError> {
    if crate::scenario::data_file::is_mat(path) {
        let cols = crate::scenario::data_file::mat_columns(path).map_err(|e| refuse(e.message))?;
        return Ok(cols.into_iter().unzip());
    }
    if path.extension().and_then(|e| e.to_str()) == Some("parquet") {
        #[cfg(feature = "parquet")]
        {
            let file = std::fs::File::open(path).map_err(|e| refuse(format!("{}: {e}", path.display())))?;
            let b = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
                .map_err(|e| refuse(format!("{}: {e}", path.display())))?;
            let fields = b.schema().fields().clone();
            let names = fields.iter().map(|f| f.name().clone()).collect();
            let numeric = fields.iter().map(|f| f.data_type().is_numeric()).collect();
            return Ok((names, numeric));
        }
        #[cfg(not(feature = "parquet"))]
        return Err(refuse(format!("{}: reading Parquet needs the `parquet` feature", path.display())));
    }
    let file = std::fs::File::open(path).map_err(|e| refuse(format!("{}: {e}", path.display())))?;
    let mut rd = csv::ReaderBuilder::new().delimiter(delim).trim(csv::Trim::All).from_reader(file);
    let names: Vec<String> = rd
        .headers()
        .map_err(|e| refuse(format!("{}: cannot read the header: {e}", path.display())))?
        .iter()
        .map(String::from)
        .collect();
    let first = rd.records().next().transpose().map_err(|e| refuse(format!("{}: {e}", path.display())))?;
    let numeric = names
        .iter()
        .enumerate()
        .map(|(i, _)| first.as_ref().and_then(|r| r.get(i)).is_some_and(|v| v.parse::<f64>().is_ok()))
        .collect();
    Ok((names, numeric))
}

/// The header entry naming `wanted` (`x` finds `x [m]`), or an error naming `option`.
fn find<'a>(names: &'a [String], wanted: &str, option: &str) -> Result<&'a str, ReportError> {
    names.iter().find(|h| header_is(h, wanted.trim())).map(String::as_str).ok_or_else(|| {
        refuse(format!(
            "{option} {wanted}: no such column; columns: {}{}",
            names.join(", "),
            // suggested by the bare name (`t` for `t [s]`)
            crate::scenario::error::did_you_mean(
                wanted,
                names.iter().map(|n| n.split_once(" [").map_or(n.as_str(), |(b, _)| b))
            )
        ))
    })
}

/// Draw the figure; returns its path.
pub fn write(data: &Path, r: &Replot) -> Result<PathBuf, ReportError> {
    let delim = delimiter(None, data, "DATA").map_err(|e| refuse(e.message))?;
    let (names, numeric) = header(data, delim)?;
    if names.is_empty() {
        return Err(refuse(format!("{}: no columns", data.display())));
    }
    let x = match &r.x {
        Some(x) => find(&names, x, "--x")?.to_string(),
        None => names[0].clone(),
    };
    let panels: Vec<Vec<String>> = if r.y.is_empty() {
        names
            .iter()
            .zip(&numeric)
            .filter(|(n, &num)| num && **n != x)
            .map(|(n, _)| vec![n.clone()])
            .take(MAX_PANELS)
            .collect()
    } else {
        r.y.iter()
            .map(|y| {
                panel_columns(y)
                    .into_iter()
                    .map(|c| find(&names, c, "--y").map(String::from))
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<_, _>>()?
    };
    if panels.is_empty() {
        return Err(refuse(format!(
            "{}: no numeric column besides `{x}` to draw (give --y)",
            data.display()
        )));
    }
    // every column once, x first
    let mut cols: Vec<String> = vec![x.clone()];
    for c in panels.iter().flatten() {
        if !cols.contains(c) {
            cols.push(c.clone());
        }
    }
    let wanted: Vec<(String, String)> = cols.iter().map(|c| (format!("column `{c}`"), c.clone())).collect();
    let (values, rows) = read_columns_with_gaps(data, delim, &wanted).map_err(|e| refuse(e.message))?;
    if rows == 0 {
        return Err(refuse(format!("{}: a header and no rows: nothing to draw", data.display())));
    }
    let monotone = values[0].windows(2).all(|w| w[1] >= w[0]);
    let (values, note) = if rows > DECIMATE_ABOVE && monotone && !r.logx {
        let mut b = PlotBuffer::new(values[0][0], values[0][rows - 1], 4000);
        b.begin(&cols[1..], &[]);
        let mut row = vec![0.0; cols.len() - 1];
        for k in 0..rows {
            for (j, v) in row.iter_mut().enumerate() {
                *v = values[j + 1][k];
            }
            b.sample(values[0][k], &row, &[]);
        }
        b.finish();
        (b.columns, format!(" ({rows} rows; per-slot min/max shown)"))
    } else {
        (values, String::new())
    };
    let col = |c: &str| values[cols.iter().position(|n| n == c).unwrap_or(0)].as_slice();
    let drawn: Vec<plot::Panel> = panels
        .iter()
        .map(|p| {
            let series = p.iter().map(|c| plot::Series { label: c.clone(), x: col(&x), y: col(c) }).collect();
            plot::Panel { logy: r.logy, ..plot::Panel::new(p.join(", "), series) }
        })
        .collect();
    let out = r.out.clone().unwrap_or_else(|| {
        let stem = data.file_stem().and_then(|s| s.to_str()).unwrap_or("data");
        data.with_file_name(format!("{stem}-plot.png"))
    });
    if !matches!(out.extension().and_then(|e| e.to_str()), Some("png") | Some("svg")) {
        return Err(refuse(format!("--out {}: the figure must end in .png or .svg", out.display())));
    }
    let title = format!("{}{note}", data.file_name().and_then(|s| s.to_str()).unwrap_or(""));
    let layout = plot::Layout { logx: r.logx, height: (x != names[0] && drawn.len() == 1).then_some(640) };
    plot::panels_with(&out, &title, &x, &drawn, &layout)
        .map_err(|message| ReportError::Plot { path: out.display().to_string(), message })?;
    Ok(out)
}
