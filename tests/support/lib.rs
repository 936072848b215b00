//! Shared helpers of the cross-crate verification tests in `tests/`: where the reference data is,
//! how to read its text time series, and error norms.

use std::path::{Path, PathBuf};

pub mod frequency_domain;

/// The workspace root (this package's manifest directory).
pub fn project_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The reference-data folder: `$HYDRO_REFERENCE_DIR`, else `../shared/reference` next to the
/// project root. `None` (with one line on stderr naming the test) when it does not exist, so a
/// user's fresh clone passes; CI exports the variable and fails without the folder.
pub fn reference_dir(test: &str) -> Option<PathBuf> {
    let dir = match std::env::var_os("HYDRO_REFERENCE_DIR") {
        Some(d) => {
            let p = PathBuf::from(d);
            if p.is_relative() {
                project_root().join(p)
            } else {
                p
            }
        }
        None => project_root().join("../shared/reference"),
    };
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "{test}: reference data not found at {} (set HYDRO_REFERENCE_DIR); skipped",
            dir.display()
        );
        None
    }
}

/// A file under the reference folder, or `None` (skip) when the folder is absent.
pub fn reference_file(test: &str, rel: &str) -> Option<PathBuf> {
    let p = reference_dir(test)?.join(rel);
    assert!(
        p.exists(),
        "{test}: reference folder present but {} is missing",
        p.display()
    );
    Some(p)
}

/// The project's own coefficient file `resources/bem/<name>`.
pub fn resource(rel: &str) -> PathBuf {
    project_root().join("resources").join(rel)
}

/// Reads a whitespace/colon/comma separated numeric table, skipping lines that do not parse
/// (headers). Returns rows.
pub fn read_table(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter_map(|l| {
            let vals: Result<Vec<f64>, _> = l
                .split(|c: char| c.is_whitespace() || c == ',' || c == ':' || c == ';')
                .filter(|s| !s.is_empty())
                .map(str::parse::<f64>)
                .collect();
            match vals {
                Ok(v) if !v.is_empty() => Some(v),
                _ => None,
            }
        })
        .collect()
}

/// RMS-relative error ‖a − b‖₂ / ‖b‖₂ (HydroChrono's regression criterion).
pub fn rms_relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

/// Amplitude and phase (rad) of the fundamental of `y(t)` at frequency ω by least squares over
/// the samples: y ≈ c + A cos(ωt) + B sin(ωt) → amplitude √(A² + B²), phase atan2(−B, A)
/// (y ≈ amp·cos(ωt + phase)). `t` should span whole periods.
pub fn fit_harmonic(t: &[f64], y: &[f64], omega: f64) -> (f64, f64) {
    // normal equations of the 3-parameter fit
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for (&ti, &yi) in t.iter().zip(y) {
        let b = [1.0, (omega * ti).cos(), (omega * ti).sin()];
        for i in 0..3 {
            r[i] += b[i] * yi;
            for j in 0..3 {
                m[i][j] += b[i] * b[j];
            }
        }
    }
    let x = solve3(m, r);
    let amp = (x[1] * x[1] + x[2] * x[2]).sqrt();
    (amp, (-x[2]).atan2(x[1]))
}

fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> [f64; 3] {
    for c in 0..3 {
        let p = (c..3)
            .max_by(|&a, &b| m[a][c].abs().partial_cmp(&m[b][c].abs()).unwrap())
            .unwrap();
        m.swap(c, p);
        r.swap(c, p);
        for rr in c + 1..3 {
            let f = m[rr][c] / m[c][c];
            for k in c..3 {
                m[rr][k] -= f * m[c][k];
            }
            r[rr] -= f * r[c];
        }
    }
    let mut x = [0.0; 3];
    for c in (0..3).rev() {
        let mut s = r[c];
        for k in c + 1..3 {
            s -= m[c][k] * x[k];
        }
        x[c] = s / m[c][c];
    }
    x
}

/// Linear interpolation of the samples (t, y) at `x` (t increasing; clamped to the end intervals).
pub fn interp(t: &[f64], y: &[f64], x: f64) -> f64 {
    let i = t.partition_point(|v| *v <= x).clamp(1, t.len() - 1);
    let s = (x - t[i - 1]) / (t[i] - t[i - 1]);
    y[i - 1] + s * (y[i] - y[i - 1])
}

/// Loads `resources/cases/<name>` after `edit` has changed its text (e.g. another `bem`): the
/// edited copy is written to a temporary file of its own (tests run in parallel threads) and
/// loaded as a user's case would be.
pub fn load_edited_case(
    name: &str,
    edit: impl Fn(String) -> String,
) -> hydrofmu_host::case::LoadedCase {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let text = std::fs::read_to_string(project_root().join("resources/cases").join(name)).unwrap();
    let dir = std::env::temp_dir().join(format!("hydrofmu-cases-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{}_{name}", N.fetch_add(1, Ordering::Relaxed)));
    std::fs::write(&path, edit(text)).unwrap();
    hydrofmu_host::case::load(&path).unwrap()
}

/// `resources/cases/<name>` with `edit` applied to its text, parsed as if it were at its own
/// path (its relative paths — coefficient files, a controller library — resolve as the file's).
pub fn edited_case(name: &str, edit: impl Fn(String) -> String) -> hydrofmu_host::case::LoadedCase {
    let path = project_root().join("resources/cases").join(name);
    let text = edit(std::fs::read_to_string(&path).unwrap());
    hydrofmu_host::case::parse(&text, &path).unwrap_or_else(|e| panic!("{e}"))
}

/// The text with its first line `key = …` replaced by `key = value`.
pub fn set_key(text: String, key: &str, value: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && l.starts_with(&format!("{key} =")) {
                done = true;
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether ROSCO's controller library is in the project's venv (the README's set-up installs
/// the `rosco` wheel there); without it a one-line note that `test` is skipped.
pub fn rosco_installed(test: &str) -> bool {
    let lib = project_root().join("fmpy_tests/.venv/site/rosco/lib/libdiscon.so");
    if !lib.is_file() {
        eprintln!(
            "{test}: ROSCO's libdiscon.so not in fmpy_tests/.venv/site (the README's set-up \
             installs it): skipped"
        );
    }
    lib.is_file()
}
