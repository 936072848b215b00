//! A body moved by a prescribed motion (`[[bodies]] prescribed_motion`) driving a mooring line's
//! fairlead: the body follows q(t) = offset + amplitude · sin(2π t/T + phase) exactly, and a line
//! driven slowly (T = 400 s: the fairlead speed ≤ 0.08 m/s, its acceleration ≤ 1.3e-3 m/s²)
//! stays on its quasi-static shape — at the extremes of the motion, where every velocity
//! vanishes, the fairlead tension equals the closed-form elastic catenary with a grounded part
//! (Irvine 1981; `hydrofmu_host::fea::catenary`) of the displaced ends within 0.5 % (the
//! residual inertia and drag of the line, and 20 elements against the exact shape); so does it
//! at t = 0, where the line starts on its static shape moving with the fairlead (the
//! quasi-static initial velocities of `System::initialize`; a line started at rest under a
//! moving fairlead does not get through its first steps).

use hydrofmu_host::case;
use hydrofmu_host::fea::catenary::Catenary;
use hydrofmu_host::run::run_in_memory;
use std::path::Path;

const CASE: &str = r#"
[simulation]
duration = 300.0
dt = 0.1

[environment]
water_depth = 50.0
rho = 1025.0
gravity = 9.81

[[bodies]]
name = "buoy"
cg = [0.0, 0.0, 0.0]
prescribed_motion = { offset = [2.0, 0.0, 0.0, 0.0, 0.0, 0.0],
  amplitude = [6.0, 0.0, 0.0, 0.0, 0.0, 0.0], period = 400.0, phase = 0.3 }

[[line_types]]
name = "chain"
diameter = 0.05
mass_per_length = 50.0
EA = 2e8
damping = -0.5
Cdn = 1.2
Cdt = 0.4
Can = 1.0
Cat = 0.5

[[lines]]
name = "moor"
type = "chain"
length = 120.0
n_elements = 20
end_a = { body = "ground", point = [-100.0, 0.0, -50.0] }
end_b = { body = "buoy", point = [0.0, 0.0, -5.0] }
"#;

#[test]
fn test_prescribed_motion_drives_a_quasi_static_line() {
    let c = case::parse(CASE, Path::new("prescribed.toml")).unwrap();
    let rec = run_in_memory(&c).unwrap();
    let t = rec.column("time").unwrap();
    let x = rec.column("buoy.x").unwrap();
    let z = rec.column("buoy.z").unwrap();
    let tension = rec.column("moor.tension_b").unwrap();
    let w = 2.0 * std::f64::consts::PI / 400.0;
    // the body is where its motion puts it, at every output time
    for i in 0..t.len() {
        let want = 2.0 + 6.0 * (w * t[i] + 0.3).sin();
        assert!(
            (x[i] - want).abs() < 1e-9 && z[i].abs() < 1e-12,
            "t {}: x {} vs {want}, z {}",
            t[i],
            x[i],
            z[i]
        );
    }
    // the start (the static shape at x = 2 + 6 sin 0.3, moving with its fairlead) and the
    // extremes: w t + 0.3 = π/2 (x = 8 m) and 3π/2 (x = −4 m)
    let wet = (50.0 - 1025.0 * std::f64::consts::PI * 0.05 * 0.05 / 4.0) * 9.81;
    for (phase, dx) in [
        (0.3, 2.0 + 6.0 * 0.3f64.sin()),
        (std::f64::consts::FRAC_PI_2, 8.0),
        (1.5 * std::f64::consts::PI, -4.0),
    ] {
        let te = (phase - 0.3) / w;
        let i = t
            .iter()
            .position(|v| (v - te).abs() < 0.051)
            .expect("the output covers the time");
        let cat = Catenary::solve(100.0 + dx, 45.0, 120.0, wet, 2e8, true).unwrap();
        let e = (tension[i] - cat.fairlead_tension()).abs() / cat.fairlead_tension();
        eprintln!(
            "prescribed surge {dx:+} m at t = {:.1} s: fairlead tension {:.1} N vs quasi-static \
             catenary {:.1} N ({:.3} %)",
            t[i],
            tension[i],
            cat.fairlead_tension(),
            100.0 * e
        );
        assert!(e < 5e-3, "{e}");
    }
    // and the tension follows the offset: taut at +8 m, slack at −4 m
    let (hi, lo) = (
        tension.iter().cloned().fold(0.0, f64::max),
        tension.iter().cloned().fold(f64::INFINITY, f64::min),
    );
    assert!(hi > 1.5 * lo, "{hi} {lo}");
}

#[test]
fn test_prescribed_motion_errors() {
    let bad = CASE.replace("period = 400.0", "period = 0.0");
    let e = case::parse(&bad, Path::new("p.toml"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("p.toml") && e.contains("prescribed_motion period"),
        "{e}"
    );
    let bad = CASE.replace("cg = [0.0, 0.0, 0.0]", "cg = [0.0, 0.0, 0.0]\nfixed = true");
    let e = case::parse(&bad, Path::new("p.toml"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("a fixed body cannot move"), "{e}");
    let bad = CASE.replace(
        "period = 400.0",
        "period = 400.0, amplitud = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    );
    let e = case::parse(&bad, Path::new("p.toml"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("amplitud"), "{e}");
}

/// `hydrofmu run` on a case with lines also writes `<case>_lines.png`, the lines' end tensions
/// (a PNG: its signature and size checked), next to the CSV, HDF5 and main plot.
#[test]
fn test_prescribed_run_writes_the_line_tension_plot() {
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("prescribed_run");
    let _ = std::fs::remove_dir_all(&out);
    let c = case::parse(
        &CASE.replace("duration = 300.0", "duration = 5.0"),
        Path::new("driven.toml"),
    )
    .unwrap();
    let s = hydrofmu_host::run::run_case(&c, &out, true).unwrap();
    let p = s.lines_png.expect("a line-tension plot");
    assert_eq!(p, out.join("driven_lines.png"));
    let bytes = std::fs::read(&p).unwrap();
    assert!(
        bytes.starts_with(&[0x89, b'P', b'N', b'G']) && bytes.len() > 1000,
        "{} bytes",
        bytes.len()
    );
    assert!(s.csv.exists() && s.h5.exists());
}
