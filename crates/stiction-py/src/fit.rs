//! `fit`: identification from a fit file (path or text), run with the GIL released.

use crate::convert::spec_error;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use stiction::identify::Fit;

/// Measured and modelled signal of each model, as arrays.
type SeriesOut<'py> = Vec<Bound<'py, PyDict>>;

/// Run a fit: `(report JSON, one dict of series per model)`. `kind` is `path` or `text`;
/// relative paths in a text start at `base`.
#[pyfunction]
#[pyo3(signature = (kind, source, base=None))]
pub fn fit<'py>(
    py: Python<'py>,
    kind: &str,
    source: String,
    base: Option<PathBuf>,
) -> PyResult<(String, SeriesOut<'py>)> {
    let report = py.detach(|| {
        let fit = if kind == "path" {
            Fit::from_file(&source)?
        } else {
            Fit::from_toml(&source, &base.unwrap_or_default())?
        };
        fit.run(&mut |_, _| ())
    });
    let report = report.map_err(|e| spec_error(py, &e))?;
    let json = serde_json::to_string(&report).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    let arr = |v: &[f64]| -> Bound<'py, PyArray1<f64>> { v.to_vec().into_pyarray(py) };
    let mut series = Vec::new();
    for m in &report.models {
        let s = &m.series;
        let d = PyDict::new(py);
        d.set_item("t", arr(&s.t))?;
        d.set_item("x", arr(&s.x))?;
        d.set_item("v", arr(&s.v))?;
        d.set_item("measured", arr(&s.measured))?;
        d.set_item("model", arr(&s.model))?;
        d.set_item("fit", (s.fit.start, s.fit.end))?;
        d.set_item("validation", s.validation.as_ref().map(|r| (r.start, r.end)))?;
        series.push(d);
    }
    Ok((json, series))
}
