//! Case files: [`LoadedCase`] (load from a file, from TOML text or from a dict; check; run in
//! memory or into a folder, the GIL released) and [`package_fmu`].

use crate::stop::{interruptible, StopFlag};
use hydrofmu_host::{case, package, run};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};
use std::path::PathBuf;
use std::time::Instant;

/// A parsed, validated case (`hydrofmu_host::case::LoadedCase`): the file it came from (or the
/// path it stands for), its text and name. Immutable; safe to share between threads.
#[pyclass(module = "hydrofmu._core", frozen)]
pub struct LoadedCase {
    inner: case::LoadedCase,
}

impl LoadedCase {
    /// The case as a Python object.
    pub fn new(inner: case::LoadedCase) -> Self {
        LoadedCase { inner }
    }

    /// The parsed case.
    pub fn inner(&self) -> &case::LoadedCase {
        &self.inner
    }
}

/// A case error as the `hydrofmu` command prints it (`<file>: <message>`).
fn case_err(e: case::CaseError) -> PyErr {
    crate::module::case_error(e.to_string())
}

#[pymethods]
impl LoadedCase {
    /// Reads, parses and validates the case file `path` (as `hydrofmu check` and `run` do).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = py.detach(|| case::load(&path)).map_err(case_err)?;
        Ok(LoadedCase { inner })
    }

    /// Parses and validates `text` as if read from `path` (the name is its stem; relative paths
    /// resolve against its folder; the file itself need not exist).
    #[staticmethod]
    fn parse(py: Python<'_>, text: String, path: PathBuf) -> PyResult<Self> {
        let inner = py.detach(|| case::parse(&text, &path)).map_err(case_err)?;
        Ok(LoadedCase { inner })
    }

    /// The TOML text of the dict `d` ([`crate::value::table`]).
    #[staticmethod]
    fn toml_text(d: &Bound<'_, PyDict>) -> PyResult<String> {
        let t = crate::value::table(d, "")?;
        toml::to_string(&t).map_err(|e| crate::module::case_error(format!("the dict as TOML: {e}")))
    }

    /// The case file's path (or the path it stands for).
    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.path.clone()
    }

    /// The case text (TOML).
    #[getter]
    fn text(&self) -> &str {
        &self.inner.text
    }

    /// The case name: the file stem (output file names).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// `hydrofmu check`: builds the system (reads the BEM file, checks the bodies against it and
    /// the joints at t = 0) without running it. Returns the warnings.
    fn check(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        py.detach(|| run::build(&self.inner, &std::env::temp_dir()).map(|b| b.warnings.clone()))
            .map_err(crate::module::error)
    }

    /// Runs the case in memory ([`run::run_in_memory`]), the GIL released and Ctrl-C stopping
    /// it at the next step with KeyboardInterrupt ([`interruptible`]). Returns (columns,
    /// the values as f64 bytes column by column ([`columns_bytes`]), number of rows, warnings,
    /// Newton iterations, wall seconds of the run inside Rust).
    #[allow(clippy::type_complexity)] // the tuple is the Python-side contract (_core.pyi)
    fn run<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Vec<String>,
        Bound<'py, PyByteArray>,
        usize,
        Vec<String>,
        usize,
        f64,
    )> {
        let (rec, secs) = interruptible(py, None, || {
            let t0 = Instant::now();
            run::run_in_memory(&self.inner).map(|r| (r, t0.elapsed().as_secs_f64()))
        })?
        .map_err(crate::module::error)?;
        let n = rec.columns.len();
        if let Some(bad) = rec.rows.iter().find(|r| r.len() != n) {
            return Err(crate::module::error(format!(
                "a row of {} values for {n} columns",
                bad.len()
            )));
        }
        let bytes = columns_bytes(py, n, &rec.rows)?;
        Ok((
            rec.columns,
            bytes,
            rec.rows.len(),
            rec.warnings,
            rec.newton_iterations,
            secs,
        ))
    }

    /// `hydrofmu run CASE --out OUT --quiet`: writes `OUT/<name>.csv`, `.h5` and the plots, the
    /// GIL released; Ctrl-C stops it at the next step (the files kept, marked incomplete, as
    /// the command keeps them) with KeyboardInterrupt. Returns a dict of the summary (files, steps, wall seconds, warnings).
    fn run_to<'py>(&self, py: Python<'py>, out: PathBuf) -> PyResult<Bound<'py, PyDict>> {
        let s = interruptible(py, None, || run::run_case(&self.inner, &out, true))?
            .map_err(crate::module::error)?;
        let d = PyDict::new(py);
        d.set_item("csv", s.csv)?;
        d.set_item("h5", s.h5)?;
        d.set_item("png", s.png)?;
        d.set_item("lines_png", s.lines_png)?;
        d.set_item("spectra_png", s.spectra_png)?;
        d.set_item("steps", s.steps)?;
        d.set_item("newton_iterations", s.newton_iterations)?;
        d.set_item("wall_seconds", s.wall_seconds)?;
        d.set_item("warnings", s.warnings)?;
        Ok(d)
    }

    /// One run's statistics `stats` (`COLUMN:STAT`) as a sweep's point
    /// ([`crate::sweep::case_run_stats`]): (statistics or None, the run's error or None, wall
    /// seconds).
    #[pyo3(signature = (stats, transient, stop=None))]
    fn run_stats(
        &self,
        py: Python<'_>,
        stats: Vec<String>,
        transient: f64,
        stop: Option<&StopFlag>,
    ) -> PyResult<crate::sweep::PointResult> {
        crate::sweep::case_run_stats(py, &self.inner, &stats, transient, stop)
    }

    /// The statistics a sweep takes of a recorded run of this case
    /// ([`crate::sweep::case_statistics`]).
    fn statistics(
        &self,
        py: Python<'_>,
        columns: Vec<String>,
        data: &[u8],
        n_rows: usize,
        stats: Vec<String>,
        transient: f64,
    ) -> PyResult<Vec<f64>> {
        crate::sweep::case_statistics(py, &self.inner, columns, data, n_rows, &stats, transient)
    }

    /// A new case with the dotted keys of `changes` set ([`crate::sweep::case_replace`]).
    fn replace(&self, py: Python<'_>, changes: Vec<(String, Bound<'_, PyAny>)>) -> PyResult<Self> {
        crate::sweep::case_replace(py, &self.inner, &changes).map(LoadedCase::new)
    }
}

/// The rows' values column by column (`n` columns), native-endian f64: column `j` is bytes
/// `8·j·rows .. 8·(j+1)·rows`. A `bytearray`, so that the NumPy columns over it are writable
/// without a copy (bench/python_overhead.py: the copy of a transposed table cost more than 1 ms
/// for 4000 rows × 38 columns).
fn columns_bytes<'py>(
    py: Python<'py>,
    n: usize,
    rows: &[Vec<f64>],
) -> PyResult<Bound<'py, PyByteArray>> {
    let nr = rows.len();
    PyByteArray::new_with(py, 8 * n * nr, |buf| {
        for (j, col) in buf.chunks_exact_mut(8 * nr.max(1)).enumerate().take(n) {
            for (cell, row) in col.chunks_exact_mut(8).zip(rows) {
                cell.copy_from_slice(&row[j].to_ne_bytes());
            }
        }
        Ok(())
    })
}

/// `hydrofmu fmu BEM -o OUT` ([`package::package_fmu`]), the GIL released. The FMU binary is
/// found as the command finds it ([`package::find_cdylib`]); the Python package points
/// `HYDROFMU_CDYLIB` at the copy inside the wheel.
#[pyfunction]
pub fn package_fmu(py: Python<'_>, bem: PathBuf, out: PathBuf) -> PyResult<()> {
    py.detach(|| package::package_fmu(&bem, &out))
        .map_err(crate::module::error)
}
