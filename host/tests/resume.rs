//! Resumed runs (issue 17 item 4): `[output] checkpoint_every` and `hydrofmu run CASE --resume
//! DIR` (host/src/resume.rs). Each test runs the `hydrofmu` binary on a case to the end (the
//! reference), runs it again and stops it — SIGKILL or SIGINT — once its checkpoint file counts
//! a given number of rows, resumes it, and requires the resumed files (CSV, HDF5 and the PNGs) to
//! equal the reference's byte for byte: tolerance 0, as a resumed run must compute the same
//! bits and write them the same way. Cases: the project's sphere heave decay (one body, the
//! radiation convolution; rows every 10 steps, checkpoints between rows) and RM3 in a JONSWAP
//! sea (two bodies, a prismatic joint, a PTO, the wave phasors and the fixed-step excitation
//! table, which a checkpoint must carry over). Then the refusals: nothing to resume, another
//! case text, a case the checkpoint format does not cover.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn fresh_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("resume-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `resources/cases/<name>.toml` as `dir/<stem>.toml`, its files found from there, with the
/// duration replaced and the lines `output` in its `[output]` table.
fn write_case(dir: &Path, name: &str, stem: &str, duration: f64, output: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join(format!("resources/cases/{name}.toml")))
        .unwrap()
        .replace("../bem/", &format!("{}/resources/bem/", root().display()));
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("duration =") {
                format!("duration = {duration:?}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let text = if text.contains("\n[output]\n") {
        text.replace("\n[output]\n", &format!("\n[output]\n{output}\n"))
    } else {
        format!("{text}\n[output]\n{output}\n")
    };
    let p = dir.join(format!("{stem}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

fn hydrofmu(args: &[&str], case: &Path, dir: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hydrofmu"));
    c.arg("run")
        .arg(case)
        .args(args)
        .arg(dir)
        .arg("--quiet")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn succeeded(r: &Output) {
    assert!(
        r.status.success(),
        "hydrofmu failed: {}",
        String::from_utf8_lossy(&r.stderr)
    );
}

/// The rows a checkpoint file counts (its header's second word), None while there is none.
fn checkpoint_rows(p: &Path) -> Option<u64> {
    let b = std::fs::read(p).ok()?;
    (b.len() >= 24).then(|| u64::from_le_bytes(b[16..24].try_into().unwrap()))
}

/// Runs `case` into `dir` and sends `signal` once its checkpoint counts ≥ `rows` rows; returns
/// the process's output. Fails when the run ends first (the case is then too short to test).
fn stop_after_checkpoint(case: &Path, dir: &Path, rows: u64, signal: i32) -> Output {
    let stem = case.file_stem().unwrap().to_string_lossy().to_string();
    let ck = dir.join(format!("{stem}.checkpoint"));
    let child = hydrofmu(&["-o"], case, dir).spawn().unwrap();
    let start = Instant::now();
    while checkpoint_rows(&ck).is_none_or(|r| r < rows) {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no checkpoint of {rows} rows after 300 s"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    // SAFETY: kill(2) on the child's pid, which has not been reaped (wait_with_output below)
    unsafe { libc::kill(child.id() as i32, signal) };
    let out = child.wait_with_output().unwrap();
    assert!(
        !dir.join(format!("{stem}.csv")).exists(),
        "the run ended before the signal: make the case longer"
    );
    out
}

/// The files of a complete run of `stem` in `dir`, each path with its bytes.
fn results(dir: &Path, stem: &str, pngs: &[&str]) -> Vec<(String, Vec<u8>)> {
    let mut names = vec![format!("{stem}.csv"), format!("{stem}.h5")];
    names.extend(pngs.iter().map(|s| format!("{stem}{s}.png")));
    names
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).unwrap_or_else(|e| panic!("{n}: {e}"));
            (n, bytes)
        })
        .collect()
}

/// Resumes the run in `dir` and compares its files with `reference` byte for byte; the
/// checkpoint and the copied rows are gone after it.
fn resume_equals(case: &Path, dir: &Path, reference: &[(String, Vec<u8>)]) {
    let stem = case.file_stem().unwrap().to_string_lossy().to_string();
    let r = hydrofmu(&["--resume"], case, dir).output().unwrap();
    succeeded(&r);
    for (name, bytes) in reference {
        let now = std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            now.len() == bytes.len() && now == *bytes,
            "{name}: the resumed run's file differs from the uninterrupted run's ({} vs {} bytes)",
            now.len(),
            bytes.len()
        );
    }
    for leftover in [
        format!("{stem}.checkpoint"),
        format!("{stem}.resume.h5"),
        format!("{stem}.incomplete.csv"),
        format!("{stem}.incomplete.h5"),
    ] {
        assert!(!dir.join(&leftover).exists(), "{leftover} left behind");
    }
}

/// The sphere decay, 1500 s at dt 0.01 with a row every 10 steps and a checkpoint every
/// 50.03 s (5003 steps: checkpoints fall between rows).
fn sphere_case(dir: &Path) -> PathBuf {
    write_case(
        dir,
        "sphere_decay",
        "sphere",
        1500.0,
        "every = 10\ncheckpoint_every = 50.03",
    )
}

#[test]
fn test_resume_sphere_after_sigkill_bit_for_bit() {
    let dir = fresh_dir("sphere-kill");
    let case = sphere_case(&dir);
    let full = dir.join("full");
    succeeded(&hydrofmu(&["-o"], &case, &full).output().unwrap());
    let reference = results(&full, "sphere", &[""]);
    let part = dir.join("part");
    // after the third checkpoint (500 rows each, 150 s): the partial files hold rows beyond it
    stop_after_checkpoint(&case, &part, 1501, libc::SIGKILL);
    resume_equals(&case, &part, &reference);
}

#[test]
fn test_resume_sphere_after_sigint_and_from_the_kept_source() {
    let dir = fresh_dir("sphere-int");
    let case = sphere_case(&dir);
    let full = dir.join("full");
    succeeded(&hydrofmu(&["-o"], &case, &full).output().unwrap());
    let reference = results(&full, "sphere", &[""]);
    let part = dir.join("part");
    let r = stop_after_checkpoint(&case, &part, 501, libc::SIGINT);
    assert_eq!(r.status.code(), Some(130), "SIGINT: exit 130");
    assert!(
        part.join("sphere.checkpoint").exists(),
        "the checkpoint is kept"
    );
    // a resume killed while it copied the rows leaves them in <case>.resume.h5 and a shorter
    // partial file: the next resume takes them from there
    std::fs::rename(
        part.join("sphere.incomplete.h5"),
        part.join("sphere.resume.h5"),
    )
    .unwrap();
    std::fs::remove_file(part.join("sphere.incomplete.csv")).unwrap();
    resume_equals(&case, &part, &reference);
}

#[test]
fn test_resume_rm3_irregular_after_sigkill_bit_for_bit() {
    let dir = fresh_dir("rm3");
    // 400 s in JONSWAP (the case's own), a checkpoint every 37.77 s; the excitation table is
    // built after ~1000 steps and must be the same on both sides of each checkpoint
    let case = write_case(
        &dir,
        "rm3_irregular",
        "rm3",
        400.0,
        "checkpoint_every = 37.77",
    );
    let full = dir.join("full");
    succeeded(&hydrofmu(&["-o"], &case, &full).output().unwrap());
    let reference = results(&full, "rm3", &["", "_spectra"]);
    let part = dir.join("part");
    // after the fourth checkpoint (t = 151.08 s)
    stop_after_checkpoint(&case, &part, 15_109, libc::SIGKILL);
    resume_equals(&case, &part, &reference);
}

#[test]
fn test_resume_refusals_name_the_cause() {
    let dir = fresh_dir("refusals");
    let case = write_case(&dir, "sphere_decay", "s", 2.0, "checkpoint_every = 1.0");
    // nothing to resume: no run yet, then a run that ended normally (its checkpoint deleted)
    let r = hydrofmu(&["--resume"], &case, &dir).output().unwrap();
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && e.contains("no checkpoint to resume from"),
        "{e}"
    );
    succeeded(&hydrofmu(&["-o"], &case, &dir).output().unwrap());
    assert!(!dir.join("s.checkpoint").exists());
    // another case text: refused by its hash, the files left as they were
    let ck = hydrofmu_host::resume::encode("another case", 1, b"state");
    std::fs::write(dir.join("s.checkpoint"), ck).unwrap();
    let r = hydrofmu(&["--resume"], &case, &dir).output().unwrap();
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && e.contains("another case text"),
        "{e}"
    );
    // a fresh run deletes that stale checkpoint
    succeeded(&hydrofmu(&["-o"], &case, &dir).output().unwrap());
    assert!(!dir.join("s.checkpoint").exists(), "stale checkpoint kept");
    // checkpoint_every ≤ 0 and a case with lines: refused by `check`, before any step
    for (name, output, says) in [
        (
            "sphere_decay",
            "checkpoint_every = -1.0",
            "checkpoint_every = -1",
        ),
        (
            "oc4_surge_decay",
            "checkpoint_every = 10.0",
            "lines or beams",
        ),
    ] {
        let case = write_case(&dir, name, "c", 2.0, output);
        let r = Command::new(env!("CARGO_BIN_EXE_hydrofmu"))
            .arg("check")
            .arg(&case)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success() && e.contains(says), "{name}: {e}");
    }
}
