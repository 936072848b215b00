//! The project's own rotor-blade files (CSV, `#` comment lines allowed):
//!
//! - the blade: a header `span_m,curve_m,chord_m,twist_deg,airfoil`, then one row per
//!   aerodynamic station — span from the blade root along the (coned) blade axis (m), the
//!   out-of-plane offset of the aerodynamic centre (AeroDyn's BlCrvAC, positive downwind, m), the
//!   chord (m), the twist (degrees, positive toward feather) and the airfoil table's file,
//!   relative to the blade file;
//! - an airfoil: a header `alpha_deg,cl,cd,cm`, then its rows (α from −180° to 180°,
//!   increasing).
//!
//! Errors name the file and the line, and say what was expected there. A station must lie on
//! the blade: 0 ≤ span ≤ tip radius − hub radius, spans strictly increasing from 0.

use super::polar::Polar;
use super::rotor::BladeStation;
use std::path::{Path, PathBuf};

/// The data rows of a CSV file after its header (which must be `header`): (line, fields); `#`
/// lines and blank ones skipped. Errors name the file and the line.
pub(crate) fn rows(path: &Path, header: &str) -> Result<Vec<(usize, Vec<String>)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    match lines.next() {
        Some((_, h)) if h.replace(' ', "") == header => {}
        Some((l, h)) => {
            return Err(format!(
                "{}:{l}: header {h:?}: expected {header:?}",
                path.display()
            ))
        }
        None => {
            return Err(format!(
                "{}: empty file: expected the header {header:?} and rows",
                path.display()
            ))
        }
    }
    Ok(lines
        .map(|(l, t)| (l, t.split(',').map(|s| s.trim().to_string()).collect()))
        .collect())
}

fn number(path: &Path, line: usize, name: &str, s: &str) -> Result<f64, String> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            format!(
                "{}:{line}: {name} = {s:?} is not a finite number",
                path.display()
            )
        })
}

/// An airfoil table (module docs): α in degrees in the file, radians in the polar.
pub fn read_polar(path: &Path) -> Result<Polar, String> {
    let (mut a, mut cl, mut cd, mut cm) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (l, f) in rows(path, "alpha_deg,cl,cd,cm")? {
        if f.len() != 4 {
            return Err(format!(
                "{}:{l}: {} fields: expected alpha_deg, cl, cd, cm",
                path.display(),
                f.len()
            ));
        }
        a.push(number(path, l, "alpha_deg", &f[0])?.to_radians());
        cl.push(number(path, l, "cl", &f[1])?);
        cd.push(number(path, l, "cd", &f[2])?);
        cm.push(number(path, l, "cm", &f[3])?);
    }
    Polar::new(a, cl, cd, cm).map_err(|e| format!("{}: {e}", path.display()))
}

/// A blade's stations and the airfoils they use (module docs), checked against the blade
/// length `length` = tip radius − hub radius (m).
pub fn read_blade(path: &Path, length: f64) -> Result<(Vec<BladeStation>, Vec<Polar>), String> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut files: Vec<PathBuf> = Vec::new();
    let mut stations = Vec::new();
    for (l, f) in rows(path, "span_m,curve_m,chord_m,twist_deg,airfoil")? {
        if f.len() != 5 {
            return Err(format!(
                "{}:{l}: {} fields: expected span_m, curve_m, chord_m, twist_deg, airfoil",
                path.display(),
                f.len()
            ));
        }
        let span = number(path, l, "span_m", &f[0])?;
        let chord = number(path, l, "chord_m", &f[2])?;
        if !(chord > 0.0) {
            return Err(format!(
                "{}:{l}: chord_m = {chord} must be > 0",
                path.display()
            ));
        }
        if !(0.0..=length * (1.0 + 1e-9)).contains(&span) {
            return Err(format!(
                "{}:{l}: span_m = {span} is outside the blade \
                 (0 to tip radius − hub radius = {length} m)",
                path.display()
            ));
        }
        if let Some(prev) = stations.last().map(|s: &BladeStation| s.span) {
            if !(span > prev) {
                return Err(format!(
                    "{}:{l}: span_m = {span} must be above the previous station's {prev}",
                    path.display()
                ));
            }
        } else if span != 0.0 {
            return Err(format!(
                "{}:{l}: the first station's span_m = {span} must be 0 (the blade root)",
                path.display()
            ));
        }
        let file = dir.join(&f[4]);
        let airfoil = match files.iter().position(|p| *p == file) {
            Some(i) => i,
            None => {
                files.push(file);
                files.len() - 1
            }
        };
        stations.push(BladeStation {
            span,
            curve: number(path, l, "curve_m", &f[1])?,
            chord,
            twist: number(path, l, "twist_deg", &f[3])?.to_radians(),
            airfoil,
        });
    }
    if stations.len() < 2 {
        return Err(format!(
            "{}: {} station(s): a blade needs at least two",
            path.display(),
            stations.len()
        ));
    }
    let polars = files
        .iter()
        .map(|p| read_polar(p).map_err(|e| format!("{e} (airfoil of {})", path.display())))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((stations, polars))
}
