//! Measured data for identification: a CSV/TSV file, its column map, unit scales, sign
//! flips, the fitting and validation windows, decimation, and the velocity formed from the
//! position where it is not measured.
//!
//! Nothing is dropped silently: a row that does not parse, a non-finite value or a time that
//! does not increase is an error naming its row and column; decimation reports how many rows
//! it removed ([`Dataset::rows_read`], [`Dataset::rows_kept`]).

use super::differentiate::local_polynomial;
use crate::scenario::{data_file, SpecError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Fewest samples a fitting window may hold.
pub const MIN_SAMPLES: usize = 10;

/// The signals a data file can provide, by their role.
pub const ROLES: [&str; 6] = ["t", "x", "v", "f", "u", "normal"];

/// `[data]`: where the measurement is and how to read it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DataSpec {
    /// The data file, relative to the fit file (CSV or TSV with one header line).
    pub file: String,
    /// Field delimiter: `","`, `";"`, `"tab"` or `" "`; default from the extension (`.tsv`/`.txt`
    /// tab, else comma).
    #[serde(default)]
    pub delimiter: Option<String>,
    /// Column name of each role: `t` (required), `x` position, `v` velocity, `f` friction
    /// force, `u` applied force or control output, `normal` normal load.
    pub columns: BTreeMap<String, String>,
    /// Factor turning each role's file unit into SI (`x = 1e-3` for mm, `f = 1e-6` for µN).
    #[serde(default)]
    pub scale: BTreeMap<String, f64>,
    /// Roles whose sign is flipped (e.g. `["f"]` where the instrument's force convention is
    /// opposite to ours: friction opposes the motion).
    #[serde(default)]
    pub flip: Vec<String>,
    /// Fitting window `[t_start, t_end]` [s].
    pub fit: [f64; 2],
    /// Held-out validation window `[t_start, t_end]` [s].
    #[serde(default)]
    pub validate: Option<[f64; 2]>,
    /// Keep every `decimate`-th row (after the velocity is formed at full rate).
    #[serde(default = "one")]
    pub decimate: usize,
    /// Time simulated before the window starts so that the model's internal states forget
    /// their zero start [s] (prescribed-motion and simulation modes).
    #[serde(default)]
    pub warmup: f64,
    /// The differentiator that forms the velocity from the position.
    #[serde(default)]
    pub velocity: VelocitySpec,
}

fn one() -> usize {
    1
}

/// `[data.velocity]`: the local-polynomial (Savitzky–Golay) differentiator.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VelocitySpec {
    /// Samples in each window (odd, ≥ order + 2).
    pub window: usize,
    /// Polynomial order (1 to 4).
    pub order: usize,
}

impl Default for VelocitySpec {
    fn default() -> Self {
        VelocitySpec { window: 11, order: 2 }
    }
}

/// A loaded measurement, in SI units, decimated.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// Sample times [s].
    pub t: Vec<f64>,
    /// Signals by role (`x`, `v`, `f`, `u`, `normal`), same length as `t`.
    pub signals: BTreeMap<String, Vec<f64>>,
    /// Where the velocity came from: `measured`, or the differentiator used.
    pub velocity_from: String,
    /// Rows in the file (after its header).
    pub rows_read: usize,
    /// Rows kept after decimation.
    pub rows_kept: usize,
    /// Sample indices of the fitting window.
    pub fit: Range<usize>,
    /// Sample indices of the validation window.
    pub validate: Option<Range<usize>>,
    /// The file read.
    pub source: PathBuf,
}

impl Dataset {
    /// The signal of `role`, if the file provides it.
    pub fn get(&self, role: &str) -> Option<&[f64]> {
        self.signals.get(role).map(|v| v.as_slice())
    }
    /// The signal of `role`, or an error naming the column map entry the `mode` needs.
    pub fn need(&self, role: &str, mode: &str) -> Result<&[f64], SpecError> {
        self.get(role).ok_or_else(|| {
            SpecError::at(
                format!("data.columns.{role}"),
                format!("{mode} needs the `{role}` signal; map it to a column of the data file"),
            )
        })
    }
}

impl DataSpec {
    /// Read and check the data file (`base` is the folder of the fit file).
    pub fn load(&self, base: &Path) -> Result<Dataset, SpecError> {
        self.check()?;
        let path = base.join(&self.file);
        let delim = data_file::delimiter(self.delimiter.as_deref(), &path, "data.delimiter")?;
        let wanted: Vec<(String, String)> =
            self.columns.iter().map(|(role, name)| (format!("data.columns.{role}"), name.clone())).collect();
        let (values, rows) = data_file::read_columns(&path, delim, &wanted)?;
        let mut cols: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for ((role, _), mut v) in self.columns.iter().zip(values) {
            let f = self.factor(role);
            v.iter_mut().for_each(|x| *x *= f);
            cols.insert(role.clone(), v);
        }
        if rows == 0 {
            return Err(SpecError::at(
                "data.file",
                format!("{} has a header but no data rows", path.display()),
            ));
        }
        let t = cols.remove("t").unwrap_or_default();
        if let Some((line, tk, prev)) = data_file::first_non_increasing(&t) {
            return Err(SpecError::at(
                "data.columns.t",
                format!(
                    "line {line} of {}: time {tk} does not increase (previous {prev}); times must be strictly increasing",
                    path.display()
                ),
            ));
        }
        let velocity_from = if cols.contains_key("v") {
            "measured".to_string()
        } else if let Some(x) = cols.get("x") {
            let VelocitySpec { window, order } = self.velocity;
            if t.len() < window {
                return Err(SpecError::at(
                    "data.velocity.window",
                    format!("the file has {} rows, fewer than one window of {window}", t.len()),
                ));
            }
            let v = local_polynomial(&t, x, window, order);
            cols.insert("v".into(), v);
            format!(
                "local polynomial (Savitzky-Golay) derivative of x, window {window} samples, order {order}"
            )
        } else {
            "none".to_string()
        };
        let keep = |v: Vec<f64>| v.into_iter().step_by(self.decimate).collect::<Vec<f64>>();
        let t = keep(t);
        let signals: BTreeMap<String, Vec<f64>> = cols.into_iter().map(|(k, v)| (k, keep(v))).collect();
        let fit = window(&t, self.fit, "data.fit")?;
        let validate = self.validate.map(|w| window(&t, w, "data.validate")).transpose()?;
        Ok(Dataset {
            rows_kept: t.len(),
            t,
            signals,
            velocity_from,
            rows_read: rows,
            fit,
            validate,
            source: path,
        })
    }

    fn factor(&self, role: &str) -> f64 {
        let s = self.scale.get(role).copied().unwrap_or(1.0);
        if self.flip.iter().any(|f| f == role) {
            -s
        } else {
            s
        }
    }

    /// The checks that need no file: known roles, a time column, scales, windows, decimation.
    fn check(&self) -> Result<(), SpecError> {
        let known = |r: &str, at: &str| {
            if ROLES.contains(&r) {
                Ok(())
            } else {
                Err(SpecError::at(
                    at.to_string(),
                    format!("unknown signal `{r}`; the roles are {}", ROLES.join(", ")),
                ))
            }
        };
        for r in self.columns.keys() {
            known(r, &format!("data.columns.{r}"))?;
        }
        if !self.columns.contains_key("t") {
            return Err(SpecError::at(
                "data.columns.t",
                "the time column is required: `t = \"<column name>\"`",
            ));
        }
        for (r, s) in &self.scale {
            known(r, &format!("data.scale.{r}"))?;
            if !s.is_finite() || *s == 0.0 {
                return Err(SpecError::at(
                    format!("data.scale.{r}"),
                    format!("value {s} is out of range: a finite nonzero factor (use `flip` for the sign)"),
                ));
            }
        }
        for r in &self.flip {
            known(r, "data.flip")?;
        }
        if self.decimate == 0 {
            return Err(SpecError::at(
                "data.decimate",
                "value 0 is out of range: allowed integers in [1, inf)",
            ));
        }
        if !(self.warmup.is_finite() && self.warmup >= 0.0) {
            return Err(SpecError::at(
                "data.warmup",
                format!("value {} is out of range: allowed [0, inf) s", self.warmup),
            ));
        }
        let VelocitySpec { window, order } = self.velocity;
        if !(1..=4).contains(&order) {
            return Err(SpecError::at(
                "data.velocity.order",
                format!("value {order} is out of range: allowed integers in [1, 4]"),
            ));
        }
        if window % 2 == 0 || window < order + 2 {
            return Err(SpecError::at(
                "data.velocity.window",
                format!(
                    "value {window} is out of range: an odd number of samples >= order + 2 = {}",
                    order + 2
                ),
            ));
        }
        Ok(())
    }
}

/// The indices of the samples in `[a, b]`, with at least [`MIN_SAMPLES`].
fn window(t: &[f64], [a, b]: [f64; 2], at: &str) -> Result<Range<usize>, SpecError> {
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(SpecError::at(
            at,
            format!("[{a}, {b}] is not a window: need finite t_start < t_end [s]"),
        ));
    }
    let (t0, t1) = (t.first().copied().unwrap_or(f64::NAN), t.last().copied().unwrap_or(f64::NAN));
    let lo = t.partition_point(|&s| s < a);
    let hi = t.partition_point(|&s| s <= b);
    let n = hi.saturating_sub(lo);
    if n < MIN_SAMPLES {
        return Err(SpecError::at(
            at,
            format!(
                "[{a}, {b}] s holds {n} samples (the data spans [{t0}, {t1}] s); at least {MIN_SAMPLES} are needed"
            ),
        ));
    }
    Ok(lo..hi)
}
