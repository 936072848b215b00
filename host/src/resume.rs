//! Checkpoint files and resumed runs (issue 17 item 4): `[output] checkpoint_every = s` writes
//! `DIR/<case>.checkpoint` every s of simulated time; `hydrofmu run CASE --resume DIR` continues
//! the run from it and leaves the same `DIR/<case>.csv` and `.h5` as a run that was never
//! stopped, bit for bit.
//!
//! **The checkpoint file**: the magic `HFMURUN1`, then little-endian u64s: the FNV-1a hash of
//! the case text, the number of output rows written before it, the length of the solver state,
//! then the solver state ([`crate::run::Built::save_checkpoint`], its own magic and records).
//! The writer thread writes it ([`crate::output_thread::ThreadedOutput::checkpoint`]) after it
//! has put every row before it on disk (`.incomplete.csv` and `.h5` flushed), to the hidden
//! `.<case>.checkpoint.part-<pid>` renamed over the old one: a kill leaves either checkpoint
//! whole, and the rows it counts always stand in the partial files. Not fsynced, as the results
//! are not (they survive the process, not a power cut). A run that ends normally deletes it;
//! one that stops early keeps it; a new run (not resumed) deletes a stale one at its start.
//!
//! **Resuming**: the rows before the checkpoint are read back from the partial HDF5 file (the
//! exact f64s; the CSV text is written again from them, identically), handed to the new files
//! and to the plots, and the solver continues from the checkpoint's state. The source is the
//! first of `DIR/<case>.incomplete.h5` and `DIR/<case>.resume.h5` that holds enough rows of
//! this case; it is renamed to `<case>.resume.h5` (so the new run's partial files do not
//! replace it) and deleted once the new files hold its rows on disk: at the new run's first
//! checkpoint or end. A resume killed while copying the rows is therefore resumed again from
//! `<case>.resume.h5`. The case text must be the one the checkpoint was written with (its
//! hash); the coefficient and other files it names are not hashed, only their sizes checked.

use std::path::{Path, PathBuf};

/// The first bytes of a checkpoint file (and its format version).
pub const FILE_MAGIC: &[u8; 8] = b"HFMURUN1";

/// Rows read back from the source per block.
const BLOCK_ROWS: usize = 4096;

/// `DIR/<case>.checkpoint`.
pub fn checkpoint_path(dir: &Path, case_name: &str) -> PathBuf {
    dir.join(format!("{case_name}.checkpoint"))
}

/// `DIR/<case>.resume.h5`: the partial results a resumed run copies its first rows from.
pub fn source_path(dir: &Path, case_name: &str) -> PathBuf {
    dir.join(format!("{case_name}.resume.h5"))
}

/// FNV-1a (64 bits) of the case text: h ← (h ⊕ byte) · 1099511628211 from 14695981039346656037.
pub fn case_hash(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The bytes of a checkpoint file ([module docs](self)).
pub fn encode(case_text: &str, rows: u64, solver: &[u8]) -> Vec<u8> {
    let mut v = Vec::with_capacity(32 + solver.len());
    v.extend_from_slice(FILE_MAGIC);
    for x in [case_hash(case_text), rows, solver.len() as u64] {
        v.extend_from_slice(&x.to_le_bytes());
    }
    v.extend_from_slice(solver);
    v
}

/// A checkpoint file read back.
#[derive(Debug)]
pub struct Checkpoint {
    /// Output rows written before it.
    pub rows: u64,
    /// The solver state ([`crate::run::Built::restore_checkpoint`]).
    pub solver: Vec<u8>,
}

/// Reads `DIR/<case>.checkpoint` and checks it against the case text.
pub fn read_checkpoint(dir: &Path, case_name: &str, case_text: &str) -> Result<Checkpoint, String> {
    let path = checkpoint_path(dir, case_name);
    let bytes = std::fs::read(&path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            format!(
                "{}: no checkpoint to resume from (the run ended normally, or wrote none: set \
                 [output] checkpoint_every)",
                path.display()
            )
        } else {
            format!("{}: cannot read the checkpoint: {e}", path.display())
        }
    })?;
    let bad = |what: &str| format!("{}: not a checkpoint file: {what}", path.display());
    if bytes.len() < 32 || &bytes[..8] != FILE_MAGIC {
        return Err(bad(
            "it does not start with HFMURUN1 and its 24-byte header",
        ));
    }
    let word = |k: usize| u64::from_le_bytes(bytes[8 + 8 * k..16 + 8 * k].try_into().unwrap());
    let (hash, rows, len) = (word(0), word(1), word(2));
    if hash != case_hash(case_text) {
        return Err(format!(
            "{}: written by a run of another case text (its hash {hash:016x}, this case's {:016x}): \
             a run resumes only with the case file it was started with",
            path.display(),
            case_hash(case_text)
        ));
    }
    if len != (bytes.len() - 32) as u64 {
        return Err(bad(&format!(
            "its header announces {len} bytes of solver state, the file holds {}",
            bytes.len() - 32
        )));
    }
    Ok(Checkpoint {
        rows,
        solver: bytes[32..].to_vec(),
    })
}

/// The rows a resumed run copies from the partial results of the run it continues.
pub struct Replay {
    path: PathBuf,
    results: hdf5::Dataset,
    rows: usize,
    columns: usize,
}

impl Replay {
    /// Picks the source ([module docs](self)): the first of `DIR/<case>.incomplete.h5` and
    /// `DIR/<case>.resume.h5` that holds `rows` rows of this case (its `case` text and `columns`
    /// equal to these); renames it to `<case>.resume.h5`. The error names each candidate and why
    /// it was not taken.
    pub fn open(
        dir: &Path,
        case_name: &str,
        columns: &[String],
        case_text: &str,
        rows: u64,
    ) -> Result<Replay, String> {
        let source = source_path(dir, case_name);
        let partial = dir.join(format!("{case_name}.incomplete.h5"));
        let mut why = Vec::new();
        for candidate in [&partial, &source] {
            match check_source(candidate, columns, case_text, rows) {
                Ok(()) => {
                    if candidate != &source {
                        std::fs::rename(candidate, &source).map_err(|e| {
                            format!(
                                "cannot move {} to {}: {e}",
                                candidate.display(),
                                source.display()
                            )
                        })?;
                    }
                    return Self::open_checked(&source, rows as usize, columns.len());
                }
                Err(e) => why.push(e),
            }
        }
        Err(format!(
            "the checkpoint counts {rows} output rows, and no partial result holds them: {}",
            why.join("; ")
        ))
    }

    fn open_checked(path: &Path, rows: usize, columns: usize) -> Result<Replay, String> {
        let e = |x: hdf5::Error| format!("{}: {x}", path.display());
        let file = hdf5::File::open(path).map_err(e)?;
        let results = file.dataset("results").map_err(e)?;
        Ok(Replay {
            path: path.to_path_buf(),
            results,
            rows,
            columns,
        })
    }

    /// The number of rows copied.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Hands each of the first `rows` rows to `f`, in order, reading them in blocks.
    pub fn for_each_row(
        &self,
        mut f: impl FnMut(&[f64]) -> Result<(), String>,
    ) -> Result<(), String> {
        let mut r0 = 0;
        while r0 < self.rows {
            let r1 = (r0 + BLOCK_ROWS).min(self.rows);
            let block: ndarray::Array2<f64> = self
                .results
                .read_slice_2d((r0..r1, ..))
                .map_err(|e| format!("{}: reading `results`: {e}", self.path.display()))?;
            let block = block.as_standard_layout();
            let flat = block.as_slice().expect("standard layout");
            for row in flat.chunks_exact(self.columns) {
                f(row)?;
            }
            r0 = r1;
        }
        Ok(())
    }
}

/// Why `path` cannot give a resumed run its first `rows` rows (Ok: it can).
fn check_source(path: &Path, columns: &[String], case_text: &str, rows: u64) -> Result<(), String> {
    let p = path.display();
    if !path.exists() {
        return Err(format!("{p}: no such file"));
    }
    let file = hdf5::File::open(path).map_err(|e| format!("{p}: cannot open: {e}"))?;
    let text: hdf5::types::VarLenUnicode = file
        .dataset("case")
        .and_then(|d| d.read_scalar())
        .map_err(|e| format!("{p}: dataset `case`: {e}"))?;
    if text.as_str() != case_text {
        return Err(format!("{p}: written by a run of another case text"));
    }
    let names: Vec<hdf5::types::VarLenUnicode> = file
        .dataset("columns")
        .and_then(|d| d.read_raw())
        .map_err(|e| format!("{p}: dataset `columns`: {e}"))?;
    if names.len() != columns.len() || names.iter().zip(columns).any(|(a, b)| a.as_str() != b) {
        return Err(format!(
            "{p}: its {} columns are not this case's {}",
            names.len(),
            columns.len()
        ));
    }
    let shape = file
        .dataset("results")
        .map(|d| d.shape())
        .map_err(|e| format!("{p}: dataset `results`: {e}"))?;
    if shape.len() != 2 || shape[1] != columns.len() || (shape[0] as u64) < rows {
        return Err(format!(
            "{p}: `results` has shape {shape:?}, at least [{rows}, {}] needed",
            columns.len()
        ));
    }
    Ok(())
}

/// Removes `path` if it exists (a stale checkpoint or a copied source); the error names it.
pub fn remove_if_present(path: &Path) -> Result<(), String> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(format!("{}: cannot remove: {e}", path.display()))
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_resume_checkpoint_file_round_trip_and_refusals() {
        let dir = std::env::temp_dir().join(format!("hydrofmu-resume-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = checkpoint_path(&dir, "c");
        std::fs::write(&path, encode("case text", 17, b"solver bytes")).unwrap();
        let ck = read_checkpoint(&dir, "c", "case text").unwrap();
        assert_eq!((ck.rows, ck.solver.as_slice()), (17, &b"solver bytes"[..]));
        let e = read_checkpoint(&dir, "c", "other text").unwrap_err();
        assert!(e.contains("another case text"), "{e}");
        let mut bytes = encode("case text", 17, b"solver bytes");
        bytes.truncate(bytes.len() - 3);
        std::fs::write(&path, &bytes).unwrap();
        let e = read_checkpoint(&dir, "c", "case text").unwrap_err();
        assert!(e.contains("announces 12 bytes"), "{e}");
        std::fs::write(&path, b"HFMURUN0 and more than thirty-two bytes").unwrap();
        assert!(read_checkpoint(&dir, "c", "case text")
            .unwrap_err()
            .contains("not a checkpoint file"));
        let e = read_checkpoint(&dir, "missing", "x").unwrap_err();
        assert!(e.contains("no checkpoint to resume from"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn test_resume_case_hash_is_fnv1a() {
        // FNV-1a 64 test vectors: "" and "a"
        assert_eq!(case_hash(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(case_hash("a"), 0xaf63_dc4c_8601_ec8c);
    }
}
