//! Stated size limits of the coefficient readers, checked against the sizes a file *declares*
//! (dataset shapes, NetCDF dimensions, counts in a text header) before anything of that size is
//! allocated or read, so that a corrupt or hostile file gets a [`BemError`] naming the file, the
//! dataset, the declared size and the limit instead of an aborted process.
//!
//! The limits are generous: real coefficient files have at most a few hundred frequencies, a
//! few dozen headings and about a hundred bodies, and their largest dataset (a BEMIO K(t),
//! 6 · 6N · Nt values per body) stays below 10⁸ elements.

use super::BemError;
use ndarray::Array3;
use std::path::Path;

/// Most bodies a coefficient file may define (real multi-body files: ≤ ~100).
pub const MAX_BODIES: usize = 1000;

/// Most wave frequencies ω a coefficient file may list (real files: ≤ a few hundred).
pub const MAX_FREQUENCIES: usize = 100_000;

/// Most wave headings β a coefficient file may list (real files: ≤ a few dozen).
pub const MAX_HEADINGS: usize = 10_000;

/// Most elements one dataset or variable may declare: 2²⁷ ≈ 1.3·10⁸ (1 GiB of f64).
pub const MAX_DATASET_ELEMENTS: usize = 1 << 27;

/// Most elements one assembled coefficient array (A(ω), B(ω), X(ω, β), K(t)) may have: 2²⁸
/// ≈ 2.7·10⁸ (2 GiB of f64; 100 bodies at 200 frequencies is 7.2·10⁷).
pub const MAX_ARRAY_ELEMENTS: usize = 1 << 28;

/// Most bytes read from one text dataset or attribute (a name, a code, `"infinite"`, the 6N
/// dof labels of a Capytaine file): 16 MiB.
pub const MAX_TEXT_BYTES: usize = 1 << 24;

/// Most elements a text dataset may declare: 65 536 (BEMIO text is a scalar or a 1-element
/// array; a Capytaine file labels its 6N dofs, 6000 for [`MAX_BODIES`]).
pub const MAX_TEXT_ELEMENTS: usize = 1 << 16;

/// The product of `shape`, or `None` on overflow.
pub fn element_count(shape: &[usize]) -> Option<usize> {
    shape.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d))
}

/// Checks that a declared `shape` has at most `limit` elements; the error names `file`,
/// `dataset`, the shape and the limit (`what` names the limit's constant).
pub fn check_elements(
    file: &Path,
    dataset: &str,
    shape: &[usize],
    limit: usize,
    what: &str,
) -> Result<usize, BemError> {
    match element_count(shape) {
        Some(n) if n <= limit => Ok(n),
        _ => Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: dataset.into(),
            expected: format!("at most {limit} elements ({what})"),
            found: format!("{shape:?}"),
        }),
    }
}

/// Checks a declared count (bodies, frequencies, headings) against its limit.
pub fn check_count(
    file: &Path,
    dataset: &str,
    what: &str,
    count: usize,
    limit: usize,
) -> Result<(), BemError> {
    if count > limit {
        return Err(BemError::invalid(
            file,
            dataset,
            format!("declares {count} {what}, more than the limit of {limit}"),
        ));
    }
    Ok(())
}

/// A zero array of `shape`, allocated fallibly: more than [`MAX_ARRAY_ELEMENTS`] elements, or
/// memory the allocator refuses, is a [`BemError`] naming `file` and `dataset` (the array the
/// file's declared sizes call for). `zero` is the fill value.
pub fn zeros3<T: Clone>(
    file: &Path,
    dataset: &str,
    shape: (usize, usize, usize),
    zero: T,
) -> Result<Array3<T>, BemError> {
    let dims = [shape.0, shape.1, shape.2];
    let n = check_elements(
        file,
        dataset,
        &dims,
        MAX_ARRAY_ELEMENTS,
        "bem::limits::MAX_ARRAY_ELEMENTS",
    )?;
    let mut v: Vec<T> = Vec::new();
    v.try_reserve_exact(n).map_err(|e| {
        BemError::invalid(
            file,
            dataset,
            format!("cannot allocate {n} elements for shape {dims:?}: {e}"),
        )
    })?;
    v.resize(n, zero);
    Ok(Array3::from_shape_vec(shape, v).expect("length is the shape's product"))
}
