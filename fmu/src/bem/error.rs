//! Errors of the coefficient readers. Every variant names the file and the dataset (or key) and,
//! where it applies, the expected form, so a user can fix the input without reading the code.

use std::path::{Path, PathBuf};

/// A coefficient file could not be turned into a [`super::BemData`].
#[derive(Debug, thiserror::Error)]
pub enum BemError {
    /// The file does not exist or cannot be opened: a wrong path, a missing WAMIT sibling
    /// (`.1`, `.3`/`.2`, `.hst`), a file that is not HDF5/NetCDF, an unreadable sidecar.
    #[error("{}: cannot open coefficient file: {reason}", file.display())]
    Open {
        /// The file that could not be opened (for a missing sibling: the sibling's path).
        file: PathBuf,
        /// Why: the OS error, or what the file's signature says it is.
        reason: String,
    },
    /// A dataset the reader needs is absent, e.g. `added_mass` in a Capytaine file, `body1` in
    /// a BEMIO file, `Gravity` in a WAMIT `.out`.
    #[error("{}: missing dataset `{dataset}` ({expected})", file.display())]
    Missing {
        /// The file that lacks it.
        file: PathBuf,
        /// HDF5 path, NetCDF variable or `.out` key that is absent.
        dataset: String,
        /// The form the reader expected to find (shape, type, line format).
        expected: String,
    },
    /// A dataset has the wrong number of elements or dimensions, e.g. a BEMIO `added_mass/all`
    /// that is not (6, 6N, Nω), or a Capytaine variable with an unexpected dimension.
    #[error("{}: dataset `{dataset}` has shape {found}, expected {expected}", file.display())]
    Shape {
        /// The file holding the dataset.
        file: PathBuf,
        /// The dataset or variable with the wrong shape.
        dataset: String,
        /// The shape (or dimension names) the reader needs.
        expected: String,
        /// The shape (or dimension names) in the file.
        found: String,
    },
    /// A dataset contains NaN or ±Inf where finite numbers are required (coefficients, headings,
    /// stiffness, body properties).
    #[error("{}: dataset `{dataset}` contains NaN or infinite values", file.display())]
    NonFinite {
        /// The file holding the dataset.
        file: PathBuf,
        /// The dataset with the non-finite values.
        dataset: String,
    },
    /// A grid (frequencies, times) is not strictly increasing, e.g. a repeated ω or an IRF time
    /// that goes back.
    #[error(
        "{}: dataset `{dataset}` is not strictly increasing: element {index} = {value} follows \
         {prev}",
        file.display()
    )]
    NotIncreasing {
        /// The file holding the grid.
        file: PathBuf,
        /// The grid dataset (`omega`, `simulation_parameters/w`, an IRF `t`).
        dataset: String,
        /// 0-based index of the first element not above its predecessor.
        index: usize,
        /// The predecessor's value (rad/s for ω, s for t).
        prev: f64,
        /// The offending value, same unit.
        value: f64,
    },
    /// A dataset holds a value of the wrong kind (text where a number is expected, an unknown
    /// keyword, an inconsistent count...).
    #[error("{}: dataset `{dataset}`: {reason}", file.display())]
    Invalid {
        /// The file holding the value.
        file: PathBuf,
        /// The dataset, variable, key or `line <n>` of a text file.
        dataset: String,
        /// What is wrong and what was expected.
        reason: String,
    },
    /// The underlying HDF5 / NetCDF library reported an error while reading a dataset (or, from
    /// the BEMIO writer, while writing one).
    #[error("{}: cannot read `{dataset}`: {reason}", file.display())]
    Read {
        /// The file being read or written.
        file: PathBuf,
        /// The dataset the library failed on.
        dataset: String,
        /// The library's message.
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
