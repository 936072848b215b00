//! WAMIT output reader: a run is named by its `.out` file; the numeric files next to it are read
//! too — `.1` (added mass and damping), `.3` (diffraction excitation; `.2`, Haskind, when there
//! is
//! no `.3`) and `.hst` (hydrostatic restoring).
//!
//! From the `.out`: `Length scale` (ULEN, L), `Gravity` (g), `Water depth` (a number or
//! `infinite`), and per body `XBODY/YBODY/ZBODY` (the body origin, world frame — the point all
//! coefficients are given about, taken as [`BemBody::cg`]), `Volumes (VOLX,VOLY,VOLZ)` (disp_vol =
//! their mean), `Center of Buoyancy` and `Center of Gravity` (body coordinates, relative to the
//! origin). WAMIT does not print ρ: [`DEFAULT_RHO`] is assumed and said in the warnings.
//!
//! Numeric files are non-dimensional (WAMIT manual, ch. 4 "Definitions of output quantities"),
//! with k = number of rotational indices (dof 4..6 of a body) among (i, j):
//!   `.1`   `PER I J Ā [B̄]`:     A_ij = ρ L^(3+k) Ā,   B_ij = ρ ω L^(3+k) B̄,
//!   `.3`   `PER β I |X̄| ∠X̄ Re Im`: X_i = ρ g A L^(2+k) X̄ (A = 1 m, per metre of
//! amplitude),
//!   `.hst` `I J C̄`:            C_ij = ρ g L^(2+k) C̄.
//! PER is the wave period in s (ω = 2π/PER); PER = −1 is the infinite-period (ω = 0) limit
//! (not kept) and PER = 0 the zero-period (ω = ∞) limit, A∞ — as the `.out` blocks "Wave
//! period =
//! infinite" / "Wave period = zero" confirm. Rows with PER ≤ 0 carry Ā only. β is in degrees.
//! Indices run over 1..6N for N bodies (global dof 6·(body−1)+dof); absent entries are zero.
//! WAMIT's phase convention is e^{+iωt}, the one of [`BemData`]: no conjugation.
//! Frequencies are sorted increasing (the files list them by period) and every array follows.

use super::irf::estimate_added_mass_inf;
use super::{limits, BemBody, BemData, BemError};
use ndarray::{Array2, Array3};
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Water density assumed for WAMIT runs (kg/m³): the `.out` does not state ρ (WAMIT's outputs are
/// normalized by it).
pub const DEFAULT_RHO: f64 = 1000.0;

/// What the `.out` file says about the run.
#[derive(Clone, Debug, PartialEq)]
pub struct OutInfo {
    /// ULEN (m).
    pub ulen: f64,
    /// g (m/s²).
    pub g: f64,
    /// Water depth (m), `None` = infinite.
    pub water_depth: Option<f64>,
    /// Per body: name (the `.gdf` stem, else `body<k>`).
    pub names: Vec<String>,
    /// Per body: origin XBODY, YBODY, ZBODY (m, world).
    pub origin: Vec<[f64; 3]>,
    /// Per body: PHIBODY (deg).
    pub phibody: Vec<f64>,
    /// Per body: VOLX, VOLY, VOLZ (m³).
    pub volumes: Vec<[f64; 3]>,
    /// Per body: centre of buoyancy relative to the origin (m).
    pub cb: Vec<Option<[f64; 3]>>,
    /// Per body: centre of gravity relative to the origin (m).
    pub cog: Vec<Option<[f64; 3]>>,
}

/// Reads a WAMIT run from its `.out` file and the sibling `.1`, `.3` (or `.2`) and `.hst`; see the
/// module doc for the conventions.
pub fn read(out_file: &Path) -> Result<BemData, BemError> {
    let info = read_out(out_file)?;
    let nbody = info.origin.len();
    limits::check_count(
        out_file,
        "Body number (bodies listed)",
        "bodies (bem::limits::MAX_BODIES)",
        nbody,
        limits::MAX_BODIES,
    )?;
    let n = 6 * nbody;
    let rho = DEFAULT_RHO;
    let g = info.g;
    let l = info.ulen;
    let mut warnings = vec![format!(
        "{}: WAMIT does not print the water density; assumed rho = {DEFAULT_RHO} kg/m^3 to \
            dimensionalize",
        out_file.display()
    )];
    let run = Run {
        out_file,
        n,
        rho,
        g,
        l,
    };
    let Radiation {
        f1,
        omega,
        widx,
        added_mass,
        radiation_damping,
        added_mass_inf,
    } = read_radiation(&run, &mut warnings)?;
    let (headings, excitation) = read_excitation(&run, &f1, &widx, omega.len(), &mut warnings)?;
    let bodies = read_bodies(&run, &info, &mut warnings)?;

    let data = BemData {
        source: out_file.to_path_buf(),
        code: "WAMIT".into(),
        rho,
        g,
        water_depth: info.water_depth,
        omega,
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

/// The run-wide constants used to dimensionalize the numeric files.
struct Run<'a> {
    /// The `.out` file; the numeric files are its siblings.
    out_file: &'a Path,
    /// Number of dofs, 6N.
    n: usize,
    /// Water density ρ, kg/m³ ([`DEFAULT_RHO`]).
    rho: f64,
    /// g, m/s², from the `.out`.
    g: f64,
    /// ULEN, m, from the `.out`.
    l: f64,
}

/// k = the number of rotational indices (dof 4..6 of a body) among (i, j): the power of ULEN.
fn scale_k(i: usize, j: usize) -> i32 {
    ((i % 6 >= 3) as i32) + ((j % 6 >= 3) as i32)
}

/// What the `.1` file gives: the frequency grid and the dimensional A(ω), B(ω), A∞.
struct Radiation {
    /// The `.1` file (named in later messages).
    f1: PathBuf,
    /// ω, rad/s, increasing (2π/PER over the finite periods).
    omega: Vec<f64>,
    /// Period bits → index into `omega`.
    widx: BTreeMap<u64, usize>,
    /// A(ω), kg (and kg·m, kg·m²), (Nω, 6N, 6N).
    added_mass: Array3<f64>,
    /// B(ω), kg/s (and analogues), (Nω, 6N, 6N).
    radiation_damping: Array3<f64>,
    /// A∞: the PER = 0 rows, else Kramers–Kronig's estimate (with a warning).
    added_mass_inf: Array2<f64>,
}

/// The frequency grid of the `.1` rows: ω increasing (= period decreasing) and period bits →
/// index.
fn frequency_grid(rows1: &[(usize, Vec<f64>)]) -> (Vec<f64>, BTreeMap<u64, usize>) {
    let mut per_set: BTreeMap<u64, f64> = BTreeMap::new();
    for (_, v) in rows1 {
        if v[0] > 0.0 {
            per_set.insert(v[0].to_bits(), v[0]);
        }
    }
    // ω increasing = period decreasing.
    let mut periods: Vec<f64> = per_set.values().copied().collect();
    periods.sort_by(|a, b| b.partial_cmp(a).unwrap());
    let omega: Vec<f64> = periods.iter().map(|t| 2.0 * PI / t).collect();
    let widx: BTreeMap<u64, usize> = periods
        .iter()
        .enumerate()
        .map(|(i, t)| (t.to_bits(), i))
        .collect();
    (omega, widx)
}

/// Reads the `.1` file: `PER I J Ā [B̄]` → A(ω), B(ω), A∞.
fn read_radiation(run: &Run, warnings: &mut Vec<String>) -> Result<Radiation, BemError> {
    let Run {
        out_file,
        n,
        rho,
        l,
        ..
    } = *run;
    // --- .1: added mass and damping
    let f1 = sibling(out_file, "1", "added mass and radiation damping (.1)")?;
    let rows1 = parse_numeric(
        &f1,
        &[4, 5],
        "`PER I J Abar` (PER <= 0) or `PER I J Abar Bbar`",
    )?;
    let (omega, widx) = frequency_grid(&rows1);
    let nw = omega.len();

    // sizes from the file's rows and body list: allocated fallibly, within MAX_ARRAY_ELEMENTS
    let mut added_mass = limits::zeros3(&f1, "added mass A(PER, I, J)", (nw, n, n), 0.0)?;
    let mut radiation_damping = limits::zeros3(&f1, "damping B(PER, I, J)", (nw, n, n), 0.0)?;
    let mut added_mass_inf = Array2::<f64>::zeros((n, n));
    let mut have_inf = false;
    for (line, v) in &rows1 {
        let (i, j) = (
            dof_index(&f1, *line, v[1], n, "I")?,
            dof_index(&f1, *line, v[2], n, "J")?,
        );
        let s = rho * l.powi(3 + scale_k(i, j));
        let per = v[0];
        if per == 0.0 {
            added_mass_inf[[i, j]] = s * v[3];
            have_inf = true;
        } else if per < 0.0 {
            // ω = 0 limit: BemData has no slot for it.
        } else {
            if v.len() < 5 {
                return Err(BemError::invalid(
                    &f1,
                    format!("line {line}"),
                    "a finite period needs 5 columns `PER I J Abar Bbar`",
                ));
            }
            let w = widx[&per.to_bits()];
            added_mass[[w, i, j]] = s * v[3];
            radiation_damping[[w, i, j]] = s * omega[w] * v[4];
        }
    }
    if nw < 2 {
        return Err(BemError::invalid(
            &f1,
            "PER",
            format!("needs at least 2 finite periods, found {nw}"),
        ));
    }
    if !have_inf {
        added_mass_inf = estimate_added_mass_inf(&omega, &added_mass, &radiation_damping);
        warnings.push(format!(
            "{}: no PER = 0 (infinite-frequency) rows; A∞ estimated from A(ω), B(ω) by the \
                Kramers–Kronig relation",
            f1.display()
        ));
    }
    Ok(Radiation {
        f1,
        omega,
        widx,
        added_mass,
        radiation_damping,
        added_mass_inf,
    })
}

/// The excitation file: `.3`, else `.2` (Haskind) with a warning, else the error for `.3`.
fn excitation_file(out_file: &Path, warnings: &mut Vec<String>) -> Result<PathBuf, BemError> {
    let f3 = match sibling(out_file, "3", "excitation (.3)") {
        Ok(p) => p,
        Err(e3) => match sibling(out_file, "2", "excitation (.2)") {
            Ok(p) => {
                warnings.push(format!(
                    "{}: no .3 file; excitation from the Haskind relations (.2)",
                    p.display()
                ));
                p
            }
            Err(_) => return Err(e3),
        },
    };
    Ok(f3)
}

/// Reads the `.3` (or `.2`) file: `PER BETA I Mod Pha Re Im` → the headings (rad, in file
/// order) and X(ω, β), (6N, Nβ, Nω).
fn read_excitation(
    run: &Run,
    f1: &Path,
    widx: &BTreeMap<u64, usize>,
    nw: usize,
    warnings: &mut Vec<String>,
) -> Result<(Vec<f64>, Array3<Complex64>), BemError> {
    let Run {
        out_file,
        n,
        rho,
        g,
        l,
    } = *run;
    // --- .3 (or .2): excitation
    let f3 = excitation_file(out_file, warnings)?;
    let rows3 = parse_numeric(&f3, &[7], "`PER BETA I Mod Pha Re Im`")?;
    let mut headings_deg: Vec<f64> = Vec::new();
    for (_, v) in &rows3 {
        if !headings_deg.iter().any(|h| *h == v[1]) {
            headings_deg.push(v[1]);
        }
    }
    let nb = headings_deg.len();
    if nb == 0 {
        return Err(BemError::invalid(
            &f3,
            "BETA",
            "the file has no excitation rows",
        ));
    }
    let mut excitation = limits::zeros3(
        &f3,
        "excitation X(PER, BETA, I)",
        (n, nb, nw),
        Complex64::new(0.0, 0.0),
    )?;
    for (line, v) in &rows3 {
        if v[0] <= 0.0 {
            continue; // ω = 0 / ∞ limits are not in BemData.
        }
        let w = *widx.get(&v[0].to_bits()).ok_or_else(|| {
            BemError::invalid(
                &f3,
                format!("line {line}"),
                format!(
                    "period {} is not one of the periods of {}",
                    v[0],
                    f1.display()
                ),
            )
        })?;
        let i = dof_index(&f3, *line, v[2], n, "I")?;
        let b = headings_deg
            .iter()
            .position(|h| *h == v[1])
            .expect("collected above");
        let s = rho * g * l.powi(2 + scale_k(i, 0));
        excitation[[i, b, w]] = Complex64::new(v[5], v[6]) * s;
    }
    let headings: Vec<f64> = headings_deg.iter().map(|d| d.to_radians()).collect();
    Ok((headings, excitation))
}

/// Reads the `.hst` (6N × 6N; the diagonal 6×6 blocks are kept) and builds the bodies from it and
/// the `.out` values, warning about what the files cannot tell.
fn read_bodies(
    run: &Run,
    info: &OutInfo,
    warnings: &mut Vec<String>,
) -> Result<Vec<BemBody>, BemError> {
    let Run {
        out_file,
        n,
        rho,
        g,
        l,
    } = *run;
    let nbody = info.origin.len();
    // --- .hst: hydrostatic restoring (6N × 6N; the diagonal 6×6 blocks are kept)
    let fh = sibling(out_file, "hst", "hydrostatic stiffness (.hst)")?;
    let rowsh = parse_numeric(&fh, &[3], "`I J Cbar`")?;
    let mut c = Array2::<f64>::zeros((n, n));
    for (line, v) in &rowsh {
        let (i, j) = (
            dof_index(&fh, *line, v[0], n, "I")?,
            dof_index(&fh, *line, v[1], n, "J")?,
        );
        c[[i, j]] = rho * g * l.powi(2 + scale_k(i, j)) * v[2];
    }
    let mut bodies = Vec::with_capacity(nbody);
    for b in 0..nbody {
        let r = 6 * b;
        for bj in (0..nbody).filter(|&bj| bj != b) {
            if (0..6).any(|p| (0..6).any(|q| c[[r + p, 6 * bj + q]] != 0.0)) {
                warnings.push(format!(
                    "{}: non-zero hydrostatic coupling between bodies {} and {} ignored (only each \
                        body's own 6×6 block is kept)",
                    fh.display(),
                    b + 1,
                    bj + 1
                ));
            }
        }
        let k_hs = c.slice(ndarray::s![r..r + 6, r..r + 6]).to_owned();
        let o = info.origin[b];
        let vol = info.volumes[b];
        let cb = info.cb[b].map(|p| [o[0] + p[0], o[1] + p[1], o[2] + p[2]]);
        body_warnings(run, info, &fh, b, warnings);
        bodies.push(BemBody {
            name: info.names[b].clone(),
            cg: o,
            cb,
            disp_vol: (vol[0] + vol[1] + vol[2]) / 3.0,
            k_hs,
        });
    }
    Ok(bodies)
}

/// The warnings about body `b` that the files cannot settle: a centre of gravity away from the
/// origin, a rotated body frame, and whether the `.hst` holds the complete restoring matrix.
fn body_warnings(run: &Run, info: &OutInfo, fh: &Path, b: usize, warnings: &mut Vec<String>) {
    let Run { out_file, l, .. } = *run;
    let o = info.origin[b];
    if let Some(cog) = info.cog[b] {
        if cog.iter().any(|x| x.abs() > 1e-3 * l) {
            warnings.push(format!(
                "{}: body {} Center of Gravity {:?} (relative to the body origin) is not at \
                    the origin; \
                 coefficients are about the origin XBODY/YBODY/ZBODY = {:?}, used as cg",
                out_file.display(),
                b + 1,
                cog,
                o
            ));
        }
    }
    if info.phibody[b] != 0.0 {
        warnings.push(format!(
            "{}: body {} PHIBODY = {} deg: coefficients are in the body's rotated frame, not \
                rotated to the world frame",
            out_file.display(),
            b + 1,
            info.phibody[b]
        ));
    }
    warnings.push(format!(
        "{}: body {}: the .hst includes WAMIT's gravitational term −ρgV·z_g for the Center \
            of Gravity given to WAMIT \
         ({}); whether that was the body's true CG (so the matrix is the complete restoring \
             matrix) cannot be told from the files",
        fh.display(),
        b + 1,
        info.cog[b]
            .map(|p| format!("z_g = {} m relative to the origin", p[2]))
            .unwrap_or_else(|| "not printed".into())
    ));
}

/// `<stem>.<ext>` next to the `.out` file, or an error naming it and what it is needed for.
fn sibling(out_file: &Path, ext: &str, what: &str) -> Result<PathBuf, BemError> {
    let p = out_file.with_extension(ext);
    if p.is_file() {
        Ok(p)
    } else {
        Err(BemError::Open {
            file: p,
            reason: format!(
                "no such file (the WAMIT {what} file next to {})",
                out_file.display()
            ),
        })
    }
}

fn parse_f64(tok: &str) -> Option<f64> {
    tok.parse::<f64>()
        .ok()
        .or_else(|| tok.replace(['D', 'd'], "E").parse::<f64>().ok())
}

/// Numeric rows of a WAMIT file: (1-based line number, values). A first line that does not start
/// with a number is a header and skipped; every other non-blank line must have one of `ncols`
/// columns of finite numbers.
fn parse_numeric(
    path: &Path,
    ncols: &[usize],
    form: &str,
) -> Result<Vec<(usize, Vec<f64>)>, BemError> {
    let text = std::fs::read_to_string(path).map_err(|e| BemError::Open {
        file: path.into(),
        reason: e.to_string(),
    })?;
    let mut rows = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let toks: Vec<&str> = raw.split_whitespace().collect();
        if toks.is_empty() {
            continue;
        }
        if line == 1 && parse_f64(toks[0]).is_none() {
            continue;
        }
        let vals: Option<Vec<f64>> = toks.iter().map(|t| parse_f64(t)).collect();
        let vals = match vals {
            Some(v) if ncols.contains(&v.len()) => v,
            _ => {
                return Err(BemError::invalid(
                    path,
                    format!("line {line}"),
                    format!("expected {form}, found {:?}", raw.trim()),
                ));
            }
        };
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(BemError::invalid(
                path,
                format!("line {line}"),
                format!("NaN or infinite value in {:?}", raw.trim()),
            ));
        }
        rows.push((line, vals));
    }
    if rows.is_empty() {
        return Err(BemError::invalid(
            path,
            "rows",
            format!("no numeric rows ({form})"),
        ));
    }
    Ok(rows)
}

fn dof_index(path: &Path, line: usize, v: f64, n: usize, what: &str) -> Result<usize, BemError> {
    if v.fract() != 0.0 || v < 1.0 || v > n as f64 {
        return Err(BemError::invalid(
            path,
            format!("line {line}"),
            format!("{what} = {v} is not a dof index 1..{n} (6 per body)"),
        ));
    }
    Ok(v as usize - 1)
}

/// The numbers after the last ':' of a line (or after `key`).
fn numbers_after(line: &str, key: &str) -> Vec<f64> {
    let rest = match line.find(key) {
        Some(p) => &line[p + key.len()..],
        None => return Vec::new(),
    };
    let rest = rest.trim_start_matches(|c: char| c == ':' || c == '=' || c.is_whitespace());
    rest.split_whitespace().map_while(parse_f64).collect()
}

/// Reads the run parameters from a WAMIT `.out` file (first occurrence of each key).
pub fn read_out(path: &Path) -> Result<OutInfo, BemError> {
    if !path.is_file() {
        return Err(BemError::Open {
            file: path.into(),
            reason: "no such file".into(),
        });
    }
    let text = std::fs::read_to_string(path).map_err(|e| BemError::Open {
        file: path.into(),
        reason: e.to_string(),
    })?;
    let mut scan = OutScan::default();
    let mut info = OutInfo {
        ulen: 0.0,
        g: 0.0,
        water_depth: None,
        names: vec![],
        origin: vec![],
        phibody: vec![],
        volumes: vec![],
        cb: vec![],
        cog: vec![],
    };
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        if raw.contains("Wave period") {
            break; // body parameters come before the per-period results
        }
        scan_run_line(path, raw, line, &mut scan)?;
        scan_body_line(path, raw, line, &mut info)?;
    }
    finish_out(path, info, scan)
}

/// The run-wide values of a `.out` as found while scanning (first occurrence of each key).
#[derive(Default)]
struct OutScan {
    /// `Length scale:` ULEN, m.
    ulen: Option<f64>,
    /// `Gravity:` g, m/s².
    g: Option<f64>,
    /// `Water depth:`, m (`Some(None)` = infinite).
    depth: Option<Option<f64>>,
    /// The `.gdf` stems, in order.
    gdf_names: Vec<String>,
}

/// The error for a `.out` line whose value cannot be read.
fn bad(path: &Path, line: usize, what: &str) -> BemError {
    BemError::invalid(path, format!("line {line}"), format!("cannot read {what}"))
}

/// One `.out` line: a `.gdf` name, `Length scale:`, `Gravity:` or `Water depth:`.
fn scan_run_line(path: &Path, raw: &str, line: usize, scan: &mut OutScan) -> Result<(), BemError> {
    let OutScan {
        ulen,
        g,
        depth,
        gdf_names,
    } = scan;
    if let Some(p) = raw.find(".gdf") {
        if raw.contains("Input from Geometric Data File") || raw.trim_start().starts_with("N=") {
            let stem = raw[..p].split_whitespace().last().unwrap_or("").to_string();
            if !stem.is_empty() && !stem.ends_with(':') {
                gdf_names.push(stem);
            }
        }
    }
    if raw.contains("Length scale:") && ulen.is_none() {
        *ulen = Some(
            *numbers_after(raw, "Length scale:")
                .first()
                .ok_or_else(|| bad(path, line, "the length scale ULEN"))?,
        );
    }
    if raw.contains("Gravity:") && g.is_none() {
        *g = Some(
            *numbers_after(raw, "Gravity:")
                .first()
                .ok_or_else(|| bad(path, line, "the gravity g"))?,
        );
    }
    if raw.contains("Water depth:") && depth.is_none() {
        let rest = raw[raw.find("Water depth:").unwrap() + 12..].trim();
        *depth = Some(if rest.to_ascii_lowercase().starts_with("infinite") {
            None
        } else {
            Some(
                *numbers_after(raw, "Water depth:")
                    .first()
                    .ok_or_else(|| bad(path, line, "the water depth"))?,
            )
        });
    }
    Ok(())
}

/// One `.out` line of the body parameters: `XBODY` starts a body; volumes, centre of buoyancy and
/// centre of gravity fill the last one.
fn scan_body_line(path: &Path, raw: &str, line: usize, info: &mut OutInfo) -> Result<(), BemError> {
    if raw.contains("XBODY") {
        let x = numbers_after(raw, "XBODY");
        let y = numbers_after(raw, "YBODY");
        let z = numbers_after(raw, "ZBODY");
        let phi = numbers_after(raw, "PHIBODY");
        match (x.first(), y.first(), z.first()) {
            (Some(x), Some(y), Some(z)) => info.origin.push([*x, *y, *z]),
            _ => return Err(bad(path, line, "XBODY/YBODY/ZBODY")),
        }
        info.phibody.push(phi.first().copied().unwrap_or(0.0));
        info.volumes.push([f64::NAN; 3]);
        info.cb.push(None);
        info.cog.push(None);
    }
    let nb = info.origin.len();
    let three = |key: &str| -> Result<[f64; 3], BemError> {
        let v = numbers_after(raw, key);
        if v.len() < 3 {
            return Err(bad(path, line, key));
        }
        Ok([v[0], v[1], v[2]])
    };
    if nb > 0 {
        if raw.contains("Volumes (VOLX,VOLY,VOLZ):") {
            info.volumes[nb - 1] = three("Volumes (VOLX,VOLY,VOLZ):")?;
        } else if raw.contains("Center of Buoyancy (Xb,Yb,Zb):") {
            info.cb[nb - 1] = Some(three("Center of Buoyancy (Xb,Yb,Zb):")?);
        } else if raw.contains("(Xg,Yg,Zg):") {
            info.cog[nb - 1] = Some(three("(Xg,Yg,Zg):")?);
        }
    }
    Ok(())
}

/// Checks the scanned values and fills the run-wide fields and body names of `info`.
fn finish_out(path: &Path, mut info: OutInfo, scan: OutScan) -> Result<OutInfo, BemError> {
    let OutScan {
        ulen,
        g,
        depth,
        gdf_names,
    } = scan;
    info.ulen = ulen.ok_or_else(|| {
        BemError::missing(path, "Length scale (ULEN)", "a line `Length scale: <ULEN>`")
    })?;
    info.g = g.ok_or_else(|| BemError::missing(path, "Gravity", "a line `Gravity: <g>`"))?;
    info.water_depth = depth.ok_or_else(|| {
        BemError::missing(
            path,
            "Water depth",
            "a line `Water depth: <depth or infinite>`",
        )
    })?;
    if !(info.ulen.is_finite() && info.ulen > 0.0) {
        return Err(BemError::invalid(
            path,
            "Length scale (ULEN)",
            format!("is {}, must be > 0", info.ulen),
        ));
    }
    if info.origin.is_empty() {
        return Err(BemError::missing(
            path,
            "XBODY",
            "a body-parameters line `XBODY = .. YBODY = .. ZBODY = ..` per body",
        ));
    }
    for (b, v) in info.volumes.iter().enumerate() {
        if !v.iter().all(|x| x.is_finite()) {
            return Err(BemError::missing(
                path,
                format!("body {} Volumes (VOLX,VOLY,VOLZ)", b + 1),
                "three volumes in m^3",
            ));
        }
    }
    let nb = info.origin.len();
    info.names = (0..nb)
        .map(|b| {
            if gdf_names.len() == nb {
                gdf_names[b].clone()
            } else {
                format!("body{}", b + 1)
            }
        })
        .collect();
    Ok(info)
}
