//! Small helpers over the `hdf5` crate that turn every failure into a [`BemError`] naming the
//! file and the dataset.

use super::{limits, BemError};
use hdf5::types::{FixedAscii, FixedUnicode, VarLenAscii, VarLenUnicode};
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// An open HDF5 file plus its path, for messages.
///
/// The file is only read, so what was found stays found: the links known to exist and the
/// datasets opened are kept, and a dataset read more than once (its shape checked, then its
/// values) is looked up and opened once. libhdf5 resolves every path from the root, ≈ 15 k
/// instructions a link; reading `sphere.h5` walked 162 links and opened 39 datasets for its
/// 20 reads.
pub(crate) struct H5 {
    /// Datasets opened so far, by name (dropped before `file`).
    opened: RefCell<HashMap<String, hdf5::Dataset>>,
    /// Paths (groups, datasets) known to exist.
    known: RefCell<HashSet<String>>,
    pub file: hdf5::File,
    pub path: PathBuf,
}

/// A numeric dataset read as f64 in row-major (C) order with its shape.
#[derive(Clone, Debug)]
pub(crate) struct Num {
    pub shape: Vec<usize>,
    pub data: Vec<f64>,
}

/// Refuses a file whose global heap would hang or overrun libhdf5's decoder
/// ([`super::h5_heap_guard`]), before libhdf5 opens it.
pub(crate) fn guard(path: &Path) -> Result<(), BemError> {
    super::h5_heap_guard::check(path)
        .map(|_| ())
        .map_err(|reason| BemError::Open {
            file: path.to_path_buf(),
            reason: format!("refused before the HDF5 library reads it: {reason}"),
        })
}

impl H5 {
    pub fn open(path: &Path) -> Result<Self, BemError> {
        if !path.exists() {
            return Err(BemError::Open {
                file: path.to_path_buf(),
                reason: "no such file".into(),
            });
        }
        guard(path)?;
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
            opened: RefCell::default(),
            known: RefCell::default(),
            file,
            path: path.to_path_buf(),
        })
    }

    /// Whether `name` (a path such as `body1/properties/cg`) is in the file. `link_exists` says
    /// `false` both for a missing link and for a group libhdf5 cannot read (a corrupt symbol
    /// table or heap); when a link looks absent its parent group is listed, and a group that
    /// cannot be listed is an error naming it, so that a corrupt file is not read as one with
    /// fewer bodies or without its optional datasets.
    pub fn has(&self, name: &str) -> Result<bool, BemError> {
        // `link_exists` fails on missing intermediate groups; walk the path instead.
        let mut cur = String::new();
        for part in name.split('/').filter(|p| !p.is_empty()) {
            let parent = cur.clone();
            if !cur.is_empty() {
                cur.push('/');
            }
            cur.push_str(part);
            if self.known.borrow().contains(&cur) {
                continue;
            }
            if !self.file.link_exists(&cur) {
                self.listable(&parent)?;
                return Ok(false);
            }
            self.known.borrow_mut().insert(cur.clone());
        }
        Ok(!cur.is_empty())
    }

    /// Lists the group `name` (the root for `""`), an error naming it when libhdf5 cannot.
    fn listable(&self, name: &str) -> Result<(), BemError> {
        let listed = if name.is_empty() {
            self.file.member_names()
        } else {
            self.file.group(name).and_then(|g| g.member_names())
        };
        let shown = if name.is_empty() { "/" } else { name };
        listed.map(|_| ()).map_err(|e| {
            BemError::read(
                &self.path,
                shown,
                format!("cannot list the group's members, the file is likely corrupt ({e})"),
            )
        })
    }

    fn dataset(&self, name: &str, expected: &str) -> Result<hdf5::Dataset, BemError> {
        if let Some(ds) = self.opened.borrow().get(name) {
            return Ok(ds.clone());
        }
        if !self.has(name)? {
            return Err(BemError::missing(&self.path, name, expected));
        }
        let ds = self.file.dataset(name).map_err(|e| {
            BemError::read(
                &self.path,
                name,
                format!("cannot open it as a dataset ({e})"),
            )
        })?;
        self.opened
            .borrow_mut()
            .insert(name.to_string(), ds.clone());
        Ok(ds)
    }

    /// The declared shape of a dataset, refused (nothing read) when it declares more than
    /// [`limits::MAX_DATASET_ELEMENTS`] elements.
    fn declared(&self, name: &str, ds: &hdf5::Dataset) -> Result<Vec<usize>, BemError> {
        let shape = ds.shape();
        limits::check_elements(
            &self.path,
            name,
            &shape,
            limits::MAX_DATASET_ELEMENTS,
            "bem::limits::MAX_DATASET_ELEMENTS",
        )?;
        Ok(shape)
    }

    /// Reads a numeric dataset of shape `want` (length-1 axes may be added or dropped, e.g. a
    /// 1-heading excitation written as (6, Nω)), checking the declared shape before reading.
    pub fn shaped(&self, name: &str, want: &[usize]) -> Result<Num, BemError> {
        let expected = format!("{want:?} float");
        let ds = self.dataset(name, &expected)?;
        let shape = self.declared(name, &ds)?;
        if !shape_matches(&shape, want) {
            return Err(self.shape_err(name, &format!("{want:?}"), &shape));
        }
        self.finite(name, &expected)
    }

    /// Reads a numeric dataset (any integer or float type is converted to f64); the declared
    /// shape is checked against [`limits::MAX_DATASET_ELEMENTS`] before anything is read.
    pub fn num(&self, name: &str, expected: &str) -> Result<Num, BemError> {
        let ds = self.dataset(name, expected)?;
        let shape = self.declared(name, &ds)?;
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
        // the declared shape first: a (10⁹, 10⁹) "vector" is refused unread
        let shape = self.declared(name, &self.dataset(name, &want)?)?;
        let count: usize = shape.iter().product();
        let ok_rank = shape.iter().filter(|&&d| d != 1).count() <= 1 && shape.len() <= 2;
        if !ok_rank || len.is_some_and(|l| l != count) {
            return Err(self.shape_err(name, &want, &shape));
        }
        Ok(self.finite(name, &want)?.data)
    }

    /// Reads a vector ((n,), (n, 1) or (1, n)) of at most `max` `what` (frequencies,
    /// headings, times), the declared length checked before anything is read.
    pub fn vector_at_most(&self, name: &str, max: usize, what: &str) -> Result<Vec<f64>, BemError> {
        let ds = self.dataset(name, &format!("a vector of at most {max} {what}"))?;
        let n = limits::element_count(&ds.shape()).unwrap_or(usize::MAX);
        limits::check_count(&self.path, name, what, n, max)?;
        self.vector(name, None)
    }

    /// Reads a text dataset in any of the string types BEMIO writers use (fixed or variable
    /// length, ASCII or UTF-8, scalar or 1-element).
    /// Only the first element of a fixed-length string is read; other string types are read
    /// whole, so a text dataset declaring more than [`limits::MAX_TEXT_ELEMENTS`] elements is
    /// refused unread.
    pub fn string(&self, name: &str, expected: &str) -> Result<String, BemError> {
        let ds = self.dataset(name, expected)?;
        if let Some(s) = fixed_string(&ds) {
            return s.map_err(|size| {
                BemError::invalid(
                    &self.path,
                    name,
                    format!(
                        "declares {size}-byte strings, more than the limit of {} \
                        (bem::limits::MAX_TEXT_BYTES); expected {expected}",
                        limits::MAX_TEXT_BYTES
                    ),
                )
            });
        }
        limits::check_elements(
            &self.path,
            name,
            &ds.shape(),
            limits::MAX_TEXT_ELEMENTS,
            "bem::limits::MAX_TEXT_ELEMENTS",
        )?;
        // variable-length strings: lengths declared beyond the limit are refused before libhdf5
        // allocates for them (regressions/bemio_h5/vlen_seq_len_huge; `h5_vlen_guard`)
        let elements = limits::element_count(&ds.shape()).unwrap_or(usize::MAX);
        super::h5_vlen_guard::check(&self.path, &ds, elements).map_err(|reason| {
            BemError::invalid(&self.path, name, format!("{reason}; expected {expected}"))
        })?;
        // variable-length strings: a NULL pointer (a crafted file; the bemio_h5 fuzzer's
        // regressions/bemio_h5/vlen_string_null) is refused before `as_bytes` reads it (strlen of
        // NULL killed the process), and the bytes are decoded with replacement, never trusted
        // as UTF-8
        let null = || {
            BemError::invalid(
                &self.path,
                name,
                format!("holds a NULL variable-length string; expected {expected}"),
            )
        };
        if let Ok(v) = ds.read_raw::<VarLenUnicode>() {
            if let Some(s) = v.first() {
                if s.as_ptr().is_null() {
                    return Err(null());
                }
                return Ok(text(s.as_bytes()));
            }
        }
        if let Ok(v) = ds.read_raw::<VarLenAscii>() {
            if let Some(s) = v.first() {
                if s.as_ptr().is_null() {
                    return Err(null());
                }
                return Ok(text(s.as_bytes()));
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

/// Whether a dataset of shape `found` holds the data of shape `want`: equal, or equal once the
/// length-1 axes are removed from both.
pub(crate) fn shape_matches(found: &[usize], want: &[usize]) -> bool {
    let squeeze = |s: &[usize]| s.iter().copied().filter(|&d| d != 1).collect::<Vec<_>>();
    found == want || squeeze(found) == squeeze(want)
}

/// The first element of a fixed-length string dataset (any padding, ASCII or UTF-8), read with
/// the file's own string type as the memory type: HDF5 then converts nothing. (Any conversion —
/// the `hdf5` crate's typed reads of fixed strings are ones — makes HDF5 allocate and zero a
/// 1 MiB conversion buffer: 256 page faults for a 9-byte name.) Only that element is read (a
/// one-element hyperslab of the file space), whatever the dataset declares. None for any other
/// dataset; `Some(Err(size))` when the string type is longer than [`limits::MAX_TEXT_BYTES`].
fn fixed_string(ds: &hdf5::Dataset) -> Option<Result<String, usize>> {
    use hdf5_sys::{h5d, h5t};
    hdf5::sync::sync(|| {
        // SAFETY: plain HDF5 C calls on a valid dataset id under the crate's global lock; every
        // id opened here is closed.
        unsafe {
            let tid = h5d::H5Dget_type(ds.id());
            if tid < 0 {
                return None;
            }
            let size = h5t::H5Tget_size(tid);
            let fixed = h5t::H5Tget_class(tid) == h5t::H5T_class_t::H5T_STRING
                && h5t::H5Tis_variable_str(tid) == 0
                && size > 0;
            let out = if !fixed {
                None
            } else if size > limits::MAX_TEXT_BYTES {
                Some(Err(size))
            } else {
                read_first(ds.id(), tid, size).map(Ok)
            };
            h5t::H5Tclose(tid);
            out
        }
    })
}

/// Reads element 0 of dataset `did` with memory type `tid` (`size` bytes) into a
/// `size`-byte buffer, up to the first NUL; None when the dataset is empty or the read fails.
///
/// # Safety
/// `did` is a valid dataset id and `tid` a valid fixed-length string type of `size` bytes;
/// called under the `hdf5` crate's global lock.
unsafe fn read_first(
    did: hdf5_sys::h5i::hid_t,
    tid: hdf5_sys::h5i::hid_t,
    size: usize,
) -> Option<String> {
    use hdf5_sys::{h5d, h5p, h5s};
    // SAFETY: the caller's contract; every id opened here is closed, the buffer holds the
    // one element the memory space selects.
    unsafe {
        let sid = h5d::H5Dget_space(did);
        if sid < 0 {
            return None;
        }
        let npoints = h5s::H5Sget_simple_extent_npoints(sid);
        let rank = h5s::H5Sget_simple_extent_ndims(sid);
        let mut ok = npoints >= 1 && rank >= 0;
        if ok && rank > 0 {
            let start = vec![0 as hdf5_sys::h5::hsize_t; rank as usize];
            let count = vec![1 as hdf5_sys::h5::hsize_t; rank as usize];
            ok = h5s::H5Sselect_hyperslab(
                sid,
                h5s::H5S_seloper_t::H5S_SELECT_SET,
                start.as_ptr(),
                std::ptr::null(),
                count.as_ptr(),
                std::ptr::null(),
            ) >= 0;
        }
        let one: hdf5_sys::h5::hsize_t = 1;
        let mem = if ok {
            h5s::H5Screate_simple(1, &one, std::ptr::null())
        } else {
            -1
        };
        let mut buf = vec![0u8; size];
        let r = if mem >= 0 {
            h5d::H5Dread(
                did,
                tid,
                mem,
                sid,
                h5p::H5P_DEFAULT,
                buf.as_mut_ptr().cast(),
            )
        } else {
            -1
        };
        if mem >= 0 {
            h5s::H5Sclose(mem);
        }
        h5s::H5Sclose(sid);
        (r >= 0).then(|| {
            let end = buf.iter().position(|&b| b == 0).unwrap_or(size);
            String::from_utf8_lossy(&buf[..end]).trim().to_string()
        })
    }
}

/// A stored string's bytes as text: invalid UTF-8 replaced, trailing NULs and blanks trimmed.
fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes)
        .trim_end_matches('\0')
        .trim()
        .to_string()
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

    /// Variable-length strings by storage layout (`h5_vlen_guard`): chunked is read; compact
    /// and filtered chunks, whose stored lengths cannot be checked, are refused naming the layout.
    #[test]
    fn test_h5util_vlen_string_layouts() {
        let path =
            std::env::temp_dir().join(format!("hydrofmu_vlen_layouts_{}.h5", std::process::id()));
        {
            let f = hdf5::File::create(&path).unwrap();
            f.new_dataset::<VarLenUnicode>()
                .shape(())
                .layout(hdf5::plist::dataset_create::Layout::Compact)
                .create("vu_compact")
                .unwrap()
                .write_scalar(&"WAMIT".parse::<VarLenUnicode>().unwrap())
                .unwrap();
            let names =
                ["sphere", "cylinder", "plate"].map(|n| n.parse::<VarLenUnicode>().unwrap());
            f.new_dataset::<VarLenUnicode>()
                .shape(3)
                .chunk(2)
                .create("vu_chunked")
                .unwrap()
                .write_raw(&names)
                .unwrap();
            f.new_dataset::<VarLenUnicode>()
                .shape(3)
                .chunk(2)
                .shuffle()
                .create("vu_filtered")
                .unwrap()
                .write_raw(&names)
                .unwrap();
        }
        let h = H5::open(&path).unwrap();
        // a variable-length string whose stored lengths cannot be checked is refused, naming
        // its layout (h5_vlen_guard)
        let e = h.string("vu_compact", "text").unwrap_err().to_string();
        assert!(
            e.contains("`vu_compact`") && e.contains("compact storage"),
            "{e}"
        );
        let e = h.string("vu_filtered", "text").unwrap_err().to_string();
        assert!(
            e.contains("`vu_filtered`") && e.contains("filtered chunked storage"),
            "{e}"
        );
        // unfiltered chunks are checked and read (their first element)
        assert_eq!(h.string("vu_chunked", "text").unwrap(), "sphere");
        drop(h);
        let _ = std::fs::remove_file(&path);
    }
}
