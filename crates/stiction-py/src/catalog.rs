//! What the library offers: friction models with their parameters, and every parameter table
//! of the experiment file by section and type (what `stiction models` / `stiction params`
//! print, as values).

use pyo3::prelude::*;
use pyo3::types::PyDict;
use stiction::core::ParamSpec;
use stiction::model::friction::registry::{Kind, MODELS};

fn param<'py>(py: Python<'py>, p: &ParamSpec, default: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", p.name.as_str())?;
    d.set_item("unit", p.unit)?;
    d.set_item("default", default)?;
    d.set_item("min", p.min)?;
    d.set_item("max", p.max)?;
    d.set_item("allowed", p.interval())?;
    d.set_item("doc", p.doc)?;
    Ok(d)
}

/// Every friction model: name, kind, summary (with its equation), default parameters.
#[pyfunction]
pub fn models(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    MODELS
        .iter()
        .map(|e| {
            let m = (e.default)();
            let d = PyDict::new(py);
            d.set_item("name", e.name)?;
            d.set_item("kind", if e.kind == Kind::Static { "static" } else { "dynamic" })?;
            d.set_item("summary", e.summary)?;
            d.set_item("elements", e.has_elements)?;
            let ps: PyResult<Vec<_>> =
                m.params().iter().zip(m.values()).map(|(p, v)| param(py, p, Some(v))).collect();
            d.set_item("parameters", ps?)?;
            Ok(d)
        })
        .collect()
}

/// Every parameter table: `section`, `type` and its entries (default `None` where required).
#[pyfunction]
pub fn tables(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    stiction::scenario::tables::all()
        .iter()
        .map(|t| {
            let d = PyDict::new(py);
            d.set_item("section", t.section)?;
            d.set_item("type", t.kind)?;
            let rows: PyResult<Vec<_>> = t
                .rows
                .iter()
                .zip(&t.optional)
                .map(|((p, v), &opt)| {
                    let r = param(py, p, *v)?;
                    r.set_item("optional", opt)?;
                    Ok(r)
                })
                .collect();
            d.set_item("parameters", rows?)?;
            Ok(d)
        })
        .collect()
}
