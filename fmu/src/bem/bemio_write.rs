//! Writes a [`BemData`] as a BEMIO `.h5` in the current MATLAB-writer layout, the one
//! [`super::bemio::read`] reads back identically.
//!
//! Normalization (`simulation_parameters/scaled` = 0, the inverse of the reader's):
//!   Â = A/ρ,  Â∞ = A∞/ρ,  B̂(ω) = B(ω)/(ρω),  K̂_hs = K_hs/(ρg),  X̂ = X/(ρg),
//!   K̂_rad(t) = K_rad(t)/ρ,  K̂_e(t) = K_e(t)/(ρg).
//! Row-major shapes: `added_mass/all` and `radiation_damping/all` (6, 6N, Nω), `inf_freq` (6, 6N),
//! `excitation/{re,im,mag,phase}` (6, Nβ, Nω) (phase = atan2(im, re), rad, e^{+iωt}),
//! `impulse_response_fun/K` (6, 6N, Nt), `excitation/impulse_response_fun/f` (6, Nβ, Nt),
//! vectors (n, 1), scalars (1, 1), `wave_dir` in degrees, `water_depth` a number or the string
//! "infinite", text as variable-length UTF-8 scalars.

use super::{BemBody, BemData, BemError};
use hdf5::types::VarLenUnicode;
use std::f64::consts::PI;
use std::path::Path;
use std::str::FromStr;

struct W<'a> {
    file: hdf5::File,
    path: &'a Path,
}

impl W<'_> {
    fn err(&self, name: &str, e: impl ToString) -> BemError {
        BemError::Read {
            file: self.path.to_path_buf(),
            dataset: name.into(),
            reason: format!("cannot write: {}", e.to_string()),
        }
    }

    /// Creates every missing group on the way to `name`'s parent.
    fn parent(&self, name: &str) -> Result<(), BemError> {
        let parts: Vec<&str> = name.split('/').collect();
        let mut cur = String::new();
        for p in &parts[..parts.len() - 1] {
            if !cur.is_empty() {
                cur.push('/');
            }
            cur.push_str(p);
            if !self.file.link_exists(&cur) {
                self.file
                    .create_group_builder()
                    .obj_track_times(false)
                    .create(cur.as_str())
                    .map_err(|e| self.err(&cur, e))?;
            }
        }
        Ok(())
    }

    fn num(&self, name: &str, shape: &[usize], data: &[f64]) -> Result<(), BemError> {
        debug_assert_eq!(shape.iter().product::<usize>(), data.len());
        self.parent(name)?;
        let ds = self
            .file
            .new_dataset::<f64>()
            .shape(shape.to_vec())
            .create(name)
            .map_err(|e| self.err(name, e))?;
        ds.write_raw(data).map_err(|e| self.err(name, e))?;
        Ok(())
    }

    fn scalar(&self, name: &str, v: f64) -> Result<(), BemError> {
        self.num(name, &[1, 1], &[v])
    }

    fn vector(&self, name: &str, v: &[f64]) -> Result<(), BemError> {
        self.num(name, &[v.len(), 1], v)
    }

    fn text(&self, name: &str, s: &str) -> Result<(), BemError> {
        self.parent(name)?;
        let v = VarLenUnicode::from_str(s).map_err(|e| self.err(name, e))?;
        let ds = self
            .file
            .new_dataset::<VarLenUnicode>()
            .shape(())
            .create(name)
            .map_err(|e| self.err(name, e))?;
        ds.write_scalar(&v).map_err(|e| self.err(name, e))?;
        Ok(())
    }
}

/// Writes `data` to `path` (overwritten) in the BEMIO layout of the module doc. The IRFs are
/// written
/// when present (call [`BemData::ensure_irfs`] first to always have them).
pub fn write(data: &BemData, path: &Path) -> Result<(), BemError> {
    // no object timestamps: the same coefficients give the same bytes (and FMU GUID)
    let file = hdf5::File::with_options()
        .with_fcpl(|p| p.obj_track_times(false))
        .create(path)
        .map_err(|e| BemError::Open {
            file: path.to_path_buf(),
            reason: format!("cannot create HDF5 file ({e})"),
        })?;
    let w = W { file, path };
    let (rho, g) = (data.rho, data.g);
    let sp = "simulation_parameters";
    w.scalar(&format!("{sp}/rho"), rho)?;
    w.scalar(&format!("{sp}/g"), g)?;
    match data.water_depth {
        Some(h) => w.scalar(&format!("{sp}/water_depth"), h)?,
        None => w.text(&format!("{sp}/water_depth"), "infinite")?,
    }
    w.vector(&format!("{sp}/w"), &data.omega)?;
    let periods: Vec<f64> = data.omega.iter().map(|om| 2.0 * PI / om).collect();
    w.vector(&format!("{sp}/T"), &periods)?;
    let deg: Vec<f64> = data.headings.iter().map(|b| b.to_degrees()).collect();
    w.vector(&format!("{sp}/wave_dir"), &deg)?;
    w.scalar(&format!("{sp}/scaled"), 0.0)?;
    w.text("bem_data/code", &data.code)?;

    for (b, body) in data.bodies.iter().enumerate() {
        write_body(&w, data, b, body)?;
    }
    w.file.flush().map_err(|e| w.err("(file)", e))?;
    Ok(())
}

/// Body `b`'s properties, K̂_hs, Â(ω), B̂(ω), Â∞, then its excitation and IRFs.
fn write_body(w: &W, data: &BemData, b: usize, body: &BemBody) -> Result<(), BemError> {
    let (rho, g) = (data.rho, data.g);
    let rg = rho * g;
    let n = data.n_dof();
    let nw = data.omega.len();
    let r0 = 6 * b;
    let pr = format!("body{}/properties", b + 1);
    let hc = format!("body{}/hydro_coeffs", b + 1);
    w.text(&format!("{pr}/name"), &body.name)?;
    w.vector(&format!("{pr}/cg"), &body.cg)?;
    if let Some(cb) = body.cb {
        w.vector(&format!("{pr}/cb"), &cb)?;
    }
    w.scalar(&format!("{pr}/disp_vol"), body.disp_vol)?;
    w.scalar(&format!("{pr}/body_number"), (b + 1) as f64)?;

    let khs: Vec<f64> = body.k_hs.iter().map(|v| v / rg).collect();
    w.num(&format!("{hc}/linear_restoring_stiffness"), &[6, 6], &khs)?;

    let mut am = Vec::with_capacity(6 * n * nw);
    let mut rd = Vec::with_capacity(6 * n * nw);
    for i in 0..6 {
        for j in 0..n {
            for (k, om) in data.omega.iter().enumerate() {
                am.push(data.added_mass[[k, r0 + i, j]] / rho);
                rd.push(data.radiation_damping[[k, r0 + i, j]] / (rho * om));
            }
        }
    }
    w.num(&format!("{hc}/added_mass/all"), &[6, n, nw], &am)?;
    w.num(&format!("{hc}/radiation_damping/all"), &[6, n, nw], &rd)?;
    let ai: Vec<f64> = (0..6)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| data.added_mass_inf[[r0 + i, j]] / rho)
        .collect();
    w.num(&format!("{hc}/added_mass/inf_freq"), &[6, n], &ai)?;

    let ex = write_excitation(w, data, r0, &hc)?;
    write_irfs(w, data, r0, &hc, &ex)
}

/// X̂(ω, β) of the body whose rows start at `r0`, as re/im and mag/phase; returns the group name
/// `{hc}/excitation`.
fn write_excitation(w: &W, data: &BemData, r0: usize, hc: &str) -> Result<String, BemError> {
    let (rho, g) = (data.rho, data.g);
    let rg = rho * g;
    let nw = data.omega.len();
    let nb = data.headings.len();
    let mut re = Vec::with_capacity(6 * nb * nw);
    let mut im = Vec::with_capacity(6 * nb * nw);
    for i in 0..6 {
        for bb in 0..nb {
            for k in 0..nw {
                let x = data.excitation[[r0 + i, bb, k]] / rg;
                re.push(x.re);
                im.push(x.im);
            }
        }
    }
    let mag: Vec<f64> = re.iter().zip(&im).map(|(a, c)| a.hypot(*c)).collect();
    let phase: Vec<f64> = re.iter().zip(&im).map(|(a, c)| c.atan2(*a)).collect();
    let ex = format!("{hc}/excitation");
    w.num(&format!("{ex}/re"), &[6, nb, nw], &re)?;
    w.num(&format!("{ex}/im"), &[6, nb, nw], &im)?;
    w.num(&format!("{ex}/mag"), &[6, nb, nw], &mag)?;
    w.num(&format!("{ex}/phase"), &[6, nb, nw], &phase)?;
    Ok(ex)
}

/// The radiation and excitation IRFs (when present) of the body whose rows start at `r0`.
fn write_irfs(w: &W, data: &BemData, r0: usize, hc: &str, ex: &str) -> Result<(), BemError> {
    let (rho, g) = (data.rho, data.g);
    let rg = rho * g;
    let n = data.n_dof();
    let nb = data.headings.len();
    if let Some(irf) = &data.radiation_irf {
        let nt = irf.t.len();
        let mut k = Vec::with_capacity(6 * n * nt);
        for i in 0..6 {
            for j in 0..n {
                for m in 0..nt {
                    k.push(irf.k[[m, r0 + i, j]] / rho);
                }
            }
        }
        w.num(
            &format!("{hc}/radiation_damping/impulse_response_fun/K"),
            &[6, n, nt],
            &k,
        )?;
        w.vector(
            &format!("{hc}/radiation_damping/impulse_response_fun/t"),
            &irf.t,
        )?;
    }
    if let Some(irf) = &data.excitation_irf {
        let nt = irf.t.len();
        let mut f = Vec::with_capacity(6 * nb * nt);
        for i in 0..6 {
            for bb in 0..nb {
                for m in 0..nt {
                    f.push(irf.k[[m, r0 + i, bb]] / rg);
                }
            }
        }
        w.num(&format!("{ex}/impulse_response_fun/f"), &[6, nb, nt], &f)?;
        w.vector(&format!("{ex}/impulse_response_fun/t"), &irf.t)?;
    }
    Ok(())
}
