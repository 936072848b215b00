//! The NetCDF-3 back end (classic `CDF\x01` and 64-bit-offset `CDF\x02`), read with the
//! `netcdf3` crate: what xarray writes when only scipy is installed.

use super::{apply_fill, chars_to_strings, clean_text, NcSource, Text, Var};
use crate::bem::{limits, BemError};
use ndarray::{ArrayD, IxDyn};
use std::path::{Path, PathBuf};

/// (dimension names, shape, `_FillValue`) of a NetCDF-3 variable.
type Nc3Layout = (Vec<String>, Vec<usize>, Option<f64>);

pub(super) struct Nc3 {
    path: PathBuf,
    reader: netcdf3::FileReader,
    /// The file's length in bytes: a NetCDF-3 variable's data are stored uncompressed, so no
    /// variable can hold more elements than the file has bytes.
    file_len: usize,
}

impl Nc3 {
    pub(super) fn open(path: &Path) -> Result<Self, BemError> {
        // the header's list counts against the file size first: the crate allocates from them
        super::nc3_header::check(path)?;
        let reader = netcdf3::FileReader::open(path).map_err(|e| BemError::Open {
            file: path.to_path_buf(),
            reason: format!("not a readable NetCDF-3 file ({e})"),
        })?;
        let file_len = std::fs::metadata(path).map_or(usize::MAX, |m| m.len() as usize);
        Ok(Nc3 {
            path: path.to_path_buf(),
            reader,
            file_len,
        })
    }

    /// Refuses (unread) a variable whose declared shape has more elements than the file has
    /// bytes or than [`limits::MAX_DATASET_ELEMENTS`].
    fn check_declared(&self, name: &str, shape: &[usize]) -> Result<(), BemError> {
        let limit = limits::MAX_DATASET_ELEMENTS.min(self.file_len);
        limits::check_elements(
            &self.path,
            name,
            shape,
            limit,
            "the file's size in bytes, at most bem::limits::MAX_DATASET_ELEMENTS",
        )
        .map(|_| ())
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
        self.check_declared(name, &shape)?;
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
        self.check_declared(name, &shape)?;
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
