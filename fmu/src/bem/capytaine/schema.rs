//! Capytaine's variables and dimensions → arrays in our dof order: axes arranged by dimension
//! *name* (never by position), the frequency grid sorted out (ω = 0 dropped, ω = ∞ kept for
//! A∞,
//! unsolved rows dropped), dof labels mapped to 6·body + dof, per-body points matched to bodies.

use super::{NcSource, Var};
use crate::bem::BemError;
use ndarray::{Array2, ArrayD, Axis, IxDyn};
use std::path::Path;

/// Capytaine's rigid-body dof names, in the global dof order.
const DOF_NAMES: [&str; 6] = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"];

/// Names Capytaine may give the frequency dimension (the one used to define the problems).
const FREQ_DIMS: [&str; 5] = ["omega", "freq", "period", "wavenumber", "wavelength"];

pub(super) const EXPECT_RADIATION: &str =
    "(omega, radiating_dof, influenced_dof) float64, axes in any order";
pub(super) const EXPECT_EXCITATION: &str =
    "(complex, omega, wave_direction, influenced_dof) float64, axes in any order";

// ------------------------------------------------------------------------------------------------
// From variables to BemData
// ------------------------------------------------------------------------------------------------

fn describe_dims(v: &Var) -> String {
    let parts: Vec<String> = v
        .dims
        .iter()
        .zip(v.data.shape())
        .map(|(d, n)| format!("{d}: {n}"))
        .collect();
    format!("({})", parts.join(", "))
}

/// Brings `var` to the axis order `want` by dimension name. Extra axes of length 1 (Capytaine
/// keeps e.g. `g`, `rho`, `water_depth` as dimensions when they were swept) are dropped; any other
/// difference is a [`BemError::Shape`].
pub(super) fn arrange(
    file: &Path,
    name: &str,
    var: Var,
    want: &[&str],
    expected: &str,
) -> Result<ArrayD<f64>, BemError> {
    let found = describe_dims(&var);
    let shape_err = || BemError::Shape {
        file: file.to_path_buf(),
        dataset: name.into(),
        expected: expected.into(),
        found: found.clone(),
    };
    let Var { mut dims, mut data } = var;
    for k in (0..dims.len()).rev() {
        if !want.contains(&dims[k].as_str()) {
            if data.shape()[k] != 1 {
                return Err(shape_err());
            }
            data = data.index_axis_move(Axis(k), 0);
            dims.remove(k);
        }
    }
    if dims.len() != want.len() {
        return Err(shape_err());
    }
    let perm = want
        .iter()
        .map(|w| dims.iter().position(|d| d == w))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(shape_err)?;
    Ok(data.permuted_axes(IxDyn(&perm)))
}

/// Checks the lengths of an arranged array against the sizes the rest of the file implies.
pub(super) fn check_len(
    file: &Path,
    name: &str,
    a: &ArrayD<f64>,
    want: &[usize],
    expected: &str,
) -> Result<(), BemError> {
    if a.shape() != want {
        return Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: name.into(),
            expected: format!("{expected} with sizes {want:?}"),
            found: format!("{:?}", a.shape()),
        });
    }
    Ok(())
}

pub(super) fn require_numeric(
    file: &Path,
    src: &mut dyn NcSource,
    name: &str,
    expected: &str,
) -> Result<Var, BemError> {
    src.numeric(name)?
        .ok_or_else(|| BemError::missing(file, name, expected))
}

/// A scalar variable (size-1 axes allowed), `None` when absent.
pub(super) fn scalar(
    file: &Path,
    src: &mut dyn NcSource,
    name: &str,
) -> Result<Option<f64>, BemError> {
    match src.numeric(name)? {
        None => Ok(None),
        Some(v) => Ok(Some(
            arrange(file, name, v, &[], "a scalar")?
                .iter()
                .next()
                .copied()
                .unwrap_or(f64::NAN),
        )),
    }
}

/// The frequency grid: file indices of the finite ω kept, in increasing order, and of ω = ∞.
pub(super) struct FreqGrid {
    pub(super) omega: Vec<f64>,
    pub(super) index: Vec<usize>,
    pub(super) inf: Option<usize>,
    /// File indices of ω = 0 (dropped).
    pub(super) zero: Vec<usize>,
    /// Frequencies dropped because the file has no results at all there (every coefficient NaN).
    pub(super) unsolved: Vec<f64>,
}

/// The frequency dimension of a radiation variable (`omega` unless the problems were defined by
/// `freq`, `period`, `wavenumber` or `wavelength`).
pub(super) fn frequency_dim(file: &Path, name: &str, v: &Var) -> Result<String, BemError> {
    v.dims
        .iter()
        .find(|d| FREQ_DIMS.contains(&d.as_str()))
        .cloned()
        .ok_or_else(|| BemError::Shape {
            file: file.to_path_buf(),
            dataset: name.into(),
            expected: "a frequency dimension (omega, freq, period, wavenumber or wavelength) and \
            radiating_dof, influenced_dof"
                .into(),
            found: describe_dims(v),
        })
}

/// Reads `omega` along `dim` (length `n_file`) and sorts its entries out: NaN is an error, ∞
/// gives
/// A∞, 0 is dropped, finite entries for which `unsolved(i)` holds are dropped (Capytaine leaves
/// NaN
/// where the problems were not solved, e.g. the lowest frequencies in finite depth), and the rest
/// must be
/// strictly increasing (strictly decreasing is taken reversed when the grid was defined by period
/// or
/// wavelength).
pub(super) fn frequency_grid(
    file: &Path,
    src: &mut dyn NcSource,
    dim: &str,
    n_file: usize,
    unsolved: impl Fn(usize) -> bool,
) -> Result<FreqGrid, BemError> {
    let expected = format!("({dim}) float64, angular frequency in rad/s");
    let ov = require_numeric(file, src, "omega", &expected)?;
    let w: Vec<f64> = arrange(file, "omega", ov, &[dim], &expected)?
        .iter()
        .copied()
        .collect();
    if w.len() != n_file {
        return Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: "omega".into(),
            expected: format!("({dim}: {n_file}) like added_mass"),
            found: format!("({dim}: {})", w.len()),
        });
    }
    let mut finite = Vec::with_capacity(n_file);
    let mut inf = None;
    let mut zero = Vec::new();
    for (i, &x) in w.iter().enumerate() {
        if x.is_nan() {
            return Err(BemError::NonFinite {
                file: file.to_path_buf(),
                dataset: "omega".into(),
            });
        } else if x == f64::INFINITY {
            if inf.replace(i).is_some() {
                return Err(BemError::invalid(
                    file,
                    "omega",
                    "contains ω = ∞ more than once",
                ));
            }
        } else if x == 0.0 {
            zero.push(i);
        } else if x < 0.0 || !x.is_finite() {
            return Err(BemError::invalid(
                file,
                "omega",
                format!("element {i} = {x}: frequencies must be ≥ 0 (or +∞)"),
            ));
        } else {
            finite.push(i);
        }
    }
    // A grid defined by period or wavelength runs downwards in ω: take it reversed.
    let decreasing = finite.windows(2).all(|p| w[p[1]] < w[p[0]]);
    if finite.len() >= 2 && decreasing && (dim == "period" || dim == "wavelength") {
        finite.reverse();
    }
    if let Some(k) = finite.windows(2).position(|p| w[p[1]] <= w[p[0]]) {
        return Err(BemError::NotIncreasing {
            file: file.to_path_buf(),
            dataset: "omega".into(),
            index: finite[k + 1],
            prev: w[finite[k]],
            value: w[finite[k + 1]],
        });
    }
    let (dead, index): (Vec<usize>, Vec<usize>) = finite.into_iter().partition(|&i| unsolved(i));
    let omega = index.iter().map(|&i| w[i]).collect();
    Ok(FreqGrid {
        omega,
        index,
        inf,
        zero,
        unsolved: dead.iter().map(|&i| w[i]).collect(),
    })
}

/// The bodies and, for each file dof index, its global dof index 6·body + dof.
pub(super) struct Dofs {
    pub(super) bodies: Vec<String>,
    pub(super) radiating: Vec<usize>,
    pub(super) influenced: Vec<usize>,
}

fn split_label<'a>(label: &'a str, default_body: &'a str) -> (&'a str, &'a str) {
    match label.rsplit_once("__") {
        Some((b, d)) => (b, d),
        None => (default_body, label),
    }
}

/// Maps labels (`Heave` or `body__Heave`) to global dof indices, bodies in order of appearance
/// (`order` fixes it when given), checking that every body has exactly the six rigid-body dofs.
fn map_labels(
    file: &Path,
    name: &str,
    labels: &[String],
    default_body: &str,
    order: Option<&[String]>,
) -> Result<(Vec<String>, Vec<usize>), BemError> {
    let mut bodies: Vec<String> = order.map(|o| o.to_vec()).unwrap_or_default();
    let mut seen: Vec<[Option<usize>; 6]> = vec![[None; 6]; bodies.len()];
    let mut map = Vec::with_capacity(labels.len());
    for (i, l) in labels.iter().enumerate() {
        let (b, d) = split_label(l, default_body);
        let bi = match bodies.iter().position(|x| x == b) {
            Some(k) => k,
            None if order.is_some() => {
                return Err(BemError::invalid(
                    file,
                    name,
                    format!(
                        "label {l:?} names body {b:?}, \
                    which radiating_dof does not have ({bodies:?})"
                    ),
                ));
            }
            None => {
                bodies.push(b.to_string());
                seen.push([None; 6]);
                bodies.len() - 1
            }
        };
        let Some(di) = DOF_NAMES.iter().position(|x| x.eq_ignore_ascii_case(d)) else {
            return Err(BemError::invalid(
                file,
                name,
                format!(
                    "label {l:?}: dof {d:?} is not a rigid-body dof (expected {DOF_NAMES:?}; \
                    generalized dofs are not supported)"
                ),
            ));
        };
        if let Some(j) = seen[bi][di] {
            return Err(BemError::invalid(
                file,
                name,
                format!(
                    "labels {:?} and {l:?} are the same dof of body {b:?}",
                    labels[j]
                ),
            ));
        }
        seen[bi][di] = Some(i);
        map.push(6 * bi + di);
    }
    for (bi, s) in seen.iter().enumerate() {
        if s.iter().any(|x| x.is_none()) {
            let missing: Vec<&str> = DOF_NAMES
                .iter()
                .zip(s)
                .filter(|(_, x)| x.is_none())
                .map(|(n, _)| *n)
                .collect();
            return Err(BemError::invalid(
                file,
                name,
                format!(
                    "body {:?} lacks the dofs {missing:?}: each body needs exactly {DOF_NAMES:?}",
                    bodies[bi]
                ),
            ));
        }
    }
    Ok((bodies, map))
}

fn labels(file: &Path, src: &mut dyn NcSource, name: &str) -> Result<Vec<String>, BemError> {
    let t = src.text(name)?.ok_or_else(|| {
        BemError::missing(
            file,
            name,
            format!("({name}) strings such as \"Heave\" or \"body__Heave\""),
        )
    })?;
    if t.dims.len() != 1 || t.dims[0] != name {
        return Err(BemError::Shape {
            file: file.to_path_buf(),
            dataset: name.into(),
            expected: format!("({name}) strings"),
            found: format!("{:?}", t.dims),
        });
    }
    Ok(t.values)
}

pub(super) fn dofs(file: &Path, src: &mut dyn NcSource) -> Result<Dofs, BemError> {
    let rad = labels(file, src, "radiating_dof")?;
    let inf = labels(file, src, "influenced_dof")?;
    let body_name = match src.text("body_name")? {
        Some(t) if t.values.len() == 1 && !t.values[0].is_empty() && !t.values[0].contains('+') => {
            t.values[0].clone()
        }
        _ => "body1".to_string(),
    };
    let (bodies, radiating) = map_labels(file, "radiating_dof", &rad, &body_name, None)?;
    let (_, influenced) = map_labels(file, "influenced_dof", &inf, &body_name, Some(&bodies))?;
    Ok(Dofs {
        bodies,
        radiating,
        influenced,
    })
}

/// Fills a (6N × 6N) global matrix from a file-indexed (influenced, radiating) matrix.
pub(super) fn to_global(a: &ndarray::ArrayViewD<f64>, d: &Dofs, n: usize) -> Array2<f64> {
    let mut out = Array2::zeros((n, n));
    for (i, &gi) in d.influenced.iter().enumerate() {
        for (j, &gj) in d.radiating.iter().enumerate() {
            out[[gi, gj]] = a[[i, j]];
        }
    }
    out
}

/// The order of x, y, z along `space_coordinate` (labels when the file has them).
pub(super) fn xyz_order(file: &Path, src: &mut dyn NcSource) -> Result<[usize; 3], BemError> {
    let Some(t) = src.text("space_coordinate")? else {
        return Ok([0, 1, 2]);
    };
    let p = |s: &str| t.values.iter().position(|v| v.eq_ignore_ascii_case(s));
    match (p("x"), p("y"), p("z")) {
        (Some(x), Some(y), Some(z)) if t.values.len() == 3 => Ok([x, y, z]),
        _ => Err(BemError::invalid(
            file,
            "space_coordinate",
            format!("labels {:?}, expected [\"x\", \"y\", \"z\"]", t.values),
        )),
    }
}

/// Reads per-body variables (Capytaine 3: `rotation_center`, `center_of_mass`,
/// `center_of_buoyancy` over (body, space_coordinate), `disp_mass` over (body); a single body may
/// have the body axis squeezed out). Rows are matched to the bodies by the `body` labels, or by
/// order when there are none; a row with NaN (Capytaine's "not defined") gives `None`.
pub(super) struct PerBody<'a> {
    pub(super) file: &'a Path,
    pub(super) bodies: &'a [String],
    pub(super) labels: &'a Option<Vec<String>>,
    pub(super) xyz: [usize; 3],
}

impl PerBody<'_> {
    fn rows(
        &self,
        src: &mut dyn NcSource,
        name: &str,
        points: bool,
    ) -> Result<Vec<Option<Vec<f64>>>, BemError> {
        let nb = self.bodies.len();
        let Some(v) = src.numeric(name)? else {
            return Ok(vec![None; nb]);
        };
        let expected = if points {
            "(body, space_coordinate) float64"
        } else {
            "(body) float64"
        };
        let found = describe_dims(&v);
        let shape_err = || BemError::Shape {
            file: self.file.to_path_buf(),
            dataset: name.into(),
            expected: format!("{expected} for {nb} bodies"),
            found: found.clone(),
        };
        let has_body = v.dims.iter().any(|x| x == "body");
        let want: &[&str] = match (has_body, points) {
            (true, true) => &["body", "space_coordinate"],
            (true, false) => &["body"],
            (false, true) => &["space_coordinate"],
            (false, false) => &[],
        };
        let mut a = arrange(self.file, name, v, want, expected)?;
        if !has_body {
            if nb != 1 {
                return Err(shape_err());
            }
            a = a.insert_axis(Axis(0));
        }
        if !points {
            a = a.insert_axis(Axis(1));
        }
        if a.shape()[1] != if points { 3 } else { 1 } {
            return Err(shape_err());
        }
        let rows = a.shape()[0];
        let mut out = Vec::with_capacity(nb);
        for (b, body) in self.bodies.iter().enumerate() {
            let r = match self.labels {
                Some(l) if l.len() == rows && has_body => l.iter().position(|x| x == body),
                _ if rows == nb => Some(b),
                _ => return Err(shape_err()),
            };
            out.push(
                r.map(|r| {
                    a.index_axis(Axis(0), r)
                        .iter()
                        .copied()
                        .collect::<Vec<f64>>()
                })
                .filter(|v| v.iter().all(|x| x.is_finite())),
            );
        }
        Ok(out)
    }

    pub(super) fn points(
        &self,
        src: &mut dyn NcSource,
        name: &str,
    ) -> Result<Vec<Option<[f64; 3]>>, BemError> {
        let [x, y, z] = self.xyz;
        Ok(self
            .rows(src, name, true)?
            .into_iter()
            .map(|r| r.map(|v| [v[x], v[y], v[z]]))
            .collect())
    }

    pub(super) fn scalars(
        &self,
        src: &mut dyn NcSource,
        name: &str,
    ) -> Result<Vec<Option<f64>>, BemError> {
        Ok(self
            .rows(src, name, false)?
            .into_iter()
            .map(|r| r.map(|v| v[0]))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn test_capytaine_labels() {
        let l: Vec<String> = [
            "b__Heave", "a__Surge", "a__Sway", "a__Heave", "a__Roll", "a__Pitch", "a__Yaw",
            "b__Surge", "b__Sway", "b__Roll", "b__Pitch", "b__Yaw",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let (bodies, map) =
            map_labels(Path::new("x.nc"), "radiating_dof", &l, "body1", None).unwrap();
        assert_eq!(bodies, ["b", "a"]);
        assert_eq!(map[0], 2);
        assert_eq!(map[1], 6);
        let bad: Vec<String> = ["Surge", "Sway", "Heave", "Roll", "Pitch"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let e = map_labels(Path::new("x.nc"), "radiating_dof", &bad, "body1", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("Yaw") && e.contains("radiating_dof"), "{e}");
    }
}
