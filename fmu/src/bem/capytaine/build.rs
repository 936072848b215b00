//! Assembles [`BemData`] from the variables of a Capytaine file: radiation on the kept frequency
//! grid, A∞, the excitation conjugated to e^{+iωt}, the scalars, the hydrostatic stiffness and the
//! body properties (with the sidecar files as fallback), in that order of reading.

use super::schema::{
    arrange, check_len, dofs, frequency_dim, frequency_grid, require_numeric, scalar, to_global,
    xyz_order, PerBody, EXPECT_EXCITATION, EXPECT_RADIATION,
};
use super::sidecar::{parse_hydrostatics, parse_kh, read_sidecar, show_paths, sidecar_names};
use super::{NcSource, Var};
use crate::bem::{irf, BemBody, BemData, BemError};
use ndarray::{Array2, Array3, ArrayD, Axis};
use num_complex::Complex64;
use std::path::Path;

pub(super) fn build(file: &Path, src: &mut dyn NcSource) -> Result<BemData, BemError> {
    let mut warnings = Vec::new();
    let dir = file.parent().map(Path::to_path_buf).unwrap_or_default();

    // -- the frequency-dependent variables, by dimension name, still indexed as in the file
    let am_var = require_numeric(file, src, "added_mass", EXPECT_RADIATION)?;
    let fdim = frequency_dim(file, "added_mass", &am_var)?;
    let fdim = fdim.as_str();
    let d = dofs(file, src)?;
    let nb = d.bodies.len();
    let n = 6 * nb;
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

    // -- the frequency grid; a frequency whose radiation results are all NaN was not solved (the
    //    Capytaine 2.3.1 reference files have such rows at their lowest frequencies in finite
    //    depth, with the diffraction part NaN too) and is dropped with the excitation there
    let all_nan = |a: ndarray::ArrayViewD<f64>| a.iter().all(|v| v.is_nan());
    let unsolved =
        |i: usize| all_nan(am.index_axis(Axis(0), i)) && all_nan(rd.index_axis(Axis(0), i));
    let grid = frequency_grid(file, src, fdim, n_file, unsolved)?;
    let nw = grid.omega.len();
    if !grid.zero.is_empty() {
        warnings.push(format!(
            "{}: dropped the ω = 0 entry of `omega` (not used by the time-domain model)",
            file.display()
        ));
    }
    if !grid.unsolved.is_empty() {
        warnings.push(format!(
            "{}: dropped {} frequencies without radiation results (added_mass and radiation_damping all NaN): ω = {:?} rad/s",
            file.display(),
            grid.unsolved.len(),
            grid.unsolved
        ));
    }

    // -- radiation: [[w, force = influenced, motion = radiating]]
    let on_grid = |name: &str, a: &ArrayD<f64>| -> Result<Array3<f64>, BemError> {
        let mut out = Array3::<f64>::zeros((nw, n, n));
        for (k, &fi) in grid.index.iter().enumerate() {
            let m = to_global(&a.index_axis(Axis(0), fi), &d, n);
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
    let added_mass = on_grid("added_mass", &am)?;
    let radiation_damping = on_grid("radiation_damping", &rd)?;
    let inf_solved = grid.inf.filter(|&fi| !all_nan(am.index_axis(Axis(0), fi)));
    if grid.inf.is_some() && inf_solved.is_none() {
        warnings.push(format!(
            "{}: the ω = ∞ entry of added_mass is all NaN (not solved); ignored",
            file.display()
        ));
    }
    let added_mass_inf = match inf_solved {
        Some(fi) => {
            let a = to_global(&am.index_axis(Axis(0), fi), &d, n);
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

    // -- excitation, conjugated from Capytaine's e^{−iωt} to e^{+iωt}
    let mut excitation = Array3::<Complex64>::zeros((n, headings.len(), nw));
    for (k, &fi) in grid.index.iter().enumerate() {
        for h in 0..headings.len() {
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
            warnings.push(format!("{}: forward_speed = {u} m/s: coefficients are for a body with forward speed (encounter frequency)", file.display()));
        }
    }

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
            let k = to_global(&a.view(), &d, n);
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
            warnings.push(format!("{}: hydrostatic_stiffness has body-to-body terms (max |K| = {off:.3e}); only the diagonal 6×6 blocks are used", file.display()));
        }
    }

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
    let mut bodies = Vec::with_capacity(nb);
    for (b, name) in d.bodies.iter().enumerate() {
        let hs = read_sidecar(
            &dir,
            &sidecar_names("Hydrostatics", b, nb),
            parse_hydrostatics,
        )?;
        let kh = read_sidecar(&dir, &sidecar_names("KH", b, nb), parse_kh)?;
        let block = |k: &Array2<f64>| {
            k.slice(ndarray::s![6 * b..6 * b + 6, 6 * b..6 * b + 6])
                .to_owned()
        };
        let k_hs = match (&k_nc, &kh) {
            (Some(k), Ok((kp, kf))) => {
                let kb = block(k);
                let scale = kb
                    .iter()
                    .chain(kf.iter())
                    .fold(0.0f64, |m, v| m.max(v.abs()));
                let diff = (&kb - kf).iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if diff > 1e-3 * scale {
                    warnings.push(format!(
                        "{}: body {name:?}: hydrostatic_stiffness differs from {} by up to {diff:.3e}; using the .nc values",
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
                    "{}: body {name:?}: reference point = rotation_center {r:?}, but the centre of gravity is {c:?}{}",
                    file.display(),
                    hs_path.as_ref().filter(|_| center_of_mass[b].is_none()).map(|p| format!(" (XG of {})", p.display())).unwrap_or_default()
                ));
            }
        }
        let cb = center_of_buoyancy[b].or(hs.as_ref().map(|h| h.cb));
        let volume = disp_mass[b]
            .map(|m| m / rho)
            .or(hs.as_ref().map(|h| h.displacement));
        if reference.is_none() || volume.is_none() {
            let mass = src.numeric("inertia_matrix")?.and_then(|v| {
                let a = arrange(
                    file,
                    "inertia_matrix",
                    v,
                    &["influenced_dof", "radiating_dof"],
                    "",
                )
                .ok()?;
                (a.shape() == [n_inf, n_rad])
                    .then(|| to_global(&a.view(), &d, n)[[6 * b + 2, 6 * b + 2]])
            });
            let hint = match mass {
                Some(m) if volume.is_none() && m.is_finite() && m > 0.0 => {
                    format!(" (inertia_matrix gives mass {m:.6e} kg, i.e. V = m/ρ = {:.6e} m³ if the body floats freely)", m / rho)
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
                "{}: body {name:?}: the file gives {what} and no hydrostatics file {} was found: assumed {}",
                file.display(),
                show_paths(&looked),
                assumed.join("; ")
            ));
        }
        let (cg, disp_vol) = (reference.unwrap_or([0.0; 3]), volume.unwrap_or(0.0));
        bodies.push(BemBody {
            name: name.clone(),
            cg,
            cb,
            disp_vol,
            k_hs,
        });
    }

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
