//! A check of a variable-length string dataset's stored lengths before libhdf5 reads it (issue
//! 17, fuzz finding `bemio_h5/vlen_seq_len_huge`).
//!
//! In the file, each element of a variable-length string dataset is a descriptor of
//!   4 + O + 4 bytes: the sequence length n (u32, little-endian), then the global heap
//!   collection's address (O bytes, the superblock's "size of offsets") and the object's index
//!   (u32),
//! while the characters live in a global heap object. libhdf5 (`H5T__conv_vlen`, still in HDF5
//! 2.3) grows and zeroes its conversion buffer to n bytes *before* it reads the object and
//! before any user allocator is asked, so a descriptor declaring n ≈ 2³¹ in a 31 kB file cost
//! 27.4 s and 2.3 GB to an error. So the descriptors are read here from the dataset's raw
//! storage and Σ n over the elements to be read is refused above [`limits::MAX_TEXT_BYTES`].
//!
//! The library gives out the addresses of contiguous storage (`H5Dget_offset`) and of each
//! chunk (`H5Dget_chunk_info`); h5py, MATLAB and the `hdf5` crate store a scalar or short string
//! dataset contiguously (every BEMIO file in the reference data does), netCDF chunks a variable
//! along an unlimited axis. A variable-length string in compact, virtual or external storage or
//! in filtered chunks (stored bytes are then not descriptors) cannot be checked this way and is
//! refused with its layout named. Unallocated storage holds no descriptors (libhdf5 returns
//! fill values, nothing is read from a heap); so does a chunk's unused tail.

use super::limits;
use hdf5_sys::{h5, h5d, h5f, h5p, h5t};
use std::os::unix::fs::FileExt;
use std::path::Path;

/// Bytes of one stored descriptor: length (4), heap collection address (`offsets`), index (4).
fn descriptor_bytes(offsets: usize) -> usize {
    4 + offsets + 4
}

/// The sum of the sequence lengths in `raw`, a run of descriptors of `offsets`-byte addresses.
/// A descriptor whose heap address is 0 is a NULL string (no heap read) and counts 0.
fn declared_bytes(raw: &[u8], offsets: usize) -> u64 {
    raw.chunks_exact(descriptor_bytes(offsets))
        .filter(|d| d[4..4 + offsets].iter().any(|&b| b != 0))
        .map(|d| u64::from(u32::from_le_bytes([d[0], d[1], d[2], d[3]])))
        .sum()
}

/// What the library tells about a dataset's storage, read under its lock.
struct Storage {
    variable_string: bool,
    layout: h5d::H5D_layout_t,
    /// Filters in the pipeline (a chunked dataset's stored chunks are then not raw descriptors).
    filters: i32,
    /// The byte ranges `(address, bytes)` holding the stored elements: the contiguous block (None
    /// when unallocated), or each allocated chunk.
    ranges: Option<Vec<(u64, u64)>>,
    /// The superblock's "size of offsets".
    offsets: usize,
}

/// The superblock's "size of offsets" of the file holding `id`.
///
/// # Safety
/// `id` is a valid object id; called under the `hdf5` crate's global lock.
unsafe fn size_of_offsets(id: hdf5_sys::h5i::hid_t) -> Option<usize> {
    // SAFETY: the caller's contract; every id opened here is closed.
    unsafe {
        let fid = hdf5_sys::h5i::H5Iget_file_id(id);
        if fid < 0 {
            return None;
        }
        let fcpl = h5f::H5Fget_create_plist(fid);
        let (mut offsets, mut lengths) = (0usize, 0usize);
        let ok = fcpl >= 0 && h5p::H5Pget_sizes(fcpl, &mut offsets, &mut lengths) >= 0;
        if fcpl >= 0 {
            h5p::H5Pclose(fcpl);
        }
        h5f::H5Fclose(fid);
        ok.then_some(offsets)
    }
}

/// The allocated chunks of dataset `did`, as `(address, bytes)`; None when they cannot be listed.
///
/// # Safety
/// `did` is a valid chunked dataset id; called under the `hdf5` crate's global lock.
unsafe fn chunks(did: hdf5_sys::h5i::hid_t) -> Option<Vec<(u64, u64)>> {
    use hdf5_sys::h5s;
    // SAFETY: the caller's contract; the space is closed; `coords` has the dataset's rank.
    unsafe {
        let space = h5d::H5Dget_space(did);
        if space < 0 {
            return None;
        }
        let rank = h5s::H5Sget_simple_extent_ndims(space).max(0) as usize;
        let mut n: h5::hsize_t = 0;
        let mut out = (h5d::H5Dget_num_chunks(did, space, &mut n) >= 0).then(Vec::new);
        let mut coords = vec![0 as h5::hsize_t; rank.max(1)];
        for i in 0..n.min(limits::MAX_TEXT_ELEMENTS as u64) {
            let (mut mask, mut addr, mut size) = (0u32, 0 as h5::haddr_t, 0 as h5::hsize_t);
            let r = h5d::H5Dget_chunk_info(
                did,
                space,
                i,
                coords.as_mut_ptr(),
                &mut mask,
                &mut addr,
                &mut size,
            );
            match (&mut out, r >= 0 && addr != h5::HADDR_UNDEF) {
                (Some(v), true) => v.push((addr, size)),
                _ => out = None,
            }
        }
        if n > limits::MAX_TEXT_ELEMENTS as u64 {
            out = None;
        }
        h5s::H5Sclose(space);
        out
    }
}

fn storage(ds: &hdf5::Dataset, elements: usize) -> Option<Storage> {
    hdf5::sync::sync(|| {
        // SAFETY: plain HDF5 C calls on a valid dataset id under the crate's global lock; every
        // id opened here is closed.
        unsafe {
            let tid = h5d::H5Dget_type(ds.id());
            if tid < 0 {
                return None;
            }
            let variable_string = h5t::H5Tget_class(tid) == h5t::H5T_class_t::H5T_STRING
                && h5t::H5Tis_variable_str(tid) > 0;
            h5t::H5Tclose(tid);
            let dcpl = h5d::H5Dget_create_plist(ds.id());
            if dcpl < 0 {
                return None;
            }
            let layout = h5p::H5Pget_layout(dcpl);
            let filters = h5p::H5Pget_nfilters(dcpl);
            let external = h5p::H5Pget_external_count(dcpl) != 0;
            h5p::H5Pclose(dcpl);
            let offsets = size_of_offsets(ds.id())?;
            let ranges = match layout {
                h5d::H5D_layout_t::H5D_CONTIGUOUS if !external => {
                    let addr = h5d::H5Dget_offset(ds.id());
                    let bytes = elements.saturating_mul(descriptor_bytes(offsets)) as u64;
                    Some(if addr == h5::HADDR_UNDEF {
                        Vec::new() // unallocated: fill values, nothing read from a heap
                    } else {
                        vec![(addr, bytes)]
                    })
                }
                h5d::H5D_layout_t::H5D_CHUNKED if variable_string => chunks(ds.id()),
                _ => None,
            };
            Some(Storage {
                variable_string,
                layout,
                filters,
                ranges,
                offsets,
            })
        }
    })
}

/// Refuses a variable-length string dataset of `elements` elements whose stored descriptors
/// declare more than [`limits::MAX_TEXT_BYTES`] in all, or that is stored where they cannot be
/// read (compact, virtual or external storage, filtered chunks); Ok for any other dataset. The
/// error is the reason, for the caller to attach the file and dataset names.
pub(crate) fn check(path: &Path, ds: &hdf5::Dataset, elements: usize) -> Result<(), String> {
    let Some(st) = storage(ds, elements) else {
        return Ok(()); // the library cannot describe it: its own read fails the same way
    };
    if !st.variable_string {
        return Ok(());
    }
    let layout = match st.layout {
        h5d::H5D_layout_t::H5D_CONTIGUOUS => "external",
        h5d::H5D_layout_t::H5D_COMPACT => "compact",
        h5d::H5D_layout_t::H5D_CHUNKED if st.filters > 0 => "filtered chunked",
        h5d::H5D_layout_t::H5D_CHUNKED => "chunked",
        h5d::H5D_layout_t::H5D_VIRTUAL => "virtual",
        _ => "an unknown",
    };
    let (Some(ranges), false) = (st.ranges, st.filters > 0) else {
        return Err(format!(
            "is a variable-length string in {layout} storage, whose stored lengths cannot be \
            checked before reading; expected contiguous or unfiltered chunked storage (as \
            h5py, MATLAB and netCDF write it) or a fixed-length string"
        ));
    };
    if !(2..=16).contains(&st.offsets) {
        return Err(format!(
            "the file declares {}-byte addresses; expected 2 to 16",
            st.offsets
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| format!("cannot reopen the file ({e})"))?;
    let file_len = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut declared = 0u64;
    for (addr, bytes) in ranges {
        if addr.checked_add(bytes).is_none_or(|end| end > file_len) {
            return Err(format!(
                "its stored string descriptors ({bytes} bytes at byte {addr}) run past the end \
                of the file ({file_len} bytes)"
            ));
        }
        let mut raw = vec![0u8; bytes as usize];
        file.read_exact_at(&mut raw, addr)
            .map_err(|e| format!("cannot read its stored string descriptors ({e})"))?;
        declared = declared.saturating_add(declared_bytes(&raw, st.offsets));
    }
    if declared > limits::MAX_TEXT_BYTES as u64 {
        return Err(format!(
            "declares variable-length strings of {declared} bytes in all, more than the limit \
            of {} (bem::limits::MAX_TEXT_BYTES)",
            limits::MAX_TEXT_BYTES
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_vlen_guard_sums_descriptor_lengths_skipping_null() {
        // two 8-byte-address descriptors: n = 5 at heap 0x60, and n = 2^31 with address 0 (NULL)
        let mut raw = Vec::new();
        raw.extend_from_slice(&5u32.to_le_bytes());
        raw.extend_from_slice(&0x60u64.to_le_bytes());
        raw.extend_from_slice(&1u32.to_le_bytes());
        raw.extend_from_slice(&(1u32 << 31).to_le_bytes());
        raw.extend_from_slice(&0u64.to_le_bytes());
        raw.extend_from_slice(&0u32.to_le_bytes());
        assert_eq!(declared_bytes(&raw, 8), 5);
        raw[16 + 4] = 0x70; // the second one now points at a heap
        assert_eq!(declared_bytes(&raw, 8), 5 + (1u64 << 31));
    }

    /// A stored length patched to 2³² − 1 in a contiguous and in a chunked dataset is refused
    /// with the declared total; the unpatched file passes.
    #[test]
    fn test_vlen_guard_refuses_a_patched_length_in_either_layout() {
        use hdf5::types::VarLenUnicode;
        use std::os::unix::fs::FileExt;
        let dir = std::env::temp_dir().join(format!("hydrofmu_vlen_guard_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("vlen.h5");
        let names = ["sphere", "cylinder", "plate"].map(|n| n.parse::<VarLenUnicode>().unwrap());
        {
            let f = hdf5::File::create(&path).unwrap();
            for (name, chunked) in [("contiguous", false), ("chunked", true)] {
                let b = f.new_dataset::<VarLenUnicode>().shape(3);
                let b = if chunked { b.chunk(2) } else { b };
                b.create(name).unwrap().write_raw(&names).unwrap();
            }
        }
        for name in ["contiguous", "chunked"] {
            let addr = {
                let f = hdf5::File::open(&path).unwrap();
                let ds = f.dataset(name).unwrap();
                assert_eq!(check(&path, &ds, 3), Ok(()), "{name}");
                let st = storage(&ds, 3).unwrap();
                st.ranges.unwrap()[0].0
            };
            let file = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
            file.write_all_at(&u32::MAX.to_le_bytes(), addr).unwrap();
            drop(file);
            let f = hdf5::File::open(&path).unwrap();
            let e = check(&path, &f.dataset(name).unwrap(), 3).unwrap_err();
            let want = u64::from(u32::MAX) + 8 + 5; // "sphere" patched; "cylinder", "plate" kept
            assert!(
                e.contains(&format!("of {want} bytes in all")),
                "{name}: {e}"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
