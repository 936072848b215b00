//! The byte form of a solver checkpoint (issue 17 item 4): the full time-dependent state of a
//! run — the integrator's ([`crate::mbd::System::save_state`]), each load's (the radiation
//! history of the hydrodynamics) — so that a run continued from it computes the same bits as
//! the run that wrote it.
//!
//! Layout: the magic `HFMUCKP1`, then little-endian records written and read in the same order
//! by the owners of the state: `u64` counts and flags, `f64` values by their bits, `f64` vectors
//! as a count and the values. Every read names what it expected ("checkpoint: body 2 pose: 7
//! values expected, the checkpoint ends after 3"), and the reader refuses trailing bytes.

/// The first bytes of a checkpoint (and its format version).
pub const MAGIC: &[u8; 8] = b"HFMUCKP1";

/// Writes a checkpoint's records ([module docs](self)).
#[derive(Debug)]
pub struct StateWriter {
    bytes: Vec<u8>,
}

impl Default for StateWriter {
    fn default() -> Self {
        StateWriter::new()
    }
}

impl StateWriter {
    /// An empty checkpoint (the magic only).
    pub fn new() -> Self {
        StateWriter {
            bytes: MAGIC.to_vec(),
        }
    }

    /// A count, index or flag.
    pub fn u64(&mut self, x: u64) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }

    /// One value, bit for bit.
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }

    /// A vector: its length, then its values bit for bit.
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|&x| self.f64(x));
    }

    /// The bytes written.
    pub fn finish(self) -> Vec<u8> {
        self.bytes
    }
}

/// Reads a checkpoint's records in the order they were written ([module docs](self)).
#[derive(Debug)]
pub struct StateReader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> StateReader<'a> {
    /// A reader over `bytes`, after checking the magic.
    pub fn new(bytes: &'a [u8]) -> Result<Self, String> {
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err("checkpoint: not a HydroFMU checkpoint (no HFMUCKP1 header)".into());
        }
        Ok(StateReader {
            bytes,
            at: MAGIC.len(),
        })
    }

    /// A count, index or flag; `what` names it for the message.
    pub fn u64(&mut self, what: &str) -> Result<u64, String> {
        let end = self.at + 8;
        let b = self.bytes.get(self.at..end).ok_or_else(|| {
            format!(
                "checkpoint: {what}: the checkpoint ends after {} bytes",
                self.bytes.len()
            )
        })?;
        self.at = end;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }

    /// One value, bit for bit.
    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        self.u64(what).map(f64::from_bits)
    }

    /// A vector of exactly `want` values into `out` (cleared first).
    pub fn f64s_into(&mut self, what: &str, want: usize, out: &mut Vec<f64>) -> Result<(), String> {
        let n = self.u64(what)?;
        if n != want as u64 {
            return Err(format!(
                "checkpoint: {what}: {want} values expected, the checkpoint holds {n} (was it \
                 written by another case?)"
            ));
        }
        let left = (self.bytes.len() - self.at) / 8;
        if left < want {
            return Err(format!(
                "checkpoint: {what}: {want} values expected, the checkpoint ends after {left}"
            ));
        }
        out.clear();
        for _ in 0..want {
            out.push(self.f64(what)?);
        }
        Ok(())
    }

    /// A vector of exactly `want` values.
    pub fn f64s(&mut self, what: &str, want: usize) -> Result<Vec<f64>, String> {
        let mut v = Vec::new();
        self.f64s_into(what, want, &mut v)?;
        Ok(v)
    }

    /// Checks that every byte was read.
    pub fn finish(self) -> Result<(), String> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(format!(
                "checkpoint: {} bytes left after the last record (was it written by another \
                 case?)",
                self.bytes.len() - self.at
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_checkpoint_records_round_trip_and_refusals() {
        let mut w = StateWriter::new();
        w.u64(3);
        w.f64(-0.0);
        w.f64s(&[1.5, f64::MIN_POSITIVE]);
        let b = w.finish();
        let mut r = StateReader::new(&b).unwrap();
        assert_eq!(r.u64("n").unwrap(), 3);
        assert_eq!(r.f64("x").unwrap().to_bits(), (-0.0f64).to_bits());
        assert_eq!(r.f64s("v", 2).unwrap(), vec![1.5, f64::MIN_POSITIVE]);
        r.finish().unwrap();
        // wrong length, truncation, trailing bytes, no magic
        let mut r = StateReader::new(&b).unwrap();
        r.u64("n").unwrap();
        r.f64("x").unwrap();
        assert!(r.f64s("v", 3).unwrap_err().contains("3 values expected"));
        let mut r = StateReader::new(&b[..b.len() - 4]).unwrap();
        r.u64("n").unwrap();
        r.f64("x").unwrap();
        let e = r.f64s("v", 2).unwrap_err();
        assert!(e.contains("ends after 1"), "{e}");
        let mut r = StateReader::new(&b).unwrap();
        r.u64("n").unwrap();
        assert!(r.finish().unwrap_err().contains("bytes left"));
        assert!(StateReader::new(b"nonsense").is_err());
    }
}
