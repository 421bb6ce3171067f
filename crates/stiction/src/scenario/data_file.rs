//! Numeric columns of a CSV/TSV file with one header line (or of a Parquet file, or of a
//! MATLAB `.mat` file: `data_mat.rs`): the reader behind `input.type = "data"`, the `[data]`
//! section of fit files and `stiction plot`. Every value must parse and be finite; an error
//! names the field, the line and the column (nothing is dropped silently).

use super::error::SpecError;
use std::path::Path;

/// Largest data file read [bytes]: 512 MiB.
pub const MAX_DATA_BYTES: u64 = 512 << 20;

/// The field delimiter: `","`, `";"`, `"tab"` or `" "`, else from the extension (`.tsv`,
/// `.txt`, `.tab`: tab; otherwise comma). `at` names the field for the error.
pub fn delimiter(given: Option<&str>, path: &Path, at: &str) -> Result<u8, SpecError> {
    Ok(match given {
        Some("tab") | Some("\t") => b'\t',
        Some(",") => b',',
        Some(";") => b';',
        Some(" ") => b' ',
        Some(d) => {
            return Err(SpecError::at(
                at,
                format!("`{d}` is not a delimiter; allowed: \",\", \";\", \"tab\", \" \""),
            ))
        }
        None => match path.extension().and_then(|e| e.to_str()) {
            Some("tsv") | Some("txt") | Some("tab") => b'\t',
            _ => b',',
        },
    })
}

/// Read the columns named in `wanted` — `(field path for errors, column name)` — as `f64`
/// vectors, in that order, together with the number of rows. A `.parquet` file is read
/// through arrow (feature `parquet`; numeric columns of any float or integer width).
pub fn read_columns(
    path: &Path,
    delim: u8,
    wanted: &[(String, String)],
) -> Result<(Vec<Vec<f64>>, usize), SpecError> {
    read(path, delim, wanted, false)
}

/// [`read_columns`] that keeps `NaN`, `inf` and Parquet nulls (as `NaN`) instead of refusing
/// them: for drawing a table whose cells may have no value (`stiction plot`).
pub fn read_columns_with_gaps(
    path: &Path,
    delim: u8,
    wanted: &[(String, String)],
) -> Result<(Vec<Vec<f64>>, usize), SpecError> {
    read(path, delim, wanted, true)
}

fn read(
    path: &Path,
    delim: u8,
    wanted: &[(String, String)],
    gaps: bool,
) -> Result<(Vec<Vec<f64>>, usize), SpecError> {
    // the section's `file` key: `data.columns.f` -> `data.file`, `input.column` -> `input.file`
    let file_at = wanted.first().map_or("file".to_string(), |w| {
        w.0.split_once('.').map_or(w.0.clone(), |(s, _)| format!("{s}.file"))
    });
    if path.extension().and_then(|e| e.to_str()) == Some("parquet") {
        #[cfg(feature = "parquet")]
        return read_parquet(path, wanted, &file_at, gaps);
        #[cfg(not(feature = "parquet"))]
        return Err(SpecError::at(
            file_at,
            format!(
                "{}: reading Parquet needs the `parquet` feature (build with --features parquet)",
                path.display()
            ),
        ));
    }
    let bytes = super::files::read_capped(path, MAX_DATA_BYTES, "a data file")
        .map_err(|e| SpecError::at(file_at.clone(), e.message))?;
    if is_mat(path) {
        return super::data_mat::read(path, &bytes, wanted, &file_at, gaps);
    }
    let mut rdr = csv::ReaderBuilder::new().delimiter(delim).trim(csv::Trim::All).from_reader(&bytes[..]);
    let headers = rdr
        .headers()
        .map_err(|e| {
            SpecError::at(file_at.clone(), format!("{}: cannot read the header: {e}", path.display()))
        })?
        .clone();
    let mut index = Vec::with_capacity(wanted.len());
    for (at, name) in wanted {
        let i = headers.iter().position(|h| header_is(h, name)).ok_or_else(|| {
            SpecError::at(
                at.clone(),
                format!(
                    "no column `{name}` in {}; its columns: {}",
                    path.display(),
                    headers.iter().map(|h| format!("`{h}`")).collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
        index.push(i);
    }
    let mut cols = vec![Vec::new(); wanted.len()];
    let mut rows = 0usize;
    for (r, rec) in rdr.records().enumerate() {
        let line = r + 2; // 1-based, after the header
        let rec = rec
            .map_err(|e| SpecError::at(file_at.clone(), format!("line {line} of {}: {e}", path.display())))?;
        for (k, ((at, name), i)) in wanted.iter().zip(&index).enumerate() {
            let field = rec.get(*i).unwrap_or("");
            let v: f64 = field.parse().map_err(|_| {
                SpecError::at(
                    at.clone(),
                    format!(
                        "line {line} of {}: `{field}` in column `{name}` is not a number",
                        path.display()
                    ),
                )
            })?;
            if !v.is_finite() && !gaps {
                return Err(SpecError::at(
                    at.clone(),
                    format!(
                        "line {line} of {}: column `{name}` holds {v}; every value must be finite \
                         (remove or repair the row: nothing is dropped silently)",
                        path.display()
                    ),
                ));
            }
            cols[k].push(v);
        }
        rows += 1;
    }
    Ok((cols, rows))
}

#[cfg(feature = "parquet")]
fn read_parquet(
    path: &Path,
    wanted: &[(String, String)],
    file_at: &str,
    gaps: bool,
) -> Result<(Vec<Vec<f64>>, usize), SpecError> {
    use arrow_array::cast::AsArray;
    use arrow_array::types::{Float32Type, Float64Type, Int32Type, Int64Type, Int8Type};
    use arrow_array::Array;
    use arrow_schema::DataType;
    let fail = |e: &dyn std::fmt::Display| SpecError::at(file_at, format!("{}: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| fail(&e))?;
    let builder =
        parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| fail(&e))?;
    let schema = builder.schema().clone();
    let mut index = Vec::with_capacity(wanted.len());
    for (at, name) in wanted {
        let i = schema.index_of(name).map_err(|_| {
            SpecError::at(
                at.clone(),
                format!(
                    "no column `{name}` in {}; its columns: {}",
                    path.display(),
                    schema.fields().iter().map(|f| format!("`{}`", f.name())).collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
        index.push(i);
    }
    let mut cols = vec![Vec::new(); wanted.len()];
    let mut rows = 0usize;
    for batch in builder.build().map_err(|e| fail(&e))? {
        let batch = batch.map_err(|e| fail(&e))?;
        for (k, ((at, name), &i)) in wanted.iter().zip(&index).enumerate() {
            let a = batch.column(i);
            let values: Vec<f64> = match a.data_type() {
                DataType::Float64 => {
                    a.as_primitive::<Float64Type>().iter().map(|v| v.unwrap_or(f64::NAN)).collect()
                }
                DataType::Float32 => {
                    a.as_primitive::<Float32Type>().iter().map(|v| v.map_or(f64::NAN, f64::from)).collect()
                }
                DataType::Int64 => {
                    a.as_primitive::<Int64Type>().iter().map(|v| v.map_or(f64::NAN, |v| v as f64)).collect()
                }
                DataType::Int32 => {
                    a.as_primitive::<Int32Type>().iter().map(|v| v.map_or(f64::NAN, f64::from)).collect()
                }
                DataType::Int8 => {
                    a.as_primitive::<Int8Type>().iter().map(|v| v.map_or(f64::NAN, f64::from)).collect()
                }
                other => {
                    return Err(SpecError::at(
                        at.clone(),
                        format!("column `{name}` holds {other}, not numbers"),
                    ))
                }
            };
            if let Some(r) = values.iter().position(|v| !v.is_finite() && !gaps) {
                return Err(SpecError::at(
                    at.clone(),
                    format!(
                        "row {} of {}: column `{name}` holds a null or {}; every value must be finite",
                        rows + r + 1,
                        path.display(),
                        values[r]
                    ),
                ));
            }
            cols[k].extend(values);
        }
        rows += batch.num_rows();
    }
    Ok((cols, rows))
}

/// Whether `path` names a MATLAB file (`.mat`, read by `data_mat.rs`).
pub fn is_mat(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("mat"))
}

/// The column names of a MATLAB file with whether each is real (`stiction plot`'s header).
pub fn mat_columns(path: &Path) -> Result<Vec<(String, bool)>, SpecError> {
    let bytes = super::files::read_capped(path, MAX_DATA_BYTES, "a data file")?;
    super::data_mat::columns(path, &bytes, "file")
}

/// The line (1-based, header = 1) of the first time that does not increase, with the two times.
pub fn first_non_increasing(t: &[f64]) -> Option<(usize, f64, f64)> {
    (1..t.len()).find(|&k| t[k] <= t[k - 1]).map(|k| (k + 2, t[k], t[k - 1]))
}

/// Does the CSV header `h` name the column `name`: `name` itself, or `name [unit]` as
/// stiction writes its own files (so that a run's output reads back as a data input)?
pub fn header_is(h: &str, name: &str) -> bool {
    h == name || h.strip_prefix(name).is_some_and(|rest| rest.starts_with(" [") && rest.ends_with(']'))
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_header_with_a_unit_names_its_column() {
        use super::header_is;
        assert!(header_is("x", "x") && header_is("x [m]", "x") && header_is("f_applied [N]", "f_applied"));
        assert!(!header_is("x2 [m]", "x") && !header_is("xx", "x") && !header_is("x [m", "x"));
    }
}
