//! Bounded and plausible case inputs (issue 17, items 1 and 2): every size a case sets is
//! estimated and refused above its limit before anything is allocated, validation is linear in
//! the number of bodies, and values that would run forever or give a silent zero are refused
//! with a message naming the key, the value and the cause. No numerical tolerance: the checks
//! are on the outcome (error or not) and the message text. The BEM-file cases use the project's
//! own `resources/bem/sphere.h5` (ω from 0.1 to 10 rad/s, no K(t) in the file is not assumed).

use hydrofmu_host::case::{self, Limits};
use hydrofmu_host::run::build;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// A fresh folder for one test.
fn dir(test: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("limits")
        .join(test);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The project's own sphere coefficients.
fn sphere_h5() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/sphere.h5")
}

/// A sphere case on `resources/bem/sphere.h5` with `simulation` and `extra` sections.
fn sphere_case(simulation: &str, extra: &str) -> String {
    format!(
        "[simulation]\n{simulation}\n[hydro]\nbem = {:?}\n{extra}\n[[bodies]]\nname = \
         \"sphere\"\nbem_body = 1\nmass = 261.8e3\ninertia = [1e6, 1e6, 1e6]\ncg = [0.0, 0.0, \
         0.0]\n",
        sphere_h5().display().to_string()
    )
}

/// Writes `text` as `<test>/case.toml`; loads and builds it; the error of either step.
fn error_of(test: &str, text: &str) -> String {
    let d = dir(test);
    let path = d.join("case.toml");
    std::fs::write(&path, text).unwrap();
    let start = Instant::now();
    let e = match case::load(&path) {
        Err(e) => e.to_string(),
        Ok(c) => build(&c, &d).err().expect("the case must be rejected"),
    };
    // refused before any large table is built: well under a second even in the dev profile
    assert!(
        start.elapsed().as_secs_f64() < 20.0,
        "took {:?}",
        start.elapsed()
    );
    e
}

fn assert_has(msg: &str, needles: &[&str]) {
    for n in needles {
        assert!(msg.contains(n), "missing {n:?} in: {msg}");
    }
}

#[test]
fn test_limits_steps_refused() {
    let e = error_of("steps", &sphere_case("duration = 1e12\ndt = 0.01", ""));
    assert_has(
        &e,
        &[
            "[simulation] duration = 1000000000000",
            "time steps",
            "--max-steps",
        ],
    );
    let e = error_of(
        "steps_tiny",
        &sphere_case("duration = 1.0\ndt = 5e-324", ""),
    );
    assert_has(&e, &["inf time steps", "--max-steps"]);
}

#[test]
fn test_limits_newton_settings_bounded() {
    let e = error_of(
        "newton",
        &sphere_case(
            "duration = 1.0\ndt = 0.01\ntolerance = 1e-300\nmax_iterations = 20",
            "",
        ),
    );
    assert_has(&e, &["[simulation] tolerance = 1e-300", "at least 1e-15"]);
    let e = error_of(
        "iterations",
        &sphere_case(
            "duration = 1.0\ndt = 0.01\nmax_iterations = 1000000000000",
            "",
        ),
    );
    assert_has(
        &e,
        &[
            "[simulation] max_iterations = 1000000000000",
            "at most 1000",
        ],
    );
}

#[test]
fn test_limits_kernel_samples_refused() {
    let e = error_of(
        "irf_keys",
        &sphere_case(
            "duration = 1.0\ndt = 0.01",
            "irf_duration = 1e9\nirf_dt = 1e-12",
        ),
    );
    assert_has(
        &e,
        &[
            "[hydro] irf_duration",
            "1.000e21 radiation-kernel samples",
            "--max-memory",
        ],
    );
    // K(t) computed on the run's step when the file holds none, or resampled onto it
    let e = error_of(
        "irf_dt_run",
        &sphere_case("duration = 1e-9\ndt = 1e-12", ""),
    );
    assert_has(&e, &["radiation-kernel samples", "GiB", "--max-memory"]);
}

#[test]
fn test_limits_wave_components_refused() {
    let waves = "[waves]\ntype = \"irregular\"\nHs = 2.0\nTp = 8.0\nn_frequencies = 1000000000";
    let e = error_of(
        "n_frequencies",
        &sphere_case("duration = 1.0\ndt = 0.01", waves),
    );
    assert_has(
        &e,
        &[
            "[waves] n_frequencies",
            "1.000e9 wave components",
            "--max-memory",
        ],
    );
}

#[test]
fn test_limits_raised_by_the_flag() {
    let d = dir("flag");
    let path = d.join("case.toml");
    std::fs::write(&path, sphere_case("duration = 2e7\ndt = 0.01", "")).unwrap();
    assert!(case::load(&path).is_err());
    let raised = Limits {
        max_steps: 1e10,
        ..Limits::default()
    };
    assert!(case::load_with_limits(&path, raised).is_ok());
    // the command line: refused by default, accepted with --max-steps (check builds, not runs)
    let bin = env!("CARGO_BIN_EXE_hydrofmu");
    let out = Command::new(bin).arg("check").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--max-steps"));
    let out = Command::new(bin)
        .args(["check", "--max-steps", "1e10"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn test_limits_variance_missed_refused() {
    // every component far above the peak: the elevation would be zero with exit 0
    let waves = "[waves]\ntype = \"irregular\"\nHs = 2.0\nTp = 8.0\nomega_max = 1e6";
    let e = error_of(
        "omega_max",
        &sphere_case("duration = 1.0\ndt = 0.01", waves),
    );
    assert_has(
        &e,
        &[
            "omega_max = 1000000",
            "% of the spectrum's variance",
            "n_frequencies",
        ],
    );
}

#[test]
fn test_limits_regular_period_outside_file_range() {
    let waves = "[waves]\ntype = \"regular\"\nheight = 1.0\nperiod = 1e-300";
    let e = error_of("period", &sphere_case("duration = 1.0\ndt = 0.01", waves));
    assert_has(
        &e,
        &[
            "[waves] period = 1e-300",
            "outside the BEM file's frequency range",
        ],
    );
}

#[test]
fn test_limits_symlink_loop_named() {
    let d = dir("symlink");
    std::os::unix::fs::symlink(d.join("loop.h5"), d.join("loop.h5")).unwrap();
    let text = sphere_case("duration = 1.0\ndt = 0.01", "").replace(
        &format!("{:?}", sphere_h5().display().to_string()),
        "\"loop.h5\"",
    );
    let path = d.join("case.toml");
    std::fs::write(&path, text).unwrap();
    let e = case::load(&path).unwrap_err().to_string();
    assert_has(&e, &["[hydro] bem = \"loop.h5\"", "cannot open"]);
    assert!(!e.contains("file not found"), "{e}");
}

#[test]
fn test_limits_validation_linear_in_bodies() {
    // 20 000 bodies on a chain of 20 000 fixed joints: 2.6 s before the checks were hashed
    let n = 20_000;
    let mut text = String::from("[simulation]\nduration = 1.0\ndt = 0.1\n");
    for i in 0..n {
        text.push_str(&format!(
            "[[bodies]]\nname = \"b{i}\"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\ncg = [0.0, 0.0, \
             0.0]\n"
        ));
    }
    for i in 0..n {
        let other = if i == 0 {
            "ground".to_string()
        } else {
            format!("b{}", i - 1)
        };
        text.push_str(&format!(
            "[[joints]]\ntype = \"fixed\"\nbody1 = \"{other}\"\nbody2 = \"b{i}\"\n"
        ));
    }
    let d = dir("bodies");
    let path = d.join("case.toml");
    std::fs::write(&path, &text).unwrap();
    let parsed = case::load(&path).expect("valid");
    assert_eq!(parsed.case.bodies.len(), n);
    // quadratic: doubling the count must not quadruple the time (parse included, so the bound
    // is loose: 3× for 2× the text)
    let time = |t: &str| {
        let s = Instant::now();
        case::parse(t, &path).unwrap();
        s.elapsed().as_secs_f64()
    };
    let half: String = {
        let mut h = String::from("[simulation]\nduration = 1.0\ndt = 0.1\n");
        for i in 0..n / 2 {
            h.push_str(&format!(
                "[[bodies]]\nname = \"b{i}\"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\ncg = [0.0, \
                 0.0, 0.0]\n"
            ));
        }
        for i in 0..n / 2 {
            let other = if i == 0 {
                "ground".to_string()
            } else {
                format!("b{}", i - 1)
            };
            h.push_str(&format!(
                "[[joints]]\ntype = \"fixed\"\nbody1 = \"{other}\"\nbody2 = \"b{i}\"\n"
            ));
        }
        h
    };
    let (t_half, t_full) = (time(&half).min(time(&half)), time(&text).min(time(&text)));
    assert!(
        t_full < 3.0 * t_half + 0.05,
        "n/2: {t_half:.3} s, n: {t_full:.3} s"
    );
}

#[test]
fn test_limits_bem_irf_cli_refuses_empty_and_huge() {
    let bin = env!("CARGO_BIN_EXE_hydrofmu");
    let d = dir("bem_irf");
    let out = Command::new(bin)
        .args(["bem", "irf"])
        .arg(sphere_h5())
        .args(["--duration", "1e308", "--dt", "1", "-o"])
        .arg(d.join("k.csv"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("--duration") && (e.contains("--max-memory") || e.contains("samples")),
        "{e}"
    );
    assert!(!d.join("k.csv").exists());
}
