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
            return Err(BemError::Open { file: path.to_path_buf(), reason: "no such file".into() });
        }
        // HDF5's core driver: the file is read into memory in one go at open (coefficient files
        // are at most tens of MB) instead of ~100 small preads, one per dataset piece; read-only,
        // so nothing is written back
        let file = hdf5::File::with_options().with_fapl(|p| p.core_filebacked(false)).open(path).map_err(|e| BemError::Open {
            file: path.to_path_buf(),
            reason: format!("not a readable HDF5 file ({e})"),
        })?;
        Ok(H5 { file, path: path.to_path_buf() })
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
        self.file.dataset(name).map_err(|e| BemError::read(&self.path, name, format!("not a dataset ({e})")))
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
            return Err(BemError::invalid(&self.path, name, format!("holds the text {text:?}, expected {expected}")));
        }
        let data = ds.read_raw::<f64>().map_err(|e| BemError::read(&self.path, name, e))?;
        Ok(Num { shape, data })
    }

    /// Reads a numeric dataset that must be finite.
    pub fn finite(&self, name: &str, expected: &str) -> Result<Num, BemError> {
        let n = self.num(name, expected)?;
        if n.data.iter().any(|v| !v.is_finite()) {
            return Err(BemError::NonFinite { file: self.path.clone(), dataset: name.into() });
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
        Err(BemError::invalid(&self.path, name, format!("cannot be read as text, expected {expected}")))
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
        BemError::Shape { file: self.path.clone(), dataset: name.into(), expected: expected.into(), found: format!("{found:?}") }
    }
}
