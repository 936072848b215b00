//! # hydrofmu-python — the `hydrofmu` Python package's extension module
//!
//! `hydrofmu._core`, wrapped by the pure-Python package in `python/hydrofmu/` (its docstrings
//! and `_core.pyi` are the API's documentation):
//! - `bem` reads a coefficient file of any format the readers know into flat arrays, and
//!   writes a Capytaine dataset's variables as a BEMIO `.h5` (through the Capytaine reader,
//!   so the same conventions and checks apply);
//! - `case` loads a case file (or the TOML written from a Python dict), checks and runs it with
//!   the GIL released, and packages FMUs;
//! - `sweep` runs `hydrofmu sweep`'s grid from Python (the same grid, points and statistics;
//!   each point on its own, for a thread pool or a Dask worker) and writes its table;
//! - `stop` lets Ctrl-C stop a run (KeyboardInterrupt at the next time step);
//! - `value` turns a Python dict into a TOML table and TOML values back into Python.
//!
//! Errors are raised as `hydrofmu.HydroFmuError` (`CaseError`, `BemError`) carrying the message
//! the `hydrofmu` command prints after `error: `.

pub mod bem;
pub mod case;
mod module;
pub mod stop;
pub mod sweep;
pub mod value;
