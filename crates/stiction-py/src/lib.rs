//! The Python module `stiction._stiction` (wrapped by the pure-Python package `stiction`):
//! the experiment API, studies and identification of the Rust library, each call running
//! with the GIL released and rayon inside. Arrays come back as numpy arrays, moved rather
//! than copied where the library hands over its vectors.

mod catalog;
mod convert;
mod fit;
mod run;
mod sweep;

use pyo3::prelude::*;

#[pymodule]
fn _stiction(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SpecError", m.py().get_type::<convert::SpecError>())?;
    m.add_class::<run::RunHandle>()?;
    m.add_class::<sweep::StudyHandle>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::parameters, m)?)?;
    m.add_function(wrap_pyfunction!(run::to_toml_text, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit, m)?)?;
    m.add_function(wrap_pyfunction!(catalog::models, m)?)?;
    m.add_function(wrap_pyfunction!(catalog::tables, m)?)?;
    Ok(())
}
