//! The NetCDF-4 back end: an HDF5 file (signature `\x89HDF`) read with the `hdf5` crate, what
//! xarray writes with the netcdf4 or h5netcdf engines. Dimension names come from the HDF5
//! dimension scales (`DIMENSION_LIST`) or netCDF-4's `_Netcdf4Coordinates` ids.

use super::{apply_fill, chars_to_strings, clean_text, NcSource, Text, Var};
use crate::bem::{limits, BemError};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub(super) struct Nc4 {
    path: PathBuf,
    file: hdf5::File,
    /// netCDF-4 dimension ids (`_Netcdf4Dimid` of the dimension-scale datasets) → names.
    dim_ids: HashMap<i64, String>,
}

/// HDF5 objects that back netCDF dimensions without a coordinate variable may carry this prefix.
const NON_COORD_PREFIX: &str = "_nc4_non_coord_";

impl Nc4 {
    pub(super) fn open(path: &Path) -> Result<Self, BemError> {
        crate::bem::h5util::guard(path)?;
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
        if name.is_empty() || name.contains('/') {
            return Ok(None);
        }
        if !self.file.link_exists(name) {
            // `link_exists` is also `false` when the root group cannot be read: tell them apart
            return self.file.member_names().map(|_| None).map_err(|e| {
                BemError::read(
                    &self.path,
                    name,
                    format!("cannot list the root group, the file is likely corrupt ({e})"),
                )
            });
        }
        self.file.dataset(name).map(Some).map_err(|e| {
            BemError::read(
                &self.path,
                name,
                format!("cannot open it as a dataset ({e})"),
            )
        })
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
            Some(d) => Err(BemError::invalid(
                &self.path,
                name,
                format!(
                    "has {rank} axes but names \
                {} dimensions {d:?}",
                    d.len()
                ),
            )),
            None => Err(BemError::invalid(
                &self.path,
                name,
                "has no dimension names (neither DIMENSION_LIST nor _Netcdf4Coordinates): not a \
                    NetCDF-4 variable",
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
    use hdf5_sys::{h5a, h5p, h5r, h5s, h5t};
    use std::ffi::CString;
    if !has_attr(ds, "DIMENSION_LIST") {
        return None;
    }
    let cname = CString::new("DIMENSION_LIST").ok()?;
    // SAFETY: `ds.id()` is an open dataset for the borrow of `ds` and `cname` outlives the calls;
    // every id opened here (attr, space, vlen) is checked before use and closed before returning;
    // `buf` holds `n` `hvl_t`, the attribute's element count, which is what H5Aread writes with
    // the vlen type; each `hv.p` is checked non-null with `hv.len >= 1` object references; `s`
    // has the `len + 1` bytes H5Rget_name asked for; the vlen memory is reclaimed with the same
    // type and space. Everything runs under the hdf5 crate's global lock (`sync`).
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
                    h5r::H5R_type_t::H5R_OBJECT1,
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
                    h5r::H5R_type_t::H5R_OBJECT1,
                    rp,
                    s.as_mut_ptr().cast(),
                    s.len(),
                );
                if let Some(v) = names.as_mut() {
                    v.push(dim_name(&clean_text(&s)));
                }
            }
            h5t::H5Treclaim(vlen, space, h5p::H5P_DEFAULT, buf.as_mut_ptr().cast());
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

/// Reads a dataset or attribute holding text: variable-length strings (xarray's `str`),
/// fixed-length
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
    let bytes = n
        .checked_mul(width)
        .filter(|&b| b <= limits::MAX_TEXT_BYTES)
        .ok_or_else(|| {
            format!(
                "declares {n} strings of {width} bytes, more than the limit of {} bytes \
                (bem::limits::MAX_TEXT_BYTES)",
                limits::MAX_TEXT_BYTES
            )
        })?;
    let mut buf = vec![0u8; bytes];
    // SAFETY: `c.id()` is an open attribute or dataset for the borrow of `c`; `ftype` is checked
    // before use and closed; `buf` has n·width bytes, exactly the n elements of the container's
    // own fixed-length string type of width `width` that H5Aread/H5Dread write in that type.
    // Everything runs under the hdf5 crate's global lock (`sync`).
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
        // the declared shape first: a variable declaring 10⁹ values is refused unread
        limits::check_elements(
            &self.path,
            name,
            &ds.shape(),
            limits::MAX_DATASET_ELEMENTS,
            "bem::limits::MAX_DATASET_ELEMENTS",
        )?;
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
        let shape = ds.shape();
        limits::check_elements(
            &self.path,
            name,
            &shape,
            limits::MAX_TEXT_ELEMENTS,
            "bem::limits::MAX_TEXT_ELEMENTS",
        )?;
        let dims = self.dims(name, &ds)?;
        // variable-length strings declaring more than the text limit are refused before libhdf5
        // allocates for them (`bem::h5_vlen_guard`)
        let elements = limits::element_count(&shape).unwrap_or(usize::MAX);
        crate::bem::h5_vlen_guard::check(&self.path, &ds, elements)
            .map_err(|e| BemError::invalid(&self.path, name, e))?;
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
