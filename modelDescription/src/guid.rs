//! The content GUID of an FMU: 128-bit FNV-1a over
//!
//!   canonical variable table text ‖ 0x00 ‖ BEM file bytes,
//!
//! written as `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`. The packager computes it from the file it
//! packs; the binary recomputes it at `fmi2Instantiate` from the file in `resources/` and
//! rejects an importer's GUID that differs — so a modelDescription.xml, a binary and a
//! coefficient file that do not belong together are caught. FNV is not cryptographic; it only
//! has to detect accidental mismatches.

use crate::table::VariableTable;

/// FNV-1a, 128 bit (offset basis and prime of the FNV reference).
#[derive(Clone, Copy, Debug)]
pub struct Fnv128(u128);

impl Default for Fnv128 {
    fn default() -> Self {
        Self::new()
    }
}

impl Fnv128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;

    /// A fresh hash state: the FNV-1a 128 offset basis (the hash of no bytes).
    pub fn new() -> Self {
        Fnv128(Self::OFFSET)
    }

    /// Feeds `bytes` (for each byte: xor into the state, then multiply by the FNV prime
    /// mod 2¹²⁸). Updates concatenate: `update(a); update(b)` = `update(a ‖ b)`.
    pub fn update(&mut self, bytes: &[u8]) {
        let mut h = self.0;
        for &b in bytes {
            h ^= b as u128;
            h = h.wrapping_mul(Self::PRIME);
        }
        self.0 = h;
    }

    /// The 128-bit hash of all bytes fed so far (the state is left unchanged).
    pub fn finish(&self) -> u128 {
        self.0
    }
}

/// The GUID of an FMU built from `table` and the coefficient file contents `bem_bytes`.
pub fn content_guid(table: &VariableTable, bem_bytes: &[u8]) -> String {
    let mut h = Fnv128::new();
    h.update(table.canonical_text().as_bytes());
    h.update(&[0]);
    h.update(bem_bytes);
    let x = h.finish();
    let hex = format!("{x:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{BodyInfo, ModelInfo};

    /// FNV-1a 128 test vectors (the FNV reference: "" → offset basis; "a" →
    /// d228cb696f1a8caf78912b704e4a8964), and GUID sensitivity to table and file bytes.
    #[test]
    fn test_guid_fnv_vectors_and_sensitivity() {
        assert_eq!(Fnv128::new().finish(), 0x6c62272e07bb014262b821756295c58d);
        let mut h = Fnv128::new();
        h.update(b"a");
        assert_eq!(h.finish(), 0xd228cb696f1a8caf78912b704e4a8964);
        let info = ModelInfo {
            bem_file: "s.h5".into(),
            bodies: vec![BodyInfo {
                name: "s".into(),
                cg: [0.0, 0.0, -2.0],
            }],
        };
        let t = VariableTable::new(&info).unwrap();
        let g = content_guid(&t, b"abc");
        assert_eq!(g.len(), 38);
        assert_eq!(g, content_guid(&t, b"abc"));
        assert_ne!(g, content_guid(&t, b"abd"));
        let info2 = ModelInfo {
            bodies: vec![BodyInfo {
                name: "s".into(),
                cg: [0.0, 0.0, -2.5],
            }],
            ..info
        };
        assert_ne!(
            g,
            content_guid(&VariableTable::new(&info2).unwrap(), b"abc")
        );
    }
}
