//! The WAMIT reader (`hydrofmu::bem::wamit::read`: the `.out` and its sibling `.1`, `.3`, `.hst`)
//! on arbitrary text. The input is split at lines `@@@` into up to four files, in the order
//! `.out`, `.1`, `.3`, `.hst`; a missing part means a missing file. Every input must give `Ok`
//! or a `BemError`, never a panic, abort or hang. Seeds: a one-body run written here, and the
//! reference folder's sphere run cut to its first three periods (generated, not committed).
#![no_main]

use hydrofmu_fuzz::{reference, scratch, seed, seeding, verbose};
use libfuzzer_sys::fuzz_target;

const EXT: [&str; 4] = ["out", "1", "3", "hst"];
const SEP: &[u8] = b"\n@@@\n";

/// A small valid one-body run: 2 finite periods, the PER = 0 limit, one heading.
const TINY: [&str; 4] = [
    " Input from Geometric Data File:         tiny.gdf\n\
     Gravity:     9.81000                Length scale:        1.00000\n\
     Water depth:        infinite\n\
     XBODY =    0.0000 YBODY =    0.0000 ZBODY =   0.0000 PHIBODY =   0.0\n\
     Volumes (VOLX,VOLY,VOLZ):           1.0      1.0      1.0\n\
     Center of Buoyancy (Xb,Yb,Zb):     0.000000     0.000000     -0.100000\n\
     Center of Gravity  (Xg,Yg,Zg):     0.000000     0.000000     0.000000\n\
     Wave period = infinite\n",
    " WAMIT Numeric Output -- Filename  tiny.1\n\
     -1.000000E+00     3     3  5.0E-01\n\
      0.000000E+00     3     3  4.0E-01\n\
      6.283185E+00     3     3  6.0E-01  1.0E-01\n\
      3.141593E+00     3     3  5.5E-01  2.0E-01\n\
      6.283185E+00     1     1  6.0E-01  1.0E-01\n\
      3.141593D+00     5     5  1.0E-01  1.0D-02\n",
    " 6.283185E+00   0.0   3  1.0  0.0  1.0  0.0\n\
      3.141593E+00   0.0   3  1.0  90.0  0.0  1.0\n\
      6.283185E+00  90.0   1  1.0  0.0  1.0  0.0\n",
    " 3 3 1.0\n 4 4 0.5\n 5 5 0.5\n",
];

/// Lines of a reference WAMIT numeric file whose first column is one of its first `k` periods
/// (and the PER <= 0 rows), or the head of a `.out` up to the first "Wave period".
fn cut(text: &str, ext: &str, k: usize) -> String {
    if ext == "out" {
        let end = text.find("Wave period").unwrap_or(text.len());
        let end = text[end..].find('\n').map_or(text.len(), |e| end + e + 1);
        return text[..end].to_string();
    }
    if ext == "hst" {
        return text.to_string();
    }
    let mut periods: Vec<String> = Vec::new();
    let mut out = String::new();
    for line in text.lines() {
        let Some(first) = line.split_whitespace().next() else {
            continue;
        };
        let per: f64 = first.parse().unwrap_or(f64::NAN);
        if per.is_nan() || per <= 0.0 {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        if !periods.iter().any(|p| p == first) {
            if periods.len() == k {
                continue;
            }
            periods.push(first.to_string());
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn join(parts: &[String]) -> Vec<u8> {
    parts.join(std::str::from_utf8(SEP).unwrap()).into_bytes()
}

fuzz_target!(
    init: {
        if seeding() {
            let tiny: Vec<String> = TINY.iter().map(|s| s.to_string()).collect();
            seed("tiny_run", &join(&tiny));
            seed("tiny_run_no_hst", &join(&tiny[..3]));
            if let Some(r) = reference() {
                for case in ["sphere", "rm3"] {
                    let dir = r.join(format!("bem/wamit/{case}"));
                    let parts: Option<Vec<String>> = EXT
                        .iter()
                        .map(|e| {
                            let t = std::fs::read_to_string(dir.join(format!("{case}.{e}"))).ok()?;
                            Some(cut(&t, e, 3))
                        })
                        .collect();
                    if let Some(p) = parts {
                        seed(&format!("{case}_cut"), &join(&p));
                    }
                }
            }
        }
    },
    |data: &[u8]| {
        let dir = scratch().join("wamit");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mut rest = data;
        for ext in EXT {
            let (part, more) = match rest.windows(SEP.len()).position(|w| w == SEP) {
                Some(i) => (&rest[..i], Some(&rest[i + SEP.len()..])),
                None => (rest, None),
            };
            std::fs::write(dir.join(format!("run.{ext}")), part).unwrap();
            match more {
                Some(m) => rest = m,
                None => break,
            }
        }
        let r = hydrofmu::bem::wamit::read(&dir.join("run.out"));
        verbose(|| format!("wamit_text: {:?}", r.as_ref().map(|d| d.omega.len())));
    }
);
