//! Parameter sweeps from Python (`hydrofmu.sweep`, `python/hydrofmu/_sweep.py`): the grid of
//! `hydrofmu sweep` through the same code — `grid::parse_vary` for the command's `KEY=SPEC`
//! text, `grid::set` and the case parser for every point (`sweep::prepare_text`) — one point's
//! statistics through `sweep::run_stats` (the GIL released, Ctrl-C honoured: [`crate::stop`]),
//! and the table written by `Sweep::csv`. So a sweep from Python, on threads or on a Dask
//! cluster, gives the command's table bit for bit. Also `Case.replace` (dotted keys set by
//! `grid::set`) and `Case.statistics` (a run's statistics as a sweep takes them).

use crate::case::LoadedCase;
use crate::module::{case_error, error};
use crate::stop::{interruptible, StopFlag};
use crate::value::{to_py, to_toml};
use hydrofmu_host::case as hcase;
use hydrofmu_host::run::Recording;
use hydrofmu_host::sweep::{self, grid, stats};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};
use std::time::Instant;

/// One run's row: the statistics, or the run's error, and its wall seconds.
pub type PointResult = (Option<Vec<f64>>, Option<String>, f64);

/// Checks a dotted case-file key given from Python (`where` names it in the message): non-empty
/// segments and no `=`, as `--vary` requires.
pub fn check_key(key: &str, r#where: &str) -> PyResult<()> {
    if key.is_empty() || key.split('.').any(|s| s.trim().is_empty()) || key.contains('=') {
        return Err(case_error(format!(
            "{where}: the key {key:?} is not a dotted case-file key (tables by name, arrays of \
             tables by 0-based index: \"waves.period\", \"ptos.0.damping\")"
        )));
    }
    Ok(())
}

/// The axis of `key`: `spec` a string in `--vary`'s syntax (`"4:16:0.5"`, `"1e5,2e5"`, read by
/// `grid::parse_vary` as the command reads `--vary KEY=SPEC`) or a list (tuple) of values.
fn axis(key: &str, spec: &Bound<'_, PyAny>) -> PyResult<grid::Axis> {
    let r#where = format!("grid[{key:?}]");
    check_key(key, &r#where)?;
    if let Ok(s) = spec.cast::<PyString>() {
        return grid::parse_vary(&format!("{key}={}", s.to_str()?)).map_err(case_error);
    }
    if spec.cast::<PyList>().is_err() && spec.cast::<PyTuple>().is_err() {
        return Err(case_error(format!(
            "{where}: expected a list of values or a string in --vary's syntax \
             (\"start:stop:step\" or \"v1,v2,…\"), not a {}",
            spec.get_type().name()?
        )));
    }
    let values = spec
        .try_iter()?
        .enumerate()
        .map(|(i, v)| to_toml(&v?, &format!("{where}[{i}]")))
        .collect::<PyResult<Vec<_>>>()?;
    if values.is_empty() {
        return Err(case_error(format!("{where}: no values")));
    }
    Ok(grid::Axis {
        key: key.to_string(),
        values,
    })
}

/// `--stat COLUMN:STAT` requests ([`stats::parse_stat`], its messages).
fn parse_stats(requests: &[String]) -> PyResult<Vec<stats::StatSpec>> {
    if requests.is_empty() {
        return Err(case_error(
            "stats: no statistics (give \"COLUMN:STAT\" strings such as \"sphere.z:amplitude\")",
        ));
    }
    requests
        .iter()
        .map(|s| stats::parse_stat(s).map_err(case_error))
        .collect()
}

/// The command's check of `--transient`.
fn check_transient(t: f64) -> PyResult<()> {
    if !(t >= 0.0 && t.is_finite()) {
        return Err(case_error(format!("transient={t}: expected seconds ≥ 0")));
    }
    Ok(())
}

/// A statistic's column name in the table: `COLUMN:STAT`.
fn stat_name(s: &stats::StatSpec) -> String {
    format!("{}:{}", s.column, s.stat.name())
}

/// A panic payload's message.
fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(no message)".into())
}

/// One point's run as a CLI sweep's thread runs it ([`sweep::run_stats`], a panic caught as
/// the command catches it), timed the same way, the GIL released and Ctrl-C honoured.
fn run_point(
    py: Python<'_>,
    case: &hcase::LoadedCase,
    specs: &[stats::StatSpec],
    transient: f64,
    stop: Option<&StopFlag>,
) -> PyResult<PointResult> {
    let (r, seconds) = interruptible(py, stop, || {
        let t0 = Instant::now();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            sweep::run_stats(case, specs, transient)
        }))
        .unwrap_or_else(|p| Err(format!("the run panicked: {}", panic_text(&p))));
        (r, t0.elapsed().as_secs_f64())
    })?;
    Ok(match r {
        Ok(v) => (Some(v), None, seconds),
        Err(e) => (None, Some(e), seconds),
    })
}

/// A sweep's grid over a case, every point's case built and checked before anything runs.
#[pyclass(module = "hydrofmu._core", frozen)]
pub struct SweepGrid {
    axes: Vec<grid::Axis>,
    specs: Vec<stats::StatSpec>,
    transient: f64,
    points: Vec<(Vec<usize>, hcase::LoadedCase)>,
}

#[pymethods]
impl SweepGrid {
    /// The grid of `case` over `grid` = [(key, values or --vary text)] (first slowest), with
    /// the statistics `stats` over t ≥ ramp + `transient`. Checked in the command's order
    /// (axes, statistics, transient, every point's case); raises CaseError with its messages.
    #[staticmethod]
    fn prepare(
        py: Python<'_>,
        case: &LoadedCase,
        grid: Vec<(String, Bound<'_, PyAny>)>,
        stats: Vec<String>,
        transient: f64,
    ) -> PyResult<Self> {
        if grid.is_empty() {
            return Err(case_error(
                "grid: no axes (give each key to vary with its values, e.g. {\"waves.period\": \
                 \"4:16:0.5\"})",
            ));
        }
        let axes = grid
            .iter()
            .map(|(k, v)| axis(k, v))
            .collect::<PyResult<Vec<_>>>()?;
        let specs = parse_stats(&stats)?;
        check_transient(transient)?;
        let c = case.inner();
        let points = py
            .detach(|| sweep::prepare_text(&c.text, &c.path, &axes, c.limits))
            .map_err(case_error)?;
        Ok(SweepGrid {
            axes,
            specs,
            transient,
            points,
        })
    }

    /// The axes' keys, first slowest.
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.axes.iter().map(|a| a.key.clone()).collect()
    }

    /// The statistics' column names, `COLUMN:STAT`.
    #[getter]
    fn stats(&self) -> Vec<String> {
        self.specs.iter().map(stat_name).collect()
    }

    /// The transient (s).
    #[getter]
    fn transient(&self) -> f64 {
        self.transient
    }

    fn __len__(&self) -> usize {
        self.points.len()
    }

    /// Point `k`'s value of each axis.
    fn values<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let (point, _) = self.point(k)?;
        self.axes
            .iter()
            .zip(point)
            .map(|(a, &i)| to_py(py, &a.values[i]))
            .collect()
    }

    /// Point `k`'s case (its text is the case file with the point's values set).
    fn case(&self, k: usize) -> PyResult<LoadedCase> {
        Ok(LoadedCase::new(self.point(k)?.1.clone()))
    }

    /// Runs point `k`: (statistics or None, the run's error or None, wall seconds).
    #[pyo3(signature = (k, stop=None))]
    fn run(&self, py: Python<'_>, k: usize, stop: Option<&StopFlag>) -> PyResult<PointResult> {
        let (_, case) = self.point(k)?;
        run_point(py, case, &self.specs, self.transient, stop)
    }
}

impl SweepGrid {
    fn point(&self, k: usize) -> PyResult<&(Vec<usize>, hcase::LoadedCase)> {
        self.points.get(k).ok_or_else(|| {
            pyo3::exceptions::PyIndexError::new_err(format!(
                "point {k} of a grid of {}",
                self.points.len()
            ))
        })
    }
}

/// `LoadedCase.run_stats` (python/src/case.rs): the statistics `stats` (`COLUMN:STAT`) of one
/// run of `case`, as a sweep's point. Bad requests raise CaseError.
pub fn case_run_stats(
    py: Python<'_>,
    case: &hcase::LoadedCase,
    stats: &[String],
    transient: f64,
    stop: Option<&StopFlag>,
) -> PyResult<PointResult> {
    let specs = parse_stats(stats)?;
    check_transient(transient)?;
    run_point(py, case, &specs, transient, stop)
}

/// `LoadedCase.statistics`: the statistics a sweep takes ([`sweep::recording_stats`]) of a
/// recorded run of `case`: `columns` (time first) with their values as f64 bytes column after
/// column, `n_rows` rows.
pub fn case_statistics(
    py: Python<'_>,
    case: &hcase::LoadedCase,
    columns: Vec<String>,
    data: &[u8],
    n_rows: usize,
    stats: &[String],
    transient: f64,
) -> PyResult<Vec<f64>> {
    let specs = parse_stats(stats)?;
    check_transient(transient)?;
    if data.len() != 8 * columns.len() * n_rows {
        return Err(error(format!(
            "{} bytes for {} columns of {n_rows} rows",
            data.len(),
            columns.len()
        )));
    }
    let value = |j: usize, i: usize| {
        let at = 8 * (j * n_rows + i);
        f64::from_ne_bytes(data[at..at + 8].try_into().expect("8 bytes"))
    };
    let rec = Recording {
        rows: (0..n_rows)
            .map(|i| (0..columns.len()).map(|j| value(j, i)).collect())
            .collect(),
        columns,
        ..Recording::default()
    };
    py.detach(|| sweep::recording_stats(case, &rec, &specs, transient))
        .map_err(error)
}

/// `LoadedCase.replace`: `case` with the dotted keys of `changes` set ([`grid::set`], as a
/// sweep sets a point's values) and parsed again.
pub fn case_replace(
    py: Python<'_>,
    case: &hcase::LoadedCase,
    changes: &[(String, Bound<'_, PyAny>)],
) -> PyResult<hcase::LoadedCase> {
    let table: toml::Table = case
        .text
        .parse()
        .map_err(|e| case_error(format!("{}: not a TOML file: {e}", case.path.display())))?;
    let mut doc = toml::Value::Table(table);
    for (key, v) in changes {
        let r#where = format!("Case.replace[{key:?}]");
        check_key(key, &r#where)?;
        let value = to_toml(v, key)?;
        // grid::set names the key as `--vary KEY: …`; here it is a replace's
        grid::set(&mut doc, key, &value).map_err(|e| {
            case_error(match e.strip_prefix(&format!("--vary {key}: ")) {
                Some(rest) => format!("{where}: {rest}"),
                None => e,
            })
        })?;
    }
    let text = toml::to_string(&doc).map_err(|e| case_error(format!("writing the case: {e}")))?;
    py.detach(|| hcase::parse_with_limits(&text, &case.path, case.limits))
        .map_err(|e| case_error(e.to_string()))
}

/// A sweep table as the command's `<case>_sweep.csv` ([`sweep::Sweep::csv`]): the axes `keys`,
/// the statistics `stats` (`COLUMN:STAT`) and per run (its axis values, its statistics or None,
/// its error or None, its wall seconds), in run order.
#[pyfunction]
#[allow(clippy::type_complexity)] // the rows are the Python-side contract (_core.pyi)
pub fn sweep_csv(
    keys: Vec<String>,
    stats: Vec<String>,
    rows: Vec<(Vec<Bound<'_, PyAny>>, Option<Vec<f64>>, Option<String>, f64)>,
) -> PyResult<String> {
    let specs = parse_stats(&stats)?;
    let mut axes: Vec<grid::Axis> = keys
        .iter()
        .map(|k| grid::Axis {
            key: k.clone(),
            values: Vec::with_capacity(rows.len()),
        })
        .collect();
    let mut runs = Vec::with_capacity(rows.len());
    for (k, (values, st, err, seconds)) in rows.into_iter().enumerate() {
        if values.len() != keys.len() {
            return Err(error(format!(
                "run {k}: {} values for {} keys",
                values.len(),
                keys.len()
            )));
        }
        for (a, v) in axes.iter_mut().zip(&values) {
            a.values.push(to_toml(v, &a.key)?);
        }
        let stats = match (st, err) {
            (_, Some(e)) => Err(e),
            (Some(v), None) if v.len() == specs.len() => Ok(v),
            (v, None) => {
                return Err(error(format!(
                    "run {k}: {} statistics for {} columns and no error",
                    v.map_or(0, |v| v.len()),
                    specs.len()
                )))
            }
        };
        runs.push(sweep::SweepRun {
            point: vec![k; keys.len()],
            stats,
            seconds,
        });
    }
    Ok(sweep::Sweep {
        axes,
        stats: specs,
        runs,
    }
    .csv())
}
