//! WEC-Sim BEMIO `.h5` reader, for every layout in use: the current MATLAB writer, the 2015 MATLAB
//! layout (1-D vectors, no ρ/g, `scaled` as text) and the Python-bemio layout (scalars of shape
//! (), 0-based body numbers, text as variable-length strings).
//!
//! Normalization undone at load (`simulation_parameters/scaled` = 0 / "false", the BEMIO default):
//!   A = ρ·Â,  A∞ = ρ·Â∞,  B(ω) = ρω·B̂(ω),  K_hs = ρg·K̂_hs,  X = ρg·X̂ (per
//! metre of amplitude),
//!   K_rad(t) = ρ·K̂(t),  K_e(t) = ρg·K̂_e(t).
//! With `scaled` = 1 / "true" the values are taken as already dimensional.
//! Row-major axis order (what this reader sees): `added_mass/all` (6, 6N, Nω),
//! `excitation/re` (6, Nβ, Nω), `impulse_response_fun/K` (6, 6N, Nt), vectors (n, 1) or (n,).

use super::h5util::H5;
use super::irf::{estimate_added_mass_inf, ExcitationIrf, RadiationIrf};
use super::limits::{self, zeros3};
use super::{BemBody, BemData, BemError};
use ndarray::{Array2, Array3};
use num_complex::Complex64;
use std::path::Path;

/// Default water density when an old layout does not store it (kg/m³).
pub const DEFAULT_RHO: f64 = 1000.0;
/// Default gravitational acceleration when an old layout does not store it (m/s²).
pub const DEFAULT_G: f64 = 9.81;

/// Reads a BEMIO `.h5` file; see the module doc for layouts and normalization.
pub fn read(path: &Path) -> Result<BemData, BemError> {
    let h = H5::open(path)?;
    let mut warnings = Vec::new();
    let p = read_params(&h, path, &mut warnings)?;
    let nw = p.omega.len();
    let nb = p.headings.len();

    // --- bodies: body1, body2, ... consecutively
    let mut n_bodies = 0;
    while n_bodies <= limits::MAX_BODIES && h.has(&format!("body{}", n_bodies + 1))? {
        n_bodies += 1;
    }
    if n_bodies == 0 {
        return Err(BemError::missing(path, "body1", "groups body1..bodyN"));
    }
    if n_bodies > limits::MAX_BODIES {
        return Err(BemError::invalid(
            path,
            "body1..bodyN",
            format!(
                "declares more than {} body groups (bem::limits::MAX_BODIES)",
                limits::MAX_BODIES
            ),
        ));
    }
    let n = 6 * n_bodies;
    let (s_a, s_hs) = if p.scaled {
        (1.0, 1.0)
    } else {
        (p.rho, p.rho * p.g)
    };
    let dims = Dims {
        path,
        n,
        nw,
        nb,
        scaled: p.scaled,
        rho: p.rho,
        s_a,
        s_hs,
        omega: &p.omega,
    };
    // the sizes the file declares, checked before these allocations
    let mut c = Coeffs {
        bodies: Vec::with_capacity(n_bodies),
        added_mass: zeros3(path, "body*/hydro_coeffs/added_mass/all", (nw, n, n), 0.0)?,
        radiation_damping: zeros3(
            path,
            "body*/hydro_coeffs/radiation_damping/all",
            (nw, n, n),
            0.0,
        )?,
        added_mass_inf: Array2::<f64>::zeros((n, n)),
        have_inf: true,
        excitation: zeros3(
            path,
            "body*/hydro_coeffs/excitation",
            (n, nb, nw),
            Complex64::new(0.0, 0.0),
        )?,
        rad_irf: None,
        rad_irf_complete: true,
        exc_irf: None,
        exc_irf_complete: true,
    };
    for b in 0..n_bodies {
        read_body(&h, &dims, b, &mut c, &mut warnings)?;
    }
    assemble(path, p, c, warnings)
}

/// [`BemData`] from the parameters and the per-body coefficients: ω reversed to increasing when
/// stored decreasing, A∞ estimated when a body lacks it, the IRFs kept when every body has them.
fn assemble(
    path: &Path,
    p: Params,
    mut c: Coeffs,
    mut warnings: Vec<String>,
) -> Result<BemData, BemError> {
    let Params {
        rho,
        g,
        water_depth,
        wname,
        omega,
        decreasing,
        headings,
        code,
        ..
    } = p;
    let (n, nw, nb) = (c.added_mass_inf.nrows(), omega.len(), headings.len());
    let omega = if decreasing {
        reverse_frequencies(path, &wname, nw, omega, &mut c, &mut warnings)
    } else {
        omega
    };
    let Coeffs {
        bodies,
        added_mass,
        radiation_damping,
        mut added_mass_inf,
        have_inf,
        excitation,
        rad_irf,
        rad_irf_complete,
        exc_irf,
        exc_irf_complete,
    } = c;

    if !have_inf {
        added_mass_inf = estimate_added_mass_inf(&omega, &added_mass, &radiation_damping);
        warnings.push(format!(
            "{}: no added_mass/inf_freq; A∞ estimated from A(ω), B(ω) by the Kramers–Kronig \
                relation",
            path.display()
        ));
    }
    let radiation_irf = if rad_irf_complete {
        rad_irf.map(|(t, k)| RadiationIrf { t, k })
    } else {
        None
    };
    let excitation_irf = if exc_irf_complete {
        exc_irf.map(|(t, k)| ExcitationIrf { t, k })
    } else {
        None
    };

    let data = BemData {
        source: path.to_path_buf(),
        code,
        rho,
        g,
        water_depth,
        omega,
        headings,
        bodies,
        added_mass,
        added_mass_inf,
        radiation_damping,
        excitation,
        radiation_irf,
        excitation_irf,
        warnings,
    };
    validated(path, data, n, nb)
}

/// Reverses a strictly decreasing ω and the frequency axes of A, B and X (with a warning).
fn reverse_frequencies(
    path: &Path,
    wname: &str,
    nw: usize,
    omega: Vec<f64>,
    c: &mut Coeffs,
    warnings: &mut Vec<String>,
) -> Vec<f64> {
    warnings.push(format!(
        "{}: {wname} is stored in decreasing order; reversed to increasing",
        path.display()
    ));
    let mut om = omega;
    om.reverse();
    let rev3 = |a: &Array3<f64>| {
        let mut b = a.clone();
        for w in 0..nw {
            b.index_axis_mut(ndarray::Axis(0), w)
                .assign(&a.index_axis(ndarray::Axis(0), nw - 1 - w));
        }
        b
    };
    let mut ex = c.excitation.clone();
    for w in 0..nw {
        ex.index_axis_mut(ndarray::Axis(2), w)
            .assign(&c.excitation.index_axis(ndarray::Axis(2), nw - 1 - w));
    }
    c.added_mass = rev3(&c.added_mass);
    c.radiation_damping = rev3(&c.radiation_damping);
    c.excitation = ex;
    om
}

/// Checks the IRFs read from the file against the 6N dofs and Nβ headings, then the whole data.
fn validated(path: &Path, data: BemData, n: usize, nb: usize) -> Result<BemData, BemError> {
    if let Some(irf) = &data.radiation_irf {
        irf.validate(
            path,
            "body*/hydro_coeffs/radiation_damping/impulse_response_fun/t",
            n,
        )?;
    }
    if let Some(irf) = &data.excitation_irf {
        irf.validate(
            path,
            "body*/hydro_coeffs/excitation/impulse_response_fun/t",
            n,
            nb,
        )?;
    }
    data.validate()?;
    Ok(data)
}

/// `simulation_parameters` and the file-level datasets: ρ, g, whether the file is dimensional,
/// the depth, the frequency grid (checked, not yet reversed) and the headings (converted to rad).
struct Params {
    /// Water density ρ, kg/m³ (`simulation_parameters/rho`, default [`DEFAULT_RHO`]).
    rho: f64,
    /// Gravitational acceleration g, m/s² (`simulation_parameters/g`, default [`DEFAULT_G`]).
    g: f64,
    /// True when the coefficients are stored dimensional (`simulation_parameters/scaled`).
    scaled: bool,
    /// Water depth, m; `None` = infinite.
    water_depth: Option<f64>,
    /// The frequency dataset's name, `simulation_parameters/w`.
    wname: String,
    /// ω, rad/s, as stored.
    omega: Vec<f64>,
    /// True when ω is stored strictly decreasing (reversed after the bodies are read).
    decreasing: bool,
    /// Wave headings β, rad (`simulation_parameters/wave_dir` is in degrees).
    headings: Vec<f64>,
    /// The BEM code that made the file (`bem_data/code` or `simulation_parameters/bem_code`).
    code: String,
}

/// Reads [`Params`]; a missing ρ, g, `scaled` or depth is assumed with a warning.
fn read_params(h: &H5, path: &Path, warnings: &mut Vec<String>) -> Result<Params, BemError> {
    // --- simulation parameters
    let sp = "simulation_parameters";
    let rho = if h.has(&format!("{sp}/rho"))? {
        h.scalar(&format!("{sp}/rho"))?
    } else {
        warnings.push(format!(
            "{}: no {sp}/rho (old layout); assumed rho = {DEFAULT_RHO} kg/m^3",
            path.display()
        ));
        DEFAULT_RHO
    };
    let g = if h.has(&format!("{sp}/g"))? {
        h.scalar(&format!("{sp}/g"))?
    } else {
        warnings.push(format!(
            "{}: no {sp}/g (old layout); assumed g = {DEFAULT_G} m/s^2",
            path.display()
        ));
        DEFAULT_G
    };
    let scaled = match read_scaled(h)? {
        Some(s) => s,
        None => guess_scaled(h, warnings)?,
    };
    let water_depth = read_depth(h, warnings)?;
    let wname = format!("{sp}/w");
    let omega = h.vector_at_most(&wname, limits::MAX_FREQUENCIES, "frequencies")?;
    let nw = omega.len();
    if nw < 2 {
        return Err(BemError::invalid(
            path,
            &wname,
            format!("needs at least 2 frequencies, found {nw}"),
        ));
    }
    // WAMIT-derived files (the Python-bemio layout) may list the frequencies by increasing period,
    // i.e. strictly decreasing ω: accepted and reversed once below. Any other order is an error.
    let decreasing = omega.windows(2).all(|p| p[1] < p[0]);
    if !decreasing {
        if let Some(i) = omega.windows(2).position(|p| p[1] <= p[0]) {
            return Err(BemError::NotIncreasing {
                file: path.into(),
                dataset: wname,
                index: i + 1,
                prev: omega[i],
                value: omega[i + 1],
            });
        }
    }
    if let Some(i) = omega.iter().position(|w| *w <= 0.0) {
        return Err(BemError::invalid(
            path,
            &wname,
            format!("frequency #{i} = {} must be > 0", omega[i]),
        ));
    }
    let dir_name = format!("{sp}/wave_dir");
    let headings: Vec<f64> = h
        .vector_at_most(&dir_name, limits::MAX_HEADINGS, "headings")?
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let code = if h.has("bem_data/code")? {
        h.string("bem_data/code", "text").unwrap_or_default()
    } else if h.has(&format!("{sp}/bem_code"))? {
        h.string(&format!("{sp}/bem_code"), "text")
            .unwrap_or_default()
    } else {
        String::new()
    };
    Ok(Params {
        rho,
        g,
        scaled,
        water_depth,
        wname,
        omega,
        decreasing,
        headings,
        code,
    })
}

/// Sizes and scale factors shared by the per-body reads.
struct Dims<'a> {
    /// The file (named in messages).
    path: &'a Path,
    /// Number of dofs, 6N.
    n: usize,
    /// Number of frequencies Nω.
    nw: usize,
    /// Number of headings Nβ.
    nb: usize,
    /// True when the file is dimensional (no factors applied).
    scaled: bool,
    /// Water density ρ, kg/m³.
    rho: f64,
    /// Factor on A, A∞ and K_rad: ρ, or 1 when scaled.
    s_a: f64,
    /// Factor on K_hs, X and K_e: ρg, or 1 when scaled.
    s_hs: f64,
    /// ω, rad/s, as stored (B is scaled by ρω).
    omega: &'a [f64],
}

/// The coefficients, filled body by body (rows 6b..6b+6 of the global matrices).
struct Coeffs {
    /// The bodies read so far.
    bodies: Vec<BemBody>,
    /// A(ω), kg, (Nω, 6N, 6N).
    added_mass: Array3<f64>,
    /// B(ω), kg/s, (Nω, 6N, 6N).
    radiation_damping: Array3<f64>,
    /// A∞, kg, (6N, 6N).
    added_mass_inf: Array2<f64>,
    /// False once a body lacks `added_mass/inf_freq` (A∞ is then estimated).
    have_inf: bool,
    /// X(ω, β) per metre of amplitude, (6N, Nβ, Nω).
    excitation: Array3<Complex64>,
    /// Radiation IRF (t, K(t) of shape (Nt, 6N, 6N)), when the bodies have one.
    rad_irf: Option<(Vec<f64>, Array3<f64>)>,
    /// False once a body lacks the radiation IRF (none is then kept).
    rad_irf_complete: bool,
    /// Excitation IRF (t, K_e(t) of shape (Nt, 6N, Nβ)), when the bodies have one.
    exc_irf: Option<(Vec<f64>, Array3<f64>)>,
    /// False once a body lacks the excitation IRF (none is then kept).
    exc_irf_complete: bool,
}

/// Reads group `body{b+1}`: properties, stiffness, A, B, A∞, X and the IRFs, into `c`.
fn read_body(
    h: &H5,
    dims: &Dims,
    b: usize,
    c: &mut Coeffs,
    warnings: &mut Vec<String>,
) -> Result<(), BemError> {
    let bp = format!("body{}", b + 1);
    let hc = format!("{bp}/hydro_coeffs");
    let pr = format!("{bp}/properties");
    let r0 = 6 * b;

    let body = read_properties(h, b, &pr, &hc, dims.s_hs)?;
    read_radiation(h, dims, &hc, r0, c)?;
    read_excitation(h, dims, &hc, r0, &mut c.excitation, warnings)?;
    read_irfs(h, dims, &hc, r0, c)?;
    c.bodies.push(body);
    Ok(())
}

/// Body `b`'s name, cg, cb, displaced volume and K_hs (scaled by `s_hs`).
fn read_properties(h: &H5, b: usize, pr: &str, hc: &str, s_hs: f64) -> Result<BemBody, BemError> {
    let name = if h.has(&format!("{pr}/name"))? {
        h.string(&format!("{pr}/name"), "text")?
    } else {
        format!("body{}", b + 1)
    };
    let cg = vec3(h, &format!("{pr}/cg"))?;
    let cb = if h.has(&format!("{pr}/cb"))? {
        Some(vec3(h, &format!("{pr}/cb"))?)
    } else {
        None
    };
    let disp_vol = h.scalar(&format!("{pr}/disp_vol"))?;
    let khs_name = format!("{hc}/linear_restoring_stiffness");
    let k = h.shaped(&khs_name, &[6, 6])?;
    let scaled = k
        .data
        .iter()
        .map(|&v| dimensional(&h.path, &khs_name, v, s_hs))
        .collect::<Result<Vec<f64>, BemError>>()?;
    let k_hs = Array2::from_shape_vec((6, 6), scaled).expect("6x6");
    Ok(BemBody {
        name,
        cg,
        cb,
        disp_vol,
        k_hs,
    })
}

/// A(ω), B(ω) and A∞ of one body into rows `r0..r0 + 6` of `c`.
fn read_radiation(
    h: &H5,
    dims: &Dims,
    hc: &str,
    r0: usize,
    c: &mut Coeffs,
) -> Result<(), BemError> {
    let Dims {
        path,
        n,
        nw,
        scaled,
        rho,
        s_a,
        omega,
        ..
    } = *dims;
    let Coeffs {
        added_mass,
        radiation_damping,
        added_mass_inf,
        have_inf,
        ..
    } = c;
    // A(ω), B(ω): (6, 6N, Nω)
    let am_name = format!("{hc}/added_mass/all");
    let am = h.shaped(&am_name, &[6, n, nw])?;
    let rd_name = format!("{hc}/radiation_damping/all");
    let rd = h.shaped(&rd_name, &[6, n, nw])?;
    for i in 0..6 {
        for j in 0..n {
            for w in 0..nw {
                let idx = (i * n + j) * nw + w;
                added_mass[[w, r0 + i, j]] = dimensional(path, &am_name, am.data[idx], s_a)?;
                let sb = if scaled { 1.0 } else { rho * omega[w] };
                radiation_damping[[w, r0 + i, j]] = dimensional(path, &rd_name, rd.data[idx], sb)?;
            }
        }
    }
    let inf_name = format!("{hc}/added_mass/inf_freq");
    if h.has(&inf_name)? {
        let ai = h.shaped(&inf_name, &[6, n])?;
        for i in 0..6 {
            for j in 0..n {
                added_mass_inf[[r0 + i, j]] =
                    dimensional(path, &inf_name, ai.data[i * n + j], s_a)?;
            }
        }
    } else {
        *have_inf = false;
    }
    Ok(())
}

/// X(ω, β) of one body (re/im, or mag/phase with a warning) into rows `r0..r0 + 6`.
fn read_excitation(
    h: &H5,
    dims: &Dims,
    hc: &str,
    r0: usize,
    excitation: &mut Array3<Complex64>,
    warnings: &mut Vec<String>,
) -> Result<(), BemError> {
    let Dims {
        path, nw, nb, s_hs, ..
    } = *dims;
    // X(ω, β): (6, Nβ, Nω); re/im, or mag/phase
    let ex = format!("{hc}/excitation");
    let (re, im) = if h.has(&format!("{ex}/re"))? || !h.has(&format!("{ex}/mag"))? {
        let re = h.shaped(&format!("{ex}/re"), &[6, nb, nw])?;
        let im = h.shaped(&format!("{ex}/im"), &[6, nb, nw])?;
        (re.data, im.data)
    } else {
        let mag = h.shaped(&format!("{ex}/mag"), &[6, nb, nw])?;
        let ph = h.shaped(&format!("{ex}/phase"), &[6, nb, nw])?;
        warnings.push(format!(
            "{}: {ex} has no re/im; built from mag/phase",
            path.display()
        ));
        (
            mag.data
                .iter()
                .zip(&ph.data)
                .map(|(m, p)| m * p.cos())
                .collect(),
            mag.data
                .iter()
                .zip(&ph.data)
                .map(|(m, p)| m * p.sin())
                .collect(),
        )
    };
    for i in 0..6 {
        for bb in 0..nb {
            for w in 0..nw {
                let idx = (i * nb + bb) * nw + w;
                let (r, i_) = (re[idx], im[idx]);
                excitation[[r0 + i, bb, w]] = Complex64::new(
                    dimensional(path, &ex, r, s_hs)?,
                    dimensional(path, &ex, i_, s_hs)?,
                );
            }
        }
    }
    Ok(())
}

/// The optional radiation and excitation IRFs of one body; a body without one drops it for all.
fn read_irfs(h: &H5, dims: &Dims, hc: &str, r0: usize, c: &mut Coeffs) -> Result<(), BemError> {
    let Dims {
        n, nb, s_a, s_hs, ..
    } = *dims;
    // Radiation IRF (optional): K (6, 6N, Nt), t (Nt); K_rad = ρ K̂
    let kname = format!("{hc}/radiation_damping/impulse_response_fun/K");
    if h.has(&kname)? && c.rad_irf_complete {
        let tname = format!("{hc}/radiation_damping/impulse_response_fun/t");
        let irf = IrfRead {
            name: &kname,
            tname: &tname,
            cols: n,
            scale: s_a,
            what: "radiation",
        };
        read_irf(h, dims, &irf, r0, &mut c.rad_irf)?;
    } else {
        c.rad_irf_complete = false;
    }
    // Excitation IRF (optional): f (6, Nβ, Nt), t (Nt); K_e = ρg K̂_e
    let fname = format!("{hc}/excitation/impulse_response_fun/f");
    if h.has(&fname)? && c.exc_irf_complete {
        let tname = format!("{hc}/excitation/impulse_response_fun/t");
        let irf = IrfRead {
            name: &fname,
            tname: &tname,
            cols: nb,
            scale: s_hs,
            what: "excitation",
        };
        read_irf(h, dims, &irf, r0, &mut c.exc_irf)?;
    } else {
        c.exc_irf_complete = false;
    }
    Ok(())
}

/// One IRF dataset of one body: (6, `cols`, Nt) values, times in `tname`, scaled by `scale`.
struct IrfRead<'a> {
    /// The kernel dataset (`.../K` or `.../f`).
    name: &'a str,
    /// Its time dataset.
    tname: &'a str,
    /// Columns: 6N (radiation) or Nβ (excitation).
    cols: usize,
    /// The dimensionalization factor (ρ or ρg, 1 when scaled).
    scale: f64,
    /// "radiation" or "excitation", for messages.
    what: &'a str,
}

/// Reads one body's IRF into rows `r0..r0 + 6` of `entry` (allocated, fallibly, at the first
/// body: shape (Nt, 6N, cols)); every value is checked finite after the scaling.
fn read_irf(
    h: &H5,
    dims: &Dims,
    irf: &IrfRead,
    r0: usize,
    entry: &mut Option<(Vec<f64>, Array3<f64>)>,
) -> Result<(), BemError> {
    let (path, n, cols) = (dims.path, dims.n, irf.cols);
    let t = h.vector(irf.tname, None)?;
    let nt = t.len();
    let kk = h.shaped(irf.name, &[6, cols, nt])?;
    if entry.is_none() {
        *entry = Some((t.clone(), zeros3(path, irf.name, (nt, n, cols), 0.0)?));
    }
    let entry = entry.as_mut().expect("just set");
    if entry.0 != t {
        return Err(BemError::invalid(
            path,
            irf.tname,
            format!("{} IRF times differ between bodies", irf.what),
        ));
    }
    for i in 0..6 {
        for j in 0..cols {
            for m in 0..nt {
                let stored = kk.data[(i * cols + j) * nt + m];
                entry.1[[m, r0 + i, j]] = dimensional(path, irf.name, stored, irf.scale)?;
            }
        }
    }
    Ok(())
}

/// `factor · stored`, the dimensional value of a stored coefficient, which must be finite: a
/// finite stored value can overflow when multiplied by ρ or ρg (1e308 · 1000 = inf), so the
/// check is made after the scaling; the error names the dataset, the value and the factor.
fn dimensional(path: &Path, name: &str, stored: f64, factor: f64) -> Result<f64, BemError> {
    let v = factor * stored;
    if v.is_finite() {
        return Ok(v);
    }
    Err(BemError::invalid(
        path,
        name,
        format!(
            "the stored value {stored:e} times the dimensionalization factor {factor} \
            (rho, rho*g or rho*omega) is {v}: coefficients must be finite"
        ),
    ))
}

fn vec3(h: &H5, name: &str) -> Result<[f64; 3], BemError> {
    let v = h.vector(name, Some(3))?;
    Ok([v[0], v[1], v[2]])
}

/// `simulation_parameters/scaled`: 0 / "false" (normalized) or 1 / "true"; None when absent.
fn read_scaled(h: &H5) -> Result<Option<bool>, BemError> {
    let name = "simulation_parameters/scaled";
    if !h.has(name)? {
        return Ok(None);
    }
    if h.is_text(name) {
        let s = h
            .string(name, "0/1 or \"false\"/\"true\"")?
            .to_ascii_lowercase();
        return match s.as_str() {
            "false" | "0" => Ok(Some(false)),
            "true" | "1" => Ok(Some(true)),
            _ => Err(BemError::invalid(
                &h.path,
                name,
                format!("is {s:?}, expected 0/1 or \"false\"/\"true\""),
            )),
        };
    }
    let v = h.scalar(name)?;
    match v {
        0.0 => Ok(Some(false)),
        1.0 => Ok(Some(true)),
        _ => Err(BemError::invalid(
            &h.path,
            name,
            format!("is {v}, expected 0 or 1"),
        )),
    }
}

/// Ratio above which the stored translational added mass over the displaced volume means the file
/// is dimensional: normalized, A_ii/ρ is of the order of the displaced volume (0.01…100 V for
/// real hulls: sphere 0.5, thin flap surge 3.6, plate heave ~10); dimensional it is ρ = 1000
/// times larger.
const SCALED_RATIO: f64 = 300.0;

/// Files without `simulation_parameters/scaled` (the 2015 Python-bemio layout): the Python
/// writer stores dimensional values when it was run with `scale = True`, and says so nowhere.
/// Decided from body 1: r = max_i A_ii(ω_last)/V over the translational dofs as stored;
/// r > [`SCALED_RATIO`] → dimensional. The decision is reported in the warnings.
fn guess_scaled(h: &H5, warnings: &mut Vec<String>) -> Result<bool, BemError> {
    let file = h.path.display();
    let vol = h.scalar("body1/properties/disp_vol")?;
    let name = "body1/hydro_coeffs/added_mass/all";
    let am = h.finite(name, "(6, 6N, Nw) float")?;
    let (nc, nw) = match am.shape.as_slice() {
        [6, nc, nw] if *nw > 0 => (*nc, *nw),
        s => return Err(h.shape_err(name, "(6, 6N, Nw)", s)),
    };
    let a = (0..3)
        .map(|i| am.data[(i * nc + i) * nw + nw - 1].abs())
        .fold(0.0f64, f64::max);
    if !(vol > 0.0) || a == 0.0 {
        warnings.push(format!(
            "{file}: no simulation_parameters/scaled; assumed normalized coefficients (scaled = 0)"
        ));
        return Ok(false);
    }
    let r = a / vol;
    let dimensional = r > SCALED_RATIO;
    warnings.push(format!(
        "{file}: no simulation_parameters/scaled; body 1's stored translational added mass is \
            {r:.1} × its displaced \
         volume, so the coefficients are taken as {} (scaled = {})",
        if dimensional {
            "dimensional"
        } else {
            "normalized"
        },
        dimensional as u8
    ));
    Ok(dimensional)
}

/// `simulation_parameters/water_depth`: a number (inf = infinite) or the text "infinite"/"inf".
fn read_depth(h: &H5, warnings: &mut Vec<String>) -> Result<Option<f64>, BemError> {
    let name = "simulation_parameters/water_depth";
    if !h.has(name)? {
        warnings.push(format!(
            "{}: no {name}; assumed infinite depth",
            h.path.display()
        ));
        return Ok(None);
    }
    if h.is_text(name) {
        let s = h.string(name, "a depth in m or \"infinite\"")?;
        return match s.to_ascii_lowercase().as_str() {
            "infinite" | "inf" | "infinity" => Ok(None),
            other => other
                .parse::<f64>()
                .ok()
                .filter(|d| *d > 0.0)
                .map(Some)
                .ok_or_else(|| {
                    BemError::invalid(
                        &h.path,
                        name,
                        format!("is {s:?}, expected a depth in m or \"infinite\""),
                    )
                }),
        };
    }
    let v = h.scalar(name)?;
    if v.is_infinite() && v > 0.0 {
        Ok(None)
    } else if v.is_finite() && v > 0.0 {
        Ok(Some(v))
    } else {
        Err(BemError::invalid(
            &h.path,
            name,
            format!("is {v}, expected a positive depth in m or \"infinite\""),
        ))
    }
}
