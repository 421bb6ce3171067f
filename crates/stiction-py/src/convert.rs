//! Python values to TOML values (an experiment given as a dict, `set=` values) and the
//! library's errors to Python exceptions.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use stiction::SpecError as LibError;

pyo3::create_exception!(
    stiction,
    SpecError,
    PyValueError,
    "A bad experiment, study or fit: `.path` names the field, `.line` the line where known."
);

/// The Python `SpecError` for a library error, with `.path`, `.line` and `.message` set.
pub fn spec_error(py: Python<'_>, e: &LibError) -> PyErr {
    let err = SpecError::new_err(e.to_string());
    let v = err.value(py);
    // setting attributes on a fresh exception instance cannot fail short of memory
    let _ = v.setattr("path", e.path.as_str());
    let _ = v.setattr("line", e.line);
    let _ = v.setattr("message", e.message.as_str());
    err
}

/// A Python value as a TOML value; `at` names it in errors (`plant.m`, `set["plant.m"]`).
pub fn to_toml(v: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    // bool before int: Python's bool is an int
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| PyValueError::new_err(format!("{at}: integer {v} does not fit in 64 bits")));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return to_table(d, at).map(toml::Value::Table);
    }
    let numpy_like = v.hasattr("tolist")?;
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() || numpy_like {
        // lists, tuples, numpy arrays and numpy scalars (through tolist)
        let v = if numpy_like { v.call_method0("tolist")? } else { v.clone() };
        if !(v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>()) {
            return to_toml(&v, at);
        }
        let items: PyResult<Vec<toml::Value>> =
            v.try_iter()?.enumerate().map(|(i, x)| to_toml(&x?, &format!("{at}[{i}]"))).collect();
        return Ok(toml::Value::Array(items?));
    }
    Err(PyTypeError::new_err(format!(
        "{at}: a {} cannot be an experiment value (numbers, strings, booleans, lists and dicts can)",
        v.get_type().name()?
    )))
}

/// A Python dict as a TOML table (keys must be strings).
pub fn to_table(d: &Bound<'_, PyDict>, at: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!("{at}: key {k} is not a string (table keys must be)"))
        })?;
        let here = if at.is_empty() { key.clone() } else { format!("{at}.{key}") };
        if v.is_none() {
            continue; // None leaves the entry to its default, as an absent key does
        }
        t.insert(key, to_toml(&v, &here)?);
    }
    Ok(t)
}
