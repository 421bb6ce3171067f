//! `run`: an experiment from a path, a TOML text or a dict, changed by `set`, run with the
//! GIL released; the result's columns handed to numpy without a copy.

use crate::convert::{spec_error, to_table, to_toml};
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use stiction::{Experiment, RunResult};

/// The experiment a Python `source` names: `("path", str)`, `("text", str)` or
/// `("dict", dict)`, with `set` (a dict of path → value, or a list of `"path=value"`
/// strings in TOML syntax) applied and `variant` selected.
pub fn experiment(
    py: Python<'_>,
    kind: &str,
    source: &Bound<'_, PyAny>,
    set: Option<&Bound<'_, PyAny>>,
    variant: Option<&str>,
) -> PyResult<Experiment> {
    let e = match kind {
        "path" => {
            let p: std::path::PathBuf = source.extract()?;
            py.detach(|| Experiment::from_file(&p))
        }
        "text" => {
            let s: String = source.extract()?;
            py.detach(|| Experiment::from_toml(&s))
        }
        "dict" => Experiment::from_table(to_table(source.cast::<PyDict>()?, "")?),
        other => {
            return Err(PyValueError::new_err(format!("source kind `{other}`: allowed path, text, dict")))
        }
    };
    let mut e = e.map_err(|e| spec_error(py, &e))?;
    if let Some(set) = set {
        if let Ok(d) = set.cast::<PyDict>() {
            for (k, v) in d.iter() {
                let path: String =
                    k.extract().map_err(|_| PyTypeError::new_err("set: keys are parameter paths (str)"))?;
                let value = to_toml(&v, &format!("set[{path:?}]"))?;
                e.set(&path, value).map_err(|err| spec_error(py, &err))?;
            }
        } else if let Ok(l) = set.cast::<PyList>() {
            let a: Vec<String> = l.extract()?;
            e = e.with_assignments(&a).map_err(|err| spec_error(py, &err))?;
        } else if set.is_instance_of::<PyString>() {
            let a: String = set.extract()?;
            e = e.with_assignments(&[a]).map_err(|err| spec_error(py, &err))?;
        } else {
            return Err(PyTypeError::new_err(
                "set: give a dict {\"plant.m\": 2.0} or a list [\"plant.m=2.0\"]",
            ));
        }
    }
    e.variant(variant).map_err(|err| spec_error(py, &err))
}

/// One run's result as the Rust library returned it.
#[pyclass(module = "stiction._stiction", name = "RunHandle")]
pub struct RunHandle {
    result: RunResult,
}

#[pymethods]
impl RunHandle {
    /// The recorded columns as `(name, unit, array)`, moved into numpy without a copy; a
    /// second call gets empty arrays (the `Result` wrapper calls it once).
    fn take_columns<'py>(
        &mut self,
        py: Python<'py>,
    ) -> Vec<(String, &'static str, Bound<'py, PyArray1<f64>>)> {
        self.result
            .columns
            .iter_mut()
            .map(|c| (c.name.clone(), c.unit, std::mem::take(&mut c.values).into_pyarray(py)))
            .collect()
    }

    /// The run's summary (what `stiction run` writes as JSON), compact.
    fn summary_json(&self) -> String {
        serde_json::to_string(&self.result).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// The kept events: times [s], kinds, guard indices.
    fn events<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Vec<&'static str>, Bound<'py, PyArray1<i64>>) {
        let l = &self.result.events.list;
        (
            l.iter().map(|e| e.t).collect::<Vec<_>>().into_pyarray(py),
            l.iter().map(|e| e.kind).collect(),
            l.iter().map(|e| e.index as i64).collect::<Vec<_>>().into_pyarray(py),
        )
    }

    /// `success` or the numerical status's name.
    #[getter]
    fn status(&self) -> &'static str {
        self.result.status.name()
    }

    /// The run's name (`base` or the variant's).
    #[getter]
    fn run(&self) -> String {
        self.result.run.clone()
    }
}

/// Run an experiment (every run when `all`): a list of handles.
#[pyfunction]
#[pyo3(signature = (kind, source, set=None, variant=None, all=false))]
pub fn run(
    py: Python<'_>,
    kind: &str,
    source: &Bound<'_, PyAny>,
    set: Option<&Bound<'_, PyAny>>,
    variant: Option<&str>,
    all: bool,
) -> PyResult<Vec<RunHandle>> {
    let e = experiment(py, kind, source, set, variant)?;
    let results = py.detach(|| if all { e.run_all() } else { e.run().map(|r| vec![r]) });
    let results = results.map_err(|err| spec_error(py, &err))?;
    Ok(results.into_iter().map(|result| RunHandle { result }).collect())
}

/// Every numeric parameter of the selected run: `(path, value, unit, min, max, doc)`.
#[pyfunction]
#[pyo3(signature = (kind, source, set=None, variant=None))]
pub fn parameters(
    py: Python<'_>,
    kind: &str,
    source: &Bound<'_, PyAny>,
    set: Option<&Bound<'_, PyAny>>,
    variant: Option<&str>,
) -> PyResult<Vec<(String, f64, &'static str, f64, f64, &'static str)>> {
    let e = experiment(py, kind, source, set, variant)?;
    let ps = e.parameters().map_err(|err| spec_error(py, &err))?;
    Ok(ps.into_iter().map(|p| (p.path, p.value, p.spec.unit, p.spec.min, p.spec.max, p.spec.doc)).collect())
}

/// The experiment document after `set`, as TOML (for checking what a dict became).
#[pyfunction]
#[pyo3(signature = (kind, source, set=None, variant=None))]
pub fn to_toml_text(
    py: Python<'_>,
    kind: &str,
    source: &Bound<'_, PyAny>,
    set: Option<&Bound<'_, PyAny>>,
    variant: Option<&str>,
) -> PyResult<String> {
    Ok(experiment(py, kind, source, set, variant)?.to_toml())
}
