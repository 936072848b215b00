//! A walk over a classic NetCDF-3 header (`CDF\x01`, `CDF\x02`) before the `netcdf3` crate
//! parses it: the crate sizes its lists from the counts the header declares (a dimension list
//! declaring 2³¹ − 1 entries made it allocate 64 GB and abort). Every count is checked here
//! against the bytes that are left — each entry takes at least 4 bytes — so a count the file
//! cannot hold is a [`BemError`] naming the list and the count, and the crate only sees headers
//! whose lists fit in the file.
//!
//! Layout (NetCDF classic format spec): magic, numrecs (u32), dim_list, gatt_list, var_list; a
//! list is `tag nelems` (u32 each, `0 0` = absent) then the entries; a name is `nelems` + bytes
//! padded to 4; a dimension is `name length`; an attribute `name nc_type nelems values`
//! (padded to 4); a variable `name ndims dimids vatt_list nc_type vsize begin` (begin u32 in
//! CDF-1, u64 in CDF-2). All big-endian.

use crate::bem::BemError;
use std::io::Read;
use std::path::Path;

/// Most header bytes read for the walk: 16 MiB (real headers are a few kB). A header that
/// goes on past it is left to the crate unchecked beyond that point.
const MAX_HEADER_BYTES: u64 = 1 << 24;

/// The cursor of the walk; `None` from a read = the prefix ended (not an error by itself).
struct Cur<'a> {
    b: &'a [u8],
    pos: usize,
    /// The file's length: the bound every count is checked against.
    file_len: usize,
}

/// Why the walk stopped: the prefix ended (fine) or a count is impossible (the error text).
enum Stop {
    End,
    Bad(String),
}

impl Cur<'_> {
    fn u32(&mut self) -> Result<u32, Stop> {
        let s = self.b.get(self.pos..self.pos + 4).ok_or(Stop::End)?;
        self.pos += 4;
        Ok(u32::from_be_bytes(s.try_into().expect("4 bytes")))
    }
    fn skip(&mut self, n: usize) -> Result<(), Stop> {
        self.pos = self.pos.checked_add(n).ok_or(Stop::End)?;
        if self.pos > self.b.len() {
            return Err(Stop::End);
        }
        Ok(())
    }
    /// A count of entries of at least `min_bytes` each, checked against the bytes left.
    fn count(&mut self, what: &str, min_bytes: usize) -> Result<usize, Stop> {
        let n = self.u32()? as usize;
        let left = self.file_len.saturating_sub(self.pos);
        if n.saturating_mul(min_bytes) > left {
            return Err(Stop::Bad(format!(
                "the header declares {n} {what} at byte {}, but only {left} bytes follow",
                self.pos - 4
            )));
        }
        Ok(n)
    }
    fn name(&mut self, what: &str) -> Result<(), Stop> {
        let n = self.count(what, 1)?;
        self.skip(n.div_ceil(4) * 4)
    }
    /// A list's `tag nelems`: the entry count (0 when absent).
    fn list(&mut self, what: &str, min_bytes: usize) -> Result<usize, Stop> {
        let _tag = self.u32()?;
        self.count(what, min_bytes)
    }
    fn attributes(&mut self) -> Result<(), Stop> {
        let n = self.list("attributes", 12)?;
        for _ in 0..n {
            self.name("bytes of an attribute name")?;
            let size = match self.u32()? {
                1 | 2 => 1,
                3 => 2,
                5 | 4 => 4,
                _ => 8,
            };
            let k = self.count("attribute values", size)?;
            self.skip((k * size).div_ceil(4) * 4)?;
        }
        Ok(())
    }
}

/// Checks the list counts of the NetCDF-3 header of `path` (a `CDF\x01` or `CDF\x02` file)
/// against the file's size; see the module doc.
pub(super) fn check(path: &Path) -> Result<(), BemError> {
    let bad = |reason: String| BemError::Invalid {
        file: path.to_path_buf(),
        dataset: "NetCDF-3 header".into(),
        reason,
    };
    let f = std::fs::File::open(path).map_err(|e| BemError::Open {
        file: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    let file_len = f.metadata().map_or(usize::MAX, |m| m.len() as usize);
    let mut b = Vec::new();
    f.take(MAX_HEADER_BYTES)
        .read_to_end(&mut b)
        .map_err(|e| bad(format!("cannot read it ({e})")))?;
    let cdf2 = b.get(3) == Some(&2);
    let mut c = Cur {
        b: &b,
        pos: 8,
        file_len,
    };
    let walk = |c: &mut Cur| -> Result<(), Stop> {
        let n_dims = c.list("dimensions", 8)?;
        for _ in 0..n_dims {
            c.name("bytes of a dimension name")?;
            c.u32()?;
        }
        c.attributes()?;
        let n_vars = c.list("variables", 24)?;
        for _ in 0..n_vars {
            c.name("bytes of a variable name")?;
            let nd = c.count("dimension ids of a variable", 4)?;
            c.skip(4 * nd)?;
            c.attributes()?;
            c.skip(if cdf2 { 16 } else { 12 })?;
        }
        Ok(())
    };
    match walk(&mut c) {
        Err(Stop::Bad(reason)) => Err(bad(reason)),
        _ => Ok(()),
    }
}
