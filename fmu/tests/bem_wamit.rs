//! Tests of the WAMIT reader (`hydrofmu::bem::wamit::read`) and the BEMIO writer
//! (`hydrofmu::bem::bemio_write::write`) on the reference files `bem/wamit/{rm3,sphere}` and
//! `bem/bemio/sphere_wamit.h5` of the shared reference folder, plus corrupted copies.
//!
//! The reference folder is `$HYDRO_REFERENCE_DIR` (relative paths are taken from the workspace
//! root), default `<workspace>/../shared/reference`; when it is absent each test says so in one
//! line and passes.

use hydrofmu::bem::{bemio, bemio_write, wamit};
use hydrofmu::{BemData, BemError};
use ndarray::Array3;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn reference_dir(test: &str) -> Option<PathBuf> {
    let dir = match std::env::var_os("HYDRO_REFERENCE_DIR") {
        Some(d) if Path::new(&d).is_relative() => workspace_root().join(d),
        Some(d) => PathBuf::from(d),
        None => workspace_root().join("../shared/reference"),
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

fn ref_file(test: &str, rel: &str) -> Option<PathBuf> {
    let p = reference_dir(test)?.join(rel);
    assert!(
        p.is_file(),
        "{test}: reference folder present but {} is missing",
        p.display()
    );
    Some(p)
}

/// A fresh, empty scratch directory for one test, removed when the test passes.
struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn scratch(test: &str) -> Scratch {
    let d = std::env::temp_dir().join(format!("hydrofmu_{test}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    Scratch(d)
}

/// Linear interpolation of `f` (on increasing `x`) at `xq`.
fn interp(x: &[f64], f: &[f64], xq: f64) -> f64 {
    let (i, s) = hydrofmu::bem::bracket(x, xq);
    (1.0 - s) * f[i] + s * f[i + 1]
}

// ------------------------------------------------------------------------------------------------
// RM3 (bem/wamit/rm3: float + spar/plate, infinite depth, WAMIT 7.2, the data WEC-Sim and OpenFAST
// use)
// ------------------------------------------------------------------------------------------------

/// RM3 `.out`: 2 bodies, 12×12 A∞ from the PER = 0 rows, headings and frequency grid.
/// The float's waterplane is an annulus: outer diameter 20 m around the spar's 6 m column (RM3
/// description, Neary et al. 2014 / WEC-Sim RM3 example), so K33 = ρgπ(10² − 3²) = 2.804e6 N/m —
/// ρgπ·10² (3.082e6) would be 9 % off and is not what the file holds. Tolerance 3 %: panel
/// discretisation of the waterline (the file gives 2.801e6).
#[test]
fn test_bem_wamit_rm3_reads() {
    let Some(out) = ref_file("test_bem_wamit_rm3_reads", "bem/wamit/rm3/rm3.out") else {
        return;
    };
    let d = BemData::read(&out).unwrap();
    assert_eq!(d.code, "WAMIT");
    assert_eq!(d.n_bodies(), 2);
    assert_eq!(d.bodies[0].name, "float");
    assert_eq!(d.bodies[1].name, "spar");
    assert_eq!(d.water_depth, None);
    assert_eq!(d.added_mass_inf.shape(), &[12, 12]);
    assert_eq!(d.headings, vec![0.0]);
    // README: ω from 0.02 rad/s in steps of 0.02 (the .1 holds 260 finite periods plus PER =
    // −1, 0).
    assert_eq!(d.omega.len(), 260);
    assert!(
        (d.omega[0] - 0.02).abs() < 1e-5 && (d.omega[1] - 0.04).abs() < 1e-5,
        "{:?}",
        &d.omega[..2]
    );
    assert!(d.omega.windows(2).all(|p| p[1] > p[0]));
    // Body reference points = XBODY/YBODY/ZBODY (README: float CG z = −0.72, spar −21.29).
    assert_eq!(d.bodies[0].cg, [0.0, 0.0, -0.72]);
    assert_eq!(d.bodies[1].cg, [0.0, 0.0, -21.29]);
    assert!((d.bodies[0].disp_vol - 725.83).abs() < 0.01);
    // A∞ present, positive heave diagonal for both bodies.
    assert!(
        d.added_mass_inf[[2, 2]] > 1e5 && d.added_mass_inf[[8, 8]] > 1e6,
        "{:?}",
        d.added_mass_inf.diag()
    );
    // K33 of the float.
    let k33 = d.bodies[0].k_hs[[2, 2]];
    let want = d.rho * d.g * PI * (10.0f64.powi(2) - 3.0f64.powi(2));
    eprintln!("RM3 float K33 = {k33:.6e} N/m, rho g pi (10^2 - 3^2) = {want:.6e}");
    assert!((k33 - want).abs() / want < 0.03, "K33 {k33} vs {want}");
    // Float–spar coupling block of A(ω) is non-zero.
    let w = d.omega.iter().position(|&w| w >= 1.0).unwrap();
    let c = d.added_mass[[w, 2, 8]];
    eprintln!(
        "RM3 A(ω = {:.2})[float heave, spar heave] = {c:.6e} kg",
        d.omega[w]
    );
    assert!(c.abs() > 1e4, "coupling A39 = {c}");
    assert!(d.radiation_damping[[w, 2, 8]].abs() > 1e2);
    // Symmetry A_ij = A_ji (reciprocity) for every pair that involves a heave dof (3 or 9) — the
    // dof the RM3 cases use: |A_ij − A_ji| ≤ 2 % of the pair's scale max_ω max(|A_ij|, |A_ji|), for
    // pairs whose scale exceeds 5 % of sqrt(max A_ii · max A_jj), on ω ≤ 2 rad/s (T ≥ 3.1 s, above
    // the energetic band of every RM3 sea state). Above 2 rad/s the file's float–spar heave
    // coupling is noisy (the narrow float–spar gap): A(3,9) and A(9,3) differ by up to ≈ 8 %
    // near 4.7 rad/s. The file is NOT symmetric in the float's surge/sway–roll/pitch couplings at
    // any ω: at T = 314.16 s its `.1` gives Ā(1,5) = 1311.9 but Ā(5,1) = 899.2, Ā(1,11) = 25.7 but
    // Ā(11,1) = −879.6; those entries are only checked to be read as stored.
    let nlo = d.omega.iter().position(|&w| w > 2.0).unwrap();
    let amax = |i: usize, j: usize| {
        (0..nlo)
            .map(|w| d.added_mass[[w, i, j]].abs())
            .fold(0.0, f64::max)
    };
    let mut worst = (0.0f64, 0, 0, 0.0);
    for i in 0..12 {
        for j in 0..12 {
            if i == j || !(i % 6 == 2 || j % 6 == 2) {
                continue;
            }
            let scale = amax(i, j).max(amax(j, i));
            if scale <= 0.05 * (amax(i, i) * amax(j, j)).sqrt() {
                continue;
            }
            for w in 0..nlo {
                let e = (d.added_mass[[w, i, j]] - d.added_mass[[w, j, i]]).abs() / scale;
                if e > worst.0 {
                    worst = (e, i + 1, j + 1, d.omega[w]);
                }
            }
        }
    }
    eprintln!(
        "RM3 worst heave-pair asymmetry on ω ≤ 2 rad/s: {:.3e} (of the pair's scale) at A({},{}), \
         ω = {:.2}",
        worst.0, worst.1, worst.2, worst.3
    );
    assert!(worst.1 > 0 && worst.0 < 0.02, "asymmetry {worst:?}");
    let w0 = 0; // ω = 0.02 rad/s = T 314.16 s
    assert!(
        (d.added_mass[[w0, 0, 4]] - 1.311918e6).abs() < 1.0
            && (d.added_mass[[w0, 4, 0]] - 8.992274e5).abs() < 1.0
    );
    // Radiation damping of the float in heave is positive where it matters.
    assert!(d.radiation_damping[[w, 2, 2]] > 0.0);
    assert!(
        d.warnings.iter().any(|m| m.contains("cannot be told")),
        "{:?}",
        d.warnings
    );
}

// ------------------------------------------------------------------------------------------------
// Sphere: bem/wamit/sphere (depth 50 m, 420 ω) vs bem/bemio/sphere_wamit.h5 (depth 200 m, 240 ω)
// ------------------------------------------------------------------------------------------------

/// The two files are *different* WAMIT runs of the R = 5 m hemisphere: the `.out` has 50 m depth,
/// 2500 panels and V = 261.36 m³; the `.h5` has 200 m depth and V = 261.72 m³. So the comparison
/// is made on 1 ≤ ω ≤ 5 rad/s: from 1 rad/s k·50 m ≥ 5 (both depths are effectively deep water,
/// tanh(kh) ≥ 0.9999); above ≈ 5 rad/s the 50 m run's mesh under-resolves the short waves (its
/// B33 drifts up from 6 rad/s and turns negative at 8.22 rad/s, A33 departs by up to 5.5 % at
/// 8.4 rad/s). Tolerances: A33 0.5 % relative; B33 and X3 1 % of their peak over the band (they
/// decay to ~1 % of the peak at 5 rad/s, where a pointwise ratio means nothing) — the mesh
/// difference (0.14 % in volume) plus linear interpolation of the h5 onto the `.out` grid. The same
/// comparison checks the units (ρ, ρω, ρg scaling) and the e^{+iωt} phase convention (a sign error
/// in Im X3 would show as a 100 % error).
#[test]
fn test_bem_wamit_sphere_vs_bemio() {
    let t = "test_bem_wamit_sphere_vs_bemio";
    let Some(out) = ref_file(t, "bem/wamit/sphere/sphere.out") else {
        return;
    };
    let Some(h5) = ref_file(t, "bem/bemio/sphere_wamit.h5") else {
        return;
    };
    let d = wamit::read(&out).unwrap();
    let r = BemData::read(&h5).unwrap();
    assert_eq!(d.omega.len(), 420);
    assert_eq!(d.water_depth, Some(50.0));
    assert_eq!(d.bodies[0].cg, [0.0, 0.0, -2.0]);
    let cb = d.bodies[0].cb.unwrap();
    assert!(
        (cb[2] - r.bodies[0].cb.unwrap()[2]).abs() < 0.01,
        "cb {cb:?}"
    );
    let k = (d.bodies[0].k_hs[[2, 2]] - r.bodies[0].k_hs[[2, 2]]).abs() / r.bodies[0].k_hs[[2, 2]];
    let ainf =
        (d.added_mass_inf[[2, 2]] - r.added_mass_inf[[2, 2]]).abs() / r.added_mass_inf[[2, 2]];
    eprintln!("sphere K33 rel diff {k:.3e}, A∞33 rel diff {ainf:.3e}");
    assert!(k < 0.005 && ainf < 0.005);
    let ra33: Vec<f64> = (0..r.omega.len())
        .map(|w| r.added_mass[[w, 2, 2]])
        .collect();
    let rb33: Vec<f64> = (0..r.omega.len())
        .map(|w| r.radiation_damping[[w, 2, 2]])
        .collect();
    let rxr: Vec<f64> = (0..r.omega.len())
        .map(|w| r.excitation[[2, 0, w]].re)
        .collect();
    let rxi: Vec<f64> = (0..r.omega.len())
        .map(|w| r.excitation[[2, 0, w]].im)
        .collect();
    let (mut ea, mut eb, mut ex, mut n) = (0.0f64, 0.0f64, 0.0f64, 0);
    for (w, &om) in d.omega.iter().enumerate() {
        if !(1.0..=5.0).contains(&om) {
            continue;
        }
        n += 1;
        let a = interp(&r.omega, &ra33, om);
        let b = interp(&r.omega, &rb33, om);
        let x = num_complex::Complex64::new(interp(&r.omega, &rxr, om), interp(&r.omega, &rxi, om));
        ea = ea.max((d.added_mass[[w, 2, 2]] - a).abs() / a.abs());
        // B33 and X3 decay towards high ω: relative to their peak over the band.
        let bpk = rb33.iter().cloned().fold(0.0, f64::max);
        eb = eb.max((d.radiation_damping[[w, 2, 2]] - b).abs() / bpk);
        let xpk = r
            .excitation
            .index_axis(ndarray::Axis(0), 2)
            .iter()
            .map(|c| c.norm())
            .fold(0.0, f64::max);
        ex = ex.max((d.excitation[[2, 0, w]] - x).norm() / xpk);
    }
    eprintln!(
        "sphere .out vs sphere_wamit.h5 over {n} ω in [1, 5] rad/s: A33 {ea:.3e}, B33 {eb:.3e} (of \
         peak), X3 {ex:.3e} (of peak)"
    );
    assert!(n > 100);
    // The phase check is meaningful only if Im X3 is not negligible in the band.
    let xpk = rxr
        .iter()
        .zip(&rxi)
        .map(|(a, b)| a.hypot(*b))
        .fold(0.0, f64::max);
    let im_max = (0..d.omega.len())
        .filter(|&w| (1.0..=5.0).contains(&d.omega[w]))
        .map(|w| d.excitation[[2, 0, w]].im.abs())
        .fold(0.0, f64::max);
    eprintln!(
        "sphere max |Im X3| on [1, 5] rad/s = {:.3} of the peak |X3|",
        im_max / xpk
    );
    assert!(im_max > 0.05 * xpk);
    assert!(
        ea < 0.005 && eb < 0.01 && ex < 0.01,
        "A33 {ea}, B33 {eb}, X3 {ex}"
    );
}

// ------------------------------------------------------------------------------------------------
// Errors
// ------------------------------------------------------------------------------------------------

fn copy_run(src_out: &Path, dir: &Path) -> PathBuf {
    for ext in ["out", "1", "3", "hst"] {
        std::fs::copy(src_out.with_extension(ext), dir.join(format!("run.{ext}"))).unwrap();
    }
    dir.join("run.out")
}

/// A missing `.1` is named in the error; a malformed line of `.1` names the file and the line.
#[test]
fn test_bem_wamit_errors() {
    let Some(src) = ref_file("test_bem_wamit_errors", "bem/wamit/sphere/sphere.out") else {
        return;
    };
    let s = scratch("test_bem_wamit_errors");
    let out = copy_run(&src, &s);
    std::fs::remove_file(s.join("run.1")).unwrap();
    let e = wamit::read(&out).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(e, BemError::Open { .. }) && msg.contains("run.1"),
        "{msg}"
    );

    let out = copy_run(&src, &s);
    let text = std::fs::read_to_string(s.join("run.1")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[9] = "  3.141593E+02     1     1  abc  1.0".into(); // line 10
    std::fs::write(s.join("run.1"), lines.join("\n")).unwrap();
    let msg = wamit::read(&out).unwrap_err().to_string();
    assert!(msg.contains("run.1") && msg.contains("line 10"), "{msg}");

    let out = copy_run(&src, &s);
    let text = std::fs::read_to_string(s.join("run.3")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[4] = lines[4]
        .split_whitespace()
        .take(6)
        .chain(["NaN"])
        .collect::<Vec<_>>()
        .join(" ");
    std::fs::write(s.join("run.3"), lines.join("\n")).unwrap();
    let msg = wamit::read(&out).unwrap_err().to_string();
    assert!(
        msg.contains("run.3") && msg.contains("line 5") && msg.contains("NaN"),
        "{msg}"
    );

    let out = copy_run(&src, &s);
    let text = std::fs::read_to_string(s.join("run.out"))
        .unwrap()
        .replace("Length scale:", "Length:");
    std::fs::write(s.join("run.out"), text).unwrap();
    let msg = wamit::read(&out).unwrap_err().to_string();
    assert!(msg.contains("run.out") && msg.contains("ULEN"), "{msg}");

    // Index beyond 6N.
    let out = copy_run(&src, &s);
    let text = std::fs::read_to_string(s.join("run.hst")).unwrap();
    std::fs::write(s.join("run.hst"), format!("{text}     7     1   1.0\n")).unwrap();
    let msg = wamit::read(&out).unwrap_err().to_string();
    assert!(msg.contains("run.hst") && msg.contains("line 38"), "{msg}");

    // No .3: falls back to .2.
    let out = copy_run(&src, &s);
    std::fs::rename(s.join("run.3"), s.join("run.2")).unwrap();
    let d = wamit::read(&out).unwrap();
    assert!(d.warnings.iter().any(|w| w.contains(".2")));
}

// ------------------------------------------------------------------------------------------------
// Round trips through the BEMIO writer
// ------------------------------------------------------------------------------------------------

fn close3(name: &str, a: &Array3<f64>, b: &Array3<f64>, tol: f64) {
    assert_eq!(a.shape(), b.shape(), "{name}");
    let scale = a
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    for (x, y) in a.iter().zip(b.iter()) {
        assert!(
            (x - y).abs() <= tol * x.abs().max(1e-300) || (x - y).abs() <= 1e-15 * scale,
            "{name}: {x} vs {y}"
        );
    }
}

/// Every array equal within 1e-12 relative (the normalization ÷ρ, ÷ρω, ÷ρg and back costs a few
/// ulp; 1e-12 leaves room for that and nothing else).
fn assert_same(a: &BemData, b: &BemData) {
    let tol = 1e-12;
    let c = |x: f64, y: f64| (x - y).abs() <= tol * x.abs().max(y.abs()) || x == y;
    assert_eq!(a.n_bodies(), b.n_bodies());
    assert!(c(a.rho, b.rho) && c(a.g, b.g));
    assert_eq!(a.water_depth, b.water_depth);
    assert_eq!(a.code, b.code);
    assert!(a.omega.iter().zip(&b.omega).all(|(x, y)| c(*x, *y)) && a.omega.len() == b.omega.len());
    assert!(
        a.headings
            .iter()
            .zip(&b.headings)
            .all(|(x, y)| (x - y).abs() < 1e-14)
            && a.headings.len() == b.headings.len()
    );
    for (p, q) in a.bodies.iter().zip(&b.bodies) {
        assert_eq!(p.name, q.name);
        assert_eq!(p.cg, q.cg);
        assert_eq!(p.cb, q.cb);
        assert!(c(p.disp_vol, q.disp_vol));
        assert!(
            p.k_hs.iter().zip(q.k_hs.iter()).all(|(x, y)| c(*x, *y)),
            "k_hs"
        );
    }
    close3("added_mass", &a.added_mass, &b.added_mass, tol);
    close3(
        "radiation_damping",
        &a.radiation_damping,
        &b.radiation_damping,
        tol,
    );
    assert!(
        a.added_mass_inf
            .iter()
            .zip(b.added_mass_inf.iter())
            .all(|(x, y)| c(*x, *y)),
        "A∞"
    );
    let re = |d: &BemData| d.excitation.mapv(|z| z.re);
    let im = |d: &BemData| d.excitation.mapv(|z| z.im);
    close3("excitation.re", &re(a), &re(b), tol);
    close3("excitation.im", &im(a), &im(b), tol);
    match (&a.radiation_irf, &b.radiation_irf) {
        (Some(x), Some(y)) => {
            assert!(x.t.iter().zip(&y.t).all(|(p, q)| c(*p, *q)) && x.t.len() == y.t.len());
            close3("radiation_irf", &x.k, &y.k, tol);
        }
        (None, None) => {}
        _ => panic!("radiation IRF presence differs"),
    }
    match (&a.excitation_irf, &b.excitation_irf) {
        (Some(x), Some(y)) => {
            assert!(x.t.iter().zip(&y.t).all(|(p, q)| c(*p, *q)) && x.t.len() == y.t.len());
            close3("excitation_irf", &x.k, &y.k, tol);
        }
        (None, None) => {}
        _ => panic!("excitation IRF presence differs"),
    }
}

/// sphere_wamit.h5 → bemio_write → bemio::read: identical within 1e-12 (IRFs from the file).
#[test]
fn test_bem_wamit_bemio_round_trip_h5() {
    let Some(h5) = ref_file(
        "test_bem_wamit_bemio_round_trip_h5",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let s = scratch("test_bem_wamit_bemio_round_trip_h5");
    let a = BemData::read(&h5).unwrap();
    assert!(a.radiation_irf.is_some() && a.excitation_irf.is_some());
    let p = s.join("rt.h5");
    bemio_write::write(&a, &p).unwrap();
    let b = bemio::read(&p).unwrap();
    assert!(b.warnings.is_empty(), "{:?}", b.warnings);
    assert_same(&a, &b);
}

/// WAMIT sphere `.out` → ensure_irfs → bemio_write → bemio::read (what `hydrofmu bem convert`
/// does), and the two-body RM3 without IRFs (the multi-body block layout).
#[test]
fn test_bem_wamit_convert_round_trip() {
    let Some(out) = ref_file(
        "test_bem_wamit_convert_round_trip",
        "bem/wamit/sphere/sphere.out",
    ) else {
        return;
    };
    let s = scratch("test_bem_wamit_convert_round_trip");
    let mut a = BemData::read(&out).unwrap();
    a.ensure_irfs();
    let p = s.join("sphere.h5");
    bemio_write::write(&a, &p).unwrap();
    let b = BemData::read(&p).unwrap();
    assert_same(&a, &b);
    // K33(0)·ρ ≈ 96 700 N/(m·s) for the 200 m-depth run (reference README); the 50 m run within
    // 3 %.
    let k0 = b.radiation_irf.as_ref().unwrap().k[[0, 2, 2]];
    eprintln!("sphere .out K33(t=0) = {k0:.6e}");
    assert!((k0 - 96_700.0).abs() / 96_700.0 < 0.03, "K33(0) {k0}");

    let rm3 = out.parent().unwrap().join("../rm3/rm3.out");
    let a = BemData::read(&rm3).unwrap();
    let p = s.join("rm3.h5");
    bemio_write::write(&a, &p).unwrap();
    let b = BemData::read(&p).unwrap();
    assert_same(&a, &b);
}
