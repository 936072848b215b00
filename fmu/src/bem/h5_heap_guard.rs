//! A check of an HDF5 file's global heap collections before libhdf5 reads it (issue 17, fuzz
//! finding `bemio_h5/h5hg_deserialize_hang`).
//!
//! A global heap collection holds the file's variable-length data (the BEMIO names, the
//! NetCDF-4 dimension lists): the signature `GCOL`, version 1, three reserved zero bytes, the
//! collection size S (the superblock's "size of lengths" L bytes), then objects from offset
//! H = align8(8 + L). Each object is a heap index (u16), a reference count (u16), 4 reserved
//! bytes, its size s (L bytes), then its data; the next object starts
//!   need = align8(8 + L) + align8(s) bytes on (index > 0), or need = s (index 0, the free space),
//! until the end of the collection. libhdf5's decoder (`H5HG__cache_heap_deserialize`, still in
//! HDF5 2.3) walks exactly this chain: an index-0 object of size 0 gives need = 0 and it loops
//! forever, and in HDF5 1.10 an object that runs past the collection's end is decoded from
//! memory beyond it. So every collection is walked here first, and a file with an object
//! whose need is 0 or runs past its collection is refused, naming the offset.
//!
//! Candidates are found by their first 8 bytes (`GCOL`, 1, 0, 0, 0: a chance match in other
//! data has probability 2⁻⁶⁴ per offset) with a size from 4096 bytes (libhdf5's smallest
//! collection) up to the file's end. The file is scanned in 64 KiB blocks with memchr's
//! substring search (at memory speed; the file is in the page cache, libhdf5 reads it next), so
//! memory stays small and the block stays in the cache (a 1 MiB block cost a zeroed 1 MiB
//! allocation per file opened).

use std::fs::File;
use std::io::Read;
use std::os::unix::fs::FileExt;
use std::path::Path;

/// A collection's first bytes: signature, version 1, reserved zeros.
const SIGNATURE: [u8; 8] = *b"GCOL\x01\0\0\0";
/// The smallest collection libhdf5 writes (H5HG_MINSIZE).
const MIN_COLLECTION: u64 = 4096;
/// The superblock is looked for within the file's first MiB (as libhdf5 does).
const BLOCK: usize = 1 << 20;
/// Bytes scanned per read.
const SCAN_BLOCK: usize = 64 << 10;

/// Rounds up to a multiple of 8 (H5HG_ALIGN).
fn align8(x: u64) -> Option<u64> {
    x.checked_add(7).map(|v| v & !7)
}

/// The superblock's "size of lengths" (bytes of every length field), None when the file has no
/// HDF5 superblock at offset 0, 512, 1024, … within its first MiB (libhdf5 then refuses it).
fn size_of_lengths(f: &File, len: u64) -> Option<u64> {
    let mut at = 0u64;
    while at + 16 <= len.min(BLOCK as u64) {
        let mut b = [0u8; 16];
        f.read_exact_at(&mut b, at).ok()?;
        if b[..8] == *b"\x89HDF\r\n\x1a\n" {
            // superblock versions 0 and 1: sizes at bytes 13 (offsets) and 14 (lengths);
            // versions 2 and 3: at 9 and 10
            let l = if b[8] <= 1 { b[14] } else { b[10] };
            return matches!(l, 2 | 4 | 8).then_some(u64::from(l));
        }
        at = if at == 0 { 512 } else { at * 2 };
    }
    None
}

/// Reads a little-endian unsigned integer of `n` bytes at `at`.
fn read_uint(f: &File, at: u64, n: u64) -> std::io::Result<u64> {
    let mut b = [0u8; 8];
    f.read_exact_at(&mut b[..n as usize], at)?;
    Ok(u64::from_le_bytes(b))
}

/// Walks the collection at `at` (module docs): Ok(true) when walked, Ok(false) when it is no
/// collection libhdf5 would decode; Err says which object breaks the chain.
fn walk(f: &File, at: u64, file_len: u64, l: u64) -> Result<bool, String> {
    let size = read_uint(f, at + 8, l).map_err(|e| e.to_string())?;
    if size < MIN_COLLECTION || size > file_len - at {
        // not a collection libhdf5 would decode (it refuses a short or truncated one)
        return Ok(false);
    }
    let end = at + size;
    let header = align8(8 + l).expect("small");
    let mut p = at + header;
    while p < end {
        if p + header > end {
            // the last bytes are too few for an object header: free space
            return Ok(true);
        }
        let idx = read_uint(f, p, 2).map_err(|e| e.to_string())?;
        let s = read_uint(f, p + 8, l).map_err(|e| e.to_string())?;
        let need = if idx > 0 {
            align8(s).and_then(|a| a.checked_add(header))
        } else {
            Some(s)
        };
        match need {
            Some(0) => {
                return Err(format!(
                    "its global heap collection at byte {at} has a free-space object of size 0 at \
                     byte {p} (libhdf5 would decode it forever)"
                ))
            }
            Some(n) if n <= end - p => p += n,
            _ => {
                return Err(format!(
                    "its global heap collection at byte {at} (size {size}) has an object at byte \
                     {p} of size {s} that runs past the collection's end"
                ))
            }
        }
    }
    Ok(true)
}

/// Checks every global heap collection of the HDF5 file at `path` (module docs). Err: why the
/// file is refused (the caller names the file); Ok: the number of collections walked. A file
/// without an HDF5 superblock passes (libhdf5 refuses it itself).
pub(crate) fn check(path: &Path) -> Result<usize, String> {
    let mut f = File::open(path).map_err(|e| e.to_string())?;
    let len = f.metadata().map_err(|e| e.to_string())?.len();
    let Some(l) = size_of_lengths(&f, len) else {
        return Ok(0);
    };
    let mut walked = 0;
    let mut buf = vec![0u8; SCAN_BLOCK + SIGNATURE.len()];
    let mut keep = 0usize;
    let mut base = 0u64; // file offset of buf[0]
    loop {
        let n = f.read(&mut buf[keep..]).map_err(|e| e.to_string())?;
        let filled = keep + n;
        for i in memchr::memmem::find_iter(&buf[..filled], &SIGNATURE) {
            let at = base + i as u64;
            if at + 8 + l <= len && walk(&f, at, len, l)? {
                walked += 1;
            }
        }
        if n == 0 {
            return Ok(walked);
        }
        // keep the last 7 bytes: a signature may straddle two blocks
        keep = filled.min(SIGNATURE.len() - 1);
        buf.copy_within(filled - keep..filled, 0);
        base += (filled - keep) as u64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file of a v0 superblock (lengths of 8 bytes) and one collection of the given objects
    /// (index, size), the rest of the collection free space.
    fn file_with(objects: &[(u16, u64)]) -> std::path::PathBuf {
        let mut b = vec![0u8; 64];
        b[..8].copy_from_slice(b"\x89HDF\r\n\x1a\n");
        b[13] = 8;
        b[14] = 8;
        let at = b.len();
        b.extend_from_slice(&SIGNATURE);
        b.extend_from_slice(&4096u64.to_le_bytes());
        for &(idx, s) in objects {
            b.extend_from_slice(&idx.to_le_bytes());
            b.extend_from_slice(&[1, 0, 0, 0, 0, 0]);
            b.extend_from_slice(&s.to_le_bytes());
            if idx > 0 && s < 4096 {
                b.resize(b.len() + align8(s).unwrap() as usize, b'x');
            }
        }
        // the free space object to the end
        let used = (b.len() - at) as u64;
        if used + 16 <= 4096 {
            b.extend_from_slice(&0u16.to_le_bytes());
            b.extend_from_slice(&[0; 6]);
            b.extend_from_slice(&(4096 - used).to_le_bytes());
        }
        b.resize(at + 4096, 0);
        // one file per call: the tests run in parallel threads (a name from the objects gave
        // [(1, 5), (2, 24)] and [(1, 5), (0, 0)] the same file, and one test read the other's)
        static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "hydrofmu-gcol-{}-{}.h5",
            std::process::id(),
            N.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
        ));
        std::fs::write(&p, b).unwrap();
        p
    }

    #[test]
    fn test_heap_guard_passes_a_well_formed_collection() {
        let p = file_with(&[(1, 5), (2, 24)]);
        assert_eq!(check(&p), Ok(1));
        let _ = std::fs::remove_file(p);
    }

    #[test]
    fn test_heap_guard_refuses_a_zero_free_space_object() {
        let p = file_with(&[(1, 5), (0, 0)]);
        let e = check(&p).unwrap_err();
        assert!(e.contains("free-space object of size 0"), "{e}");
        let _ = std::fs::remove_file(p);
    }

    #[test]
    fn test_heap_guard_refuses_an_object_past_the_end() {
        let p = file_with(&[(1, 1 << 40)]);
        let e = check(&p).unwrap_err();
        assert!(e.contains("runs past the collection's end"), "{e}");
        let _ = std::fs::remove_file(p);
    }

    /// Files written by MATLAB's BEMIO and by h5py with variable-length strings: their
    /// collections are walked (not skipped) and pass; the reference folder's when present.
    #[test]
    fn test_heap_guard_passes_real_files_with_collections() {
        let Ok(dir) = std::env::var("HYDRO_REFERENCE_DIR") else {
            eprintln!("HYDRO_REFERENCE_DIR not set: reference files not checked");
            return;
        };
        for name in ["deepcwind_oc4.h5", "oswec_layout2015_pybemio.h5"] {
            let p = Path::new(&dir).join("bem/bemio").join(name);
            if !p.exists() {
                eprintln!("{}: missing, not checked", p.display());
                continue;
            }
            let n = check(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            assert!(n >= 1, "{}: no collection walked", p.display());
        }
    }
}
