//! The OpenFAST plugin (`libhydrofmu_openfast.so`, crate openfast/) called as OpenFAST's OrcaFlex
//! interface calls it (`OrcaFlexInterface.f90`, v3.5.5: f32 by reference, once per new time),
//! without OpenFAST: the C functions of the crate's rlib.
//!
//! - a forced heave of our own sphere (resources/bem/sphere.h5) in still water against
//!   frequency-domain theory: the returned force minus the hydrostatics must be the radiation
//!   force −(A(ω) − A∞) q̈ − B(ω) q̇ (Cummins / Ogilvie), and the returned matrix A∞;
//! - the VolturnUS-S platform's still-water loads with its three chains (the plugin's case
//!   resources/cases/openfast/volturnus_platform.hydrofmu.toml) against the buoyancy ρgV₀ and the
//!   elastic catenary of each line;
//! - the quick-start linear mooring (`linear_stiffness` on the platform);
//! - bad input: a missing case file, an unknown `[openfast]` key, a non-finite platform state:
//!   zero loads and the cause in the log, never a panic.

use hydrofmu::bem::BemData;
use hydrofmu_openfast::{
    OrcaFlexUserPtfmLd, OrcaFlexUserPtfmLdFinalise, OrcaFlexUserPtfmLdInitialise,
};
use hydrofmu_verification::{fit_harmonic, resource};
use std::ffi::CString;
use std::path::{Path, PathBuf};

/// A fresh folder for one test's deck.
fn work_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hydrofmu_openfast_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// OpenFAST's side of the interface: Initialise, then calls with f32 by reference.
struct Caller {
    root: CString,
}

impl Caller {
    fn new(dir_root: &Path, dt: f32, tmax: f32) -> Caller {
        // SAFETY: pointers to two live floats.
        unsafe { OrcaFlexUserPtfmLdInitialise(&dt, &tmax) };
        Caller {
            root: CString::new(dir_root.to_str().unwrap()).unwrap(),
        }
    }

    /// (A as 6×6 rows, F) at time t for the platform state (x, xd).
    fn call(&self, t: f64, x: [f64; 6], xd: [f64; 6]) -> ([[f64; 6]; 6], [f64; 6]) {
        let xf: [f32; 6] = x.map(|v| v as f32);
        let xdf: [f32; 6] = xd.map(|v| v as f32);
        let tf = t as f32;
        let mut am = [f32::NAN; 36];
        let mut ft = [f32::NAN; 6];
        // SAFETY: 6, 6, 1 readable floats, a NUL-terminated string, 36 and 6 writable floats.
        unsafe {
            OrcaFlexUserPtfmLd(
                xf.as_ptr(),
                xdf.as_ptr(),
                &tf,
                self.root.as_ptr(),
                am.as_mut_ptr(),
                ft.as_mut_ptr(),
            )
        };
        // Fortran order: PtfmAM(r, c) at r + 6 c
        let a = std::array::from_fn(|r| std::array::from_fn(|c| am[r + 6 * c] as f64));
        (a, ft.map(|v| v as f64))
    }
}

impl Drop for Caller {
    fn drop(&mut self) {
        OrcaFlexUserPtfmLdFinalise();
    }
}

fn log_text(dir_root: &Path) -> String {
    std::fs::read_to_string(format!("{}.hydrofmu.log", dir_root.display())).unwrap_or_default()
}

/// The sphere's plugin case in `dir` (root `dir/sphere`), the body's reference point at the
/// file's own (no moved coefficients), OpenFAST's step as the sub-step.
fn sphere_deck(dir: &Path, dt: f64, extra: &str) -> (PathBuf, BemData) {
    let bem = resource("bem/sphere.h5");
    let d = BemData::read(&bem).unwrap();
    let cg = d.bodies[0].cg;
    let text = format!(
        "[openfast]\nreference_point = [{}, {}, {}]\n{extra}\n[simulation]\ndt = {dt}\n\n\
         [hydro]\nbem = {:?}\n\n[waves]\ntype = \"still\"\n\n[[bodies]]\nname = \"sphere\"\n\
         bem_body = 1\n",
        cg[0],
        cg[1],
        cg[2],
        bem.to_str().unwrap()
    );
    let root = dir.join("sphere");
    std::fs::write(format!("{}.hydrofmu.toml", root.display()), text).unwrap();
    (root, d)
}

/// Forced heave q = a sin ωt of the sphere through the plugin, OpenFAST's step 0.0125 s: the
/// steady-state force minus ρgV + C₃₃ q against −(A₃₃(ω) − A∞₃₃) q̈ − B₃₃(ω) q̇ (A, B linearly
/// interpolated in ω, as the radiation test does). Tolerance 2 % in amplitude and 0.03 rad in
/// phase: the IRF's truncation and the frequency grid (tests/radiation.rs gets < 1 % with the
/// same kernel), and the f32 of the interface (1e-7). A∞ comes back to f32 precision.
#[test]
fn test_openfast_plugin_forced_heave_radiation() {
    let dir = work_dir("heave");
    let dt = 0.0125;
    let (root, d) = sphere_deck(&dir, dt, "");
    let caller = Caller::new(&root, dt as f32, 100.0);
    let (a, omega) = (0.5, 1.2);
    let c33 = d.bodies[0].k_hs[[2, 2]];
    let rho_g_v = d.rho * d.g * d.bodies[0].disp_vol;
    let (i, s) = d.omega_bracket(omega);
    let am = (1.0 - s) * d.added_mass[[i, 2, 2]] + s * d.added_mass[[i + 1, 2, 2]]
        - d.added_mass_inf[[2, 2]];
    let b = (1.0 - s) * d.radiation_damping[[i, 2, 2]] + s * d.radiation_damping[[i + 1, 2, 2]];
    let period = 2.0 * std::f64::consts::PI / omega;
    // the sphere file's memory is 15 s long: 15 s + 3 periods to settle, then 4 periods
    let t_fit0 = 20.0 + 3.0 * period;
    let steps = ((t_fit0 + 4.0 * period) / dt).ceil() as usize;
    let (mut ts, mut fs, mut ex) = (vec![], vec![], vec![]);
    for k in 0..=steps {
        let t = k as f64 * dt;
        let q = a * (omega * t).sin();
        let v = a * omega * (omega * t).cos();
        let (am_out, f) = caller.call(
            t,
            [0.0, 0.0, q, 0.0, 0.0, 0.0],
            [0.0, 0.0, v, 0.0, 0.0, 0.0],
        );
        if k == 0 {
            for r in 0..6 {
                for c in 0..6 {
                    let want = d.added_mass_inf[[r, c]];
                    assert!(
                        (am_out[r][c] - want).abs() <= 1e-6 * d.added_mass_inf[[2, 2]],
                        "A({r},{c}) = {} vs A∞ {want}",
                        am_out[r][c]
                    );
                }
            }
        }
        if t >= t_fit0 {
            ts.push(t);
            fs.push(f[2] - rho_g_v + c33 * q);
            let qdd = -a * omega * omega * (omega * t).sin();
            ex.push(-am * qdd - b * v);
        }
    }
    let (amp, ph) = fit_harmonic(&ts, &fs, omega);
    let (amp_ref, ph_ref) = fit_harmonic(&ts, &ex, omega);
    let dph = (ph - ph_ref + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
        - std::f64::consts::PI;
    let ea = (amp - amp_ref).abs() / amp_ref;
    eprintln!(
        "plugin forced heave ω = {omega}: radiation amplitude {amp:.1} N vs {amp_ref:.1} N \
         ({:.3} %), phase error {:.4} rad",
        100.0 * ea,
        dph.abs()
    );
    assert!(ea < 0.02, "amplitude error {ea}");
    assert!(dph.abs() < 0.03, "phase error {dph}");
    drop(caller);
    let log = log_text(&root);
    assert!(log.contains("finished at t ="), "the log's summary: {log}");
    assert!(!log.contains("ERROR"), "{log}");
}

/// The VolturnUS-S at rest in still water with its chains: the hydro force is the buoyancy
/// ρgV₀ (PtfmVol0) alone, and the lines' pull is, by the 120° symmetry, vertical: three times
/// the elastic catenary's fairlead V (tolerance 0.5 %: 50 ANCF elements per line against the
/// analytic catenary with seabed; the seabed's penalty stiffness lets the grounded part sink
/// a little) with the horizontal resultant and the yaw moment below 1e-6 of it.
#[test]
fn test_openfast_plugin_volturnus_still_water_statics() {
    let dir = work_dir("volturnus");
    let src = resource("cases/openfast/volturnus_platform.hydrofmu.toml");
    let text = std::fs::read_to_string(&src).unwrap();
    let bem = resource("bem/volturnus.h5");
    let text = text.replace(
        "bem = \"../../bem/volturnus.h5\"",
        &format!("bem = {:?}", bem.to_str().unwrap()),
    ) + "\n[waves]\ntype = \"still\"\n";
    let root = dir.join("volturnus");
    std::fs::write(format!("{}.hydrofmu.toml", root.display()), text).unwrap();
    let caller = Caller::new(&root, 0.025, 10.0);
    let mut last = [0.0; 6];
    for k in 0..=4 {
        let (_, f) = caller.call(k as f64 * 0.025, [0.0; 6], [0.0; 6]);
        last = f;
    }
    let log = log_text(&root);
    assert!(!log.contains("ERROR"), "{log}");
    // the line's submerged weight per length and the catenary of line 1 (all three alike)
    let (rho, g) = (1025.0, 9.81);
    let (d, m, ea) = (0.333f64, 685.0, 3.27e9);
    let w = (m - rho * std::f64::consts::PI * d * d / 4.0) * g;
    let span = ((-58.0f64 + 837.6).powi(2)).sqrt();
    let cat =
        hydrofmu_host::fea::catenary::Catenary::solve(span, 186.0, 850.0, w, ea, true).unwrap();
    let f_lines_z = -3.0 * cat.v;
    let buoy = rho * g * 20206.34889;
    eprintln!(
        "VolturnUS at rest: F = {last:?}; buoyancy {buoy:.4e} N, 3 × catenary V {:.4e} N",
        -f_lines_z
    );
    let lines_z = last[2] - buoy;
    assert!(
        (lines_z - f_lines_z).abs() < 5e-3 * f_lines_z.abs(),
        "lines' vertical pull {lines_z} vs catenary {f_lines_z}"
    );
    for k in [0, 1, 5] {
        assert!(
            last[k].abs() < 1e-6 * buoy,
            "F[{k}] = {} (symmetry)",
            last[k]
        );
    }
}

/// Bad input never panics and never hands OpenFAST NaN: a missing case file, an unknown key, a
/// non-finite state each give zero loads and the cause (the file, the key) in the log.
#[test]
fn test_openfast_plugin_bad_input_gives_zeros_and_a_log() {
    let dir = work_dir("bad");
    // no case file at all
    let root = dir.join("missing");
    let caller = Caller::new(&root, 0.01, 1.0);
    let (a, f) = caller.call(0.0, [0.0; 6], [0.0; 6]);
    assert_eq!((a, f), ([[0.0; 6]; 6], [0.0; 6]));
    drop(caller);
    let log = log_text(&root);
    assert!(
        log.contains("missing.hydrofmu.toml") && log.contains("cannot read"),
        "{log}"
    );

    // an unknown [openfast] key
    let (root, _) = sphere_deck(&dir, 0.01, "substeps = 3");
    let caller = Caller::new(&root, 0.01, 1.0);
    let (_, f) = caller.call(0.0, [0.0; 6], [0.0; 6]);
    assert_eq!(f, [0.0; 6]);
    drop(caller);
    let log = log_text(&root);
    assert!(log.contains("unknown key \"substeps\""), "{log}");

    // a NaN platform state after a good start: zeros from then on
    let (root, d) = sphere_deck(&dir, 0.01, "");
    let caller = Caller::new(&root, 0.01, 1.0);
    let (_, f) = caller.call(0.0, [0.0; 6], [0.0; 6]);
    let buoy = d.rho * d.g * d.bodies[0].disp_vol;
    assert!(
        (f[2] - buoy).abs() < 1e-6 * buoy,
        "buoyancy {} vs {buoy}",
        f[2]
    );
    let (_, f) = caller.call(0.01, [0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0], [0.0; 6]);
    assert_eq!(f, [0.0; 6]);
    let (_, f) = caller.call(0.02, [0.0; 6], [0.0; 6]);
    assert_eq!(f, [0.0; 6], "zero loads after an error");
    drop(caller);
    let log = log_text(&root);
    assert!(log.contains("non-finite platform state"), "{log}");
}

/// The quick-start mooring: a linear spring on the platform (`linear_stiffness`, no lines). The
/// sphere held 0.3 m up in still water: F_z = ρgV − (C₃₃ + k) · 0.3 exactly (no velocity, no
/// memory), to f32.
#[test]
fn test_openfast_plugin_linear_mooring() {
    let dir = work_dir("linear");
    let k = 2.0e5;
    let (root, d) = sphere_deck(&dir, 0.01, "");
    // the sphere's body table is the file's last: the spring joins it
    let path = format!("{}.hydrofmu.toml", root.display());
    let text = std::fs::read_to_string(&path).unwrap()
        + &format!("linear_stiffness = [0, 0, {k}, 0, 0, 0]\n");
    std::fs::write(&path, text).unwrap();
    let caller = Caller::new(&root, 0.01, 1.0);
    let z = 0.3;
    let mut f = [0.0; 6];
    for n in 0..5 {
        f = caller
            .call(n as f64 * 0.01, [0.0, 0.0, z, 0.0, 0.0, 0.0], [0.0; 6])
            .1;
    }
    let want = d.rho * d.g * d.bodies[0].disp_vol - (d.bodies[0].k_hs[[2, 2]] + k) * z;
    assert!(
        (f[2] - want).abs() < 1e-6 * want.abs(),
        "F_z = {} vs {want}: {}",
        f[2],
        log_text(&root)
    );
}
