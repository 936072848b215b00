//! Capytaine's Nemoh-style hydrostatics sidecar files next to the `.nc`: `Hydrostatics*.dat`
//! (centres of buoyancy and gravity, displaced volume) and `KH*.dat` (6 × 6 stiffness).

use crate::bem::BemError;
use ndarray::Array2;
use std::path::{Path, PathBuf};

/// Values of Capytaine's Nemoh-style `Hydrostatics*.dat`.
#[derive(Debug, PartialEq)]
pub(super) struct Hydrostatics {
    pub(super) cb: [f64; 3],
    pub(super) cg: [f64; 3],
    pub(super) displacement: f64,
}

/// Parses `XF = x_b - XG = x_g` (three lines: x, y, z) and `Displacement = V`.
pub(super) fn parse_hydrostatics(file: &Path, text: &str) -> Result<Hydrostatics, BemError> {
    let bad = |why: String| BemError::invalid(file, "Hydrostatics", why);
    let after = |line: &str, key: &str| -> Option<f64> {
        let rest = &line[line.find(key)? + key.len()..];
        let rest = rest.trim_start().strip_prefix('=')?.trim_start();
        let tok: String = rest.chars().take_while(|c| !c.is_whitespace()).collect();
        tok.parse().ok()
    };
    let mut xf = Vec::new();
    let mut xg = Vec::new();
    let mut disp = None;
    for (n, line) in text.lines().enumerate() {
        if line.contains("XF") {
            match (after(line, "XF"), after(line, "XG")) {
                (Some(f), Some(g)) => {
                    xf.push(f);
                    xg.push(g);
                }
                _ => {
                    return Err(bad(format!(
                        "line {}: cannot read {line:?} as `XF = <number> - XG = <number>`",
                        n + 1
                    )))
                }
            }
        } else if line.contains("Displacement") {
            disp = Some(after(line, "Displacement").ok_or_else(|| {
                bad(format!(
                    "line {}: cannot read {line:?} as `Displacement = <number>`",
                    n + 1
                ))
            })?);
        }
    }
    if xf.len() != 3 {
        return Err(bad(format!(
            "expected 3 `XF = .. - XG = ..` lines (x, y, z), found {}",
            xf.len()
        )));
    }
    let displacement = disp.ok_or_else(|| bad("no `Displacement = ..` line".into()))?;
    if !(xf.iter().chain(&xg).all(|v| v.is_finite()) && displacement.is_finite()) {
        return Err(BemError::NonFinite {
            file: file.to_path_buf(),
            dataset: "Hydrostatics".into(),
        });
    }
    Ok(Hydrostatics {
        cb: [xf[0], xf[1], xf[2]],
        cg: [xg[0], xg[1], xg[2]],
        displacement,
    })
}

/// Parses a Nemoh `KH*.dat` (6 rows of 6 numbers).
pub(super) fn parse_kh(file: &Path, text: &str) -> Result<Array2<f64>, BemError> {
    let vals: Vec<f64> = text
        .split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| BemError::invalid(file, "KH", format!("{t:?} is not a number")))
        })
        .collect::<Result<_, _>>()?;
    if vals.len() != 36 {
        return Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: "KH".into(),
            expected: "6 × 6 numbers".into(),
            found: format!("{} numbers", vals.len()),
        });
    }
    if !vals.iter().all(|v| v.is_finite()) {
        return Err(BemError::NonFinite {
            file: file.to_path_buf(),
            dataset: "KH".into(),
        });
    }
    Ok(Array2::from_shape_vec((6, 6), vals).expect("36 values"))
}

/// The sidecar file names Capytaine's `export_hydrostatics` uses for body `i` of `n`.
pub(super) fn sidecar_names(stem: &str, i: usize, n: usize) -> Vec<String> {
    if n == 1 {
        vec![format!("{stem}.dat"), format!("{stem}_0.dat")]
    } else {
        vec![format!("{stem}_{i}.dat")]
    }
}

/// Finds and reads the first existing sidecar in `dir`; `Ok(Err(paths))` with the paths looked
/// for when none is there (none when `dir` is `None`).
pub(super) fn read_sidecar<T>(
    dir: Option<&Path>,
    names: &[String],
    parse: impl Fn(&Path, &str) -> Result<T, BemError>,
) -> Result<Result<(PathBuf, T), Vec<PathBuf>>, BemError> {
    let Some(dir) = dir else {
        return Ok(Err(Vec::new()));
    };
    let candidates: Vec<PathBuf> = names.iter().map(|n| dir.join(n)).collect();
    for p in &candidates {
        if p.is_file() {
            let text = std::fs::read_to_string(p).map_err(|e| BemError::Open {
                file: p.clone(),
                reason: e.to_string(),
            })?;
            return Ok(Ok((p.clone(), parse(p, &text)?)));
        }
    }
    Ok(Err(candidates))
}

pub(super) fn show_paths(p: &[PathBuf]) -> String {
    if p.is_empty() {
        return "(none looked for: the variables were given in memory)".into();
    }
    p.iter()
        .map(|x| x.display().to_string())
        .collect::<Vec<_>>()
        .join(" or ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn test_capytaine_parse_hydrostatics() {
        let t = "XF = -0.0000 - XG =  0.0000 \nXF =  0.0000 - XG =  0.0000 \nXF = -1.8736 - XG = \
            -2.0000 \nDisplacement = 2.613640E+02";
        let h = parse_hydrostatics(Path::new("H.dat"), t).unwrap();
        assert_eq!(h.cg, [0.0, 0.0, -2.0]);
        assert_eq!(h.cb[2], -1.8736);
        assert_eq!(h.displacement, 261.364);
        let t = "XF =  0.0000 - XG =  0.0000\nXF =  0.0000 - XG =  0.0000\nXF =-10.1500 - XG \
            =-10.9000\nDisplacement = 4.870800E+01";
        let h = parse_hydrostatics(Path::new("H.dat"), t).unwrap();
        assert_eq!((h.cb[2], h.cg[2], h.displacement), (-10.15, -10.9, 48.708));
        let e = parse_hydrostatics(Path::new("H.dat"), "XF = 1 - XG = 2")
            .unwrap_err()
            .to_string();
        assert!(e.contains("H.dat") && e.contains("3"), "{e}");
    }
}
