//! Studies from Python: a parsed study held by a handle, evaluated over any range of its
//! points with the GIL released, into columns (numpy arrays and lists of labels).

use crate::convert::spec_error;
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use stiction::experiment::study::{Metric, Row, Study};

/// A checked study (the study file, its base experiment and its points).
#[pyclass(module = "stiction._stiction", name = "StudyHandle", frozen)]
pub struct StudyHandle {
    study: Study,
}

#[pymethods]
impl StudyHandle {
    /// Parse a study's text; its `study.base` is relative to `dir`.
    #[new]
    fn new(py: Python<'_>, text: String, dir: PathBuf) -> PyResult<Self> {
        let study = py.detach(|| Study::parse(&text, &dir)).map_err(|e| spec_error(py, &e))?;
        Ok(StudyHandle { study })
    }

    /// Points in the study.
    #[getter]
    fn points(&self) -> usize {
        self.study.points.len()
    }

    /// The hash of the study text, base text and variant (the one shards carry).
    #[getter]
    fn hash(&self) -> String {
        self.study.hash.clone()
    }

    /// The study's name.
    #[getter]
    fn name(&self) -> String {
        self.study.spec.study.name.clone()
    }

    /// Column names: `index`, the axis paths, the metrics, `status`.
    fn columns(&self) -> Vec<String> {
        self.study.columns()
    }

    /// The unit of each column (`""` where none is known), in the order of `columns()`.
    fn units(&self) -> Vec<String> {
        self.study.units.clone()
    }

    /// The CSV header `stiction sweep` writes: the columns with their units, `plant.m [kg]`.
    fn header(&self) -> Vec<String> {
        self.study.header()
    }

    /// Evaluate points `start..stop` (on `threads` threads; 0: all cores) into a dict of
    /// columns: `index` int64, axes float64, numeric metrics float64, labelled metrics and
    /// `status` as lists of str (a labelled metric of a failed point is NaN, as in the CSV).
    #[pyo3(signature = (start, stop, threads=0))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        start: usize,
        stop: usize,
        threads: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = self.study.points.len();
        if start > stop || stop > n {
            return Err(PyValueError::new_err(format!(
                "points {start}..{stop}: allowed 0 <= start <= stop <= {n}"
            )));
        }
        let rows = py.detach(|| -> Result<Vec<Row>, String> {
            let idx: Vec<usize> = (start..stop).collect();
            if threads == 0 {
                return Ok(self.study.run_points(idx, || ()));
            }
            let pool =
                rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?;
            Ok(pool.install(|| self.study.run_points(idx, || ())))
        });
        let rows = rows.map_err(|e| PyValueError::new_err(format!("threads = {threads}: {e}")))?;
        table(py, &self.study, &rows)
    }
}

fn table<'py>(py: Python<'py>, study: &Study, rows: &[Row]) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let names = study.columns();
    out.set_item("index", rows.iter().map(|r| r.index as i64).collect::<Vec<_>>().into_pyarray(py))?;
    let n_axes = study.spec.axis.len();
    for (a, name) in names[1..=n_axes].iter().enumerate() {
        out.set_item(name, rows.iter().map(|r| r.x[a]).collect::<Vec<_>>().into_pyarray(py))?;
    }
    for (m, name) in names[n_axes + 1..names.len() - 1].iter().enumerate() {
        let labelled = rows.iter().any(|r| matches!(r.metrics[m], Metric::Text(_)));
        if labelled {
            let cells: Vec<Py<PyAny>> = rows
                .iter()
                .map(|r| match &r.metrics[m] {
                    Metric::Text(t) => t.into_pyobject(py).map(|o| o.into_any().unbind()),
                    Metric::Num(v) => v.into_pyobject(py).map(|o| o.into_any().unbind()),
                })
                .collect::<Result<_, _>>()?;
            out.set_item(name, cells)?;
        } else {
            let v: Vec<f64> = rows
                .iter()
                .map(|r| match r.metrics[m] {
                    Metric::Num(v) => v,
                    Metric::Text(_) => f64::NAN, // unreachable: the column is not labelled
                })
                .collect();
            out.set_item(name, v.into_pyarray(py))?;
        }
    }
    out.set_item("status", rows.iter().map(|r| r.status.as_str()).collect::<Vec<_>>())?;
    Ok(out)
}
