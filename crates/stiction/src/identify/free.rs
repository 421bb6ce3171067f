//! The free parameters of a fit: which paths, their start values, bounds and coordinates,
//! resolved against the parameter table of the model (or experiment) they belong to.

use super::lm::Coordinate;
use super::spec::ModelSpec;
use crate::core::ParamSpec;
use crate::scenario::SpecError;

/// The resolved free parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Free {
    /// Paths, e.g. `friction.sigma0`.
    pub paths: Vec<String>,
    /// Units.
    pub units: Vec<&'static str>,
    /// Start values.
    pub start: Vec<f64>,
    /// Bounds and coordinates.
    pub coords: Vec<Coordinate>,
    /// Index of each free path in the table it was resolved against.
    pub index: Vec<usize>,
}

/// Resolve `m`'s free list against `table` (`(path, spec, value)` rows). `default_free`
/// names the paths freed when the model lists none.
pub fn resolve(
    m: &ModelSpec,
    at: &str,
    table: &[(String, ParamSpec, f64)],
    default_free: &[String],
) -> Result<Free, SpecError> {
    let paths: Vec<String> = if m.free.is_empty() { default_free.to_vec() } else { m.free.clone() };
    if paths.is_empty() {
        return Err(SpecError::at(
            format!("{at}.free"),
            "no parameter is free: list paths, e.g. [\"friction.fc\"]",
        ));
    }
    let known = || table.iter().map(|r| r.0.as_str()).collect::<Vec<_>>().join(", ");
    let find = |p: &str, key: &str| {
        table.iter().position(|r| r.0 == p).ok_or_else(|| {
            SpecError::at(
                format!("{at}.{key}"),
                format!("`{p}` is not a numeric parameter here; these are: {}", known()),
            )
        })
    };
    for (k, p) in paths.iter().enumerate() {
        if paths[..k].contains(p) {
            return Err(SpecError::at(format!("{at}.free"), format!("`{p}` is listed twice")));
        }
    }
    for p in m.start.keys().chain(m.bounds.keys()) {
        if !paths.contains(p) {
            return Err(SpecError::at(
                format!("{at}.start"),
                format!("`{p}` has a start value or bounds but is not in `free`"),
            ));
        }
    }
    let mut out = Free {
        paths: Vec::new(),
        units: Vec::new(),
        start: Vec::new(),
        coords: Vec::new(),
        index: Vec::new(),
    };
    for p in &paths {
        let i = find(p, "free")?;
        let (_, spec, value) = &table[i];
        if spec.integer {
            return Err(SpecError::at(
                format!("{at}.free"),
                format!("`{p}` is a whole-number count and cannot be fitted"),
            ));
        }
        let (lo, hi) = match m.bounds.get(p) {
            Some(&[lo, hi]) => {
                if !(lo < hi && lo >= spec.min && hi <= spec.max) {
                    return Err(SpecError::at(
                        format!("{at}.bounds"),
                        format!(
                            "bounds [{lo}, {hi}] of `{p}` must satisfy lo < hi inside its allowed {}",
                            spec.interval()
                        ),
                    ));
                }
                (lo, hi)
            }
            None => (spec.min, spec.max),
        };
        let start = m.start.get(p).copied().unwrap_or(*value);
        if !(start.is_finite() && start >= lo && start <= hi) {
            return Err(SpecError::at(
                format!("{at}.start"),
                format!("start value {start} of `{p}` lies outside its bounds [{lo}, {hi}]"),
            ));
        }
        let positive = lo >= 0.0 && (lo > 0.0 || spec.min_open);
        let log = positive && !m.linear.contains(p);
        if log && start <= 0.0 {
            return Err(SpecError::at(
                format!("{at}.start"),
                format!("start value {start} of `{p}` must be > 0 (fitted in log coordinates; list it in `linear` otherwise)"),
            ));
        }
        out.paths.push(p.clone());
        out.units.push(spec.unit);
        out.start.push(start);
        out.coords.push(Coordinate { lo, hi, log });
        out.index.push(i);
    }
    for p in &m.linear {
        if !paths.contains(p) {
            return Err(SpecError::at(format!("{at}.linear"), format!("`{p}` is not in `free`")));
        }
    }
    Ok(out)
}

/// Latin-hypercube starts inside the bounds (log-uniform for log coordinates); unbounded
/// coordinates span a decade either side of the start (or ±1 around a zero start).
pub fn latin_hypercube(free: &Free, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let ranges: Vec<(f64, f64, bool)> = free
        .coords
        .iter()
        .zip(&free.start)
        .map(|(c, &s)| {
            if c.log {
                let lo = if c.lo > 0.0 { c.lo } else { s / 10.0 };
                (lo, if c.hi.is_finite() { c.hi } else { s * 10.0 }, true)
            } else {
                let w = if s != 0.0 { 9.0 * s.abs() } else { 1.0 };
                (
                    if c.lo.is_finite() { c.lo } else { s - w },
                    if c.hi.is_finite() { c.hi } else { s + w },
                    false,
                )
            }
        })
        .collect();
    crate::core::seeded::latin_hypercube(&ranges, n, seed)
}

/// A friction model from a `[friction]` table, with its `(friction.NAME, spec, value)` rows.
pub fn friction_rows(
    table: &toml::Table,
    at: &str,
) -> Result<(Box<dyn crate::FrictionModel>, Vec<(String, ParamSpec, f64)>), SpecError> {
    let spec: crate::scenario::spec::FrictionSpec = table
        .clone()
        .try_into()
        .map_err(|e: toml::de::Error| SpecError::at(format!("{at}.friction"), e.message().to_string()))?;
    let model =
        crate::scenario::friction(&spec).map_err(|e| SpecError { path: format!("{at}.{}", e.path), ..e })?;
    let rows = model
        .params()
        .into_iter()
        .zip(model.values())
        .map(|(s, v)| (format!("friction.{}", s.name), s, v))
        .collect();
    Ok((model, rows))
}

/// The flat parameter vector of `base` with the free values `p` put at their indices, as a
/// model (an invalid combination, e.g. `fs < fc`, is the error the optimiser rejects).
pub fn with_free(
    base: &dyn crate::FrictionModel,
    values: &[f64],
    index: &[usize],
    p: &[f64],
) -> Result<Box<dyn crate::FrictionModel>, String> {
    let mut v = values.to_vec();
    for (i, x) in index.iter().zip(p) {
        v[*i] = *x;
    }
    base.with_values(&v).map_err(|e| e.to_string())
}
