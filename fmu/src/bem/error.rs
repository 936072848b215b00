//! Errors of the coefficient readers. Every variant names the file and the dataset (or key) and,
//! where it applies, the expected form, so a user can fix the input without reading the code.

use std::path::{Path, PathBuf};

/// A coefficient file could not be turned into a [`super::BemData`].
#[derive(Debug, thiserror::Error)]
pub enum BemError {
    /// The file does not exist or cannot be opened.
    #[error("{}: cannot open coefficient file: {reason}", file.display())]
    Open { file: PathBuf, reason: String },
    /// A dataset the reader needs is absent.
    #[error("{}: missing dataset `{dataset}` ({expected})", file.display())]
    Missing {
        file: PathBuf,
        dataset: String,
        expected: String,
    },
    /// A dataset has the wrong number of elements or dimensions.
    #[error("{}: dataset `{dataset}` has shape {found}, expected {expected}", file.display())]
    Shape {
        file: PathBuf,
        dataset: String,
        expected: String,
        found: String,
    },
    /// A dataset contains NaN or ±Inf.
    #[error("{}: dataset `{dataset}` contains NaN or infinite values", file.display())]
    NonFinite { file: PathBuf, dataset: String },
    /// A grid (frequencies, times) is not strictly increasing.
    #[error("{}: dataset `{dataset}` is not strictly increasing: element {index} = {value} follows {prev}", file.display())]
    NotIncreasing {
        file: PathBuf,
        dataset: String,
        index: usize,
        prev: f64,
        value: f64,
    },
    /// A dataset holds a value of the wrong kind (text where a number is expected, an unknown
    /// keyword, an inconsistent count...).
    #[error("{}: dataset `{dataset}`: {reason}", file.display())]
    Invalid {
        file: PathBuf,
        dataset: String,
        reason: String,
    },
    /// The underlying HDF5 / NetCDF library reported an error while reading a dataset.
    #[error("{}: cannot read `{dataset}`: {reason}", file.display())]
    Read {
        file: PathBuf,
        dataset: String,
        reason: String,
    },
}

impl BemError {
    pub(crate) fn invalid(
        file: &Path,
        dataset: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        BemError::Invalid {
            file: file.to_path_buf(),
            dataset: dataset.into(),
            reason: reason.into(),
        }
    }
    pub(crate) fn missing(
        file: &Path,
        dataset: impl Into<String>,
        expected: impl Into<String>,
    ) -> Self {
        BemError::Missing {
            file: file.to_path_buf(),
            dataset: dataset.into(),
            expected: expected.into(),
        }
    }
    pub(crate) fn read(file: &Path, dataset: impl Into<String>, reason: impl ToString) -> Self {
        BemError::Read {
            file: file.to_path_buf(),
            dataset: dataset.into(),
            reason: reason.to_string(),
        }
    }
}
