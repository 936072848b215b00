//! `fmuResourceLocation` → a local directory.
//!
//! FMI 2.0 passes the resources folder as a URI (RFC 3986 / RFC 8089 `file` scheme). Accepted:
//! `file:///p`, `file:/p`, `file://localhost/p`, `file:///p/` and percent-encoded octets anywhere
//! in the path (`%20` → space, any byte; the result is the raw byte path). The scheme is
//! case-insensitive. A query or fragment (`?…`, `#…`) ends the path, as in RFC 3986. A plain
//! absolute path without scheme is accepted too (some importers pass one). Rejected, with a
//! message: other schemes (`http:`), other hosts (`file://server/p`), relative paths, malformed
//! percent escapes.

use std::path::PathBuf;

/// Decodes the resource location `uri` to a directory path (not checked for existence).
pub fn resource_dir(uri: &str) -> Result<PathBuf, String> {
    let bad = |why: &str| Err(format!("fmuResourceLocation {uri:?}: {why}"));
    if uri.starts_with('/') {
        return Ok(PathBuf::from(uri));
    }
    let Some(colon) = uri.find(':') else {
        return bad("is neither a file URI (file:///...) nor an absolute path");
    };
    let (scheme, rest) = (&uri[..colon], &uri[colon + 1..]);
    if !scheme.eq_ignore_ascii_case("file") {
        return bad(&format!(
            "scheme {scheme:?} is not supported; only file URIs are"
        ));
    }
    let rest = rest.split(['?', '#']).next().unwrap_or("");
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority up to the next '/'
        let (host, path) = match after.find('/') {
            Some(i) => (&after[..i], &after[i..]),
            None => (after, ""),
        };
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return bad(&format!(
                "host {host:?} is not this machine (use file:///path or file://localhost/path)"
            ));
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return bad("the path is not absolute");
    }
    let bytes = percent_decode(path).map_err(|e| format!("fmuResourceLocation {uri:?}: {e}"))?;
    Ok(bytes_to_path(bytes))
}

fn percent_decode(s: &str) -> Result<Vec<u8>, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = |c: u8| (c as char).to_digit(16);
            match (
                b.get(i + 1).and_then(|c| hex(*c)),
                b.get(i + 2).and_then(|c| hex(*c)),
            ) {
                (Some(h), Some(l)) => {
                    out.push((h * 16 + l) as u8);
                    i += 3;
                }
                _ => return Err(format!("malformed percent escape at byte {i} of the path")),
            }
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    if out.contains(&0) {
        return Err("the path contains a NUL byte (%00)".into());
    }
    Ok(out)
}

#[cfg(unix)]
fn bytes_to_path(b: Vec<u8>) -> PathBuf {
    use std::os::unix::ffi::OsStringExt;
    PathBuf::from(std::ffi::OsString::from_vec(b))
}

#[cfg(not(unix))]
fn bytes_to_path(b: Vec<u8>) -> PathBuf {
    PathBuf::from(String::from_utf8_lossy(&b).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The forms FIELD-NOTES.md lists (file:///, file:/, file://localhost/, percent-encoding)
    /// and the rejections.
    #[test]
    fn test_uri_file_forms() {
        let p = |s: &str| resource_dir(s).unwrap().to_string_lossy().into_owned();
        assert_eq!(p("file:///tmp/x/resources"), "/tmp/x/resources");
        assert_eq!(p("file:///tmp/x/resources/"), "/tmp/x/resources/");
        assert_eq!(p("file:/tmp/x/resources"), "/tmp/x/resources");
        assert_eq!(p("file://localhost/tmp/x"), "/tmp/x");
        assert_eq!(p("FILE://LocalHost/tmp/x"), "/tmp/x");
        assert_eq!(p("file:///tmp/a%20b/%C3%A9t%c3%A9%25"), "/tmp/a b/été%");
        assert_eq!(p("file:///tmp/x?query#frag"), "/tmp/x");
        assert_eq!(p("/plain/path"), "/plain/path");
        for bad in [
            "http://x/y",
            "file://server/share",
            "file:relative/p",
            "relative",
            "file:///a%2",
            "file:///a%zz",
            "file:///a%00b",
        ] {
            let e = resource_dir(bad).unwrap_err();
            assert!(e.contains(bad), "{e}");
        }
    }
}
