//! Small helpers over the `hdf5` crate that turn every failure into a [`BemError`] naming the
//! file and the dataset.

use super::BemError;
use hdf5::types::{FixedAscii, FixedUnicode, VarLenAscii, VarLenUnicode};
use std::path::{Path, PathBuf};

/// An open HDF5 file plus its path, for messages.
pub(crate) struct H5 {
    pub file: hdf5::File,
    pub path: PathBuf,
}

/// A numeric dataset read as f64 in row-major (C) order with its shape.
#[derive(Clone, Debug)]
pub(crate) struct Num {
    pub shape: Vec<usize>,
    pub data: Vec<f64>,
}

impl Num {
    /// The shape with every axis of length 1 removed (BEMIO writes vectors as (n, 1) or (n,) and
    /// scalars as (1, 1), (1,) or ()).
    pub fn squeezed(&self) -> Vec<usize> {
        self.shape.iter().copied().filter(|&d| d != 1).collect()
    }
}

impl H5 {
    pub fn open(path: &Path) -> Result<Self, BemError> {
        if !path.exists() {
            return Err(BemError::Open {
                file: path.to_path_buf(),
                reason: "no such file".into(),
            });
        }
        // HDF5's core driver: the file is read into memory in one go at open (coefficient files
        // are at most tens of MB) instead of ~100 small preads, one per dataset piece; read-only,
        // so nothing is written back
        let file = hdf5::File::with_options()
            .with_fapl(|p| p.core_filebacked(false))
            .open(path)
            .map_err(|e| BemError::Open {
                file: path.to_path_buf(),
                reason: format!("not a readable HDF5 file ({e})"),
            })?;
        Ok(H5 {
            file,
            path: path.to_path_buf(),
        })
    }

    pub fn has(&self, name: &str) -> bool {
        // `link_exists` fails on missing intermediate groups; walk the path instead.
        let mut cur = String::new();
        for part in name.split('/').filter(|p| !p.is_empty()) {
            if !cur.is_empty() {
                cur.push('/');
            }
            cur.push_str(part);
            if !self.file.link_exists(&cur) {
                return false;
            }
        }
        !cur.is_empty()
    }

    fn dataset(&self, name: &str, expected: &str) -> Result<hdf5::Dataset, BemError> {
        if !self.has(name) {
            return Err(BemError::missing(&self.path, name, expected));
        }
        self.file
            .dataset(name)
            .map_err(|e| BemError::read(&self.path, name, format!("not a dataset ({e})")))
    }

    /// Reads a numeric dataset (any integer or float type is converted to f64).
    pub fn num(&self, name: &str, expected: &str) -> Result<Num, BemError> {
        let ds = self.dataset(name, expected)?;
        let shape = ds.shape();
        let is_str = ds
            .dtype()
            .and_then(|t| t.to_descriptor())
            .map(|d| {
                matches!(
                    d,
                    hdf5::types::TypeDescriptor::FixedAscii(_)
                        | hdf5::types::TypeDescriptor::FixedUnicode(_)
                        | hdf5::types::TypeDescriptor::VarLenAscii
                        | hdf5::types::TypeDescriptor::VarLenUnicode
                )
            })
            .unwrap_or(false);
        if is_str {
            let text = self.string(name, expected).unwrap_or_default();
            return Err(BemError::invalid(
                &self.path,
                name,
                format!("holds the text {text:?}, expected {expected}"),
            ));
        }
        let data = ds
            .read_raw::<f64>()
            .map_err(|e| BemError::read(&self.path, name, e))?;
        Ok(Num { shape, data })
    }

    /// Reads a numeric dataset that must be finite.
    pub fn finite(&self, name: &str, expected: &str) -> Result<Num, BemError> {
        let n = self.num(name, expected)?;
        if n.data.iter().any(|v| !v.is_finite()) {
            return Err(BemError::NonFinite {
                file: self.path.clone(),
                dataset: name.into(),
            });
        }
        Ok(n)
    }

    /// Reads a scalar stored as (), (1,) or (1, 1).
    pub fn scalar(&self, name: &str) -> Result<f64, BemError> {
        let n = self.num(name, "a number")?;
        if n.data.len() != 1 {
            return Err(self.shape_err(name, "a scalar ((), (1,) or (1, 1))", &n.shape));
        }
        Ok(n.data[0])
    }

    /// Reads a vector stored as (n,), (n, 1) or (1, n); `len` = required length if known.
    pub fn vector(&self, name: &str, len: Option<usize>) -> Result<Vec<f64>, BemError> {
        let want = match len {
            Some(l) => format!("a vector of {l} values ((n,), (n, 1) or (1, n))"),
            None => "a vector ((n,), (n, 1) or (1, n))".to_string(),
        };
        let n = self.finite(name, &want)?;
        let sq = n.squeezed();
        let ok_rank = sq.len() <= 1 && n.shape.len() <= 2;
        if !ok_rank || len.is_some_and(|l| l != n.data.len()) {
            return Err(self.shape_err(name, &want, &n.shape));
        }
        Ok(n.data)
    }

    /// Reads a text dataset in any of the string types BEMIO writers use (fixed or variable
    /// length, ASCII or UTF-8, scalar or 1-element).
    pub fn string(&self, name: &str, expected: &str) -> Result<String, BemError> {
        let ds = self.dataset(name, expected)?;
        if let Some(s) = fixed_string(&ds) {
            return Ok(s);
        }
        if let Ok(v) = ds.read_raw::<VarLenUnicode>() {
            if let Some(s) = v.first() {
                return Ok(s.as_str().trim_end_matches('\0').trim().to_string());
            }
        }
        if let Ok(v) = ds.read_raw::<VarLenAscii>() {
            if let Some(s) = v.first() {
                return Ok(s.as_str().trim_end_matches('\0').trim().to_string());
            }
        }
        if let Ok(v) = ds.read_raw::<FixedAscii<1024>>() {
            if let Some(s) = v.first() {
                return Ok(s.as_str().trim_end_matches('\0').trim().to_string());
            }
        }
        if let Ok(v) = ds.read_raw::<FixedUnicode<1024>>() {
            if let Some(s) = v.first() {
                return Ok(s.as_str().trim_end_matches('\0').trim().to_string());
            }
        }
        Err(BemError::invalid(
            &self.path,
            name,
            format!("cannot be read as text, expected {expected}"),
        ))
    }

    /// True when the dataset holds text.
    pub fn is_text(&self, name: &str) -> bool {
        self.file
            .dataset(name)
            .and_then(|d| d.dtype())
            .and_then(|t| t.to_descriptor())
            .map(|d| {
                matches!(
                    d,
                    hdf5::types::TypeDescriptor::FixedAscii(_)
                        | hdf5::types::TypeDescriptor::FixedUnicode(_)
                        | hdf5::types::TypeDescriptor::VarLenAscii
                        | hdf5::types::TypeDescriptor::VarLenUnicode
                )
            })
            .unwrap_or(false)
    }

    pub fn shape_err(&self, name: &str, expected: &str, found: &[usize]) -> BemError {
        BemError::Shape {
            file: self.path.clone(),
            dataset: name.into(),
            expected: expected.into(),
            found: format!("{found:?}"),
        }
    }
}

/// The first element of a fixed-length string dataset (any padding, ASCII or UTF-8), read with
/// the file's own string type as the memory type: HDF5 then converts nothing. (Any conversion —
/// the `hdf5` crate's typed reads of fixed strings are ones — makes HDF5 allocate and zero a
/// 1 MiB conversion buffer: 256 page faults for a 9-byte name.) None for any other dataset.
fn fixed_string(ds: &hdf5::Dataset) -> Option<String> {
    use hdf5_sys::{h5d, h5p, h5s, h5t};
    hdf5::sync::sync(|| {
        // SAFETY: plain HDF5 C calls on a valid dataset id under the crate's global lock; the
        // buffer holds npoints elements of the type's size, and every id opened here is closed.
        unsafe {
            let tid = h5d::H5Dget_type(ds.id());
            if tid < 0 {
                return None;
            }
            let size = h5t::H5Tget_size(tid);
            let fixed = h5t::H5Tget_class(tid) == h5t::H5T_class_t::H5T_STRING
                && h5t::H5Tis_variable_str(tid) == 0
                && size > 0;
            let sid = h5d::H5Dget_space(ds.id());
            let n = if sid >= 0 {
                h5s::H5Sget_simple_extent_npoints(sid)
            } else {
                -1
            };
            if sid >= 0 {
                h5s::H5Sclose(sid);
            }
            let out = if fixed && n >= 1 {
                let mut buf = vec![0u8; size * n as usize];
                let r = h5d::H5Dread(
                    ds.id(),
                    tid,
                    h5s::H5S_ALL,
                    h5s::H5S_ALL,
                    h5p::H5P_DEFAULT,
                    buf.as_mut_ptr().cast(),
                );
                (r >= 0).then(|| {
                    let first = &buf[..size];
                    let end = first.iter().position(|&b| b == 0).unwrap_or(size);
                    String::from_utf8_lossy(&first[..end]).trim().to_string()
                })
            } else {
                None
            };
            h5t::H5Tclose(tid);
            out
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hdf5::types::{FixedAscii, FixedUnicode, VarLenAscii, VarLenUnicode};

    /// Every string type BEMIO writers use reads back as its text, fixed-length ones through the
    /// conversion-free path (scalar and 1-element arrays, NUL padding); a number is not text.
    #[test]
    fn test_h5util_string_types() {
        let path =
            std::env::temp_dir().join(format!("hydrofmu-h5util-strings-{}.h5", std::process::id()));
        {
            let f = hdf5::File::create(&path).unwrap();
            f.new_dataset::<FixedAscii<16>>()
                .shape(())
                .create("fa")
                .unwrap()
                .write_scalar(&FixedAscii::<16>::from_ascii(b"Capytaine").unwrap())
                .unwrap();
            f.new_dataset::<FixedAscii<8>>()
                .shape(1)
                .create("fa1")
                .unwrap()
                .write_raw(&[FixedAscii::<8>::from_ascii(b"sphere").unwrap()])
                .unwrap();
            f.new_dataset::<FixedUnicode<12>>()
                .shape(())
                .create("fu")
                .unwrap()
                .write_scalar(&"infinite".parse::<FixedUnicode<12>>().unwrap())
                .unwrap();
            f.new_dataset::<VarLenUnicode>()
                .shape(())
                .create("vu")
                .unwrap()
                .write_scalar(&"WAMIT".parse::<VarLenUnicode>().unwrap())
                .unwrap();
            f.new_dataset::<VarLenAscii>()
                .shape(())
                .create("va")
                .unwrap()
                .write_scalar(&VarLenAscii::from_ascii(b"NEMOH").unwrap())
                .unwrap();
            f.new_dataset::<f64>()
                .shape(())
                .create("x")
                .unwrap()
                .write_scalar(&1.5)
                .unwrap();
        }
        let h = H5::open(&path).unwrap();
        for (name, text) in [
            ("fa", "Capytaine"),
            ("fa1", "sphere"),
            ("fu", "infinite"),
            ("vu", "WAMIT"),
            ("va", "NEMOH"),
        ] {
            assert_eq!(h.string(name, "text").unwrap(), text, "{name}");
            assert!(h.is_text(name), "{name}");
        }
        assert!(fixed_string(&h.file.dataset("fa").unwrap()).is_some());
        assert!(
            fixed_string(&h.file.dataset("vu").unwrap()).is_none(),
            "variable-length: the typed path"
        );
        assert!(fixed_string(&h.file.dataset("x").unwrap()).is_none());
        assert!(h.string("x", "text").is_err());
        drop(h);
        let _ = std::fs::remove_file(&path);
    }
}
