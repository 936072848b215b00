//! Reader for Capytaine's hydrodynamics NetCDF files (`*_hydrodynamics.nc`, written by
//! `capytaine.io.xarray.save_dataset_as_netcdf` / `xarray.Dataset.to_netcdf`).
//!
//! Two container formats, one code path: NetCDF-3 (classic `CDF\x01` and 64-bit-offset
//! `CDF\x02`, read with the `netcdf3` crate; what xarray writes when only scipy is installed) and
//! NetCDF-4 (an HDF5 file, signature `\x89HDF`, read with the `hdf5` crate; what xarray writes with
//! the netcdf4 or h5netcdf engines). Both back ends implement one private trait, `NcSource`: "give
//! me variable X as f64 values with its dimension names". Everything after that works by dimension
//! *name*, never by axis position, because Capytaine changed the axis order between versions (2.x writes
//! `added_mass(omega, radiating_dof, influenced_dof)`, 3.x `(omega, influenced_dof,
//! radiating_dof)`).
//!
//! What the file holds (Capytaine 2.x/3.x, all dimensional, SI, e^{−iωt}):
//! - `omega(omega)` rad/s (the frequency dimension may instead be `freq`, `period`, `wavenumber`
//!   or `wavelength`, with `omega` a coordinate along it). It may contain ω = 0 and ω = ∞ (radiation
//!   only): ∞ gives A∞, 0 is dropped; the remaining finite grid must be strictly increasing.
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

use super::{irf, BemBody, BemData, BemError};
use ndarray::{Array2, Array3, ArrayD, Axis, IxDyn};
use num_complex::Complex64;
use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Capytaine's rigid-body dof names, in the global dof order.
const DOF_NAMES: [&str; 6] = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"];

/// Names Capytaine may give the frequency dimension (the one used to define the problems).
const FREQ_DIMS: [&str; 5] = ["omega", "freq", "period", "wavenumber", "wavelength"];

const EXPECT_RADIATION: &str = "(omega, radiating_dof, influenced_dof) float64, axes in any order";
const EXPECT_EXCITATION: &str =
    "(complex, omega, wave_direction, influenced_dof) float64, axes in any order";

/// Reads a Capytaine hydrodynamics NetCDF file (NetCDF-3 or NetCDF-4) into dimensional
/// [`BemData`], with the hydrostatics sidecar files next to it when present (see the module doc).
/// Every failure names the file and the variable.
pub fn read(path: &Path) -> Result<BemData, BemError> {
    let mut src = open(path)?;
    build(path, src.as_mut())
}

// ------------------------------------------------------------------------------------------------
// The abstract NetCDF source
// ------------------------------------------------------------------------------------------------

/// A numeric variable: values converted to f64 (fill values → NaN) with the dimension names.
struct Var {
    dims: Vec<String>,
    data: ArrayD<f64>,
}

/// A text variable: one string per element of `dims` (the character dimension of NetCDF char
/// arrays is already folded into the strings).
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
        b"CDF\x01" | b"CDF\x02" => Ok(Box::new(Nc3::open(path)?)),
        b"CDF\x05" => Err(open_err(
            "NetCDF-3 CDF-5 (64-bit data) files are not supported; save as NetCDF-4 \
             (xarray: to_netcdf(engine=\"h5netcdf\")) or 64-bit offset (format=\"NETCDF3_64BIT\")"
                .into(),
        )),
        [0x89, b'H', b'D', b'F'] => Ok(Box::new(Nc4::open(path)?)),
        _ => Err(open_err(format!(
            "not a NetCDF file (starts with \"{}\"; expected \"CDF\\x01\", \"CDF\\x02\" or \"\\x89HDF\")",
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

// ---- NetCDF-3 ----------------------------------------------------------------------------------

/// (dimension names, shape, `_FillValue`) of a NetCDF-3 variable.
type Nc3Layout = (Vec<String>, Vec<usize>, Option<f64>);

struct Nc3 {
    path: PathBuf,
    reader: netcdf3::FileReader,
}

impl Nc3 {
    fn open(path: &Path) -> Result<Self, BemError> {
        let reader = netcdf3::FileReader::open(path).map_err(|e| BemError::Open {
            file: path.to_path_buf(),
            reason: format!("not a readable NetCDF-3 file ({e})"),
        })?;
        Ok(Nc3 {
            path: path.to_path_buf(),
            reader,
        })
    }

    /// Dimension names, shape and `_FillValue` of a variable, `None` when absent.
    fn layout(&self, name: &str) -> Option<Nc3Layout> {
        let var = self.reader.data_set().get_var(name)?;
        let dims = var.dim_names();
        let shape = var.get_dims().iter().map(|d| d.size()).collect();
        let fill = var.get_attr("_FillValue").and_then(|a| {
            a.get_f64()
                .and_then(|v| v.first().copied())
                .or_else(|| a.get_f32().and_then(|v| v.first().map(|x| *x as f64)))
        });
        Some((dims, shape, fill))
    }
}

impl NcSource for Nc3 {
    fn numeric(&mut self, name: &str) -> Result<Option<Var>, BemError> {
        use netcdf3::DataVector as D;
        let Some((dims, shape, fill)) = self.layout(name) else {
            return Ok(None);
        };
        let raw = self
            .reader
            .read_var(name)
            .map_err(|e| BemError::read(&self.path, name, e))?;
        let mut data: Vec<f64> = match raw {
            D::F64(v) => v,
            D::F32(v) => v.into_iter().map(f64::from).collect(),
            D::I32(v) => v.into_iter().map(f64::from).collect(),
            D::I16(v) => v.into_iter().map(f64::from).collect(),
            D::I8(v) => v.into_iter().map(f64::from).collect(),
            D::U8(v) => {
                return Err(BemError::invalid(
                    &self.path,
                    name,
                    format!("holds the text {:?}, expected numbers", clean_text(&v)),
                ));
            }
        };
        apply_fill(&mut data, fill);
        let data = ArrayD::from_shape_vec(IxDyn(&shape), data).map_err(|e| {
            BemError::read(
                &self.path,
                name,
                format!("data do not fill the shape {shape:?} ({e})"),
            )
        })?;
        Ok(Some(Var { dims, data }))
    }

    fn text(&mut self, name: &str) -> Result<Option<Text>, BemError> {
        use netcdf3::DataVector as D;
        let Some((dims, shape, _)) = self.layout(name) else {
            return Ok(None);
        };
        let raw = self
            .reader
            .read_var(name)
            .map_err(|e| BemError::read(&self.path, name, e))?;
        let bytes: Vec<u8> = match raw {
            D::U8(v) => v,
            D::I8(v) => v.into_iter().map(|b| b as u8).collect(),
            other => {
                return Err(BemError::invalid(
                    &self.path,
                    name,
                    format!("holds numbers ({:?}), expected text", other.data_type()),
                ));
            }
        };
        chars_to_strings(&self.path, name, dims, &shape, &bytes).map(Some)
    }
}

// ---- NetCDF-4 (HDF5) ---------------------------------------------------------------------------

struct Nc4 {
    path: PathBuf,
    file: hdf5::File,
    /// netCDF-4 dimension ids (`_Netcdf4Dimid` of the dimension-scale datasets) → names.
    dim_ids: HashMap<i64, String>,
}

/// HDF5 objects that back netCDF dimensions without a coordinate variable may carry this prefix.
const NON_COORD_PREFIX: &str = "_nc4_non_coord_";

impl Nc4 {
    fn open(path: &Path) -> Result<Self, BemError> {
        let file = hdf5::File::open(path).map_err(|e| BemError::Open {
            file: path.to_path_buf(),
            reason: format!("not a readable NetCDF-4/HDF5 file ({e})"),
        })?;
        let mut dim_ids = HashMap::new();
        for name in file.member_names().unwrap_or_default() {
            let Ok(ds) = file.dataset(&name) else {
                continue;
            };
            if !is_dimension_scale(&ds) {
                continue;
            }
            if let Some(id) = attr_f64s(&ds, "_Netcdf4Dimid").and_then(|v| v.first().copied()) {
                dim_ids.insert(id as i64, dim_name(&name));
            }
        }
        Ok(Nc4 {
            path: path.to_path_buf(),
            file,
            dim_ids,
        })
    }

    fn dataset(&self, name: &str) -> Result<Option<hdf5::Dataset>, BemError> {
        if name.is_empty() || name.contains('/') || !self.file.link_exists(name) {
            return Ok(None);
        }
        self.file
            .dataset(name)
            .map(Some)
            .map_err(|e| BemError::read(&self.path, name, format!("not a dataset ({e})")))
    }

    /// Dimension names of a dataset: `DIMENSION_LIST` (HDF5 dimension scales, what netCDF-C and
    /// h5netcdf attach), else `_Netcdf4Coordinates` (netCDF dimension ids, used on
    /// multi-dimensional coordinate variables, which cannot carry a `DIMENSION_LIST`), else the
    /// dataset's own name when it is a 1-D dimension scale, else none for a scalar.
    fn dims(&self, name: &str, ds: &hdf5::Dataset) -> Result<Vec<String>, BemError> {
        let rank = ds.shape().len();
        if rank == 0 {
            return Ok(vec![]);
        }
        let found = if let Some(d) = dimension_list(ds) {
            Some(d)
        } else if let Some(ids) = attr_f64s(ds, "_Netcdf4Coordinates") {
            ids.iter()
                .map(|id| self.dim_ids.get(&(*id as i64)).cloned())
                .collect::<Option<Vec<_>>>()
        } else if rank == 1 && is_dimension_scale(ds) {
            Some(vec![dim_name(name)])
        } else {
            None
        };
        match found {
            Some(d) if d.len() == rank => Ok(d),
            Some(d) => Err(BemError::invalid(&self.path, name, format!("has {rank} axes but names {} dimensions {d:?}", d.len()))),
            None => Err(BemError::invalid(
                &self.path,
                name,
                "has no dimension names (neither DIMENSION_LIST nor _Netcdf4Coordinates): not a NetCDF-4 variable",
            )),
        }
    }
}

fn dim_name(hdf5_name: &str) -> String {
    let base = hdf5_name.rsplit('/').next().unwrap_or(hdf5_name);
    base.strip_prefix(NON_COORD_PREFIX)
        .unwrap_or(base)
        .to_string()
}

fn has_attr(ds: &hdf5::Dataset, attr: &str) -> bool {
    ds.attr_names()
        .map(|n| n.iter().any(|a| a == attr))
        .unwrap_or(false)
}

/// A numeric attribute as f64 values, `None` when absent or not numeric.
fn attr_f64s(ds: &hdf5::Dataset, attr: &str) -> Option<Vec<f64>> {
    if !has_attr(ds, attr) {
        return None;
    }
    let a = ds.attr(attr).ok()?;
    match a.dtype().and_then(|t| t.to_descriptor()).ok()? {
        hdf5::types::TypeDescriptor::Float(_)
        | hdf5::types::TypeDescriptor::Integer(_)
        | hdf5::types::TypeDescriptor::Unsigned(_) => a.read_raw::<f64>().ok(),
        _ => None,
    }
}

fn is_dimension_scale(ds: &hdf5::Dataset) -> bool {
    if !has_attr(ds, "CLASS") {
        return false;
    }
    let Ok(a) = ds.attr("CLASS") else {
        return false;
    };
    let text = read_text_container(&a)
        .map(|(v, _)| v.join(""))
        .unwrap_or_default();
    text.trim_end_matches('\0').trim() == "DIMENSION_SCALE"
}

/// Reads the `DIMENSION_LIST` attribute (one variable-length list of object references per axis)
/// and turns each axis's first reference into the referenced dataset's name.
fn dimension_list(ds: &hdf5::Dataset) -> Option<Vec<String>> {
    use hdf5_sys::{h5a, h5d, h5p, h5r, h5s, h5t};
    use std::ffi::CString;
    if !has_attr(ds, "DIMENSION_LIST") {
        return None;
    }
    let cname = CString::new("DIMENSION_LIST").ok()?;
    hdf5::sync::sync(|| unsafe {
        let attr = h5a::H5Aopen(ds.id(), cname.as_ptr(), h5p::H5P_DEFAULT);
        if attr < 0 {
            return None;
        }
        let space = h5a::H5Aget_space(attr);
        let n = h5s::H5Sget_simple_extent_npoints(space).max(0) as usize;
        let vlen = h5t::H5Tvlen_create(*h5t::H5T_STD_REF_OBJ);
        let mut buf = vec![
            h5t::hvl_t {
                len: 0,
                p: std::ptr::null_mut()
            };
            n
        ];
        let mut names = Some(Vec::with_capacity(n));
        if space < 0 || vlen < 0 || h5a::H5Aread(attr, vlen, buf.as_mut_ptr().cast()) < 0 {
            names = None;
        } else {
            for hv in &buf {
                if hv.len < 1 || hv.p.is_null() {
                    names = None;
                    break;
                }
                let r: h5r::hobj_ref_t = *(hv.p as *const h5r::hobj_ref_t);
                let rp = (&r as *const h5r::hobj_ref_t).cast();
                let len = h5r::H5Rget_name(
                    ds.id(),
                    h5r::H5R_type_t::H5R_OBJECT,
                    rp,
                    std::ptr::null_mut(),
                    0,
                );
                if len <= 0 {
                    names = None;
                    break;
                }
                let mut s = vec![0u8; len as usize + 1];
                h5r::H5Rget_name(
                    ds.id(),
                    h5r::H5R_type_t::H5R_OBJECT,
                    rp,
                    s.as_mut_ptr().cast(),
                    s.len(),
                );
                if let Some(v) = names.as_mut() {
                    v.push(dim_name(&clean_text(&s)));
                }
            }
            #[allow(deprecated)]
            h5d::H5Dvlen_reclaim(vlen, space, h5p::H5P_DEFAULT, buf.as_mut_ptr().cast());
        }
        if vlen >= 0 {
            h5t::H5Tclose(vlen);
        }
        if space >= 0 {
            h5s::H5Sclose(space);
        }
        h5a::H5Aclose(attr);
        names
    })
}

/// Reads a dataset or attribute holding text: variable-length strings (xarray's `str`), fixed-length
/// strings, or netCDF `char` arrays (1-byte strings or 8-bit integers with a trailing string-length
/// axis). Returns the raw strings (one per element) and whether they are single characters.
fn read_text_container(c: &hdf5::Container) -> Result<(Vec<String>, bool), String> {
    use hdf5::types::{TypeDescriptor as T, VarLenAscii, VarLenUnicode};
    let desc = c
        .dtype()
        .and_then(|t| t.to_descriptor())
        .map_err(|e| e.to_string())?;
    match desc {
        T::VarLenUnicode => Ok((
            c.read_raw::<VarLenUnicode>()
                .map_err(|e| e.to_string())?
                .iter()
                .map(|s| s.as_str().to_string())
                .collect(),
            false,
        )),
        T::VarLenAscii => Ok((
            c.read_raw::<VarLenAscii>()
                .map_err(|e| e.to_string())?
                .iter()
                .map(|s| s.as_str().to_string())
                .collect(),
            false,
        )),
        T::FixedAscii(w) | T::FixedUnicode(w) => {
            let bytes = read_fixed_bytes(c, w)?;
            if w == 1 {
                Ok((
                    bytes.iter().map(|b| (*b as char).to_string()).collect(),
                    true,
                ))
            } else {
                Ok((bytes.chunks(w).map(clean_text).collect(), false))
            }
        }
        T::Integer(hdf5::types::IntSize::U1) | T::Unsigned(hdf5::types::IntSize::U1) => {
            let bytes = c.read_raw::<u8>().map_err(|e| e.to_string())?;
            Ok((
                bytes.iter().map(|b| (*b as char).to_string()).collect(),
                true,
            ))
        }
        other => Err(format!("holds {other}, expected text")),
    }
}

/// Raw bytes of a fixed-length string dataset or attribute, read in its own file type.
fn read_fixed_bytes(c: &hdf5::Container, width: usize) -> Result<Vec<u8>, String> {
    use hdf5_sys::{h5a, h5d, h5i, h5p, h5s, h5t};
    let n: usize = c.shape().iter().product();
    let mut buf = vec![0u8; n * width];
    let status = hdf5::sync::sync(|| unsafe {
        let is_attr = h5i::H5Iget_type(c.id()) == h5i::H5I_type_t::H5I_ATTR;
        let ftype = if is_attr {
            h5a::H5Aget_type(c.id())
        } else {
            h5d::H5Dget_type(c.id())
        };
        if ftype < 0 {
            return -1;
        }
        let st = if is_attr {
            h5a::H5Aread(c.id(), ftype, buf.as_mut_ptr().cast())
        } else {
            h5d::H5Dread(
                c.id(),
                ftype,
                h5s::H5S_ALL,
                h5s::H5S_ALL,
                h5p::H5P_DEFAULT,
                buf.as_mut_ptr().cast(),
            )
        };
        h5t::H5Tclose(ftype);
        st
    });
    if status < 0 {
        return Err("cannot read the fixed-length strings".into());
    }
    Ok(buf)
}

impl NcSource for Nc4 {
    fn numeric(&mut self, name: &str) -> Result<Option<Var>, BemError> {
        use hdf5::types::TypeDescriptor as T;
        let Some(ds) = self.dataset(name)? else {
            return Ok(None);
        };
        let dims = self.dims(name, &ds)?;
        let desc = ds
            .dtype()
            .and_then(|t| t.to_descriptor())
            .map_err(|e| BemError::read(&self.path, name, e))?;
        if !matches!(desc, T::Float(_) | T::Integer(_) | T::Unsigned(_)) {
            return Err(BemError::invalid(
                &self.path,
                name,
                format!("holds {desc}, expected numbers"),
            ));
        }
        let mut data = ds
            .read_dyn::<f64>()
            .map_err(|e| BemError::read(&self.path, name, e))?;
        apply_fill(
            data.as_slice_mut().unwrap_or(&mut []),
            attr_f64s(&ds, "_FillValue").and_then(|v| v.first().copied()),
        );
        Ok(Some(Var { dims, data }))
    }

    fn text(&mut self, name: &str) -> Result<Option<Text>, BemError> {
        let Some(ds) = self.dataset(name)? else {
            return Ok(None);
        };
        let dims = self.dims(name, &ds)?;
        let shape = ds.shape();
        let (values, chars) =
            read_text_container(&ds).map_err(|e| BemError::invalid(&self.path, name, e))?;
        if chars {
            let bytes: Vec<u8> = values
                .iter()
                .map(|s| s.bytes().next().unwrap_or(0))
                .collect();
            return chars_to_strings(&self.path, name, dims, &shape, &bytes).map(Some);
        }
        Ok(Some(Text {
            dims,
            values: values.iter().map(|s| clean_text(s.as_bytes())).collect(),
        }))
    }
}

// ------------------------------------------------------------------------------------------------
// From variables to BemData
// ------------------------------------------------------------------------------------------------

fn describe_dims(v: &Var) -> String {
    let parts: Vec<String> = v
        .dims
        .iter()
        .zip(v.data.shape())
        .map(|(d, n)| format!("{d}: {n}"))
        .collect();
    format!("({})", parts.join(", "))
}

/// Brings `var` to the axis order `want` by dimension name. Extra axes of length 1 (Capytaine
/// keeps e.g. `g`, `rho`, `water_depth` as dimensions when they were swept) are dropped; any other
/// difference is a [`BemError::Shape`].
fn arrange(
    file: &Path,
    name: &str,
    var: Var,
    want: &[&str],
    expected: &str,
) -> Result<ArrayD<f64>, BemError> {
    let found = describe_dims(&var);
    let shape_err = || BemError::Shape {
        file: file.to_path_buf(),
        dataset: name.into(),
        expected: expected.into(),
        found: found.clone(),
    };
    let Var { mut dims, mut data } = var;
    for k in (0..dims.len()).rev() {
        if !want.contains(&dims[k].as_str()) {
            if data.shape()[k] != 1 {
                return Err(shape_err());
            }
            data = data.index_axis_move(Axis(k), 0);
            dims.remove(k);
        }
    }
    if dims.len() != want.len() {
        return Err(shape_err());
    }
    let perm = want
        .iter()
        .map(|w| dims.iter().position(|d| d == w))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(shape_err)?;
    Ok(data.permuted_axes(IxDyn(&perm)))
}

/// Checks the lengths of an arranged array against the sizes the rest of the file implies.
fn check_len(
    file: &Path,
    name: &str,
    a: &ArrayD<f64>,
    want: &[usize],
    expected: &str,
) -> Result<(), BemError> {
    if a.shape() != want {
        return Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: name.into(),
            expected: format!("{expected} with sizes {want:?}"),
            found: format!("{:?}", a.shape()),
        });
    }
    Ok(())
}

fn require_numeric(
    file: &Path,
    src: &mut dyn NcSource,
    name: &str,
    expected: &str,
) -> Result<Var, BemError> {
    src.numeric(name)?
        .ok_or_else(|| BemError::missing(file, name, expected))
}

/// A scalar variable (size-1 axes allowed), `None` when absent.
fn scalar(file: &Path, src: &mut dyn NcSource, name: &str) -> Result<Option<f64>, BemError> {
    match src.numeric(name)? {
        None => Ok(None),
        Some(v) => Ok(Some(
            arrange(file, name, v, &[], "a scalar")?
                .iter()
                .next()
                .copied()
                .unwrap_or(f64::NAN),
        )),
    }
}

/// The frequency grid: file indices of the finite ω kept, in increasing order, and of ω = ∞.
struct FreqGrid {
    omega: Vec<f64>,
    index: Vec<usize>,
    inf: Option<usize>,
    /// File indices of ω = 0 (dropped).
    zero: Vec<usize>,
    /// Frequencies dropped because the file has no results at all there (every coefficient NaN).
    unsolved: Vec<f64>,
}

/// The frequency dimension of a radiation variable (`omega` unless the problems were defined by
/// `freq`, `period`, `wavenumber` or `wavelength`).
fn frequency_dim(file: &Path, name: &str, v: &Var) -> Result<String, BemError> {
    v.dims.iter().find(|d| FREQ_DIMS.contains(&d.as_str())).cloned().ok_or_else(|| BemError::Shape {
        file: file.to_path_buf(),
        dataset: name.into(),
        expected: "a frequency dimension (omega, freq, period, wavenumber or wavelength) and radiating_dof, influenced_dof".into(),
        found: describe_dims(v),
    })
}

/// Reads `omega` along `dim` (length `n_file`) and sorts its entries out: NaN is an error, ∞ gives
/// A∞, 0 is dropped, finite entries for which `unsolved(i)` holds are dropped (Capytaine leaves NaN
/// where the problems were not solved, e.g. the lowest frequencies in finite depth), and the rest must be
/// strictly increasing (strictly decreasing is taken reversed when the grid was defined by period or
/// wavelength).
fn frequency_grid(
    file: &Path,
    src: &mut dyn NcSource,
    dim: &str,
    n_file: usize,
    unsolved: impl Fn(usize) -> bool,
) -> Result<FreqGrid, BemError> {
    let expected = format!("({dim}) float64, angular frequency in rad/s");
    let ov = require_numeric(file, src, "omega", &expected)?;
    let w: Vec<f64> = arrange(file, "omega", ov, &[dim], &expected)?
        .iter()
        .copied()
        .collect();
    if w.len() != n_file {
        return Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: "omega".into(),
            expected: format!("({dim}: {n_file}) like added_mass"),
            found: format!("({dim}: {})", w.len()),
        });
    }
    let mut finite = Vec::with_capacity(n_file);
    let mut inf = None;
    let mut zero = Vec::new();
    for (i, &x) in w.iter().enumerate() {
        if x.is_nan() {
            return Err(BemError::NonFinite {
                file: file.to_path_buf(),
                dataset: "omega".into(),
            });
        } else if x == f64::INFINITY {
            if inf.replace(i).is_some() {
                return Err(BemError::invalid(
                    file,
                    "omega",
                    "contains ω = ∞ more than once",
                ));
            }
        } else if x == 0.0 {
            zero.push(i);
        } else if x < 0.0 || !x.is_finite() {
            return Err(BemError::invalid(
                file,
                "omega",
                format!("element {i} = {x}: frequencies must be ≥ 0 (or +∞)"),
            ));
        } else {
            finite.push(i);
        }
    }
    // A grid defined by period or wavelength runs downwards in ω: take it reversed.
    let decreasing = finite.windows(2).all(|p| w[p[1]] < w[p[0]]);
    if finite.len() >= 2 && decreasing && (dim == "period" || dim == "wavelength") {
        finite.reverse();
    }
    if let Some(k) = finite.windows(2).position(|p| w[p[1]] <= w[p[0]]) {
        return Err(BemError::NotIncreasing {
            file: file.to_path_buf(),
            dataset: "omega".into(),
            index: finite[k + 1],
            prev: w[finite[k]],
            value: w[finite[k + 1]],
        });
    }
    let (dead, index): (Vec<usize>, Vec<usize>) = finite.into_iter().partition(|&i| unsolved(i));
    let omega = index.iter().map(|&i| w[i]).collect();
    Ok(FreqGrid {
        omega,
        index,
        inf,
        zero,
        unsolved: dead.iter().map(|&i| w[i]).collect(),
    })
}

/// The bodies and, for each file dof index, its global dof index 6·body + dof.
struct Dofs {
    bodies: Vec<String>,
    radiating: Vec<usize>,
    influenced: Vec<usize>,
}

fn split_label<'a>(label: &'a str, default_body: &'a str) -> (&'a str, &'a str) {
    match label.rsplit_once("__") {
        Some((b, d)) => (b, d),
        None => (default_body, label),
    }
}

/// Maps labels (`Heave` or `body__Heave`) to global dof indices, bodies in order of appearance
/// (`order` fixes it when given), checking that every body has exactly the six rigid-body dofs.
fn map_labels(
    file: &Path,
    name: &str,
    labels: &[String],
    default_body: &str,
    order: Option<&[String]>,
) -> Result<(Vec<String>, Vec<usize>), BemError> {
    let mut bodies: Vec<String> = order.map(|o| o.to_vec()).unwrap_or_default();
    let mut seen: Vec<[Option<usize>; 6]> = vec![[None; 6]; bodies.len()];
    let mut map = Vec::with_capacity(labels.len());
    for (i, l) in labels.iter().enumerate() {
        let (b, d) = split_label(l, default_body);
        let bi = match bodies.iter().position(|x| x == b) {
            Some(k) => k,
            None if order.is_some() => {
                return Err(BemError::invalid(file, name, format!("label {l:?} names body {b:?}, which radiating_dof does not have ({bodies:?})")));
            }
            None => {
                bodies.push(b.to_string());
                seen.push([None; 6]);
                bodies.len() - 1
            }
        };
        let Some(di) = DOF_NAMES.iter().position(|x| x.eq_ignore_ascii_case(d)) else {
            return Err(BemError::invalid(
                file,
                name,
                format!("label {l:?}: dof {d:?} is not a rigid-body dof (expected {DOF_NAMES:?}; generalized dofs are not supported)"),
            ));
        };
        if let Some(j) = seen[bi][di] {
            return Err(BemError::invalid(
                file,
                name,
                format!(
                    "labels {:?} and {l:?} are the same dof of body {b:?}",
                    labels[j]
                ),
            ));
        }
        seen[bi][di] = Some(i);
        map.push(6 * bi + di);
    }
    for (bi, s) in seen.iter().enumerate() {
        if s.iter().any(|x| x.is_none()) {
            let missing: Vec<&str> = DOF_NAMES
                .iter()
                .zip(s)
                .filter(|(_, x)| x.is_none())
                .map(|(n, _)| *n)
                .collect();
            return Err(BemError::invalid(
                file,
                name,
                format!(
                    "body {:?} lacks the dofs {missing:?}: each body needs exactly {DOF_NAMES:?}",
                    bodies[bi]
                ),
            ));
        }
    }
    Ok((bodies, map))
}

fn labels(file: &Path, src: &mut dyn NcSource, name: &str) -> Result<Vec<String>, BemError> {
    let t = src.text(name)?.ok_or_else(|| {
        BemError::missing(
            file,
            name,
            format!("({name}) strings such as \"Heave\" or \"body__Heave\""),
        )
    })?;
    if t.dims.len() != 1 || t.dims[0] != name {
        return Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: name.into(),
            expected: format!("({name}) strings"),
            found: format!("{:?}", t.dims),
        });
    }
    Ok(t.values)
}

fn dofs(file: &Path, src: &mut dyn NcSource) -> Result<Dofs, BemError> {
    let rad = labels(file, src, "radiating_dof")?;
    let inf = labels(file, src, "influenced_dof")?;
    let body_name = match src.text("body_name")? {
        Some(t) if t.values.len() == 1 && !t.values[0].is_empty() && !t.values[0].contains('+') => {
            t.values[0].clone()
        }
        _ => "body1".to_string(),
    };
    let (bodies, radiating) = map_labels(file, "radiating_dof", &rad, &body_name, None)?;
    let (_, influenced) = map_labels(file, "influenced_dof", &inf, &body_name, Some(&bodies))?;
    Ok(Dofs {
        bodies,
        radiating,
        influenced,
    })
}

/// Values of Capytaine's Nemoh-style `Hydrostatics*.dat`.
#[derive(Debug, PartialEq)]
struct Hydrostatics {
    cb: [f64; 3],
    cg: [f64; 3],
    displacement: f64,
}

/// Parses `XF = x_b - XG = x_g` (three lines: x, y, z) and `Displacement = V`.
fn parse_hydrostatics(file: &Path, text: &str) -> Result<Hydrostatics, BemError> {
    let bad = |why: String| BemError::invalid(file, "Hydrostatics", why);
    let after = |line: &str, key: &str| -> Option<f64> {
        let rest = &line[line.find(key)? + key.len()..];
        let rest = rest.trim_start().strip_prefix('=')?.trim_start();
        let tok: String = rest.chars().take_while(|c| !c.is_whitespace()).collect();
        tok.parse().ok()
    };
    let mut xf = Vec::new();
    let mut xg = Vec::new();
    let mut disp = None;
    for (n, line) in text.lines().enumerate() {
        if line.contains("XF") {
            match (after(line, "XF"), after(line, "XG")) {
                (Some(f), Some(g)) => {
                    xf.push(f);
                    xg.push(g);
                }
                _ => {
                    return Err(bad(format!(
                        "line {}: cannot read {line:?} as `XF = <number> - XG = <number>`",
                        n + 1
                    )))
                }
            }
        } else if line.contains("Displacement") {
            disp = Some(after(line, "Displacement").ok_or_else(|| {
                bad(format!(
                    "line {}: cannot read {line:?} as `Displacement = <number>`",
                    n + 1
                ))
            })?);
        }
    }
    if xf.len() != 3 {
        return Err(bad(format!(
            "expected 3 `XF = .. - XG = ..` lines (x, y, z), found {}",
            xf.len()
        )));
    }
    let displacement = disp.ok_or_else(|| bad("no `Displacement = ..` line".into()))?;
    if !(xf.iter().chain(&xg).all(|v| v.is_finite()) && displacement.is_finite()) {
        return Err(BemError::NonFinite {
            file: file.to_path_buf(),
            dataset: "Hydrostatics".into(),
        });
    }
    Ok(Hydrostatics {
        cb: [xf[0], xf[1], xf[2]],
        cg: [xg[0], xg[1], xg[2]],
        displacement,
    })
}

/// Parses a Nemoh `KH*.dat` (6 rows of 6 numbers).
fn parse_kh(file: &Path, text: &str) -> Result<Array2<f64>, BemError> {
    let vals: Vec<f64> = text
        .split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| BemError::invalid(file, "KH", format!("{t:?} is not a number")))
        })
        .collect::<Result<_, _>>()?;
    if vals.len() != 36 {
        return Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: "KH".into(),
            expected: "6 × 6 numbers".into(),
            found: format!("{} numbers", vals.len()),
        });
    }
    if !vals.iter().all(|v| v.is_finite()) {
        return Err(BemError::NonFinite {
            file: file.to_path_buf(),
            dataset: "KH".into(),
        });
    }
    Ok(Array2::from_shape_vec((6, 6), vals).expect("36 values"))
}

/// The sidecar file names Capytaine's `export_hydrostatics` uses for body `i` of `n`.
fn sidecar_names(stem: &str, i: usize, n: usize) -> Vec<String> {
    if n == 1 {
        vec![format!("{stem}.dat"), format!("{stem}_0.dat")]
    } else {
        vec![format!("{stem}_{i}.dat")]
    }
}

/// Finds and reads the first existing sidecar; `Ok(None)` with the names looked for when none is there.
fn read_sidecar<T>(
    dir: &Path,
    names: &[String],
    parse: impl Fn(&Path, &str) -> Result<T, BemError>,
) -> Result<Result<(PathBuf, T), Vec<PathBuf>>, BemError> {
    let candidates: Vec<PathBuf> = names.iter().map(|n| dir.join(n)).collect();
    for p in &candidates {
        if p.is_file() {
            let text = std::fs::read_to_string(p).map_err(|e| BemError::Open {
                file: p.clone(),
                reason: e.to_string(),
            })?;
            return Ok(Ok((p.clone(), parse(p, &text)?)));
        }
    }
    Ok(Err(candidates))
}

fn show_paths(p: &[PathBuf]) -> String {
    p.iter()
        .map(|x| x.display().to_string())
        .collect::<Vec<_>>()
        .join(" or ")
}

/// Fills a (6N × 6N) global matrix from a file-indexed (influenced, radiating) matrix.
fn to_global(a: &ndarray::ArrayViewD<f64>, d: &Dofs, n: usize) -> Array2<f64> {
    let mut out = Array2::zeros((n, n));
    for (i, &gi) in d.influenced.iter().enumerate() {
        for (j, &gj) in d.radiating.iter().enumerate() {
            out[[gi, gj]] = a[[i, j]];
        }
    }
    out
}

/// The order of x, y, z along `space_coordinate` (labels when the file has them).
fn xyz_order(file: &Path, src: &mut dyn NcSource) -> Result<[usize; 3], BemError> {
    let Some(t) = src.text("space_coordinate")? else {
        return Ok([0, 1, 2]);
    };
    let p = |s: &str| t.values.iter().position(|v| v.eq_ignore_ascii_case(s));
    match (p("x"), p("y"), p("z")) {
        (Some(x), Some(y), Some(z)) if t.values.len() == 3 => Ok([x, y, z]),
        _ => Err(BemError::invalid(
            file,
            "space_coordinate",
            format!("labels {:?}, expected [\"x\", \"y\", \"z\"]", t.values),
        )),
    }
}

/// Reads per-body variables (Capytaine 3: `rotation_center`, `center_of_mass`,
/// `center_of_buoyancy` over (body, space_coordinate), `disp_mass` over (body); a single body may
/// have the body axis squeezed out). Rows are matched to the bodies by the `body` labels, or by
/// order when there are none; a row with NaN (Capytaine's "not defined") gives `None`.
struct PerBody<'a> {
    file: &'a Path,
    bodies: &'a [String],
    labels: &'a Option<Vec<String>>,
    xyz: [usize; 3],
}

impl PerBody<'_> {
    fn rows(
        &self,
        src: &mut dyn NcSource,
        name: &str,
        points: bool,
    ) -> Result<Vec<Option<Vec<f64>>>, BemError> {
        let nb = self.bodies.len();
        let Some(v) = src.numeric(name)? else {
            return Ok(vec![None; nb]);
        };
        let expected = if points {
            "(body, space_coordinate) float64"
        } else {
            "(body) float64"
        };
        let found = describe_dims(&v);
        let shape_err = || BemError::Shape {
            file: self.file.to_path_buf(),
            dataset: name.into(),
            expected: format!("{expected} for {nb} bodies"),
            found: found.clone(),
        };
        let has_body = v.dims.iter().any(|x| x == "body");
        let want: &[&str] = match (has_body, points) {
            (true, true) => &["body", "space_coordinate"],
            (true, false) => &["body"],
            (false, true) => &["space_coordinate"],
            (false, false) => &[],
        };
        let mut a = arrange(self.file, name, v, want, expected)?;
        if !has_body {
            if nb != 1 {
                return Err(shape_err());
            }
            a = a.insert_axis(Axis(0));
        }
        if !points {
            a = a.insert_axis(Axis(1));
        }
        if a.shape()[1] != if points { 3 } else { 1 } {
            return Err(shape_err());
        }
        let rows = a.shape()[0];
        let mut out = Vec::with_capacity(nb);
        for (b, body) in self.bodies.iter().enumerate() {
            let r = match self.labels {
                Some(l) if l.len() == rows && has_body => l.iter().position(|x| x == body),
                _ if rows == nb => Some(b),
                _ => return Err(shape_err()),
            };
            out.push(
                r.map(|r| {
                    a.index_axis(Axis(0), r)
                        .iter()
                        .copied()
                        .collect::<Vec<f64>>()
                })
                .filter(|v| v.iter().all(|x| x.is_finite())),
            );
        }
        Ok(out)
    }

    fn points(
        &self,
        src: &mut dyn NcSource,
        name: &str,
    ) -> Result<Vec<Option<[f64; 3]>>, BemError> {
        let [x, y, z] = self.xyz;
        Ok(self
            .rows(src, name, true)?
            .into_iter()
            .map(|r| r.map(|v| [v[x], v[y], v[z]]))
            .collect())
    }

    fn scalars(&self, src: &mut dyn NcSource, name: &str) -> Result<Vec<Option<f64>>, BemError> {
        Ok(self
            .rows(src, name, false)?
            .into_iter()
            .map(|r| r.map(|v| v[0]))
            .collect())
    }
}

fn build(file: &Path, src: &mut dyn NcSource) -> Result<BemData, BemError> {
    let mut warnings = Vec::new();
    let dir = file.parent().map(Path::to_path_buf).unwrap_or_default();

    // -- the frequency-dependent variables, by dimension name, still indexed as in the file
    let am_var = require_numeric(file, src, "added_mass", EXPECT_RADIATION)?;
    let fdim = frequency_dim(file, "added_mass", &am_var)?;
    let fdim = fdim.as_str();
    let d = dofs(file, src)?;
    let nb = d.bodies.len();
    let n = 6 * nb;
    let (n_rad, n_inf) = (d.radiating.len(), d.influenced.len());
    let n_file = am_var.data.shape()[am_var.dims.iter().position(|x| x == fdim).unwrap_or(0)];
    let radiation = |name: &str, var: Var| -> Result<ArrayD<f64>, BemError> {
        let a = arrange(
            file,
            name,
            var,
            &[fdim, "influenced_dof", "radiating_dof"],
            EXPECT_RADIATION,
        )?;
        check_len(file, name, &a, &[n_file, n_inf, n_rad], EXPECT_RADIATION)?;
        Ok(a)
    };
    let am = radiation("added_mass", am_var)?;
    let rd = radiation(
        "radiation_damping",
        require_numeric(file, src, "radiation_damping", EXPECT_RADIATION)?,
    )?;

    let exc_var = match src.numeric("excitation_force")? {
        Some(v) => v,
        None => match (
            src.numeric("diffraction_force")?,
            src.numeric("Froude_Krylov_force")?,
        ) {
            (Some(df), Some(fk)) if df.dims == fk.dims && df.data.shape() == fk.data.shape() => {
                warnings.push(format!(
                    "{}: no `excitation_force`; used diffraction_force + Froude_Krylov_force",
                    file.display()
                ));
                Var {
                    dims: df.dims,
                    data: df.data + fk.data,
                }
            }
            _ => {
                return Err(BemError::missing(
                    file,
                    "excitation_force",
                    EXPECT_EXCITATION,
                ))
            }
        },
    };
    let hv = require_numeric(file, src, "wave_direction", "(wave_direction) float64, rad")?;
    let headings: Vec<f64> = arrange(
        file,
        "wave_direction",
        hv,
        &["wave_direction"],
        "(wave_direction) float64, rad",
    )?
    .iter()
    .copied()
    .collect();
    if !headings.iter().all(|v| v.is_finite()) {
        return Err(BemError::NonFinite {
            file: file.to_path_buf(),
            dataset: "wave_direction".into(),
        });
    }
    let (re, im) = match src.text("complex")? {
        Some(t) => {
            let p = |s: &str| t.values.iter().position(|v| v.eq_ignore_ascii_case(s));
            match (p("re"), p("im")) {
                (Some(r), Some(i)) if t.values.len() == 2 => (r, i),
                _ => {
                    return Err(BemError::invalid(
                        file,
                        "complex",
                        format!("labels {:?}, expected [\"re\", \"im\"]", t.values),
                    ))
                }
            }
        }
        None => (0, 1),
    };
    let ex = arrange(
        file,
        "excitation_force",
        exc_var,
        &["complex", fdim, "wave_direction", "influenced_dof"],
        EXPECT_EXCITATION,
    )?;
    check_len(
        file,
        "excitation_force",
        &ex,
        &[2, n_file, headings.len(), n_inf],
        EXPECT_EXCITATION,
    )?;

    // -- the frequency grid; a frequency whose radiation results are all NaN was not solved (the
    //    Capytaine 2.3.1 reference files have such rows at their lowest frequencies in finite
    //    depth, with the diffraction part NaN too) and is dropped with the excitation there
    let all_nan = |a: ndarray::ArrayViewD<f64>| a.iter().all(|v| v.is_nan());
    let unsolved =
        |i: usize| all_nan(am.index_axis(Axis(0), i)) && all_nan(rd.index_axis(Axis(0), i));
    let grid = frequency_grid(file, src, fdim, n_file, unsolved)?;
    let nw = grid.omega.len();
    if !grid.zero.is_empty() {
        warnings.push(format!(
            "{}: dropped the ω = 0 entry of `omega` (not used by the time-domain model)",
            file.display()
        ));
    }
    if !grid.unsolved.is_empty() {
        warnings.push(format!(
            "{}: dropped {} frequencies without radiation results (added_mass and radiation_damping all NaN): ω = {:?} rad/s",
            file.display(),
            grid.unsolved.len(),
            grid.unsolved
        ));
    }

    // -- radiation: [[w, force = influenced, motion = radiating]]
    let on_grid = |name: &str, a: &ArrayD<f64>| -> Result<Array3<f64>, BemError> {
        let mut out = Array3::<f64>::zeros((nw, n, n));
        for (k, &fi) in grid.index.iter().enumerate() {
            let m = to_global(&a.index_axis(Axis(0), fi), &d, n);
            if !m.iter().all(|v| v.is_finite()) {
                return Err(BemError::NonFinite {
                    file: file.to_path_buf(),
                    dataset: name.into(),
                });
            }
            out.index_axis_mut(Axis(0), k).assign(&m);
        }
        Ok(out)
    };
    let added_mass = on_grid("added_mass", &am)?;
    let radiation_damping = on_grid("radiation_damping", &rd)?;
    let inf_solved = grid.inf.filter(|&fi| !all_nan(am.index_axis(Axis(0), fi)));
    if grid.inf.is_some() && inf_solved.is_none() {
        warnings.push(format!(
            "{}: the ω = ∞ entry of added_mass is all NaN (not solved); ignored",
            file.display()
        ));
    }
    let added_mass_inf = match inf_solved {
        Some(fi) => {
            let a = to_global(&am.index_axis(Axis(0), fi), &d, n);
            if !a.iter().all(|v| v.is_finite()) {
                return Err(BemError::NonFinite {
                    file: file.to_path_buf(),
                    dataset: "added_mass (at omega = inf)".into(),
                });
            }
            a
        }
        None => {
            warnings.push(format!(
                "{}: A∞ estimated from A(ω), B(ω) by Ogilvie's relation (no ω = ∞ in file)",
                file.display()
            ));
            irf::estimate_added_mass_inf(&grid.omega, &added_mass, &radiation_damping)
        }
    };

    // -- excitation, conjugated from Capytaine's e^{−iωt} to e^{+iωt}
    let mut excitation = Array3::<Complex64>::zeros((n, headings.len(), nw));
    for (k, &fi) in grid.index.iter().enumerate() {
        for h in 0..headings.len() {
            for (i, &gi) in d.influenced.iter().enumerate() {
                let (x, y) = (ex[[re, fi, h, i]], ex[[im, fi, h, i]]);
                if !(x.is_finite() && y.is_finite()) {
                    return Err(BemError::NonFinite {
                        file: file.to_path_buf(),
                        dataset: "excitation_force".into(),
                    });
                }
                excitation[[gi, h, k]] = Complex64::new(x, -y);
            }
        }
    }

    // -- scalars
    let g = match scalar(file, src, "g")? {
        Some(v) => v,
        None => {
            warnings.push(format!("{}: no `g`; assumed g = 9.81 m/s²", file.display()));
            9.81
        }
    };
    let rho = match scalar(file, src, "rho")? {
        Some(v) => v,
        None => {
            warnings.push(format!(
                "{}: no `rho`; assumed ρ = 1000 kg/m³",
                file.display()
            ));
            1000.0
        }
    };
    let water_depth = match scalar(file, src, "water_depth")? {
        Some(h) if h == f64::INFINITY => None,
        Some(h) if h.is_finite() && h > 0.0 => Some(h),
        Some(h) => {
            return Err(BemError::invalid(
                file,
                "water_depth",
                format!("{h} is not a positive depth or +inf"),
            ))
        }
        None => {
            warnings.push(format!(
                "{}: no `water_depth`; assumed infinite depth",
                file.display()
            ));
            None
        }
    };
    if let Some(u) = scalar(file, src, "forward_speed")? {
        if u != 0.0 {
            warnings.push(format!("{}: forward_speed = {u} m/s: coefficients are for a body with forward speed (encounter frequency)", file.display()));
        }
    }

    // -- hydrostatic stiffness (from the .nc; the KH*.dat sidecars as fallback and cross-check)
    let k_nc = match src.numeric("hydrostatic_stiffness")? {
        Some(v) => {
            let expected = "(influenced_dof, radiating_dof) float64";
            let a = arrange(
                file,
                "hydrostatic_stiffness",
                v,
                &["influenced_dof", "radiating_dof"],
                expected,
            )?;
            check_len(file, "hydrostatic_stiffness", &a, &[n_inf, n_rad], expected)?;
            let k = to_global(&a.view(), &d, n);
            if !k.iter().all(|v| v.is_finite()) {
                return Err(BemError::NonFinite {
                    file: file.to_path_buf(),
                    dataset: "hydrostatic_stiffness".into(),
                });
            }
            Some(k)
        }
        None => None,
    };
    if let Some(k) = &k_nc {
        let scale = k.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let off = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|(i, j)| i / 6 != j / 6)
            .fold(0.0f64, |m, (i, j)| m.max(k[[i, j]].abs()));
        if off > 1e-9 * scale {
            warnings.push(format!("{}: hydrostatic_stiffness has body-to-body terms (max |K| = {off:.3e}); only the diagonal 6×6 blocks are used", file.display()));
        }
    }

    // -- bodies: reference point, buoyancy, stiffness. Capytaine 3 stores the points per body in
    //    the file; otherwise they come from the Hydrostatics*.dat sidecars.
    let body_labels = match src.text("body")? {
        Some(t) if t.dims.len() <= 1 => Some(t.values),
        _ => None,
    };
    let xyz = xyz_order(file, src)?;
    let ctx = PerBody {
        file,
        bodies: &d.bodies,
        labels: &body_labels,
        xyz,
    };
    let rotation_center = ctx.points(src, "rotation_center")?;
    let center_of_mass = ctx.points(src, "center_of_mass")?;
    let center_of_buoyancy = ctx.points(src, "center_of_buoyancy")?;
    let disp_mass = ctx.scalars(src, "disp_mass")?;
    let mut bodies = Vec::with_capacity(nb);
    for (b, name) in d.bodies.iter().enumerate() {
        let hs = read_sidecar(
            &dir,
            &sidecar_names("Hydrostatics", b, nb),
            parse_hydrostatics,
        )?;
        let kh = read_sidecar(&dir, &sidecar_names("KH", b, nb), parse_kh)?;
        let block = |k: &Array2<f64>| {
            k.slice(ndarray::s![6 * b..6 * b + 6, 6 * b..6 * b + 6])
                .to_owned()
        };
        let k_hs = match (&k_nc, &kh) {
            (Some(k), Ok((kp, kf))) => {
                let kb = block(k);
                let scale = kb
                    .iter()
                    .chain(kf.iter())
                    .fold(0.0f64, |m, v| m.max(v.abs()));
                let diff = (&kb - kf).iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if diff > 1e-3 * scale {
                    warnings.push(format!(
                        "{}: body {name:?}: hydrostatic_stiffness differs from {} by up to {diff:.3e}; using the .nc values",
                        file.display(),
                        kp.display()
                    ));
                }
                kb
            }
            (Some(k), Err(_)) => block(k),
            (None, Ok((kp, kf))) => {
                warnings.push(format!(
                    "{}: no `hydrostatic_stiffness`; body {name:?} uses {}",
                    file.display(),
                    kp.display()
                ));
                kf.clone()
            }
            (None, Err(looked)) => {
                return Err(BemError::missing(
                    file,
                    "hydrostatic_stiffness",
                    format!(
                        "(influenced_dof, radiating_dof) float64, or a sidecar {}",
                        show_paths(looked)
                    ),
                ));
            }
        };
        if k_hs.iter().all(|v| *v == 0.0) {
            warnings.push(format!(
                "{}: body {name:?}: hydrostatic stiffness is all zeros (no restoring force)",
                file.display()
            ));
        }

        let (hs_path, hs, looked) = match hs {
            Ok((p, h)) => (Some(p), Some(h), Vec::new()),
            Err(looked) => (None, None, looked),
        };
        // Centre of gravity as known from the file or the sidecar.
        let com = center_of_mass[b].or(hs.as_ref().map(|h| h.cg));
        let reference = rotation_center[b].or(com);
        if let (Some(r), Some(c)) = (rotation_center[b], com) {
            if r.iter().zip(&c).any(|(x, y)| (x - y).abs() > 1e-3) {
                warnings.push(format!(
                    "{}: body {name:?}: reference point = rotation_center {r:?}, but the centre of gravity is {c:?}{}",
                    file.display(),
                    hs_path.as_ref().filter(|_| center_of_mass[b].is_none()).map(|p| format!(" (XG of {})", p.display())).unwrap_or_default()
                ));
            }
        }
        let cb = center_of_buoyancy[b].or(hs.as_ref().map(|h| h.cb));
        let volume = disp_mass[b]
            .map(|m| m / rho)
            .or(hs.as_ref().map(|h| h.displacement));
        if reference.is_none() || volume.is_none() {
            let mass = src.numeric("inertia_matrix")?.and_then(|v| {
                let a = arrange(
                    file,
                    "inertia_matrix",
                    v,
                    &["influenced_dof", "radiating_dof"],
                    "",
                )
                .ok()?;
                (a.shape() == [n_inf, n_rad])
                    .then(|| to_global(&a.view(), &d, n)[[6 * b + 2, 6 * b + 2]])
            });
            let hint = match mass {
                Some(m) if volume.is_none() && m.is_finite() && m > 0.0 => {
                    format!(" (inertia_matrix gives mass {m:.6e} kg, i.e. V = m/ρ = {:.6e} m³ if the body floats freely)", m / rho)
                }
                _ => String::new(),
            };
            let what = match (reference.is_none(), volume.is_none()) {
                (true, true) => "no reference point or displacement",
                (true, false) => "no reference point (rotation_center, center_of_mass)",
                _ => "no displacement (disp_mass)",
            };
            let mut assumed = Vec::new();
            if reference.is_none() {
                assumed.push("cg = (0, 0, 0)".to_string());
            }
            if volume.is_none() {
                assumed.push(format!("disp_vol = 0 (no buoyancy force){hint}"));
            }
            if cb.is_none() {
                assumed.push("centre of buoyancy unknown".into());
            }
            if com.is_none() {
                assumed.push("cannot tell whether K_hs includes the weight terms".into());
            }
            warnings.push(format!(
                "{}: body {name:?}: the file gives {what} and no hydrostatics file {} was found: assumed {}",
                file.display(),
                show_paths(&looked),
                assumed.join("; ")
            ));
        }
        let (cg, disp_vol) = (reference.unwrap_or([0.0; 3]), volume.unwrap_or(0.0));
        bodies.push(BemBody {
            name: name.clone(),
            cg,
            cb,
            disp_vol,
            k_hs,
        });
    }

    let data = BemData {
        source: file.to_path_buf(),
        code: "Capytaine".into(),
        rho,
        g,
        water_depth,
        omega: grid.omega,
        headings,
        bodies,
        added_mass,
        added_mass_inf,
        radiation_damping,
        excitation,
        radiation_irf: None,
        excitation_irf: None,
        warnings,
    };
    data.validate()?;
    Ok(data)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_capytaine_parse_hydrostatics() {
        let t = "XF = -0.0000 - XG =  0.0000 \nXF =  0.0000 - XG =  0.0000 \nXF = -1.8736 - XG = -2.0000 \nDisplacement = 2.613640E+02";
        let h = parse_hydrostatics(Path::new("H.dat"), t).unwrap();
        assert_eq!(h.cg, [0.0, 0.0, -2.0]);
        assert_eq!(h.cb[2], -1.8736);
        assert_eq!(h.displacement, 261.364);
        let t = "XF =  0.0000 - XG =  0.0000\nXF =  0.0000 - XG =  0.0000\nXF =-10.1500 - XG =-10.9000\nDisplacement = 4.870800E+01";
        let h = parse_hydrostatics(Path::new("H.dat"), t).unwrap();
        assert_eq!((h.cb[2], h.cg[2], h.displacement), (-10.15, -10.9, 48.708));
        let e = parse_hydrostatics(Path::new("H.dat"), "XF = 1 - XG = 2")
            .unwrap_err()
            .to_string();
        assert!(e.contains("H.dat") && e.contains("3"), "{e}");
    }

    #[test]
    fn test_capytaine_labels() {
        let l: Vec<String> = [
            "b__Heave", "a__Surge", "a__Sway", "a__Heave", "a__Roll", "a__Pitch", "a__Yaw",
            "b__Surge", "b__Sway", "b__Roll", "b__Pitch", "b__Yaw",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let (bodies, map) =
            map_labels(Path::new("x.nc"), "radiating_dof", &l, "body1", None).unwrap();
        assert_eq!(bodies, ["b", "a"]);
        assert_eq!(map[0], 2);
        assert_eq!(map[1], 6);
        let bad: Vec<String> = ["Surge", "Sway", "Heave", "Roll", "Pitch"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let e = map_labels(Path::new("x.nc"), "radiating_dof", &bad, "body1", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("Yaw") && e.contains("radiating_dof"), "{e}");
    }
}
