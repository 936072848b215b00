//! Outputs that survive (issue 17, item 3): the previous complete results of a case stay
//! byte-identical until a new complete run replaces them, whatever stops the new run — SIGINT,
//! SIGTERM, SIGKILL, an error — and what the stopped run computed stays readable as
//! `DIR/<case>.incomplete.csv/.h5` (host/src/output.rs, host/src/output_thread.rs). A second run
//! into the same files is refused while the first runs (host/src/output_lock.rs).
//!
//! The kill harness runs the `hydrofmu` binary on the sphere heave decay
//! (resources/cases/sphere_decay.toml) with a long duration and sends the signals at times drawn
//! from a seeded generator (seed from `HYDROFMU_KILL_SEED`, printed, default fixed). The SIGKILL
//! bound it checks is output_thread.rs's: a row is on disk at most 1.5 s of wall time after it
//! was computed, so every row the CSV showed ≥ 2.5 s before the kill must be in the HDF5 file.

use hydrofmu_host::output::Output;
use hydrofmu_host::output_thread::ThreadedOutput;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The sphere decay case of `duration` seconds with rows every `every` steps, as `dir/long.toml`.
fn write_case(dir: &Path, duration: f64, every: usize) -> PathBuf {
    let text = std::fs::read_to_string(root().join("resources/cases/sphere_decay.toml"))
        .unwrap()
        .replace("../bem/", &format!("{}/resources/bem/", root().display()))
        .replace("duration = 40.0", &format!("duration = {duration:?}"));
    let p = dir.join("long.toml");
    std::fs::write(&p, format!("{text}\n[output]\nevery = {every}\n")).unwrap();
    p
}

/// One test at a time in this binary. The tests that spawn `hydrofmu` would otherwise fork
/// while another test's writer has an HDF5 file open: the child inherits the descriptor (HDF5
/// opens without O_CLOEXEC) and with it the file's flock, so the in-process reader of that file
/// fails with "unable to lock file, errno = 11" until the child exits (seen once in CI).
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Holds [`SERIAL`] for the rest of the test (a failed test's poison is ignored).
fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn fresh_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("output-survival-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn hydrofmu_run(case: &Path, out: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hydrofmu"));
    c.arg("run")
        .arg(case)
        .arg("-o")
        .arg(out)
        .arg("--quiet")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

/// A complete first run: its files, byte for byte.
fn previous_results(dir: &Path, out: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let case = write_case(dir, 1.0, 1);
    let r = hydrofmu_run(&case, out).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    ["long.csv", "long.h5", "long.png"]
        .iter()
        .map(|n| (out.join(n), std::fs::read(out.join(n)).unwrap()))
        .collect()
}

fn assert_intact(previous: &[(PathBuf, Vec<u8>)]) {
    for (p, bytes) in previous {
        let now = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(now == *bytes, "{} changed", p.display());
    }
}

/// Seeded generator of delays (xorshift64*), so a failing schedule can be replayed.
struct Delays(u64);

impl Delays {
    fn new() -> Delays {
        let seed = std::env::var("HYDROFMU_KILL_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0x5eed_2026_u64);
        eprintln!("kill harness seed: {seed} (HYDROFMU_KILL_SEED)");
        Delays(seed.max(1))
    }

    /// A delay uniform in [0, max).
    fn next(&mut self, max: Duration) -> Duration {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        max.mul_f64(u)
    }
}

/// The complete data lines of the CSV at `p` (a last line without its newline is not counted).
fn csv_lines(p: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(p).unwrap_or_default();
    let mut lines: Vec<String> = text.split_inclusive('\n').map(String::from).collect();
    if lines.last().is_some_and(|l| !l.ends_with('\n')) {
        lines.pop();
    }
    lines
        .into_iter()
        .skip(1)
        .map(|l| l.trim_end().to_string())
        .collect()
}

/// Removes the last round's `.incomplete` files before a new run starts: otherwise
/// [`wait_rows`] can count their rows before the new run has replaced them, and the test signals
/// a run that has not started (seen under load: 386 rows "seen", 385 written).
fn remove_incomplete(out: &Path) {
    for ext in ["csv", "h5"] {
        let _ = std::fs::remove_file(out.join(format!("long.incomplete.{ext}")));
    }
}

/// Waits until the CSV at `p` has at least `n` complete data lines; returns how many it had.
fn wait_rows(child: &mut Child, p: &Path, n: usize) -> usize {
    let t0 = Instant::now();
    loop {
        let k = csv_lines(p).len();
        if k >= n {
            return k;
        }
        if let Some(s) = child.try_wait().unwrap() {
            panic!("the run ended ({s}) before writing {n} rows");
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no rows in {}",
            p.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn signal(child: &Child, sig: i32) {
    // SAFETY: kill(2) on our own child's pid; no memory is involved.
    let rc = unsafe { libc::kill(child.id() as libc::pid_t, sig) };
    assert_eq!(rc, 0, "kill({}, {sig})", child.id());
}

/// Waits at most 60 s for `child` to end; returns its exit code and stderr.
fn wait_end(mut child: Child) -> (Option<i32>, String) {
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the run did not stop");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let r = child.wait_with_output().unwrap();
    (
        r.status.code(),
        String::from_utf8_lossy(&r.stderr).into_owned(),
    )
}

/// The partial CSV: every line whole, the header of the previous run, numbers in every field,
/// times increasing; returns its rows.
fn parse_partial_csv(p: &Path, header: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(p).unwrap();
    assert!(
        text.ends_with('\n'),
        "{}: the last line is cut ({} bytes)",
        p.display(),
        text.len()
    );
    parse_csv_text(&text, header)
}

/// [`parse_partial_csv`] after a SIGKILL: the last line may be cut only at a page boundary of
/// the file (4096-byte offsets), the one exception output.rs documents (a kill inside the
/// write call itself: Linux stops a write between pages on a fatal signal); that line is
/// dropped. Returns the rows and whether the last line was cut.
fn parse_killed_csv(p: &Path, header: &str) -> (Vec<Vec<f64>>, bool) {
    let text = std::fs::read_to_string(p).unwrap();
    if text.ends_with('\n') {
        return (parse_csv_text(&text, header), false);
    }
    assert_eq!(
        text.len() % 4096,
        0,
        "{}: the last line is cut, and not at a page boundary",
        p.display()
    );
    let whole = &text[..text.rfind('\n').unwrap() + 1];
    (parse_csv_text(whole, header), true)
}

fn parse_csv_text(text: &str, header: &str) -> Vec<Vec<f64>> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header));
    let n = header.split(',').count();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), n, "{l}");
            v
        })
        .collect();
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "times increase");
    rows
}

/// The partial HDF5 file: opens, `complete = 0`; returns its rows and `incomplete_reason`.
fn read_partial_h5(p: &Path) -> (Vec<Vec<f64>>, Option<String>) {
    let f = hdf5::File::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let complete: i32 = f.attr("complete").unwrap().read_scalar().unwrap();
    assert_eq!(complete, 0, "{}: complete", p.display());
    let reason = f
        .attr_names()
        .unwrap()
        .contains(&"incomplete_reason".to_string())
        .then(|| {
            let r: hdf5::types::VarLenUnicode =
                f.attr("incomplete_reason").unwrap().read_scalar().unwrap();
            r.as_str().to_string()
        });
    let r = f.dataset("results").unwrap().read_2d::<f64>().unwrap();
    let rows = r.outer_iter().map(|row| row.to_vec()).collect();
    (rows, reason)
}

fn header(previous: &[(PathBuf, Vec<u8>)]) -> String {
    let csv = String::from_utf8(previous[0].1.clone()).unwrap();
    csv.lines().next().unwrap().to_string()
}

fn hidden_leftovers(out: &Path) -> Vec<String> {
    std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

/// SIGINT and SIGTERM at random times of a long run: exit 130 / 143 with a line naming the
/// signal and the incomplete files; the previous results byte-identical; the `.incomplete` CSV
/// and HDF5 file hold every row computed (equal to each other), the HDF5 file marked
/// `complete = 0` with the reason; no lock or hidden file left. While the first run holds the
/// files a second run into them fails at once, naming the first one's pid.
#[test]
fn test_output_survival_sigint_sigterm_and_a_second_run() {
    let _serial = serial();
    let dir = fresh_dir("sigint");
    let out = dir.join("out");
    let previous = previous_results(&dir, &out);
    let case = write_case(&dir, 1e5, 1);
    let mut delays = Delays::new();
    for (sig, name) in [(libc::SIGINT, "SIGINT"), (libc::SIGTERM, "SIGTERM")] {
        remove_incomplete(&out);
        let mut child = hydrofmu_run(&case, &out).spawn().unwrap();
        wait_rows(&mut child, &out.join("long.incomplete.csv"), 1);
        if sig == libc::SIGINT {
            let r = hydrofmu_run(&case, &out).output().unwrap();
            let e = String::from_utf8_lossy(&r.stderr);
            assert_eq!(r.status.code(), Some(1), "{e}");
            assert!(
                e.contains(&format!("another run (pid {})", child.id())) && e.contains(".lock"),
                "{e}"
            );
        }
        std::thread::sleep(delays.next(Duration::from_millis(1500)));
        signal(&child, sig);
        let (code, stderr) = wait_end(child);
        assert_eq!(code, Some(128 + sig), "{stderr}");
        assert!(
            stderr.contains(&format!("interrupted by {name}"))
                && stderr.contains("long.incomplete.csv")
                && stderr.contains("marked incomplete"),
            "{stderr}"
        );
        assert_intact(&previous);
        let csv = parse_partial_csv(&out.join("long.incomplete.csv"), &header(&previous));
        let (h5, reason) = read_partial_h5(&out.join("long.incomplete.h5"));
        assert!(!csv.is_empty());
        assert_eq!(h5, csv, "{name}: the HDF5 rows are the CSV rows, none lost");
        let reason = reason.expect("incomplete_reason");
        assert!(
            reason.contains(&format!("interrupted by {name}")),
            "{reason}"
        );
        assert!(
            hidden_leftovers(&out).is_empty(),
            "{:?}",
            hidden_leftovers(&out)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// SIGKILL at random times: the previous results byte-identical; the `.incomplete` CSV ends with
/// a whole line (or, the documented exception, is cut at a page boundary), the HDF5 file opens (`complete = 0`, no reason: the run could not say) and
/// holds every row the CSV showed 2.5 s before the kill (the 1.5 s bound with 1 s of margin),
/// its rows the CSV's first ones. Rows come every 2000 steps (≈ 80 rows/s in the debug
/// build), so until the kill the HDF5 file gets them only through the periodic flush (fewer
/// than one 1024-row block). A new run then takes the dead run's lock over and replaces the
/// results.
#[test]
fn test_output_survival_sigkill_leaves_readable_files() {
    let _serial = serial();
    let dir = fresh_dir("sigkill");
    let out = dir.join("out");
    let previous = previous_results(&dir, &out);
    let mut delays = Delays::new();
    for round in 0..2 {
        let case = write_case(&dir, 1e6, 2000);
        remove_incomplete(&out);
        let mut child = hydrofmu_run(&case, &out).spawn().unwrap();
        let seen = wait_rows(&mut child, &out.join("long.incomplete.csv"), 1);
        std::thread::sleep(Duration::from_millis(2500) + delays.next(Duration::from_secs(1)));
        signal(&child, libc::SIGKILL);
        let (code, stderr) = wait_end(child);
        assert_eq!(code, None, "killed: {stderr}");
        assert_intact(&previous);
        let (csv, _) = parse_killed_csv(&out.join("long.incomplete.csv"), &header(&previous));
        let (h5, reason) = read_partial_h5(&out.join("long.incomplete.h5"));
        assert_eq!(reason, None);
        assert!(
            h5.len() >= seen && h5.len() <= csv.len(),
            "round {round}: {} HDF5 rows, {} CSV rows, {seen} seen before",
            h5.len(),
            csv.len()
        );
        assert_eq!(h5[..], csv[..h5.len()]);
    }
    // the dead run's lock is stale: a new complete run replaces the results
    let case = write_case(&dir, 1.0, 1);
    let r = hydrofmu_run(&case, &out).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let f = hdf5::File::open(out.join("long.h5")).unwrap();
    assert_eq!(f.attr("complete").unwrap().read_scalar::<i32>().unwrap(), 1);
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["long.csv", "long.h5", "long.png"]);
    let _ = std::fs::remove_dir_all(&dir);
}

fn cols(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

/// A complete output `c` in `dir` with `rows` rows; returns its files' bytes.
fn complete_output(dir: &Path, rows: usize) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Output::create(dir, "c", cols(&["time", "a"]), "", vec![1]).unwrap();
    for i in 0..rows {
        out.write_row(&[i as f64, 1.0]).unwrap();
    }
    let s = out.finish().unwrap();
    assert!(s.complete);
    s.files()
        .iter()
        .map(|p| (p.to_path_buf(), std::fs::read(p).unwrap()))
        .collect()
}

/// A run that fails at row 230 (as a Newton failure at step 230 does): every row it computed is
/// in the `.incomplete` files — none of the last, unsent batch is lost — with the error as
/// `incomplete_reason`; dropping the output without the error keeps the rows too; the previous
/// results stay byte-identical and the returned message names the files.
#[test]
fn test_output_survival_failed_run_keeps_every_row() {
    let _serial = serial();
    let dir = fresh_dir("failed");
    let previous = complete_output(&dir, 50);
    for explicit in [true, false] {
        let mut th = ThreadedOutput::create(&dir, "c", cols(&["time", "a"]), "", vec![]).unwrap();
        for i in 0..230 {
            th.write_row(&[i as f64, -(i as f64)]).unwrap();
        }
        let reason = "Newton did not converge at step 230";
        if explicit {
            let msg = th.abandon(reason);
            assert!(
                msg.starts_with(reason)
                    && msg.contains("the 230 rows computed are in")
                    && msg.contains("c.incomplete.csv"),
                "{msg}"
            );
        } else {
            drop(th);
        }
        assert_intact(&previous);
        let csv = parse_partial_csv(&dir.join("c.incomplete.csv"), "time,a");
        let (h5, got) = read_partial_h5(&dir.join("c.incomplete.h5"));
        assert_eq!(csv.len(), 230);
        assert_eq!(h5, csv);
        let expected = if explicit {
            reason
        } else {
            hydrofmu_host::output::DROPPED_REASON
        };
        assert_eq!(got.as_deref(), Some(expected));
        assert!(
            hidden_leftovers(&dir).is_empty(),
            "{:?}",
            hidden_leftovers(&dir)
        );
    }
    // a new complete run replaces the results and the incomplete files go
    complete_output(&dir, 3);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["c.csv", "c.h5", "c.png"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Output creation failing — a NUL in a column name, a case text HDF5 cannot store (found after
/// the CSV was created) — leaves the previous results and an earlier run's incomplete files as
/// they were, and no new, hidden or lock file.
#[test]
fn test_output_survival_failed_creation_leaves_everything() {
    let _serial = serial();
    let dir = fresh_dir("creation");
    let previous = complete_output(&dir, 20);
    std::fs::write(dir.join("c.incomplete.csv"), "time,a\n0,1\n").unwrap();
    let before: Vec<String> = {
        let mut v: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let e = Output::create(&dir, "c", cols(&["time", "a\0b"]), "", vec![])
        .err()
        .unwrap();
    assert!(e.contains("NUL"), "{e}");
    let e = Output::create(&dir, "c", cols(&["time", "a"]), "case\0text", vec![])
        .err()
        .unwrap();
    assert!(e.contains("cannot store text in HDF5"), "{e}");
    let e = ThreadedOutput::create(&dir, "c", cols(&["time", "a"]), "bad\0", vec![])
        .unwrap()
        .finish()
        .unwrap_err();
    assert!(e.contains("cannot store text in HDF5"), "{e}");
    assert_intact(&previous);
    assert_eq!(
        std::fs::read_to_string(dir.join("c.incomplete.csv")).unwrap(),
        "time,a\n0,1\n"
    );
    let mut after: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    after.sort();
    assert_eq!(after, before);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run that fails on an error (Newton at the first step: `max_iterations = 1`), from the
/// command: exit 1 with the error and where its rows are, the previous results byte-identical,
/// the `.incomplete` files holding its row with the error as `incomplete_reason`.
#[test]
fn test_output_survival_failed_run_from_the_command() {
    let _serial = serial();
    let dir = fresh_dir("failed-cli");
    let out = dir.join("out");
    let previous = previous_results(&dir, &out);
    let case = write_case(&dir, 10.0, 1);
    let text = std::fs::read_to_string(&case)
        .unwrap()
        .replace("dt = 0.01", "dt = 0.01\nmax_iterations = 1");
    std::fs::write(&case, text).unwrap();
    let r = hydrofmu_run(&case, &out).output().unwrap();
    let e = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{e}");
    assert!(
        e.contains("Newton did not converge")
            && e.contains("the 1 row computed is in")
            && e.contains("long.incomplete.h5"),
        "{e}"
    );
    assert_intact(&previous);
    let csv = parse_partial_csv(&out.join("long.incomplete.csv"), &header(&previous));
    let (h5, reason) = read_partial_h5(&out.join("long.incomplete.h5"));
    assert_eq!(csv.len(), 1);
    assert_eq!(h5, csv);
    assert!(reason.unwrap().contains("Newton did not converge"));
    assert!(
        hidden_leftovers(&out).is_empty(),
        "{:?}",
        hidden_leftovers(&out)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Stress (ignored by default; `cargo test -p hydrofmu-host --test output_survival -- --ignored`):
/// 40 SIGKILLs at seeded random times of a run writing a row every step (full 1024-row HDF5
/// blocks land between the periodic flushes, so kills hit block writes too, and the writer is
/// busy writing, so some kills land inside a CSV write): every time the HDF5 file opens with
/// rows that are the CSV's first ones, and the CSV ends with a whole line or is cut exactly at a
/// page boundary (measured: 1 in 13–50 kills here; the CI test's sparse rows make it ~1e-4).
#[test]
#[ignore]
fn test_output_survival_sigkill_stress() {
    let _serial = serial();
    let dir = fresh_dir("stress");
    let out = dir.join("out");
    let case = write_case(&dir, 1e6, 1);
    let mut delays = Delays::new();
    let mut cut = 0;
    for round in 0..40 {
        remove_incomplete(&out);
        let mut child = hydrofmu_run(&case, &out).spawn().unwrap();
        wait_rows(&mut child, &out.join("long.incomplete.csv"), 1);
        std::thread::sleep(delays.next(Duration::from_millis(1500)));
        signal(&child, libc::SIGKILL);
        let (code, _) = wait_end(child);
        assert_eq!(code, None);
        let text = std::fs::read_to_string(out.join("long.incomplete.csv")).unwrap();
        let head = text.lines().next().unwrap().to_string();
        let (csv, was_cut) = parse_killed_csv(&out.join("long.incomplete.csv"), &head);
        cut += usize::from(was_cut);
        let (h5, _) = read_partial_h5(&out.join("long.incomplete.h5"));
        assert!(h5.len() <= csv.len(), "round {round}");
        assert_eq!(h5[..], csv[..h5.len()], "round {round}");
    }
    eprintln!("{cut} of 40 kills cut the CSV's last line at a page boundary");
    let _ = std::fs::remove_dir_all(&dir);
}
