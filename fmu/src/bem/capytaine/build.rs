//! Assembles [`BemData`] from the variables of a Capytaine file: radiation on the kept frequency
//! grid, A∞, the excitation conjugated to e^{+iωt}, the scalars, the hydrostatic stiffness and
//! the
//! body properties (with the sidecar files as fallback), in that order of reading.

use super::schema::{
    arrange, check_len, dofs, frequency_dim, frequency_grid, require_numeric, scalar, to_global,
    xyz_order, PerBody, EXPECT_EXCITATION, EXPECT_RADIATION,
};
use super::schema::{Dofs, FreqGrid};
use super::sidecar::{parse_hydrostatics, parse_kh, read_sidecar, show_paths, sidecar_names};
use super::{NcSource, Var};
use crate::bem::{irf, limits, BemBody, BemData, BemError};
use ndarray::{Array2, Array3, ArrayD, Axis};
use num_complex::Complex64;
use std::path::{Path, PathBuf};

/// Assembles [`BemData`] from an open Capytaine file; each step below reads its variables in turn
/// (the order fixes which error a broken file reports first) and appends its warnings. The
/// hydrostatics sidecar files are looked for in `dir` (none looked for when `None`: variables
/// held in memory, [`super::read_variables`]).
pub(super) fn build(
    file: &Path,
    dir: Option<&Path>,
    src: &mut dyn NcSource,
) -> Result<BemData, BemError> {
    let mut warnings = Vec::new();

    // -- the frequency-dependent variables, by dimension name, still indexed as in the file
    let Radiation {
        fdim,
        d,
        n_file,
        am,
        rd,
    } = read_radiation(file, src)?;
    let fdim = fdim.as_str();
    let nb = d.bodies.len();
    let n = 6 * nb;
    let (n_rad, n_inf) = (d.radiating.len(), d.influenced.len());
    let exc_var = excitation_var(file, src, &mut warnings)?;
    let (headings, (re, im), ex) = read_excitation(file, src, exc_var, fdim, n_file, n_inf)?;
    let grid = kept_grid(file, src, fdim, n_file, &am, &rd, &mut warnings)?;
    let (added_mass, radiation_damping, added_mass_inf) =
        radiation_on_grid(file, &grid, &d, n, &am, &rd, &mut warnings)?;
    let excitation = conjugated_excitation(file, &grid, &d, n, &ex, (re, im), headings.len())?;
    let (g, rho, water_depth) = read_scalars(file, src, &mut warnings)?;
    let k_nc = read_stiffness(file, src, &d, n, n_inf, n_rad, &mut warnings)?;
    let inputs = BodyInputs {
        file,
        dir,
        d: &d,
        n,
        n_inf,
        n_rad,
        rho,
        k_nc: &k_nc,
    };
    let bodies = read_bodies(&inputs, src, &mut warnings)?;

    let data = BemData {
        source: file.to_path_buf(),
        code: "Capytaine".into(),
        rho,
        g,
        water_depth,
        omega: grid.omega,
        headings,
        bodies,
        added_mass,
        added_mass_inf,
        radiation_damping,
        excitation,
        radiation_irf: None,
        excitation_irf: None,
        warnings,
    };
    data.validate()?;
    Ok(data)
}

/// The radiation variables, still indexed as in the file: `added_mass` and `radiation_damping`
/// arranged as (frequency, influenced_dof, radiating_dof).
struct Radiation {
    /// The frequency dimension's name (`omega`, `freq`, `period`, `wavenumber` or `wavelength`).
    fdim: String,
    /// The bodies and the file → global dof maps.
    d: Dofs,
    /// Length of the frequency dimension in the file (ω = 0, ∞ and unsolved rows included).
    n_file: usize,
    /// `added_mass`, kg (kg·m, kg·m² for the rotational terms).
    am: ArrayD<f64>,
    /// `radiation_damping`, kg/s (and the rotational analogues).
    rd: ArrayD<f64>,
}

/// Reads `added_mass` (which fixes the frequency dimension), the dof labels and
/// `radiation_damping`.
fn read_radiation(file: &Path, src: &mut dyn NcSource) -> Result<Radiation, BemError> {
    let am_var = require_numeric(file, src, "added_mass", EXPECT_RADIATION)?;
    let fdim_name = frequency_dim(file, "added_mass", &am_var)?;
    let fdim = fdim_name.as_str();
    let d = dofs(file, src)?;
    let (n_rad, n_inf) = (d.radiating.len(), d.influenced.len());
    let n_file = am_var.data.shape()[am_var.dims.iter().position(|x| x == fdim).unwrap_or(0)];
    let radiation = |name: &str, var: Var| -> Result<ArrayD<f64>, BemError> {
        let a = arrange(
            file,
            name,
            var,
            &[fdim, "influenced_dof", "radiating_dof"],
            EXPECT_RADIATION,
        )?;
        check_len(file, name, &a, &[n_file, n_inf, n_rad], EXPECT_RADIATION)?;
        Ok(a)
    };
    let am = radiation("added_mass", am_var)?;
    let rd = radiation(
        "radiation_damping",
        require_numeric(file, src, "radiation_damping", EXPECT_RADIATION)?,
    )?;
    Ok(Radiation {
        fdim: fdim_name,
        d,
        n_file,
        am,
        rd,
    })
}

/// `excitation_force`, or when absent the sum `diffraction_force + Froude_Krylov_force` (with a
/// warning), as read (not yet arranged).
fn excitation_var(
    file: &Path,
    src: &mut dyn NcSource,
    warnings: &mut Vec<String>,
) -> Result<Var, BemError> {
    let exc_var = match src.numeric("excitation_force")? {
        Some(v) => v,
        None => match (
            src.numeric("diffraction_force")?,
            src.numeric("Froude_Krylov_force")?,
        ) {
            (Some(df), Some(fk)) if df.dims == fk.dims && df.data.shape() == fk.data.shape() => {
                warnings.push(format!(
                    "{}: no `excitation_force`; used diffraction_force + Froude_Krylov_force",
                    file.display()
                ));
                Var {
                    dims: df.dims,
                    data: df.data + fk.data,
                }
            }
            _ => {
                return Err(BemError::missing(
                    file,
                    "excitation_force",
                    EXPECT_EXCITATION,
                ))
            }
        },
    };
    Ok(exc_var)
}

/// (headings in rad, (re, im) positions along `complex`, `excitation_force` arranged as
/// (complex, frequency, wave_direction, influenced_dof)).
type Excitation = (Vec<f64>, (usize, usize), ArrayD<f64>);

/// The excitation variables, still indexed as in the file: the headings `wave_direction` (rad),
/// the positions (re, im) along `complex`, and `exc_var` arranged as (complex, frequency,
/// wave_direction, influenced_dof).
fn read_excitation(
    file: &Path,
    src: &mut dyn NcSource,
    exc_var: Var,
    fdim: &str,
    n_file: usize,
    n_inf: usize,
) -> Result<Excitation, BemError> {
    let hv = require_numeric(file, src, "wave_direction", "(wave_direction) float64, rad")?;
    let headings: Vec<f64> = arrange(
        file,
        "wave_direction",
        hv,
        &["wave_direction"],
        "(wave_direction) float64, rad",
    )?
    .iter()
    .copied()
    .collect();
    if !headings.iter().all(|v| v.is_finite()) {
        return Err(BemError::NonFinite {
            file: file.to_path_buf(),
            dataset: "wave_direction".into(),
        });
    }
    let (re, im) = match src.text("complex")? {
        Some(t) => {
            let p = |s: &str| t.values.iter().position(|v| v.eq_ignore_ascii_case(s));
            match (p("re"), p("im")) {
                (Some(r), Some(i)) if t.values.len() == 2 => (r, i),
                _ => {
                    return Err(BemError::invalid(
                        file,
                        "complex",
                        format!("labels {:?}, expected [\"re\", \"im\"]", t.values),
                    ))
                }
            }
        }
        None => (0, 1),
    };
    let ex = arrange(
        file,
        "excitation_force",
        exc_var,
        &["complex", fdim, "wave_direction", "influenced_dof"],
        EXPECT_EXCITATION,
    )?;
    check_len(
        file,
        "excitation_force",
        &ex,
        &[2, n_file, headings.len(), n_inf],
        EXPECT_EXCITATION,
    )?;
    Ok((headings, (re, im), ex))
}

/// True when every entry of `a` is NaN (a problem Capytaine did not solve).
fn all_nan(a: ndarray::ArrayViewD<f64>) -> bool {
    a.iter().all(|v| v.is_nan())
}

/// The frequency grid with ω = 0 and the unsolved frequencies dropped (warnings say so).
fn kept_grid(
    file: &Path,
    src: &mut dyn NcSource,
    fdim: &str,
    n_file: usize,
    am: &ArrayD<f64>,
    rd: &ArrayD<f64>,
    warnings: &mut Vec<String>,
) -> Result<FreqGrid, BemError> {
    // -- the frequency grid; a frequency whose radiation results are all NaN was not solved (the
    //    Capytaine 2.3.1 reference files have such rows at their lowest frequencies in finite
    //    depth, with the diffraction part NaN too) and is dropped with the excitation there
    let unsolved =
        |i: usize| all_nan(am.index_axis(Axis(0), i)) && all_nan(rd.index_axis(Axis(0), i));
    let grid = frequency_grid(file, src, fdim, n_file, unsolved)?;
    if !grid.zero.is_empty() {
        warnings.push(format!(
            "{}: dropped the ω = 0 entry of `omega` (not used by the time-domain model)",
            file.display()
        ));
    }
    if !grid.unsolved.is_empty() {
        warnings.push(format!(
            "{}: dropped {} frequencies without radiation results (added_mass and \
                radiation_damping all NaN): ω = {:?} rad/s",
            file.display(),
            grid.unsolved.len(),
            grid.unsolved
        ));
    }
    Ok(grid)
}

/// (A(ω), B(ω), A∞) in the global dof order, shapes (Nω, 6N, 6N) and (6N, 6N).
type RadiationOnGrid = (Array3<f64>, Array3<f64>, Array2<f64>);

/// A(ω) and B(ω) on the kept grid in the global dof order, and A∞ (the ω = ∞ entry, else
/// Ogilvie's estimate with a warning).
fn radiation_on_grid(
    file: &Path,
    grid: &FreqGrid,
    d: &Dofs,
    n: usize,
    am: &ArrayD<f64>,
    rd: &ArrayD<f64>,
    warnings: &mut Vec<String>,
) -> Result<RadiationOnGrid, BemError> {
    let nw = grid.omega.len();
    // -- radiation: [[w, force = influenced, motion = radiating]]
    let on_grid = |name: &str, a: &ArrayD<f64>| -> Result<Array3<f64>, BemError> {
        let mut out = limits::zeros3(file, name, (nw, n, n), 0.0)?;
        for (k, &fi) in grid.index.iter().enumerate() {
            let m = to_global(&a.index_axis(Axis(0), fi), d, n);
            if !m.iter().all(|v| v.is_finite()) {
                return Err(BemError::NonFinite {
                    file: file.to_path_buf(),
                    dataset: name.into(),
                });
            }
            out.index_axis_mut(Axis(0), k).assign(&m);
        }
        Ok(out)
    };
    let added_mass = on_grid("added_mass", am)?;
    let radiation_damping = on_grid("radiation_damping", rd)?;
    let inf_solved = grid.inf.filter(|&fi| !all_nan(am.index_axis(Axis(0), fi)));
    if grid.inf.is_some() && inf_solved.is_none() {
        warnings.push(format!(
            "{}: the ω = ∞ entry of added_mass is all NaN (not solved); ignored",
            file.display()
        ));
    }
    let added_mass_inf = match inf_solved {
        Some(fi) => {
            let a = to_global(&am.index_axis(Axis(0), fi), d, n);
            if !a.iter().all(|v| v.is_finite()) {
                return Err(BemError::NonFinite {
                    file: file.to_path_buf(),
                    dataset: "added_mass (at omega = inf)".into(),
                });
            }
            a
        }
        None => {
            warnings.push(format!(
                "{}: A∞ estimated from A(ω), B(ω) by Ogilvie's relation (no ω = ∞ in file)",
                file.display()
            ));
            irf::estimate_added_mass_inf(&grid.omega, &added_mass, &radiation_damping)
        }
    };
    Ok((added_mass, radiation_damping, added_mass_inf))
}

/// X(ω, β) on the kept grid, shape (6N, Nβ, Nω), conjugated into e^{+iωt}.
fn conjugated_excitation(
    file: &Path,
    grid: &FreqGrid,
    d: &Dofs,
    n: usize,
    ex: &ArrayD<f64>,
    (re, im): (usize, usize),
    n_headings: usize,
) -> Result<Array3<Complex64>, BemError> {
    let nw = grid.omega.len();
    // -- excitation, conjugated from Capytaine's e^{−iωt} to e^{+iωt}
    let mut excitation = limits::zeros3(
        file,
        "excitation_force",
        (n, n_headings, nw),
        Complex64::new(0.0, 0.0),
    )?;
    for (k, &fi) in grid.index.iter().enumerate() {
        for h in 0..n_headings {
            for (i, &gi) in d.influenced.iter().enumerate() {
                let (x, y) = (ex[[re, fi, h, i]], ex[[im, fi, h, i]]);
                if !(x.is_finite() && y.is_finite()) {
                    return Err(BemError::NonFinite {
                        file: file.to_path_buf(),
                        dataset: "excitation_force".into(),
                    });
                }
                excitation[[gi, h, k]] = Complex64::new(x, -y);
            }
        }
    }
    Ok(excitation)
}

/// `g` (m/s², default 9.81), `rho` (kg/m³, default 1000), `water_depth` (m, `None` = deep water,
/// the default), each default with a warning; a non-zero `forward_speed` is warned about.
fn read_scalars(
    file: &Path,
    src: &mut dyn NcSource,
    warnings: &mut Vec<String>,
) -> Result<(f64, f64, Option<f64>), BemError> {
    // -- scalars
    let g = match scalar(file, src, "g")? {
        Some(v) => v,
        None => {
            warnings.push(format!("{}: no `g`; assumed g = 9.81 m/s²", file.display()));
            9.81
        }
    };
    let rho = match scalar(file, src, "rho")? {
        Some(v) => v,
        None => {
            warnings.push(format!(
                "{}: no `rho`; assumed ρ = 1000 kg/m³",
                file.display()
            ));
            1000.0
        }
    };
    let water_depth = match scalar(file, src, "water_depth")? {
        Some(h) if h == f64::INFINITY => None,
        Some(h) if h.is_finite() && h > 0.0 => Some(h),
        Some(h) => {
            return Err(BemError::invalid(
                file,
                "water_depth",
                format!("{h} is not a positive depth or +inf"),
            ))
        }
        None => {
            warnings.push(format!(
                "{}: no `water_depth`; assumed infinite depth",
                file.display()
            ));
            None
        }
    };
    if let Some(u) = scalar(file, src, "forward_speed")? {
        if u != 0.0 {
            warnings.push(format!(
                "{}: forward_speed = {u} m/s: coefficients are for a body with \
                forward speed (encounter frequency)",
                file.display()
            ));
        }
    }
    Ok((g, rho, water_depth))
}

/// `hydrostatic_stiffness` in the global dof order (`None` when absent); body-to-body terms are
/// warned about, as only the diagonal 6×6 blocks are used.
fn read_stiffness(
    file: &Path,
    src: &mut dyn NcSource,
    d: &Dofs,
    n: usize,
    n_inf: usize,
    n_rad: usize,
    warnings: &mut Vec<String>,
) -> Result<Option<Array2<f64>>, BemError> {
    // -- hydrostatic stiffness (from the .nc; the KH*.dat sidecars as fallback and cross-check)
    let k_nc = match src.numeric("hydrostatic_stiffness")? {
        Some(v) => {
            let expected = "(influenced_dof, radiating_dof) float64";
            let a = arrange(
                file,
                "hydrostatic_stiffness",
                v,
                &["influenced_dof", "radiating_dof"],
                expected,
            )?;
            check_len(file, "hydrostatic_stiffness", &a, &[n_inf, n_rad], expected)?;
            let k = to_global(&a.view(), d, n);
            if !k.iter().all(|v| v.is_finite()) {
                return Err(BemError::NonFinite {
                    file: file.to_path_buf(),
                    dataset: "hydrostatic_stiffness".into(),
                });
            }
            Some(k)
        }
        None => None,
    };
    if let Some(k) = &k_nc {
        let scale = k.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let off = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|(i, j)| i / 6 != j / 6)
            .fold(0.0f64, |m, (i, j)| m.max(k[[i, j]].abs()));
        if off > 1e-9 * scale {
            warnings.push(format!(
                "{}: hydrostatic_stiffness has body-to-body terms (max |K| = \
                {off:.3e}); only the diagonal 6×6 blocks are used",
                file.display()
            ));
        }
    }
    Ok(k_nc)
}

/// What the per-body step needs from the steps before it.
struct BodyInputs<'a> {
    /// The `.nc` file (named in messages).
    file: &'a Path,
    /// The directory of the `.nc`, where the sidecar files are looked for (`None`: nowhere).
    dir: Option<&'a Path>,
    /// The bodies and the file → global dof maps.
    d: &'a Dofs,
    /// Number of dofs, 6N.
    n: usize,
    /// Length of `influenced_dof`.
    n_inf: usize,
    /// Length of `radiating_dof`.
    n_rad: usize,
    /// Water density ρ, kg/m³.
    rho: f64,
    /// `hydrostatic_stiffness` in the global dof order, when the file has it.
    k_nc: &'a Option<Array2<f64>>,
}

/// Capytaine 3's per-body variables, one entry per body (`None` = absent or NaN).
struct BodyVars {
    rotation_center: Vec<Option<[f64; 3]>>,
    center_of_mass: Vec<Option<[f64; 3]>>,
    center_of_buoyancy: Vec<Option<[f64; 3]>>,
    disp_mass: Vec<Option<f64>>,
}

/// The bodies: reference point, buoyancy, stiffness.
fn read_bodies(
    inputs: &BodyInputs,
    src: &mut dyn NcSource,
    warnings: &mut Vec<String>,
) -> Result<Vec<BemBody>, BemError> {
    let BodyInputs { file, d, .. } = *inputs;
    let nb = d.bodies.len();
    // -- bodies: reference point, buoyancy, stiffness. Capytaine 3 stores the points per body in
    //    the file; otherwise they come from the Hydrostatics*.dat sidecars.
    let body_labels = match src.text("body")? {
        Some(t) if t.dims.len() <= 1 => Some(t.values),
        _ => None,
    };
    let xyz = xyz_order(file, src)?;
    let ctx = PerBody {
        file,
        bodies: &d.bodies,
        labels: &body_labels,
        xyz,
    };
    let rotation_center = ctx.points(src, "rotation_center")?;
    let center_of_mass = ctx.points(src, "center_of_mass")?;
    let center_of_buoyancy = ctx.points(src, "center_of_buoyancy")?;
    let disp_mass = ctx.scalars(src, "disp_mass")?;
    let vars = BodyVars {
        rotation_center,
        center_of_mass,
        center_of_buoyancy,
        disp_mass,
    };
    let mut bodies = Vec::with_capacity(nb);
    for (b, name) in d.bodies.iter().enumerate() {
        bodies.push(read_body(inputs, src, &vars, b, name, warnings)?);
    }
    Ok(bodies)
}

/// One body: its stiffness block, then its reference point, centre of buoyancy and volume from
/// the file or the `Hydrostatics*.dat` sidecar, with defaults and warnings for what is missing.
fn read_body(
    inputs: &BodyInputs,
    src: &mut dyn NcSource,
    vars: &BodyVars,
    b: usize,
    name: &String,
    warnings: &mut Vec<String>,
) -> Result<BemBody, BemError> {
    let BodyInputs {
        file, dir, d, rho, ..
    } = *inputs;
    let nb = d.bodies.len();
    let BodyVars {
        rotation_center,
        center_of_mass,
        center_of_buoyancy,
        disp_mass,
    } = vars;
    let hs = read_sidecar(
        dir,
        &sidecar_names("Hydrostatics", b, nb),
        parse_hydrostatics,
    )?;
    let kh = read_sidecar(dir, &sidecar_names("KH", b, nb), parse_kh)?;
    let k_hs = body_stiffness(file, inputs.k_nc, b, name, &kh, warnings)?;

    let (hs_path, hs, looked) = match hs {
        Ok((p, h)) => (Some(p), Some(h), Vec::new()),
        Err(looked) => (None, None, looked),
    };
    // Centre of gravity as known from the file or the sidecar.
    let com = center_of_mass[b].or(hs.as_ref().map(|h| h.cg));
    let reference = rotation_center[b].or(com);
    if let (Some(r), Some(c)) = (rotation_center[b], com) {
        if r.iter().zip(&c).any(|(x, y)| (x - y).abs() > 1e-3) {
            warnings.push(format!(
                "{}: body {name:?}: reference point = rotation_center {r:?}, but the centre of \
                    gravity is {c:?}{}",
                file.display(),
                hs_path
                    .as_ref()
                    .filter(|_| center_of_mass[b].is_none())
                    .map(|p| format!(
                        " (XG of \
                    {})",
                        p.display()
                    ))
                    .unwrap_or_default()
            ));
        }
    }
    let cb = center_of_buoyancy[b].or(hs.as_ref().map(|h| h.cb));
    let volume = disp_mass[b]
        .map(|m| m / rho)
        .or(hs.as_ref().map(|h| h.displacement));
    if reference.is_none() || volume.is_none() {
        let found = Found {
            reference,
            volume,
            cb,
            com,
        };
        warn_missing(inputs, src, b, name, &found, &looked, warnings)?;
    }
    let (cg, disp_vol) = (reference.unwrap_or([0.0; 3]), volume.unwrap_or(0.0));
    Ok(BemBody {
        name: name.clone(),
        cg,
        cb,
        disp_vol,
        k_hs,
    })
}

/// Body `b`'s 6×6 block of `hydrostatic_stiffness`, cross-checked against `KH*.dat`; the sidecar
/// when the `.nc` has none; [`BemError::Missing`] when neither exists.
fn body_stiffness(
    file: &Path,
    k_nc: &Option<Array2<f64>>,
    b: usize,
    name: &String,
    kh: &Result<(PathBuf, Array2<f64>), Vec<PathBuf>>,
    warnings: &mut Vec<String>,
) -> Result<Array2<f64>, BemError> {
    let block = |k: &Array2<f64>| {
        k.slice(ndarray::s![6 * b..6 * b + 6, 6 * b..6 * b + 6])
            .to_owned()
    };
    let k_hs = match (k_nc, kh) {
        (Some(k), Ok((kp, kf))) => {
            let kb = block(k);
            let scale = kb
                .iter()
                .chain(kf.iter())
                .fold(0.0f64, |m, v| m.max(v.abs()));
            let diff = (&kb - kf).iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if diff > 1e-3 * scale {
                warnings.push(format!(
                    "{}: body {name:?}: hydrostatic_stiffness differs from {} by up to {diff:.3e}; \
                        using the .nc values",
                    file.display(),
                    kp.display()
                ));
            }
            kb
        }
        (Some(k), Err(_)) => block(k),
        (None, Ok((kp, kf))) => {
            warnings.push(format!(
                "{}: no `hydrostatic_stiffness`; body {name:?} uses {}",
                file.display(),
                kp.display()
            ));
            kf.clone()
        }
        (None, Err(looked)) => {
            return Err(BemError::missing(
                file,
                "hydrostatic_stiffness",
                format!(
                    "(influenced_dof, radiating_dof) float64, or a sidecar {}",
                    show_paths(looked)
                ),
            ));
        }
    };
    if k_hs.iter().all(|v| *v == 0.0) {
        warnings.push(format!(
            "{}: body {name:?}: hydrostatic stiffness is all zeros (no restoring force)",
            file.display()
        ));
    }
    Ok(k_hs)
}

/// A body's reference point, volume, centre of buoyancy and centre of mass as found in the file
/// or the sidecar (`None` = not found).
struct Found {
    reference: Option<[f64; 3]>,
    volume: Option<f64>,
    cb: Option<[f64; 3]>,
    com: Option<[f64; 3]>,
}

/// The warning for a body without reference point or displacement: what is assumed instead, with
/// the mass of `inertia_matrix` as a hint for the volume.
fn warn_missing(
    inputs: &BodyInputs,
    src: &mut dyn NcSource,
    b: usize,
    name: &String,
    found: &Found,
    looked: &[PathBuf],
    warnings: &mut Vec<String>,
) -> Result<(), BemError> {
    let BodyInputs {
        file,
        d,
        n,
        n_inf,
        n_rad,
        rho,
        ..
    } = *inputs;
    let Found {
        reference,
        volume,
        cb,
        com,
    } = *found;
    let mass = src.numeric("inertia_matrix")?.and_then(|v| {
        let a = arrange(
            file,
            "inertia_matrix",
            v,
            &["influenced_dof", "radiating_dof"],
            "",
        )
        .ok()?;
        (a.shape() == [n_inf, n_rad]).then(|| to_global(&a.view(), d, n)[[6 * b + 2, 6 * b + 2]])
    });
    let hint = match mass {
        Some(m) if volume.is_none() && m.is_finite() && m > 0.0 => {
            format!(
                " (inertia_matrix gives mass {m:.6e} kg, i.e. V = m/ρ = {:.6e} m³ if the \
                body floats freely)",
                m / rho
            )
        }
        _ => String::new(),
    };
    let what = match (reference.is_none(), volume.is_none()) {
        (true, true) => "no reference point or displacement",
        (true, false) => "no reference point (rotation_center, center_of_mass)",
        _ => "no displacement (disp_mass)",
    };
    let mut assumed = Vec::new();
    if reference.is_none() {
        assumed.push("cg = (0, 0, 0)".to_string());
    }
    if volume.is_none() {
        assumed.push(format!("disp_vol = 0 (no buoyancy force){hint}"));
    }
    if cb.is_none() {
        assumed.push("centre of buoyancy unknown".into());
    }
    if com.is_none() {
        assumed.push("cannot tell whether K_hs includes the weight terms".into());
    }
    warnings.push(format!(
        "{}: body {name:?}: the file gives {what} and no hydrostatics file {} was found: assumed \
            {}",
        file.display(),
        show_paths(looked),
        assumed.join("; ")
    ));
    Ok(())
}
