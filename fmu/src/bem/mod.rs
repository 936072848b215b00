//! Reading hydrodynamic coefficient files into one dimensional in-memory model, [`BemData`].
//!
//! Every reader converts to the same conventions once, at load:
//! - SI, dimensional (the BEMIO normalization by ρ, ρω, ρg is undone);
//! - excitation in WAMIT's e^{+iωt} convention: F(t) = Re{X(ω, β) · a · e^{iωt}} for a wave
//!   of amplitude a whose crest is at the origin at t = 0 (Capytaine's e^{−iωt} values are
//!   conjugated);
//! - matrices indexed (row = force dof, column = motion dof) over all 6N dof, global dof index
//!   6·body + dof (0-based);
//! - headings in radians.

pub mod bemio;
pub mod bemio_write;
pub mod capytaine;
mod error;
mod h5_heap_guard;
pub(crate) mod h5_vlen_guard;
mod h5util;
mod interaction;
pub mod irf;
pub mod limits;
pub mod transform;
pub mod wamit;

pub use error::BemError;
pub use irf::{ExcitationIrf, RadiationIrf};

use ndarray::{Array2, Array3};
use num_complex::Complex64;
use std::path::{Path, PathBuf};

/// One body of a BEM file.
#[derive(Clone, Debug, PartialEq)]
pub struct BemBody {
    /// Body name from the file (`properties/name`).
    pub name: String,
    /// Reference point (world frame, m): `properties/cg`, the body's equilibrium position and the
    /// point about which all coefficients are given.
    pub cg: [f64; 3],
    /// Centre of buoyancy (m), when the file has it.
    pub cb: Option<[f64; 3]>,
    /// Displaced volume V (m³); the buoyancy is ρ g V.
    pub disp_vol: f64,
    /// Linear hydrostatic restoring matrix K_hs (6×6, dimensional: N/m, N, N·m/rad) about `cg`,
    /// as
    /// the file stores it (see docs/architecture.md: it is the complete linear restoring matrix).
    pub k_hs: Array2<f64>,
}

/// Dimensional coefficients for N bodies.
#[derive(Clone, Debug)]
pub struct BemData {
    /// The file the data came from (for messages).
    pub source: PathBuf,
    /// The BEM code that produced it, when known ("WAMIT", "Capytaine", ...).
    pub code: String,
    /// Water density ρ (kg/m³).
    pub rho: f64,
    /// Gravitational acceleration g (m/s²).
    pub g: f64,
    /// Water depth (m); `None` = infinite depth.
    pub water_depth: Option<f64>,
    /// Wave frequencies ω (rad/s), finite, strictly increasing, all > 0.
    pub omega: Vec<f64>,
    /// Wave headings β (rad), as in the file.
    pub headings: Vec<f64>,
    /// The bodies, in file order.
    pub bodies: Vec<BemBody>,
    /// Added mass A(ω), shape (Nω, 6N, 6N): `[[w, force_dof, motion_dof]]`.
    pub added_mass: Array3<f64>,
    /// Infinite-frequency added mass A∞, shape (6N, 6N). Handed to the solver's mass matrix,
    /// never
    /// applied as a force.
    pub added_mass_inf: Array2<f64>,
    /// Radiation damping B(ω), shape (Nω, 6N, 6N).
    pub radiation_damping: Array3<f64>,
    /// Excitation coefficient X(ω, β) per metre of wave amplitude, shape (6N, Nβ, Nω),
    /// e^{+iωt}.
    pub excitation: Array3<Complex64>,
    /// Radiation impulse response K(t), when the file has one (or after [`BemData::ensure_irfs`]).
    pub radiation_irf: Option<RadiationIrf>,
    /// Excitation impulse response K_e(t), when the file has one (or after
    /// [`BemData::ensure_irfs`]).
    pub excitation_irf: Option<ExcitationIrf>,
    /// Things the reader had to assume (e.g. ρ missing from an old layout), stated, never silent.
    pub warnings: Vec<String>,
}

impl BemData {
    /// Reads a coefficient file, choosing the reader from the file's first bytes and extension:
    /// HDF5 BEMIO `.h5` ([`bemio::read`]), Capytaine NetCDF `.nc` ([`capytaine::read`], NetCDF-3
    /// classic/64-bit-offset or NetCDF-4/HDF5) or a WAMIT run named by its `.out` file
    /// ([`wamit::read`], with the sibling `.1`, `.3`/`.2`, `.hst`).
    pub fn read(path: impl AsRef<Path>) -> Result<Self, BemError> {
        let path = path.as_ref();
        let is_nc = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("nc"));
        let is_out = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("out"));
        if is_out {
            wamit::read(path)
        } else if is_nc {
            capytaine::read(path)
        } else {
            bemio::read(path)
        }
    }

    /// Number of bodies N.
    pub fn n_bodies(&self) -> usize {
        self.bodies.len()
    }

    /// Number of dof, 6N.
    pub fn n_dof(&self) -> usize {
        6 * self.bodies.len()
    }

    /// Makes sure both impulse responses exist, computing the missing ones from the frequency data
    /// with the defaults of [`irf::IrfOptions::default`].
    pub fn ensure_irfs(&mut self) {
        let opts = irf::IrfOptions::default();
        if self.radiation_irf.is_none() {
            self.radiation_irf = Some(RadiationIrf::compute(self, &opts));
        }
        if self.excitation_irf.is_none() {
            self.excitation_irf = Some(ExcitationIrf::compute(self, &opts));
        }
    }

    /// Checks every invariant the force models rely on; readers call it last. Names the file and
    /// the quantity that fails.
    pub fn validate(&self) -> Result<(), BemError> {
        let f = &self.source;
        if self.bodies.is_empty() {
            return Err(BemError::invalid(f, "bodies", "the file defines no body"));
        }
        self.validate_omega()?;
        self.validate_arrays()?;
        for (i, b) in self.bodies.iter().enumerate() {
            check_shape(
                f,
                &format!("body{}/linear_restoring_stiffness", i + 1),
                b.k_hs.shape(),
                &[6, 6],
            )?;
            if !b.k_hs.iter().all(|v| v.is_finite())
                || !b.cg.iter().all(|v| v.is_finite())
                || !b.disp_vol.is_finite()
            {
                return Err(BemError::NonFinite {
                    file: f.clone(),
                    dataset: format!("body{} properties or stiffness", i + 1),
                });
            }
        }
        if !(self.rho.is_finite() && self.rho > 0.0 && self.g.is_finite() && self.g > 0.0) {
            return Err(BemError::invalid(
                f,
                "rho/g",
                format!(
                    "rho = {}, g = {} must be finite and positive",
                    self.rho, self.g
                ),
            ));
        }
        self.validate_volumes()
    }

    /// Each body's displaced volume V ≥ 0 with a finite buoyancy ρ g V (a negative volume made
    /// the body sink under its "buoyancy"; V = 1e308 overflowed to an infinite force that the
    /// solver then reported as a singular matrix).
    fn validate_volumes(&self) -> Result<(), BemError> {
        for (i, b) in self.bodies.iter().enumerate() {
            let buoyancy = self.rho * self.g * b.disp_vol;
            if !(b.disp_vol >= 0.0 && buoyancy.is_finite()) {
                return Err(BemError::invalid(
                    &self.source,
                    format!("body{}/properties/disp_vol", i + 1),
                    format!(
                        "displaced volume {} m³ (buoyancy ρgV = {buoyancy:e} N): must be ≥ 0 with \
                         a finite buoyancy",
                        b.disp_vol
                    ),
                ));
            }
        }
        Ok(())
    }

    /// At least 2 frequencies, each finite and positive, strictly increasing.
    fn validate_omega(&self) -> Result<(), BemError> {
        let f = &self.source;
        let nw = self.omega.len();
        if nw < 2 {
            return Err(BemError::invalid(
                f,
                "omega",
                format!("need at least 2 frequencies, found {nw}"),
            ));
        }
        for (i, w) in self.omega.iter().enumerate() {
            if !w.is_finite() || *w <= 0.0 {
                return Err(BemError::invalid(
                    f,
                    "omega",
                    format!("frequency #{i} = {w} is not a finite positive number"),
                ));
            }
        }
        if let Some(i) = self.omega.windows(2).position(|p| p[1] <= p[0]) {
            return Err(BemError::NotIncreasing {
                file: f.clone(),
                dataset: "omega".into(),
                index: i + 1,
                prev: self.omega[i],
                value: self.omega[i + 1],
            });
        }
        Ok(())
    }

    /// Shapes of A, B, A∞ and X against 6N, Nω, Nβ, and every value finite.
    fn validate_arrays(&self) -> Result<(), BemError> {
        let f = &self.source;
        let n = self.n_dof();
        let nw = self.omega.len();
        let nb = self.headings.len();
        check_shape(f, "added_mass", self.added_mass.shape(), &[nw, n, n])?;
        check_shape(
            f,
            "radiation_damping",
            self.radiation_damping.shape(),
            &[nw, n, n],
        )?;
        check_shape(f, "added_mass_inf", self.added_mass_inf.shape(), &[n, n])?;
        check_shape(f, "excitation", self.excitation.shape(), &[n, nb, nw])?;
        for (name, ok) in [
            ("added_mass", self.added_mass.iter().all(|v| v.is_finite())),
            (
                "radiation_damping",
                self.radiation_damping.iter().all(|v| v.is_finite()),
            ),
            (
                "added_mass_inf",
                self.added_mass_inf.iter().all(|v| v.is_finite()),
            ),
            (
                "excitation",
                self.excitation
                    .iter()
                    .all(|v| v.re.is_finite() && v.im.is_finite()),
            ),
        ] {
            if !ok {
                return Err(BemError::NonFinite {
                    file: f.clone(),
                    dataset: name.into(),
                });
            }
        }
        Ok(())
    }

    /// Linear interpolation of a frequency-dependent quantity on `self.omega`; outside the range
    /// the end value is held (clamped). Returns (lower index, weight of the upper sample).
    pub fn omega_bracket(&self, w: f64) -> (usize, f64) {
        bracket(&self.omega, w)
    }
}

/// A [`BemError::Shape`] naming `name` when `got` is not `want`.
fn check_shape(f: &Path, name: &str, got: &[usize], want: &[usize]) -> Result<(), BemError> {
    if got != want {
        Err(BemError::Shape {
            file: f.to_path_buf(),
            dataset: name.into(),
            expected: format!("{want:?}"),
            found: format!("{got:?}"),
        })
    } else {
        Ok(())
    }
}

/// Index `i` and weight `s` so that `x ≈ (1−s)·xs[i] + s·xs[i+1]`, clamped to the ends
/// (s = 0 at or below `xs[0]`, i = n−2 with s = 1 at or above `xs[n−1]`). `xs` increasing, n
/// ≥ 2.
pub fn bracket(xs: &[f64], x: f64) -> (usize, f64) {
    let n = xs.len();
    debug_assert!(n >= 2);
    if x <= xs[0] {
        return (0, 0.0);
    }
    if x >= xs[n - 1] {
        return (n - 2, 1.0);
    }
    let i = xs.partition_point(|v| *v <= x).saturating_sub(1).min(n - 2);
    let s = (x - xs[i]) / (xs[i + 1] - xs[i]);
    (i, s)
}
