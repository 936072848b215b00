//! # hydrofmu-host — the `hydrofmu` command
//!
//! Integrates the multibody system (the role Project Chrono plays for HydroChrono) around the
//! `hydrofmu` hydrodynamics library or its packaged FMU, and runs case files standalone.
//!
//! - [`aero`]: rotor aerodynamics (blade-element momentum, airfoil polars, AeroDyn inputs);
//! - [`case`]: TOML case files — schema, defaults, loading and validation;
//! - [`run`]: running a loaded case end to end;
//! - [`statics_report`]: `hydrofmu static`, the moored equilibrium and mooring stiffness;
//! - [`mbd`]: the multibody core (bodies, joints, PTOs, the implicit integrator);
//! - [`control`]: a wind-turbine controller library (Bladed-style DISCON, e.g. ROSCO) in-process;
//! - [`coupling`]: the hydro coupling trait (`direct` and `fmu`);
//! - [`fea`]: finite elements (ANCF cables for mooring lines) and their loads;
//! - [`output`]: streaming CSV + HDF5 writers and the PNG plot of the main response, kept
//!   whole across interrupted runs ([`output_thread`], [`output_lock`], [`interrupt`]);
//! - [`plot`]: self-contained PNG line plots (no system fonts);
//! - [`progress`]: the progress bar on stderr;
//! - [`malloc_tuning`]: glibc allocator thresholds of the `hydrofmu` command;
//! - [`package`]: packaging a BEM file into an FMI 2.0 co-simulation `.fmu`;
//! - [`sweep`]: `hydrofmu sweep`, a case over a grid of parameter values, in parallel.

pub mod aero;
pub mod case;
pub mod checkpoint;
pub mod control;
pub mod coupling;
pub mod fea;
pub mod frequency_domain;
pub mod interrupt;
pub mod malloc_tuning;
pub mod mbd;
pub mod output;
pub mod output_lock;
pub mod output_thread;
pub mod package;
pub mod plot;
pub mod progress;
pub mod resume;
pub mod run;
pub mod spectra;
pub mod statics_report;
pub mod sweep;
