//! Readers of OpenFAST AeroDyn v15 inputs, for a rotor defined by an AeroDyn deck: the airfoil
//! files (AirfoilInfo v1.01: the first table's α, C_l, C_d, C_m columns after `NumAlf`; AeroDyn's
//! `AFTabMod = 1`), the blade file (`NumBlNds` rows of BlSpn … BlAFID) and, in the main file, the
//! list of airfoil files (`NumAFfiles`, `AFNames`) and the blade files (`ADBlFile(i)`).
//!
//! Values are read as the files give them (angles in degrees, converted to radians here). Every
//! error names the file and the line, and says what was expected there.

use super::polar::Polar;
use std::path::{Path, PathBuf};

/// One AeroDyn blade node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BladeNode {
    /// Span from the blade root along the pitch axis (m), BlSpn.
    pub span: f64,
    /// Out-of-plane offset of the aerodynamic centre, positive downwind (m), BlCrvAC (prebend).
    pub curve: f64,
    /// Aerodynamic twist (rad), BlTwist.
    pub twist: f64,
    /// Chord (m), BlChord.
    pub chord: f64,
    /// Airfoil index into the main file's list (0-based; BlAFID − 1).
    pub airfoil: usize,
}

/// What a rotor needs from an AeroDyn main file: the airfoil files and blade files named in it
/// (paths resolved against its folder), and its air density when a number is given.
#[derive(Clone, Debug, PartialEq)]
pub struct AeroDynDeck {
    /// The airfoil files of `AFNames` (`NumAFfiles` of them), in order: BlAFID i is the i-th.
    pub airfoil_files: Vec<PathBuf>,
    /// The blade files `ADBlFile(1)`, `ADBlFile(2)`, … (at least one).
    pub blade_files: Vec<PathBuf>,
    /// AirDens (kg/m³), `None` for "default".
    pub air_density: Option<f64>,
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))
}

/// The data lines (not blank, not a `!` comment) with their 1-based line numbers.
fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('!'))
}

/// The value of the line whose second word is `key` (an OpenFAST "value key - description"
/// line), with its line number.
fn keyed<'a>(text: &'a str, key: &str) -> Option<(usize, &'a str)> {
    text.lines().enumerate().find_map(|(i, l)| {
        let mut w = l.split_whitespace();
        let v = w.next()?;
        (w.next()? == key).then_some((i + 1, v))
    })
}

fn numbers(
    path: &Path,
    line: usize,
    text: &str,
    at_least: usize,
    what: &str,
) -> Result<Vec<f64>, String> {
    let v: Result<Vec<f64>, _> = text
        .split_whitespace()
        .take(at_least)
        .map(|w| w.parse::<f64>())
        .collect();
    match v {
        Ok(v) if v.len() == at_least && v.iter().all(|x| x.is_finite()) => Ok(v),
        _ => Err(format!(
            "{}:{line}: expected {at_least} finite numbers ({what}), found {:?}",
            path.display(),
            text.trim()
        )),
    }
}

/// The first polar of an AeroDyn airfoil file (columns α (deg), C_l, C_d, C_m).
pub fn read_airfoil(path: &Path) -> Result<Polar, String> {
    let text = read(path)?;
    let (line, v) = keyed(&text, "NumAlf").ok_or_else(|| {
        format!(
            "{}: no `NumAlf` line (the number of rows of the polar table)",
            path.display()
        )
    })?;
    let n: usize = v.parse().map_err(|_| {
        format!(
            "{}:{line}: NumAlf = {v:?} is not a row count",
            path.display()
        )
    })?;
    let rows: Vec<(usize, &str)> = data_lines(&text)
        .filter(|(l, _)| *l > line)
        .take(n)
        .collect();
    if rows.len() < n {
        return Err(format!(
            "{}: NumAlf = {n} rows announced at line {line}, {} found",
            path.display(),
            rows.len()
        ));
    }
    let (mut a, mut cl, mut cd, mut cm) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (l, t) in rows {
        let v = numbers(path, l, t, 4, "Alpha (deg), Cl, Cd, Cm")?;
        a.push(v[0].to_radians());
        cl.push(v[1]);
        cd.push(v[2]);
        cm.push(v[3]);
    }
    Polar::new(a, cl, cd, cm)
        .map_err(|e| format!("{}: the polar table after line {line}: {e}", path.display()))
}

/// The nodes of an AeroDyn blade file (span increasing from 0).
pub fn read_blade(path: &Path) -> Result<Vec<BladeNode>, String> {
    let text = read(path)?;
    let (line, v) = keyed(&text, "NumBlNds").ok_or_else(|| {
        format!(
            "{}: no `NumBlNds` line (the number of blade nodes)",
            path.display()
        )
    })?;
    let n: usize = v.parse().map_err(|_| {
        format!(
            "{}:{line}: NumBlNds = {v:?} is not a node count",
            path.display()
        )
    })?;
    // two header lines (names, units) follow, then the rows
    let rows: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(l, t)| *l > line + 2 && !t.trim().is_empty())
        .take(n)
        .collect();
    if rows.len() < n {
        return Err(format!(
            "{}: NumBlNds = {n} nodes announced at line {line}, {} found",
            path.display(),
            rows.len()
        ));
    }
    let mut nodes = Vec::with_capacity(n);
    for (l, t) in rows {
        let v = numbers(
            path,
            l,
            t,
            7,
            "BlSpn, BlCrvAC, BlSwpAC, BlCrvAng, BlTwist (deg), BlChord, BlAFID",
        )?;
        if v[6] < 1.0 || v[6].fract() != 0.0 {
            return Err(format!(
                "{}:{l}: BlAFID = {} must be an airfoil number ≥ 1",
                path.display(),
                v[6]
            ));
        }
        if !(v[5] > 0.0) {
            return Err(format!(
                "{}:{l}: BlChord = {} must be > 0",
                path.display(),
                v[5]
            ));
        }
        nodes.push(BladeNode {
            span: v[0],
            curve: v[1],
            twist: v[4].to_radians(),
            chord: v[5],
            airfoil: v[6] as usize - 1,
        });
    }
    if nodes[0].span != 0.0 {
        return Err(format!(
            "{}: the first node's BlSpn = {} must be 0 (the blade root)",
            path.display(),
            nodes[0].span
        ));
    }
    if let Some(i) = nodes.windows(2).position(|w| !(w[1].span > w[0].span)) {
        return Err(format!(
            "{}: BlSpn must increase strictly: node {} ({} m) after node {} ({} m)",
            path.display(),
            i + 2,
            nodes[i + 1].span,
            i + 1,
            nodes[i].span
        ));
    }
    Ok(nodes)
}

fn unquote(s: &str) -> &str {
    s.trim().trim_matches('"')
}

/// The airfoil and blade files and the air density of an AeroDyn main file.
pub fn read_main(path: &Path) -> Result<AeroDynDeck, String> {
    let text = read(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let (line, v) = keyed(&text, "NumAFfiles")
        .ok_or_else(|| format!("{}: no `NumAFfiles` line", path.display()))?;
    let n: usize = v.parse().map_err(|_| {
        format!(
            "{}:{line}: NumAFfiles = {v:?} is not a file count",
            path.display()
        )
    })?;
    let names: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(l, _)| *l > line)
        .take(n)
        .collect();
    let mut airfoil_files = Vec::with_capacity(n);
    for (l, t) in names {
        let name = t
            .split_whitespace()
            .next()
            .map(unquote)
            .filter(|s| !s.is_empty())
            .ok_or_else(|| {
                format!(
                    "{}:{l}: expected an airfoil file name (AFNames, {n} lines)",
                    path.display()
                )
            })?;
        airfoil_files.push(dir.join(name));
    }
    let mut blade_files = Vec::new();
    for i in 1.. {
        let Some((_, v)) = keyed(&text, &format!("ADBlFile({i})")) else {
            break;
        };
        blade_files.push(dir.join(unquote(v)));
    }
    if blade_files.is_empty() {
        return Err(format!(
            "{}: no `ADBlFile(1)` line (the blade file)",
            path.display()
        ));
    }
    let air_density = match keyed(&text, "AirDens") {
        Some((l, v)) => match unquote(v).to_ascii_lowercase().as_str() {
            "default" => None,
            s => Some(s.parse::<f64>().ok().filter(|x| *x > 0.0).ok_or_else(|| {
                format!(
                    "{}:{l}: AirDens = {v} must be a density > 0 or \"default\"",
                    path.display()
                )
            })?),
        },
        None => None,
    };
    Ok(AeroDynDeck {
        airfoil_files,
        blade_files,
        air_density,
    })
}
