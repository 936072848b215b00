//! The module `hydrofmu._core`: its functions, class and exceptions.

use pyo3::prelude::*;

pyo3::create_exception!(
    hydrofmu,
    HydroFmuError,
    pyo3::exceptions::PyException,
    "An error of hydrofmu; its message is the one the `hydrofmu` command prints."
);
pyo3::create_exception!(
    hydrofmu,
    CaseError,
    HydroFmuError,
    "A case file (or dict) that does not load: names the file and the key or value at fault."
);
pyo3::create_exception!(
    hydrofmu,
    BemError,
    HydroFmuError,
    "A coefficient file (or dataset) that cannot be read or written: names the file and dataset."
);

/// A [`HydroFmuError`] with `message`.
pub fn error(message: impl Into<String>) -> PyErr {
    HydroFmuError::new_err(message.into())
}

/// A [`CaseError`] with `message`.
pub fn case_error(message: impl Into<String>) -> PyErr {
    CaseError::new_err(message.into())
}

/// A [`BemError`] with `message`.
pub fn bem_error(message: impl Into<String>) -> PyErr {
    BemError::new_err(message.into())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HydroFmuError", py.get_type::<HydroFmuError>())?;
    m.add("CaseError", py.get_type::<CaseError>())?;
    m.add("BemError", py.get_type::<BemError>())?;
    m.add_function(wrap_pyfunction!(crate::bem::read_bem, m)?)?;
    m.add_function(wrap_pyfunction!(crate::bem::write_bemio, m)?)?;
    m.add_function(wrap_pyfunction!(crate::case::package_fmu, m)?)?;
    m.add_function(wrap_pyfunction!(crate::sweep::sweep_csv, m)?)?;
    m.add_class::<crate::case::LoadedCase>()?;
    m.add_class::<crate::sweep::SweepGrid>()?;
    m.add_class::<crate::stop::StopFlag>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
