//! Tests of the Capytaine NetCDF reader (`hydrofmu::bem::capytaine::read`) on the Capytaine 2.3.1
//! reference files `bem/capytaine/{sphere,rm3,oswec}` of the shared reference folder, plus
//! corrupted copies of the sphere file written with the `netcdf3` crate, and (when the project's
//! Python venv with xarray + h5netcdf is present) NetCDF-4 copies.
//!
//! The reference folder is `$HYDRO_REFERENCE_DIR` (relative paths are taken from the workspace
//! root), default `<workspace>/../shared/reference`; when it is absent each test says so in one
//! line and passes.

use hydrofmu::bem::capytaine;
use hydrofmu::{BemData, BemError};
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

fn capy_file(test: &str, case: &str) -> Option<PathBuf> {
    let p = reference_dir(test)?.join(format!("bem/capytaine/{case}/{case}_hydrodynamics.nc"));
    assert!(
        p.is_file(),
        "{test}: reference folder present but {} is missing",
        p.display()
    );
    Some(p)
}

/// A fresh, empty scratch directory for one test, removed when the test passes (kept for
/// inspection when it fails).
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

fn nearest(omega: &[f64], w: f64) -> usize {
    (0..omega.len())
        .min_by(|&a, &b| (omega[a] - w).abs().total_cmp(&(omega[b] - w).abs()))
        .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ------------------------------------------------------------------------------------------------
// Reference files
// ------------------------------------------------------------------------------------------------

/// Sphere R = 5 m, centre on the waterline, Capytaine 2.3.1, depth 50 m, 420 ω (0.02…8.4 rad/s).
/// Expected values: K_hs33 = ρgπR² = 7.70e5 N/m (reference README: K_hs33·ρg ≈ 770 kN/m;
/// tolerance 1 % for the panel discretisation); A33(1 rad/s) ≈ 1.53e5 kg and B33(1 rad/s) ≈
/// 8.9e4 N·s/m (FIELD-NOTES finest-mesh numbers; WAMIT in sphere_wamit.h5 gives 1.521e5 and 8.85e4;
/// this file gives 1.540e5 and 8.911e4), ±3 % for mesh differences; cg, cb and V from the
/// Hydrostatics.dat next to the file (XG z = −2, XF z = −1.8736, V = 261.364 m³).
#[test]
fn test_bem_capytaine_sphere() {
    let Some(f) = capy_file("test_bem_capytaine_sphere", "sphere") else {
        return;
    };
    let d = capytaine::read(&f).unwrap();
    assert_eq!(d.code, "Capytaine");
    assert_eq!(d.n_bodies(), 1);
    assert_eq!(d.bodies[0].name, "floating_sphere");
    // The file has NaN everywhere at ω = 0.02, 0.04, 0.06 (problems not solved in 50 m depth):
    // those frequencies are dropped, with a warning.
    assert_eq!(d.omega.len(), 417);
    assert!((d.omega[0] - 0.08).abs() < 1e-12 && (d.omega[416] - 8.4).abs() < 1e-12);
    assert!(
        d.warnings
            .iter()
            .any(|w| w.contains("dropped 3 frequencies")),
        "{:?}",
        d.warnings
    );
    assert_eq!(d.headings, vec![0.0]);
    assert_eq!((d.rho, d.g), (1000.0, 9.81));
    assert_eq!(d.water_depth, Some(50.0));
    let b = &d.bodies[0];
    assert!(
        rel(b.k_hs[[2, 2]], 7.70e5) < 0.01,
        "K33 = {}",
        b.k_hs[[2, 2]]
    );
    assert_eq!(b.cg, [0.0, 0.0, -2.0]);
    assert_eq!(b.cb, Some([0.0, 0.0, -1.8736]));
    assert!((b.disp_vol - 261.364).abs() < 1e-3, "V = {}", b.disp_vol);
    let i = nearest(&d.omega, 1.0);
    let (a33, b33) = (d.added_mass[[i, 2, 2]], d.radiation_damping[[i, 2, 2]]);
    eprintln!(
        "sphere: A33(1) = {a33:.1} kg, B33(1) = {b33:.1} N s/m, A∞33 = {:.1} kg",
        d.added_mass_inf[[2, 2]]
    );
    assert!(rel(a33, 1.53e5) < 0.03, "A33(1) = {a33}");
    assert!(rel(b33, 8.9e4) < 0.03, "B33(1) = {b33}");
    // No ω = ∞ in the file: A∞ comes from Ogilvie's relation, and the reader says so. WAMIT's
    // A∞33 for this sphere is 130 877 kg (reference README); 3 % covers mesh and the truncated
    // tail.
    assert!(
        d.warnings.iter().any(|w| w.contains("Ogilvie")),
        "{:?}",
        d.warnings
    );
    assert!(
        rel(d.added_mass_inf[[2, 2]], 130_877.0) < 0.03,
        "A∞33 = {}",
        d.added_mass_inf[[2, 2]]
    );
    // Surge–pitch coupling about the CG below the waterline: A15 = A51 (symmetry of the radiation
    // matrices survives the transpose to [force, motion]).
    assert!(rel(d.added_mass[[i, 0, 4]], d.added_mass[[i, 4, 0]]) < 1e-6);
    assert!(d.added_mass[[i, 0, 4]].abs() > 1e3);
}

/// RM3 float + spar/plate, infinite depth, 260 ω. Bodies named from the dof-label prefixes
/// (`rm3_float__Heave`); CGs from Hydrostatics_{0,1}.dat agree with the reference README
/// (float (0, 0, −0.72), spar (0, 0, −21.29)).
#[test]
fn test_bem_capytaine_rm3() {
    let Some(f) = capy_file("test_bem_capytaine_rm3", "rm3") else {
        return;
    };
    let d = capytaine::read(&f).unwrap();
    let names: Vec<&str> = d.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["rm3_float", "rm3_spar"]);
    assert_eq!(d.added_mass.shape(), &[260, 12, 12]);
    assert_eq!(d.radiation_damping.shape(), &[260, 12, 12]);
    assert_eq!(d.added_mass_inf.shape(), &[12, 12]);
    assert_eq!(d.excitation.shape(), &[12, 1, 260]);
    assert_eq!(d.water_depth, None);
    assert_eq!(d.bodies[0].cg, [0.0, 0.0, -0.72]);
    assert_eq!(d.bodies[1].cg, [0.0, 0.0, -21.29]);
    assert!((d.bodies[0].disp_vol - 725.833).abs() < 1e-3);
    assert!((d.bodies[1].disp_vol - 886.6878).abs() < 1e-3);
    // KH_0.dat: K33 = 2.800973e6 N/m for the float.
    assert!(rel(d.bodies[0].k_hs[[2, 2]], 2.800973e6) < 1e-6);
    let i = nearest(&d.omega, 1.0);
    let (c, ct) = (d.added_mass[[i, 2, 8]], d.added_mass[[i, 8, 2]]);
    eprintln!("rm3: warnings {:#?}", d.warnings);
    eprintln!(
        "rm3: A(float heave, spar heave)(1) = {c:.1} kg, transpose {ct:.1}; B = {:.1}",
        d.radiation_damping[[i, 2, 8]]
    );
    // Both coupling terms are there. They are not equal in this file (9.69e3 vs −3.78e4 kg at
    // ω = 1; WAMIT rm3.1 has A39 ≈ A93 ≈ −3.07e4 kg): the asymmetry is the file's, not the
    // reader's (the transpose itself is checked in test_bem_capytaine_omega_inf_and_zero).
    assert!(
        c.abs() > 1e3 && ct.abs() > 1e3,
        "coupling A[2, 8] = {c}, A[8, 2] = {ct}"
    );
    assert!(d.added_mass_inf[[2, 8]].abs() > 1e3);
}

/// OSWEC flap + base, depth 10.9 m, 500 ω, 10 headings 0…90°.
#[test]
fn test_bem_capytaine_oswec() {
    let Some(f) = capy_file("test_bem_capytaine_oswec", "oswec") else {
        return;
    };
    let d = capytaine::read(&f).unwrap();
    let names: Vec<&str> = d.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["oswec_flap", "oswec_base_shift"]);
    // 500 ω in the file; 0.04, 0.08, 0.12 rad/s have no results (NaN) and are dropped.
    assert_eq!(d.omega.len(), 497);
    assert!((d.omega[0] - 0.16).abs() < 1e-12);
    assert_eq!(d.headings.len(), 10);
    assert!((d.headings[9] - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    assert_eq!(d.excitation.shape(), &[12, 10, 497]);
    assert_eq!(d.bodies[0].cg, [0.0, 0.0, -3.9]);
    let w = d.water_depth.unwrap();
    eprintln!("oswec: depth {w}, warnings {:?}", d.warnings);
    // The flap's pitch excitation in head seas is the dominant load; at 90° it is near zero.
    let i = nearest(&d.omega, 1.0);
    assert!(d.excitation[[4, 0, i]].norm() > 100.0 * d.excitation[[4, 9, i]].norm());
}

/// Phase convention: Capytaine writes e^{−iωt}; BemData is e^{+iωt} like WAMIT/BEMIO. The sphere's
/// heave excitation at ω = 1 rad/s must agree in sign and phase with sphere_wamit.h5 (WAMIT,
/// re/im × ρg: 3.984e5 + 9.197e4 i N/m; Capytaine after conjugation 3.965e5 + 9.276e4 i).
/// Tolerances: 2 % in magnitude and 1° in phase (different meshes and depths, 50 m vs 200 m, at
/// kh ≈ 5).
#[test]
fn test_bem_capytaine_excitation_conjugated() {
    let Some(refdir) = reference_dir("test_bem_capytaine_excitation_conjugated") else {
        return;
    };
    let d = capytaine::read(&refdir.join("bem/capytaine/sphere/sphere_hydrodynamics.nc")).unwrap();
    let h5 = hdf5::File::open(refdir.join("bem/bemio/sphere_wamit.h5")).unwrap();
    let w: Vec<f64> = h5
        .dataset("simulation_parameters/w")
        .unwrap()
        .read_raw()
        .unwrap();
    let rho: Vec<f64> = h5
        .dataset("simulation_parameters/rho")
        .unwrap()
        .read_raw()
        .unwrap();
    let g: Vec<f64> = h5
        .dataset("simulation_parameters/g")
        .unwrap()
        .read_raw()
        .unwrap();
    let re = h5
        .dataset("body1/hydro_coeffs/excitation/re")
        .unwrap()
        .read_dyn::<f64>()
        .unwrap();
    let im = h5
        .dataset("body1/hydro_coeffs/excitation/im")
        .unwrap()
        .read_dyn::<f64>()
        .unwrap();
    for target in [0.5, 1.0, 1.5] {
        let iw = nearest(&w, target);
        let xw = num_complex::Complex64::new(re[[2, 0, iw]], im[[2, 0, iw]]) * rho[0] * g[0];
        let xc = d.excitation[[2, 0, nearest(&d.omega, target)]];
        eprintln!("ω = {target}: WAMIT {xw:.1}, Capytaine (conjugated) {xc:.1}");
        assert!(
            rel(xc.norm(), xw.norm()) < 0.02,
            "ω = {target}: |X| {} vs {}",
            xc.norm(),
            xw.norm()
        );
        assert!(
            (xc.arg() - xw.arg()).abs().to_degrees() < 1.0,
            "ω = {target}: phase {} vs {}",
            xc.arg(),
            xw.arg()
        );
        assert!(xc.im > 0.0 && xw.im > 0.0);
    }
}

// ------------------------------------------------------------------------------------------------
// Corrupted copies written with the netcdf3 crate
// ------------------------------------------------------------------------------------------------

/// One variable of a NetCDF-3 file, to be edited and written back.
struct NcVar {
    name: String,
    dims: Vec<String>,
    data: netcdf3::DataVector,
}

/// Copies a NetCDF-3 file through `edit` (variables, extra dims) into `dst` (64-bit offset).
fn rewrite(src: &Path, dst: &Path, edit: impl FnOnce(&mut Vec<NcVar>, &mut Vec<(String, usize)>)) {
    let mut r = netcdf3::FileReader::open(src).unwrap();
    let ds = r.data_set();
    let mut dims: Vec<(String, usize)> =
        ds.get_dims().iter().map(|d| (d.name(), d.size())).collect();
    let mut vars: Vec<NcVar> = ds
        .get_vars()
        .iter()
        .map(|v| NcVar {
            name: v.name().to_string(),
            dims: v.dim_names(),
            data: netcdf3::DataVector::I8(vec![]),
        })
        .collect();
    for v in vars.iter_mut() {
        v.data = r.read_var(&v.name).unwrap();
    }
    edit(&mut vars, &mut dims);
    let mut out = netcdf3::DataSet::new();
    for (n, s) in &dims {
        out.add_fixed_dim(n, *s).unwrap();
    }
    for v in &vars {
        out.add_var(&v.name, &v.dims, v.data.data_type()).unwrap();
    }
    let mut w = netcdf3::FileWriter::open(dst).unwrap();
    w.set_def(&out, netcdf3::Version::Offset64Bit, 0).unwrap();
    for v in &vars {
        use netcdf3::DataVector as D;
        match &v.data {
            D::F64(x) => w.write_var_f64(&v.name, x),
            D::F32(x) => w.write_var_f32(&v.name, x),
            D::I32(x) => w.write_var_i32(&v.name, x),
            D::I16(x) => w.write_var_i16(&v.name, x),
            D::I8(x) => w.write_var_i8(&v.name, x),
            D::U8(x) => w.write_var_u8(&v.name, x),
        }
        .unwrap();
    }
    w.close().unwrap();
}

fn var<'a>(vars: &'a mut [NcVar], name: &str) -> &'a mut NcVar {
    vars.iter_mut().find(|v| v.name == name).unwrap()
}

fn f64s(v: &mut NcVar) -> &mut Vec<f64> {
    match &mut v.data {
        netcdf3::DataVector::F64(x) => x,
        _ => panic!("{} is not f64", v.name),
    }
}

/// Writes an edited copy of the sphere file and reads it back.
fn corrupted(
    test: &str,
    edit: impl FnOnce(&mut Vec<NcVar>, &mut Vec<(String, usize)>),
) -> Option<(PathBuf, Result<BemData, BemError>)> {
    let src = capy_file(test, "sphere")?;
    let dir = scratch(test);
    let dst = dir.join("sphere_edited.nc");
    rewrite(&src, &dst, edit);
    let r = capytaine::read(&dst);
    Some((dst, r))
}

fn assert_names(err: &BemError, variable: &str, file: &Path) {
    let msg = err.to_string();
    assert!(
        msg.contains(variable),
        "message does not name `{variable}`: {msg}"
    );
    assert!(
        msg.contains(&file.display().to_string()),
        "message does not name the file: {msg}"
    );
}

/// An unedited copy (without the sidecar files next to it) reads the same numbers, and the reader
/// states that it had no reference point or displacement and which file it looked for.
#[test]
fn test_bem_capytaine_roundtrip_without_sidecar() {
    let t = "test_bem_capytaine_roundtrip_without_sidecar";
    let Some(orig) = capy_file(t, "sphere") else {
        return;
    };
    let Some((copy, r)) = corrupted(t, |_, _| {}) else {
        return;
    };
    let (a, b) = (capytaine::read(&orig).unwrap(), r.unwrap());
    assert_eq!(a.added_mass, b.added_mass);
    assert_eq!(a.radiation_damping, b.radiation_damping);
    assert_eq!(a.excitation, b.excitation);
    assert_eq!(a.bodies[0].k_hs, b.bodies[0].k_hs);
    assert_eq!(b.bodies[0].cg, [0.0; 3]);
    assert_eq!(b.bodies[0].cb, None);
    assert_eq!(b.bodies[0].disp_vol, 0.0);
    let sidecar = copy.with_file_name("Hydrostatics.dat");
    assert!(
        b.warnings.iter().any(|w| {
            w.contains("no reference point") && w.contains(&sidecar.display().to_string())
        }),
        "{:#?}",
        b.warnings
    );
}

#[test]
fn test_bem_capytaine_missing_variable() {
    let Some((f, r)) = corrupted("test_bem_capytaine_missing_variable", |vars, _| {
        vars.retain(|v| v.name != "radiation_damping")
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert!(matches!(e, BemError::Missing { .. }), "{e}");
    assert_names(&e, "radiation_damping", &f);
}

#[test]
fn test_bem_capytaine_missing_excitation() {
    let Some((f, r)) = corrupted("test_bem_capytaine_missing_excitation", |vars, _| {
        vars.retain(|v| !["excitation_force", "diffraction_force"].contains(&v.name.as_str()))
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert!(matches!(e, BemError::Missing { .. }), "{e}");
    assert_names(&e, "excitation_force", &f);
}

/// radiation_damping reduced to (omega, radiating_dof): one axis short.
#[test]
fn test_bem_capytaine_wrong_shape() {
    let Some((f, r)) = corrupted("test_bem_capytaine_wrong_shape", |vars, _| {
        let v = var(vars, "radiation_damping");
        v.dims.pop();
        let x = f64s(v);
        let y: Vec<f64> = x.chunks(6).map(|c| c[0]).collect();
        *x = y;
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert!(matches!(e, BemError::Shape { .. }), "{e}");
    assert_names(&e, "radiation_damping", &f);
}

/// added_mass over (omega, radiating_dof, influenced_dof, rho) with rho of length 2: an extra
/// axis that cannot be squeezed.
#[test]
fn test_bem_capytaine_extra_axis() {
    let Some((f, r)) = corrupted("test_bem_capytaine_extra_axis", |vars, dims| {
        dims.push(("rho_sweep".into(), 2));
        let v = var(vars, "added_mass");
        v.dims.push("rho_sweep".into());
        let x = f64s(v);
        let y: Vec<f64> = x.iter().flat_map(|a| [*a, 1.025 * a]).collect();
        *x = y;
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert!(matches!(e, BemError::Shape { .. }), "{e}");
    assert_names(&e, "added_mass", &f);
    assert!(e.to_string().contains("rho_sweep: 2"), "{e}");
}

#[test]
fn test_bem_capytaine_nan() {
    let Some((f, r)) = corrupted("test_bem_capytaine_nan", |vars, _| {
        f64s(var(vars, "added_mass"))[6 * 6 * 100 + 14] = f64::NAN
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert!(matches!(e, BemError::NonFinite { .. }), "{e}");
    assert_names(&e, "added_mass", &f);
}

#[test]
fn test_bem_capytaine_nan_excitation() {
    let Some((f, r)) = corrupted("test_bem_capytaine_nan_excitation", |vars, _| {
        f64s(var(vars, "excitation_force"))[420 * 6 + 100 * 6 + 2] = f64::NAN
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert!(matches!(e, BemError::NonFinite { .. }), "{e}");
    assert_names(&e, "excitation_force", &f);
}

#[test]
fn test_bem_capytaine_nan_omega() {
    let Some((f, r)) = corrupted("test_bem_capytaine_nan_omega", |vars, _| {
        f64s(var(vars, "omega"))[7] = f64::NAN
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert!(matches!(e, BemError::NonFinite { .. }), "{e}");
    assert_names(&e, "omega", &f);
}

/// Two frequencies swapped.
#[test]
fn test_bem_capytaine_omega_not_increasing() {
    let Some((f, r)) = corrupted("test_bem_capytaine_omega_not_increasing", |vars, _| {
        f64s(var(vars, "omega")).swap(10, 11)
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert!(
        matches!(e, BemError::NotIncreasing { index: 11, .. }),
        "{e}"
    );
    assert_names(&e, "omega", &f);
}

/// Capytaine ≥ 2 may store ω = ∞ (gives A∞ directly) and ω = 0 (dropped). Here the last
/// frequency is turned into ∞ and its A replaced by a known matrix; the first into 0.
#[test]
fn test_bem_capytaine_omega_inf_and_zero() {
    let Some((f, r)) = corrupted("test_bem_capytaine_omega_inf_and_zero", |vars, _| {
        let w = f64s(var(vars, "omega"));
        let nw = w.len();
        w[0] = 0.0;
        w[nw - 1] = f64::INFINITY;
        let a = f64s(var(vars, "added_mass"));
        for k in 0..36 {
            a[(nw - 1) * 36 + k] = k as f64;
        }
        // Capytaine leaves the diffraction results at ω = ∞ and 0 undefined.
        for name in [
            "excitation_force",
            "diffraction_force",
            "Froude_Krylov_force",
        ] {
            let x = f64s(var(vars, name));
            for c in 0..2 {
                for i in 0..6 {
                    x[c * nw * 6 + i] = f64::NAN;
                    x[c * nw * 6 + (nw - 1) * 6 + i] = f64::NAN;
                }
            }
        }
    }) else {
        return;
    };
    let d = r.unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    // 420 − ω = 0 − ω = ∞ − the two unsolved (all-NaN) frequencies 0.04 and 0.06 of the file.
    assert_eq!(d.omega.len(), 416);
    assert!((d.omega[0] - 0.08).abs() < 1e-12 && (d.omega[415] - 8.38).abs() < 1e-12);
    // File layout is (omega, radiating_dof, influenced_dof): element k = 6·radiating + influenced,
    // BemData is [force = influenced, motion = radiating].
    assert_eq!(d.added_mass_inf[[2, 0]], 2.0);
    assert_eq!(d.added_mass_inf[[0, 2]], 12.0);
    assert!(!d.warnings.iter().any(|w| w.contains("Ogilvie")));
    assert!(d.warnings.iter().any(|w| w.contains("ω = 0")));
}

/// A body whose labels lack a rigid-body dof (`Yaw` renamed to `Flap`).
#[test]
fn test_bem_capytaine_bad_dof_labels() {
    let Some((f, r)) = corrupted("test_bem_capytaine_bad_dof_labels", |vars, _| {
        let v = var(vars, "radiating_dof");
        if let netcdf3::DataVector::U8(x) = &mut v.data {
            let w = x.len() / 6;
            let last = &mut x[5 * w..6 * w];
            last.fill(0);
            last[..4].copy_from_slice(b"Flap");
        }
    }) else {
        return;
    };
    let e = r.unwrap_err();
    assert_names(&e, "radiating_dof", &f);
    assert!(e.to_string().contains("Flap"), "{e}");
}

#[test]
fn test_bem_capytaine_unopenable() {
    let dir = scratch("test_bem_capytaine_unopenable");
    let missing = dir.join("nothing_here.nc");
    let e = capytaine::read(&missing).unwrap_err();
    assert!(matches!(e, BemError::Open { .. }), "{e}");
    assert!(e.to_string().contains("nothing_here.nc"));
    let junk = dir.join("junk.nc");
    std::fs::write(&junk, b"this is not NetCDF").unwrap();
    let e = capytaine::read(&junk).unwrap_err();
    assert!(
        matches!(e, BemError::Open { .. }) && e.to_string().contains("junk.nc"),
        "{e}"
    );
    let trunc = dir.join("truncated.nc");
    std::fs::write(&trunc, b"CDF\x02\x00\x00").unwrap();
    let e = capytaine::read(&trunc).unwrap_err();
    assert!(
        matches!(e, BemError::Open { .. }) && e.to_string().contains("truncated.nc"),
        "{e}"
    );
}

// ------------------------------------------------------------------------------------------------
// NetCDF-4 (HDF5) copies, made with the project's Python venv when it is available
// ------------------------------------------------------------------------------------------------

/// The venv Python (`$HYDRO_PYTHON`, default `<workspace>/.venv/bin/python`) if it can import
/// xarray and h5netcdf.
fn python_with_h5netcdf() -> Option<PathBuf> {
    let py = std::env::var_os("HYDRO_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join(".venv/bin/python"));
    let ok = std::process::Command::new(&py)
        .args(["-c", "import xarray, h5netcdf"])
        .stderr(std::process::Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    ok.then_some(py)
}

/// The sphere and RM3 files re-saved as NetCDF-4 by xarray's h5netcdf engine, once with the
/// NetCDF-3 char arrays kept and once with the labels as variable-length strings (what Capytaine's
/// own `save_dataset_as_netcdf` writes), must read exactly like the NetCDF-3 originals (apart from
/// the sidecar files, which stay next to the originals). A third copy keeps the dimension names
/// only in HDF5 `DIMENSION_LIST` references (no `_Netcdf4Coordinates`), as the netCDF-C library
/// writes.
#[test]
fn test_bem_capytaine_netcdf4() {
    let t = "test_bem_capytaine_netcdf4";
    let Some(refdir) = reference_dir(t) else {
        return;
    };
    let Some(py) = python_with_h5netcdf() else {
        eprintln!("{t}: no Python with xarray + h5netcdf (set HYDRO_PYTHON); skipped");
        return;
    };
    let dir = scratch(t);
    for case in ["sphere", "rm3"] {
        let src = refdir.join(format!("bem/capytaine/{case}/{case}_hydrodynamics.nc"));
        let chars = dir.join(format!("{case}_chars.nc"));
        let vlen = dir.join(format!("{case}_vlen.nc"));
        // As netCDF-C writes it: dimension names only through DIMENSION_LIST (object references)
        // on variables that are not coordinates.
        let dimlist = dir.join(format!("{case}_dimlist.nc"));
        let script = format!(
            "import xarray as xr\n\
             ds = xr.open_dataset({src:?})\n\
             ds.to_netcdf({chars:?}, engine='h5netcdf')\n\
             for v in ['radiating_dof', 'influenced_dof', 'complex', 'body_name']:\n    \
             ds[v].encoding = {{}}\n\
             ds['radiating_dof'] = ds['radiating_dof'].astype(str)\n\
             ds['influenced_dof'] = ds['influenced_dof'].astype(str)\n\
             ds.to_netcdf({vlen:?}, engine='h5netcdf', encoding={{'radiating_dof': {{'dtype': \
             str}}, 'influenced_dof': {{'dtype': str}}}})\n\
             import shutil, h5py\n\
             shutil.copy({chars:?}, {dimlist:?})\n\
             with h5py.File({dimlist:?}, 'r+') as f:\n    for v in f.values():\n        if \
             'DIMENSION_LIST' in v.attrs and '_Netcdf4Coordinates' in v.attrs:\n            del \
             v.attrs['_Netcdf4Coordinates']\n",
            src = src.display().to_string(),
            chars = chars.display().to_string(),
            vlen = vlen.display().to_string(),
            dimlist = dimlist.display().to_string()
        );
        let out = std::process::Command::new(&py)
            .args(["-c", &script])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{t}: python failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let a = capytaine::read(&src).unwrap();
        for f in [&chars, &vlen, &dimlist] {
            assert_eq!(
                &std::fs::read(f).unwrap()[..4],
                b"\x89HDF",
                "{} is not HDF5",
                f.display()
            );
            let b = capytaine::read(f).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(a.omega, b.omega);
            assert_eq!(a.headings, b.headings);
            assert_eq!(a.water_depth, b.water_depth);
            assert_eq!((a.rho, a.g), (b.rho, b.g));
            assert_eq!(a.added_mass, b.added_mass);
            assert_eq!(a.radiation_damping, b.radiation_damping);
            assert_eq!(a.added_mass_inf, b.added_mass_inf);
            assert_eq!(a.excitation, b.excitation);
            let names = |d: &BemData| {
                d.bodies
                    .iter()
                    .map(|x| (x.name.clone(), x.k_hs.clone()))
                    .collect::<Vec<_>>()
            };
            assert_eq!(names(&a), names(&b));
        }
    }
}

/// Two spheres (R = 1 m, 4 m apart) computed by Capytaine 3 itself with ω = 0, 0.5, 1, 2, ∞ and
/// two headings, saved by `capytaine.io.xarray.save_dataset_as_netcdf` (NetCDF-4, variable-length
/// string labels, Capytaine 3 axis order `(omega, influenced_dof, radiating_dof)`, per-body
/// `rotation_center`, `center_of_buoyancy`, `disp_mass`) and by xarray's scipy engine (NetCDF-3
/// 64-bit offset, char-array labels). The script also writes the expected numbers taken from the
/// in-memory dataset by label, so this checks the axis permutation, the ω = ∞ → A∞ path, dropping
/// ω = 0, the conjugation, the dof mapping and the body properties to round-off.
const CAPYTAINE3_SCRIPT: &str = r#"
import sys, numpy as np, xarray as xr, capytaine as cpt
out_dir = sys.argv[1]
def body(name, x):
    m = cpt.mesh_sphere(radius=1.0, center=(x, 0, 0), resolution=(8, 12)).immersed_part()
    return cpt.FloatingBody(mesh=m, dofs=cpt.rigid_body_dofs(rotation_center=(x, 0, -0.2)),
                            center_of_mass=(x, 0, -0.3), name=name)
both = body("left", -2.0) + body("right", 2.0)
tm = xr.Dataset(coords={"omega": [0.0, 0.5, 1.0, 2.0, np.inf], "wave_direction": [0.0, np.pi / 2],
                        "radiating_dof": list(both.dofs), "water_depth": [np.inf]})
ds = cpt.BEMSolver().fill_dataset(tm, both, hydrostatics=True)
cpt.io.xarray.save_dataset_as_netcdf(f"{out_dir}/two_spheres_nc4.nc", ds)
ds3 = cpt.io.xarray.separate_complex_values(ds)
for v in ["radiating_dof", "influenced_dof", "body", "space_coordinate"]:
    ds3[v] = ds3[v].astype(str)
ds3.to_netcdf(f"{out_dir}/two_spheres_nc3.nc", engine="scipy", format="NETCDF3_64BIT")
dofs = list(ds.influenced_dof.values)
assert dofs == list(ds.radiating_dof.values)
with open(f"{out_dir}/expected.txt", "w") as f:
    def put(k, v): f.write(k + " " + " ".join(repr(float(x)) for x in np.ravel(v)) + "\n")
    put("labels_ok", [1.0 if dofs[6 * b + k] == f"{n}__{d}" else 0.0
                      for b, n in enumerate(["left", "right"])
                      for k, d in enumerate(["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"])])
    put("A_inf",
        ds.added_mass.sel(omega=np.inf).transpose("influenced_dof", "radiating_dof").values)
    put("A_1", ds.added_mass.sel(omega=1.0).transpose("influenced_dof", "radiating_dof").values)
    put("B_1",
        ds.radiation_damping.sel(omega=1.0).transpose("influenced_dof", "radiating_dof").values)
    x = ds.excitation_force.sel(omega=1.0).transpose("wave_direction", "influenced_dof").values
    put("X_1_re", x.real); put("X_1_im", x.imag)
    put("rotation_center", ds.rotation_center.transpose("body", "space_coordinate").values)
    put("center_of_buoyancy", ds.center_of_buoyancy.transpose("body", "space_coordinate").values)
    put("disp_mass", ds.disp_mass.values)
    put("K", ds.hydrostatic_stiffness.transpose("influenced_dof", "radiating_dof").values)
    put("rho", ds.rho.values)
"#;

/// The Python of `HYDRO_PYTHON` (default: the workspace's .venv) if it imports capytaine,
/// xarray, h5netcdf and scipy.
fn capytaine_python() -> Option<PathBuf> {
    let py = std::env::var_os("HYDRO_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join(".venv/bin/python"));
    let has = std::process::Command::new(&py)
        .args(["-c", "import capytaine, xarray, h5netcdf, scipy"])
        .stderr(std::process::Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    has.then_some(py)
}

/// The expected numbers the Capytaine script wrote: one line per key, `key v1 v2 …`.
type Expected = std::collections::HashMap<String, Vec<f64>>;

/// Reads the script's expected.txt into its keys and values.
fn read_expected(path: &Path) -> Expected {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let mut it = l.split_whitespace();
            (
                it.next().unwrap().to_string(),
                it.map(|x| x.parse().unwrap()).collect(),
            )
        })
        .collect()
}

/// Equal to round-off: |a − b| ≤ 1e-12 (1 + |b|).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

/// A∞, A(ω = 1), B(ω = 1) and X(ω = 1) of file `f` against the script's in-memory dataset
/// (X conjugated: Capytaine's e^{−iωt} against our e^{+iωt}).
fn check_v3_coefficients(d: &BemData, expected: &Expected, f: &Path) {
    for i in 0..12 {
        for j in 0..12 {
            assert!(
                close(d.added_mass_inf[[i, j]], expected["A_inf"][12 * i + j]),
                "A∞[{i}, {j}] in {}",
                f.display()
            );
            assert!(
                close(d.added_mass[[1, i, j]], expected["A_1"][12 * i + j]),
                "A(1)[{i}, {j}] in {}",
                f.display()
            );
            assert!(
                close(d.radiation_damping[[1, i, j]], expected["B_1"][12 * i + j]),
                "B(1)[{i}, {j}]"
            );
        }
    }
    for h in 0..2 {
        for i in 0..12 {
            let x = d.excitation[[i, h, 1]];
            assert!(
                close(x.re, expected["X_1_re"][12 * h + i])
                    && close(x.im, -expected["X_1_im"][12 * h + i]),
                "X(1)[{i}, {h}] in {}",
                f.display()
            );
        }
    }
}

/// Each body's rotation centre (our cg), centre of buoyancy, volume and hydrostatic stiffness
/// against the script's in-memory dataset.
fn check_v3_bodies(d: &BemData, expected: &Expected) {
    for (b, body) in d.bodies.iter().enumerate() {
        assert_eq!(
            body.cg.to_vec(),
            expected["rotation_center"][3 * b..3 * b + 3].to_vec()
        );
        assert_eq!(
            body.cb.unwrap().to_vec(),
            expected["center_of_buoyancy"][3 * b..3 * b + 3].to_vec()
        );
        assert!(close(
            body.disp_vol,
            expected["disp_mass"][b] / expected["rho"][0]
        ));
        for i in 0..6 {
            for j in 0..6 {
                assert_eq!(
                    body.k_hs[[i, j]],
                    expected["K"][12 * (6 * b + i) + 6 * b + j]
                );
            }
        }
    }
}

#[test]
fn test_bem_capytaine_v3_files() {
    let t = "test_bem_capytaine_v3_files";
    let Some(py) = capytaine_python() else {
        eprintln!(
            "{t}: no Python with capytaine + xarray + h5netcdf + scipy (set HYDRO_PYTHON); skipped"
        );
        return;
    };
    let dir = scratch(t);
    let out = std::process::Command::new(&py)
        .args(["-c", CAPYTAINE3_SCRIPT])
        .arg(&*dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{t}: capytaine script failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let expected = read_expected(&dir.join("expected.txt"));
    assert!(
        expected["labels_ok"].iter().all(|v| *v == 1.0),
        "dof labels not in the standard order"
    );
    for (f, magic) in [
        ("two_spheres_nc4.nc", &b"\x89HDF"[..]),
        ("two_spheres_nc3.nc", &b"CDF\x02"[..]),
    ] {
        let f = dir.join(f);
        assert_eq!(&std::fs::read(&f).unwrap()[..4], magic);
        let d = capytaine::read(&f).unwrap_or_else(|e| panic!("{e}"));
        eprintln!("{}: warnings {:#?}", f.display(), d.warnings);
        let names: Vec<&str> = d.bodies.iter().map(|b| b.name.as_str()).collect();
        assert_eq!(names, ["left", "right"], "{}", f.display());
        assert_eq!(d.omega, vec![0.5, 1.0, 2.0]);
        assert_eq!(d.headings.len(), 2);
        assert_eq!(d.water_depth, None);
        assert!(
            !d.warnings.iter().any(|w| w.contains("Ogilvie")),
            "{:?}",
            d.warnings
        );
        check_v3_coefficients(&d, &expected, &f);
        check_v3_bodies(&d, &expected);
        // The rotation centre (z = −0.2) is not the centre of mass (z = −0.3): said so.
        assert!(
            d.warnings
                .iter()
                .any(|w| w.contains("rotation_center") && w.contains("centre of gravity")),
            "{:?}",
            d.warnings
        );
    }
}
