//! One OpenFAST run's platform loads: the host's case built with the platform driven by
//! OpenFAST ([`hydrofmu_host::run::external`]), advanced to each new time OpenFAST calls at.
//!
//! OpenFAST's OrcaFlex interface (`modules/orcaflex-interface/src/OrcaFlexInterface.f90`, v3.5)
//! calls once per new time t (the first call of `Orca_CalcOutput` at t), with the platform
//! reference point's displacement X (m; rotations as small angles from its direction cosines,
//! `GetSmllRotAngs`) and velocity XD (m/s, rad/s), both inertial; it takes back the added-mass
//! matrix A and the force F_t, and applies F = F_t − A q̈ at the reference point on every
//! iteration of that step. So here:
//!
//!   A = A∞ of the platform about the reference point,
//!   F_t = F_hs + F_rad + F_exc + F_visc + F_lines + F_springs   (without −A∞ q̈),
//!
//! with X's angles taken as the Cardan angles of the body (equal to first order; the hydro
//! model is linear in them).

use crate::config::{self, Options, Start};
use hydrofmu_host::run::Built;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A built run (module docs).
pub struct Plugin {
    built: Built,
    body: usize,
    /// The longest sub-step (s): `[simulation] dt`.
    h_max: f64,
    /// The plugin's options.
    pub options: Options,
    /// The case file it was built from.
    pub path: PathBuf,
    /// Calls, sub-steps and the time spent in them.
    pub calls: u64,
    /// Sub-steps taken.
    pub substeps: u64,
    /// Wall time inside [`Plugin::call`].
    pub busy: Duration,
    /// The record of every call ([`Plugin::record_to`]).
    record: Option<std::io::BufWriter<std::fs::File>>,
    row: Vec<f64>,
}

/// What one call returns: A (6×6, row r column c) and F_t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Loads {
    /// A∞ about the reference point (kg, kg·m, kg·m²).
    pub added_mass: [[f64; 6]; 6],
    /// The force and moment about the reference point (N, N·m), world frame.
    pub force: [f64; 6],
}

impl Plugin {
    /// Builds the run of the case at `path` with the platform at OpenFAST's first state `start`
    /// (held there for the lines' static equilibrium), initialized at time `t0`.
    pub fn open(path: &Path, start: &Start, t0: f64) -> Result<(Plugin, Vec<String>), String> {
        let (text, options) = config::read(path, start)?;
        let case = hydrofmu_host::case::parse(&text, path).map_err(|e| e.to_string())?;
        let out_dir = path.parent().unwrap_or(Path::new("."));
        let mut built = hydrofmu_host::run::build(&case, out_dir)?;
        let body = built.driven_body(&options.platform)?;
        if built.added_mass_of(body).is_none() {
            return Err(format!(
                "{}: the platform body {:?} has no hydrodynamics (`bem_body`)",
                path.display(),
                options.platform
            ));
        }
        built
            .system
            .initialize(t0)
            .map_err(|e| format!("{}: the initial state at t = {t0} s: {e}", path.display()))?;
        built.drive_to(body, t0, start.x, start.xd, built.dt)?;
        let h_max = built.dt;
        let warnings = std::mem::take(&mut built.warnings);
        Ok((
            Plugin {
                built,
                body,
                h_max,
                options,
                path: path.to_path_buf(),
                calls: 0,
                substeps: 0,
                busy: Duration::ZERO,
                record: None,
                row: Vec::new(),
            },
            warnings,
        ))
    }

    /// The loads at time `t` with the platform at (x, xd): the system advanced from its last
    /// time to t (module docs). NaN or infinite inputs are refused.
    pub fn call(&mut self, t: f64, x: [f64; 6], xd: [f64; 6]) -> Result<Loads, String> {
        let clock = Instant::now();
        if !t.is_finite() || x.iter().chain(&xd).any(|v| !v.is_finite()) {
            return Err(format!(
                "t = {t} s: non-finite platform state from OpenFAST: X = {x:?}, XD = {xd:?}"
            ));
        }
        let n = self
            .built
            .drive_to(self.body, t, x, xd, self.h_max)
            .map_err(|e| format!("t = {t} s: {e}"))?;
        let force = self.built.body_loads(self.body).total();
        if force.iter().any(|f| !f.is_finite()) {
            return Err(format!("t = {t} s: non-finite platform loads {force:?}"));
        }
        let added_mass = self.built.added_mass_of(self.body).unwrap_or_default();
        self.write_row()?;
        self.calls += 1;
        self.substeps += n as u64;
        self.busy += clock.elapsed();
        Ok(Loads { added_mass, force })
    }

    /// Records the host's output row (the columns of a `hydrofmu run` of the case: the
    /// platform's motion, the force components, each line's end tensions `<line>.tension_b` at
    /// the fairlead) at every call from now on, as CSV at `path` (the current state first).
    pub fn record_to(&mut self, path: &Path) -> Result<(), String> {
        use std::io::Write;
        let f = std::fs::File::create(path)
            .map_err(|e| format!("{}: cannot write the record: {e}", path.display()))?;
        let mut w = std::io::BufWriter::new(f);
        writeln!(w, "{}", self.built.columns.join(","))
            .map_err(|e| format!("{}: {e}", path.display()))?;
        self.record = Some(w);
        self.write_row()
    }

    /// The current row into the record, if one is kept.
    fn write_row(&mut self) -> Result<(), String> {
        use std::io::Write;
        let Some(w) = self.record.as_mut() else {
            return Ok(());
        };
        self.built.row(&mut self.row);
        // straight into the buffered file: no string per value or per row
        let write = |w: &mut std::io::BufWriter<std::fs::File>, row: &[f64]| {
            for (k, v) in row.iter().enumerate() {
                if k > 0 {
                    w.write_all(b",")?;
                }
                write!(w, "{v}")?;
            }
            w.write_all(b"\n")
        };
        write(w, &self.row).map_err(|e| format!("the record: {e}"))
    }

    /// Flushes the record.
    pub fn finish(&mut self) -> Result<(), String> {
        use std::io::Write;
        match self.record.as_mut() {
            Some(w) => w.flush().map_err(|e| format!("the record: {e}")),
            None => Ok(()),
        }
    }

    /// The system's time (s).
    pub fn time(&self) -> f64 {
        self.built.system.t
    }

    /// The longest sub-step (s).
    pub fn substep(&self) -> f64 {
        self.h_max
    }

    /// The built run (its system, columns).
    pub fn built(&self) -> &Built {
        &self.built
    }

    /// The platform body's index in the system.
    pub fn body(&self) -> usize {
        self.body
    }
}
