//! MATLAB `.mat` files (level 5: MATLAB's `-v6` and its default `-v7`, compressed or not) as
//! data files: a numeric variable is a column — a vector (`n × 1` or `1 × n`) by its name,
//! a column of a matrix by `name(:,k)` (1-based, as MATLAB writes it). Every integer and float
//! class is read as `f64` (the format: `mat5.rs`). Char, cell, struct and sparse variables are
//! not columns, and a v7.3 file (HDF5) is refused with how to save it instead.
//!
//! Why these rules: a measurement saved from MATLAB holds its signals as column vectors
//! (`t`, `qm`, `vir` of the EMPS benchmark) or as the columns of one matrix; naming them as
//! MATLAB indexes them leaves nothing to guess, and vectors of different lengths, a complex
//! or a missing variable are errors that name it.

use super::error::SpecError;
use super::mat5::{Class, Variable};
use std::path::Path;

/// A `name(:,k)` column reference: the variable and the 0-based column, or the plain name.
fn reference(name: &str) -> (&str, Option<usize>) {
    let parsed = name.strip_suffix(')').and_then(|s| s.split_once("(:,")).and_then(|(v, k)| {
        let k: usize = k.trim().parse().ok()?;
        (k >= 1).then_some((v.trim(), k - 1))
    });
    match parsed {
        Some((v, k)) => (v, Some(k)),
        None => (name, None),
    }
}

/// The variables of a parsed file, or the error: not readable, v7.3, not a MAT file.
fn parse(path: &Path, bytes: &[u8], file_at: &str) -> Result<Vec<Variable>, SpecError> {
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(116)]);
    if head.starts_with("MATLAB 7.3") {
        return Err(SpecError::at(
            file_at,
            format!(
                "{} is a MAT file of version 7.3 (HDF5), which is not read here: save it with \
                 `save(file, ..., '-v7')` (or -v6) in MATLAB, or `scipy.io.savemat` in Python",
                path.display()
            ),
        ));
    }
    super::mat5::read(bytes).map_err(|e| {
        SpecError::at(file_at, format!("{} is not a readable MAT file (level 5): {e}", path.display()))
    })
}

/// A variable's values, or what it is instead of real numbers.
fn values(a: &Variable) -> Result<&[f64], String> {
    match a.class {
        Class::Other(c) => Err(format!("a {c} array")),
        Class::Numeric(_) if a.complex => Err("complex".to_string()),
        Class::Numeric(_) => Ok(&a.real),
    }
}

/// The column names a file offers: each vector by its name, each matrix's columns as
/// `name(:,k)`; with whether each is real (complex ones are listed, and refused when read).
pub fn columns(path: &Path, bytes: &[u8], file_at: &str) -> Result<Vec<(String, bool)>, SpecError> {
    let mut out = Vec::new();
    for a in parse(path, bytes, file_at)? {
        let ok = values(&a).is_ok();
        match a.dims.as_slice() {
            [r, c] if *r > 1 && *c > 1 => out.extend((1..=*c).map(|k| (format!("{}(:,{k})", a.name), ok))),
            _ => out.push((a.name.clone(), ok)),
        }
    }
    Ok(out)
}

/// Read the columns named in `wanted` — `(field path for errors, column name)` — and the
/// number of rows; `gaps`: keep `NaN` and `inf` (else an error naming the row).
pub fn read(
    path: &Path,
    bytes: &[u8],
    wanted: &[(String, String)],
    file_at: &str,
    gaps: bool,
) -> Result<(Vec<Vec<f64>>, usize), SpecError> {
    let m = parse(path, bytes, file_at)?;
    let listing = || {
        let names: Vec<String> = m
            .iter()
            .map(|a| {
                let dims: Vec<String> = a.dims.iter().map(usize::to_string).collect();
                let kind = match a.class {
                    Class::Numeric(c) => c,
                    Class::Other(c) => c,
                };
                format!("`{}` ({} {kind})", a.name, dims.join(" x "))
            })
            .collect();
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        }
    };
    let mut cols: Vec<Vec<f64>> = Vec::with_capacity(wanted.len());
    let mut first: Option<(usize, &str)> = None;
    for (at, name) in wanted {
        let (var, column) = reference(name);
        let a = m.iter().find(|a| a.name == var).ok_or_else(|| {
            SpecError::at(
                at.clone(),
                format!("no variable `{var}` in {}; its variables: {}", path.display(), listing()),
            )
        })?;
        let v = values(a).map_err(|why| {
            SpecError::at(
                at.clone(),
                format!("variable `{var}` of {} is {why}, not real numbers", path.display()),
            )
        })?;
        let (rows, ncols) = match a.dims.as_slice() {
            [r, c] => (*r, *c),
            dims => {
                let d: Vec<String> = dims.iter().map(usize::to_string).collect();
                return Err(SpecError::at(
                    at.clone(),
                    format!(
                        "variable `{var}` of {} has {} dimensions ({}): not a column",
                        path.display(),
                        dims.len(),
                        d.join(" x ")
                    ),
                ));
            }
        };
        let col = match column {
            // a vector, either way round
            None if rows == 1 || ncols == 1 => v.to_vec(),
            None => {
                return Err(SpecError::at(
                    at.clone(),
                    format!(
                        "variable `{var}` of {} is a {rows} x {ncols} matrix: name one of its columns, \
                         `{var}(:,1)` … `{var}(:,{ncols})`",
                        path.display()
                    ),
                ))
            }
            Some(k) if k < ncols => v[k * rows..(k + 1) * rows].to_vec(),
            Some(k) => {
                return Err(SpecError::at(
                    at.clone(),
                    format!(
                        "`{name}`: variable `{var}` of {} has {ncols} columns, not {}",
                        path.display(),
                        k + 1
                    ),
                ))
            }
        };
        match first {
            None => first = Some((col.len(), name)),
            Some((n, other)) if n != col.len() => {
                return Err(SpecError::at(
                    at.clone(),
                    format!(
                        "`{name}` of {} has {} values and `{other}` {n}: the columns of a data file \
                         must have the same length",
                        path.display(),
                        col.len()
                    ),
                ))
            }
            Some(_) => {}
        }
        if let Some(r) = col.iter().position(|v| !v.is_finite()).filter(|_| !gaps) {
            return Err(SpecError::at(
                at.clone(),
                format!(
                    "row {} of {}: `{name}` holds {}; every value must be finite (nothing is dropped silently)",
                    r + 1,
                    path.display(),
                    col[r]
                ),
            ));
        }
        cols.push(col);
    }
    let n = first.map_or(0, |(n, _)| n);
    Ok((cols, n))
}

#[cfg(test)]
mod tests {
    use super::reference;

    #[test]
    fn a_column_reference_is_matlabs() {
        assert_eq!(reference("M(:,2)"), ("M", Some(1)));
        assert_eq!(reference("q_s(:, 10)"), ("q_s", Some(9)));
        assert_eq!(reference("qm"), ("qm", None));
        // not a column reference: the name as written (and then not found)
        assert_eq!(reference("M(:,0)"), ("M(:,0)", None));
        assert_eq!(reference("M(2,:)"), ("M(2,:)", None));
    }
}
