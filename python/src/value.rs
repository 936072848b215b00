//! A Python dict as a TOML table (`Case.from_dict`): the dict is written as the TOML text the
//! case parser reads, so a dict and a file with the same keys give the same case and the same
//! error messages.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// `obj` as a TOML value. bool, int, float and str map to their TOML types, dicts to tables
/// (string keys; a `None` value leaves its key out, TOML having no null), lists and tuples to
/// arrays; anything with `tolist()` (NumPy arrays and scalars) through it. `key` is the dotted
/// path named in the error for any other type.
pub fn to_toml(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    use toml::Value;
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Boolean(b.is_true()));
    }
    if let Ok(i) = obj.cast::<PyInt>() {
        let v: i64 = i.extract().map_err(|_| {
            crate::module::case_error(format!("{key}: the integer {i} does not fit in 64 bits"))
        })?;
        return Ok(Value::Integer(v));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(Value::Float(f.value()));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_str()?.to_owned()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(Value::Table(table(d, key)?));
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
        let mut out = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            out.push(to_toml(&item?, &format!("{key}[{i}]"))?);
        }
        return Ok(Value::Array(out));
    }
    if obj.hasattr("tolist")? {
        return to_toml(&obj.call_method0("tolist")?, key);
    }
    Err(crate::module::case_error(format!(
        "{key}: a {} cannot be written to a case file (expected bool, int, float, str, dict, \
         list or tuple)",
        obj.get_type().name()?
    )))
}

/// A dict with string keys as a TOML table (`None` values left out); `key` the dotted path of
/// the dict (empty at the top).
pub fn table(d: &Bound<'_, PyDict>, key: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let Ok(k) = k.cast::<PyString>() else {
            return Err(crate::module::case_error(format!(
                "{}: the key {} is not a string",
                if key.is_empty() { "(top)" } else { key },
                k.repr()?
            )));
        };
        let k = k.to_str()?.to_owned();
        if v.is_none() {
            continue;
        }
        let path = if key.is_empty() {
            k.clone()
        } else {
            format!("{key}.{k}")
        };
        t.insert(k, to_toml(&v, &path)?);
    }
    Ok(t)
}

/// A TOML value as the Python value `tomllib` gives: int, float, bool, str (a date or time as
/// its text), list, dict.
pub fn to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    use toml::Value;
    match v {
        Value::Integer(i) => i.into_bound_py_any(py),
        Value::Float(x) => x.into_bound_py_any(py),
        Value::Boolean(b) => b.into_bound_py_any(py),
        Value::String(s) => s.into_bound_py_any(py),
        Value::Datetime(d) => d.to_string().into_bound_py_any(py),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_bound_py_any(py)
        }
        Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_bound_py_any(py)
        }
    }
}
