//! The FMI 2.0 `variableNamingConvention="structured"` grammar (FMI 2.0.4 §2.2.9), as a checker:
//!
//! ```text
//! name         = identifier | "der(" identifier ["," unsignedInteger] ")"
//! identifier   = B-name [arrayIndices] {"." B-name [arrayIndices]}
//! B-name       = nondigit {digit | nondigit} | Q-name
//! nondigit     = "_" | letters "a" to "z" | letters "A" to "Z"
//! arrayIndices = "[" unsignedInteger {"," unsignedInteger} "]"
//! ```
//!
//! Q-names (quoted) are not used by HydroFMU and are rejected here (conservative).

/// True when `name` is a legal structured name without Q-names.
pub fn is_structured_name(name: &str) -> bool {
    let s = name.as_bytes();
    if let Some(inner) = name.strip_prefix("der(").and_then(|r| r.strip_suffix(')')) {
        let (id, order) = match inner.rsplit_once(',') {
            Some((id, o)) if !o.is_empty() && o.bytes().all(|b| b.is_ascii_digit()) => (id, true),
            _ => (inner, false),
        };
        let _ = order;
        return identifier(id.as_bytes()) == Some(id.len());
    }
    identifier(s) == Some(s.len())
}

/// Length of the longest identifier prefix, when it is one.
fn identifier(s: &[u8]) -> Option<usize> {
    let mut i = bname_with_indices(s, 0)?;
    while i < s.len() && s[i] == b'.' {
        i = bname_with_indices(s, i + 1)?;
    }
    Some(i)
}

fn bname_with_indices(s: &[u8], mut i: usize) -> Option<usize> {
    let nondigit = |b: u8| b == b'_' || b.is_ascii_alphabetic();
    if i >= s.len() || !nondigit(s[i]) {
        return None;
    }
    while i < s.len() && (nondigit(s[i]) || s[i].is_ascii_digit()) {
        i += 1;
    }
    if i < s.len() && s[i] == b'[' {
        i += 1;
        loop {
            let start = i;
            while i < s.len() && s[i].is_ascii_digit() {
                i += 1;
            }
            if i == start || i >= s.len() {
                return None;
            }
            match s[i] {
                b',' => i += 1,
                b']' => {
                    i += 1;
                    break;
                }
                _ => return None,
            }
        }
    }
    Some(i)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Examples from the FMI 2.0 standard's grammar (§2.2.9) and their near misses.
    #[test]
    fn test_naming_structured_grammar() {
        for ok in [
            "a",
            "body[1].position[3]",
            "added_mass[12,7]",
            "wave.Hs",
            "bem_file",
            "_x1.y_2[3,4,5]",
            "der(x)",
            "der(a.b[2],2)",
        ] {
            assert!(is_structured_name(ok), "{ok} should be legal");
        }
        for bad in [
            "",
            "1a",
            "a.",
            ".a",
            "a[]",
            "a[1",
            "a[1,]",
            "a[x]",
            "a..b",
            "a b",
            "a[1]b",
            "der(x,)",
            "a-b",
            "body[1].force[k]",
        ] {
            assert!(!is_structured_name(bad), "{bad} should be illegal");
        }
    }
}
