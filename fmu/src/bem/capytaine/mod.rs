//! Reader for Capytaine's hydrodynamics NetCDF files (`*_hydrodynamics.nc`, written by
//! `capytaine.io.xarray.save_dataset_as_netcdf` / `xarray.Dataset.to_netcdf`).
//!
//! Two container formats, one code path: NetCDF-3 (classic `CDF\x01` and 64-bit-offset
//! `CDF\x02`, read with the `netcdf3` crate; what xarray writes when only scipy is installed) and
//! NetCDF-4 (an HDF5 file, signature `\x89HDF`, read with the `hdf5` crate; what xarray writes with
//! the netcdf4 or h5netcdf engines). Both back ends implement one private trait, `NcSource`: "give
//! me variable X as f64 values with its dimension names". Everything after that works by dimension
//! *name*, never by axis position, because Capytaine changed the axis order between versions (2.x
//! writes
//! `added_mass(omega, radiating_dof, influenced_dof)`, 3.x `(omega, influenced_dof,
//! radiating_dof)`).
//!
//! What the file holds (Capytaine 2.x/3.x, all dimensional, SI, e^{−iωt}):
//! - `omega(omega)` rad/s (the frequency dimension may instead be `freq`, `period`, `wavenumber`
//!   or `wavelength`, with `omega` a coordinate along it). It may contain ω = 0 and ω = ∞
//!   (radiation only): ∞ gives A∞, 0 is dropped; the remaining finite grid must be strictly
//!   increasing.
//!   A frequency whose `added_mass` and `radiation_damping` are entirely NaN was not solved
//!   (xarray fills missing results with NaN; the 2.3.1 reference files have three such rows at
//!   their lowest frequencies) and is dropped with a warning; any other NaN is an error.
//! - `radiating_dof`, `influenced_dof`: labels `Heave` (single body, named by `body_name`) or
//!   `body__Heave`; each body must have exactly Surge, Sway, Heave, Roll, Pitch, Yaw (any order);
//! - `added_mass`, `radiation_damping` (ω, radiating_dof, influenced_dof) [2.x] or (ω,
//!   influenced_dof, radiating_dof) [3.x]: the force on `influenced_dof` due to the motion of
//!   `radiating_dof`, so `BemData::added_mass[[w, force = influenced, motion = radiating]]`;
//! - `excitation_force` (complex, ω, wave_direction, influenced_dof) with `complex = [re, im]`,
//!   or its parts `diffraction_force` + `Froude_Krylov_force`;
//! - `hydrostatic_stiffness` (influenced_dof, radiating_dof), `inertia_matrix`;
//! - scalars `g`, `rho`, `water_depth` (∞ = deep water), `forward_speed`; `body_name`;
//! - Capytaine 3 adds `rotation_center`, `center_of_mass`, `center_of_buoyancy` (body,
//!   space_coordinate) and `disp_mass` (body).
//!
//! Axes of length 1 not listed (e.g. a swept `rho` or `water_depth` with one value) are dropped;
//! longer ones are a [`BemError::Shape`].
//!
//! Conventions applied here (see [`super`]): excitation conjugated into e^{+iωt}:
//!   Capytaine F(t) = Re{X_c e^{−iωt}} = Re{conj(X_c) e^{+iωt}}  ⇒  X = conj(X_c),
//! dof indices mapped to the global order 6·body + {surge, sway, heave, roll, pitch, yaw}.
//!
//! Body properties. Capytaine 2.x files do not store the reference point, displaced volume or
//! centre of buoyancy; they come from Capytaine's Nemoh-style hydrostatics files next to the `.nc`
//! (`Hydrostatics.dat` for one body, `Hydrostatics_{i}.dat` for body i, 0-based), lines
//! `XF = x_b - XG = x_g` for x, y, z and `Displacement = V`. Precedence:
//! - reference point `cg`: `rotation_center` (the point the coefficients are about) >
//!   `center_of_mass` > XG of the sidecar (Capytaine's usual set-up is rotation centre = centre of
//!   mass; a warning is given when they differ) > (0, 0, 0) with a warning;
//! - `cb`: `center_of_buoyancy` > XF of the sidecar > unknown;
//! - `disp_vol`: `disp_mass`/ρ > Displacement of the sidecar > 0 with a warning (no buoyancy);
//! - `k_hs`: the body's diagonal 6×6 block of `hydrostatic_stiffness` (cross-checked against
//!   `KH.dat`/`KH_{i}.dat` when present), else the KH sidecar, else [`BemError::Missing`].
//!
//! A∞ is the ω = ∞ entry when present, else it is estimated with
//! [`super::irf::estimate_added_mass_inf`] (Ogilvie's relation) and a warning says so.
//!
//! Layout of this module: `mod.rs` (this file) holds [`read`], the abstract NetCDF source
//! (`NcSource`, "give me variable X as f64 values with its dimension names") and the format
//! sniffing; `netcdf3.rs` and `netcdf4.rs` are the two back ends; `schema.rs` maps Capytaine's
//! variables and dimensions (by name) to arrays in our dof order; `sidecar.rs` parses the
//! Nemoh-style `Hydrostatics*.dat` / `KH*.dat` files; `build.rs` assembles [`BemData`] and applies
//! the conventions above.

mod build;
mod nc3_header;
mod netcdf3;
mod netcdf4;
mod schema;
mod sidecar;

use super::{BemData, BemError};
use ndarray::ArrayD;
use std::io::Read;
use std::path::Path;

/// Reads a Capytaine hydrodynamics NetCDF file (NetCDF-3 or NetCDF-4) into dimensional
/// [`BemData`], with the hydrostatics sidecar files next to it when present (see the module doc).
/// Every failure names the file and the variable.
pub fn read(path: &Path) -> Result<BemData, BemError> {
    let mut src = open(path)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    build::build(path, Some(dir), src.as_mut())
}

/// Capytaine's variables held in memory, by name, with their dimension names: what a Capytaine
/// `xarray.Dataset` holds before it is saved (the Python package's `write_bemio`). Complex
/// variables are given as their real and imaginary parts along a dimension `complex` with the
/// text variable `complex = ["re", "im"]`, as Capytaine saves them.
#[derive(Clone, Debug, Default)]
pub struct Variables {
    numeric: Vec<(String, Var)>,
    text: Vec<(String, Text)>,
}

impl Variables {
    /// No variables.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the numeric variable `name` over `dims` of lengths `shape` (row-major `values`);
    /// an error when the lengths disagree.
    pub fn add_numeric(
        &mut self,
        name: &str,
        dims: Vec<String>,
        shape: &[usize],
        values: Vec<f64>,
    ) -> Result<(), String> {
        if dims.len() != shape.len() {
            return Err(format!(
                "variable {name}: {} dimension names for a shape of rank {}",
                dims.len(),
                shape.len()
            ));
        }
        let data = ArrayD::from_shape_vec(ndarray::IxDyn(shape), values)
            .map_err(|e| format!("variable {name}: the values do not fill {shape:?} ({e})"))?;
        self.numeric.retain(|(n, _)| n != name);
        self.numeric.push((name.to_string(), Var { dims, data }));
        Ok(())
    }

    /// Adds the text variable `name` (one string per element, row-major over `dims`).
    pub fn add_text(&mut self, name: &str, dims: Vec<String>, values: Vec<String>) {
        self.text.retain(|(n, _)| n != name);
        self.text.push((name.to_string(), Text { dims, values }));
    }
}

impl NcSource for Variables {
    fn numeric(&mut self, name: &str) -> Result<Option<Var>, BemError> {
        Ok(self
            .numeric
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.clone()))
    }

    fn text(&mut self, name: &str) -> Result<Option<Text>, BemError> {
        Ok(self
            .text
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.clone()))
    }
}

/// [`read`] for variables held in memory: the same conventions and checks, `source` naming them
/// in messages (and as [`BemData::source`]). The hydrostatics sidecar files
/// (`Hydrostatics*.dat`, `KH*.dat`) are looked for in `sidecar_dir`, not at all when `None`;
/// without them the body's reference point and volume come from the variables
/// `rotation_center`, `center_of_mass` and `disp_mass` (Capytaine 3), else the defaults with
/// warnings (module doc).
pub fn read_variables(
    source: &Path,
    sidecar_dir: Option<&Path>,
    mut vars: Variables,
) -> Result<BemData, BemError> {
    build::build(source, sidecar_dir, &mut vars)
}

// ------------------------------------------------------------------------------------------------
// The abstract NetCDF source
// ------------------------------------------------------------------------------------------------

/// A numeric variable: values converted to f64 (fill values → NaN) with the dimension names.
#[derive(Clone, Debug)]
struct Var {
    dims: Vec<String>,
    data: ArrayD<f64>,
}

/// A text variable: one string per element of `dims` (the character dimension of NetCDF char
/// arrays is already folded into the strings).
#[derive(Clone, Debug)]
struct Text {
    dims: Vec<String>,
    values: Vec<String>,
}

/// What the reader needs from a NetCDF container. `Ok(None)` = the variable does not exist.
trait NcSource {
    fn numeric(&mut self, name: &str) -> Result<Option<Var>, BemError>;
    fn text(&mut self, name: &str) -> Result<Option<Text>, BemError>;
}

/// Opens `path` with the back end its first bytes call for.
fn open(path: &Path) -> Result<Box<dyn NcSource>, BemError> {
    let open_err = |reason: String| BemError::Open {
        file: path.to_path_buf(),
        reason,
    };
    let mut f = std::fs::File::open(path).map_err(|e| open_err(e.to_string()))?;
    let mut magic = [0u8; 4];
    f.read_exact(&mut magic)
        .map_err(|e| open_err(format!("cannot read the file signature ({e})")))?;
    drop(f);
    match &magic {
        b"CDF\x01" | b"CDF\x02" => Ok(Box::new(netcdf3::Nc3::open(path)?)),
        b"CDF\x05" => Err(open_err(
            "NetCDF-3 CDF-5 (64-bit data) files are not supported; save as NetCDF-4 \
             (xarray: to_netcdf(engine=\"h5netcdf\")) or 64-bit offset (format=\"NETCDF3_64BIT\")"
                .into(),
        )),
        [0x89, b'H', b'D', b'F'] => Ok(Box::new(netcdf4::Nc4::open(path)?)),
        _ => Err(open_err(format!(
            "not a NetCDF file (starts with \"{}\"; expected \"CDF\\x01\", \"CDF\\x02\" or \
                \"\\x89HDF\")",
            magic.escape_ascii()
        ))),
    }
}

/// Splits a flat char array (last dimension = string length) into trimmed strings.
fn chars_to_strings(
    file: &Path,
    name: &str,
    mut dims: Vec<String>,
    shape: &[usize],
    bytes: &[u8],
) -> Result<Text, BemError> {
    let width = shape.last().copied().unwrap_or(bytes.len().max(1));
    if dims.is_empty() {
        // A scalar char: one string of one character.
        return Ok(Text {
            dims,
            values: vec![clean_text(bytes)],
        });
    }
    if width == 0 {
        let n: usize = shape[..shape.len() - 1].iter().product();
        dims.pop();
        return Ok(Text {
            dims,
            values: vec![String::new(); n],
        });
    }
    if !bytes.len().is_multiple_of(width) {
        return Err(BemError::read(
            file,
            name,
            format!(
                "{} characters do not split into strings of {width}",
                bytes.len()
            ),
        ));
    }
    dims.pop();
    Ok(Text {
        dims,
        values: bytes.chunks(width).map(clean_text).collect(),
    })
}

fn clean_text(bytes: &[u8]) -> String {
    let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
    String::from_utf8_lossy(&bytes[..end]).trim().to_string()
}

/// Replaces the values equal to the variable's `_FillValue` by NaN (NaN fills are NaN already).
fn apply_fill(data: &mut [f64], fill: Option<f64>) {
    if let Some(fv) = fill.filter(|v| !v.is_nan()) {
        for v in data.iter_mut() {
            if *v == fv {
                *v = f64::NAN;
            }
        }
    }
}
