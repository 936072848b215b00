//! Coefficient files: [`read_bem`] (any format the readers know, as flat arrays the Python side
//! turns into a Capytaine-style `xarray.Dataset`) and [`write_bemio`] (a Capytaine dataset's
//! variables to a BEMIO `.h5`).

use hydrofmu::bem::capytaine::{self, Variables};
use hydrofmu::bem::{BemData, BemError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use std::path::PathBuf;

/// `values` (exactly `len` of them) as native-endian f64 bytes, without an intermediate copy.
pub fn f64_bytes<'py>(
    py: Python<'py>,
    len: usize,
    values: impl Iterator<Item = f64>,
) -> PyResult<Bound<'py, PyBytes>> {
    PyBytes::new_with(py, len * 8, |buf| {
        for (chunk, v) in buf.chunks_exact_mut(8).zip(values) {
            chunk.copy_from_slice(&v.to_ne_bytes());
        }
        Ok(())
    })
}

/// Reads the coefficient file `path` with the reader `hydrofmu bem info` uses
/// ([`BemData::read`]: BEMIO `.h5`, Capytaine `.nc`, WAMIT `.out`), the GIL released. Returns a
/// dict of the dimensional [`BemData`] in its own conventions (e^{+iωt}, matrices
/// `[ω, force dof, motion dof]`); arrays are f64 bytes in row-major order.
#[pyfunction]
pub fn read_bem<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let d = py
        .detach(|| BemData::read(&path))
        .map_err(|e| crate::module::bem_error(e.to_string()))?;
    bem_dict(py, &d)
}

/// The dict of [`read_bem`].
fn bem_dict<'py>(py: Python<'py>, d: &BemData) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("source", d.source.display().to_string())?;
    out.set_item("code", &d.code)?;
    out.set_item("rho", d.rho)?;
    out.set_item("g", d.g)?;
    out.set_item("water_depth", d.water_depth)?;
    out.set_item(
        "omega",
        f64_bytes(py, d.omega.len(), d.omega.iter().copied())?,
    )?;
    out.set_item(
        "headings",
        f64_bytes(py, d.headings.len(), d.headings.iter().copied())?,
    )?;
    let bodies = PyList::empty(py);
    for b in &d.bodies {
        let bd = PyDict::new(py);
        bd.set_item("name", &b.name)?;
        bd.set_item("cg", b.cg.to_vec())?;
        bd.set_item("cb", b.cb.map(|c| c.to_vec()))?;
        bd.set_item("disp_vol", b.disp_vol)?;
        bd.set_item("k_hs", f64_bytes(py, 36, b.k_hs.iter().copied())?)?;
        bodies.append(bd)?;
    }
    out.set_item("bodies", bodies)?;
    let arr = |a: &ndarray::Array3<f64>| f64_bytes(py, a.len(), a.iter().copied());
    out.set_item("added_mass", arr(&d.added_mass)?)?;
    out.set_item("radiation_damping", arr(&d.radiation_damping)?)?;
    let ainf = &d.added_mass_inf;
    out.set_item(
        "added_mass_inf",
        f64_bytes(py, ainf.len(), ainf.iter().copied())?,
    )?;
    let ex = &d.excitation;
    out.set_item(
        "excitation_re",
        f64_bytes(py, ex.len(), ex.iter().map(|c| c.re))?,
    )?;
    out.set_item(
        "excitation_im",
        f64_bytes(py, ex.len(), ex.iter().map(|c| c.im))?,
    )?;
    out.set_item(
        "excitation_shape",
        (ex.shape()[0], ex.shape()[1], ex.shape()[2]),
    )?;
    match &d.radiation_irf {
        Some(k) => out.set_item(
            "radiation_irf",
            (f64_bytes(py, k.t.len(), k.t.iter().copied())?, arr(&k.k)?),
        )?,
        None => out.set_item("radiation_irf", py.None())?,
    }
    match &d.excitation_irf {
        Some(k) => out.set_item(
            "excitation_irf",
            (f64_bytes(py, k.t.len(), k.t.iter().copied())?, arr(&k.k)?),
        )?,
        None => out.set_item("excitation_irf", py.None())?,
    }
    out.set_item("warnings", d.warnings.clone())?;
    Ok(out)
}

/// One numeric variable of a dataset: name, dimension names, shape, f64 bytes (row-major).
type NumericVar = (String, Vec<String>, Vec<usize>, Vec<u8>);

/// One text variable of a dataset: name, dimension names, one string per element.
type TextVar = (String, Vec<String>, Vec<String>);

/// Writes the BEMIO `.h5` `out` from a Capytaine dataset's variables: they are read by the
/// Capytaine reader ([`capytaine::read_variables`], `source` naming them in messages, the
/// hydrostatics sidecars looked for in `sidecar_dir`), the impulse responses computed when
/// `irf` (as `hydrofmu bem convert` does), and written by [`hydrofmu::bem::bemio_write`]. The
/// GIL is released meanwhile. Returns the reader's warnings.
#[pyfunction]
#[pyo3(signature = (numeric, text, source, sidecar_dir, irf, out))]
pub fn write_bemio(
    py: Python<'_>,
    numeric: Vec<NumericVar>,
    text: Vec<TextVar>,
    source: PathBuf,
    sidecar_dir: Option<PathBuf>,
    irf: bool,
    out: PathBuf,
) -> PyResult<Vec<String>> {
    let mut vars = Variables::new();
    for (name, dims, shape, bytes) in numeric {
        let values: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|c| f64::from_ne_bytes(c.try_into().expect("8 bytes")))
            .collect();
        vars.add_numeric(&name, dims, &shape, values)
            .map_err(|e| crate::module::bem_error(format!("{}: {e}", source.display())))?;
    }
    for (name, dims, values) in text {
        vars.add_text(&name, dims, values);
    }
    py.detach(|| -> Result<Vec<String>, BemError> {
        let mut d = capytaine::read_variables(&source, sidecar_dir.as_deref(), vars)?;
        if irf {
            d.ensure_irfs();
        }
        if let Some(dir) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| BemError::Open {
                file: dir.to_path_buf(),
                reason: format!("cannot create the folder: {e}"),
            })?;
        }
        hydrofmu::bem::bemio_write::write(&d, &out)?;
        Ok(d.warnings)
    })
    .map_err(|e| crate::module::bem_error(e.to_string()))
}
