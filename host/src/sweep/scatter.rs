//! A scatter diagram — how often each sea state (Hs, Tp) occurs in a year at a site — and the
//! annual energy of a power matrix over it:
//!
//! ```text
//!   AEP = 8766 h · Σ_ij p_ij P̄_ij,   p_ij = n_ij / Σ_kl n_kl,
//! ```
//!
//! P̄_ij the mean power of the sweep's run at (Hs_i, Tp_j), n_ij the occurrences (hours, counts
//! or percent: only their ratios count). Every sea state that occurs (n > 0) must be a point of
//! the sweep, with its run done: one that is not is an error naming it (nothing is dropped or
//! interpolated). Sweep points the diagram does not hold weigh nothing.
//!
//! File (`--scatter FILE`): CSV; blank lines and lines starting with `#` are skipped; the first
//! row is `<label>, Tp_1, …, Tp_m` (s), each following row `Hs_i, n_i1, …, n_im` (m).

use std::path::Path;

/// Hours in a year (365.25 days).
pub const HOURS_PER_YEAR: f64 = 8766.0;

/// A scatter diagram (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Scatter {
    /// Significant wave heights of the rows (m).
    pub hs: Vec<f64>,
    /// Peak periods of the columns (s).
    pub tp: Vec<f64>,
    /// Occurrences, `occurrence[i][j]` of (`hs[i]`, `tp[j]`), ≥ 0.
    pub occurrence: Vec<Vec<f64>>,
}

/// The annual energy of a power matrix over a scatter diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct Aep {
    /// Annual energy (Wh per year).
    pub energy: f64,
    /// The occurrence-weighted mean power Σ p P̄ (W).
    pub mean_power: f64,
    /// Number of sea states that occur.
    pub states: usize,
}

/// Reads a scatter diagram file (module docs).
pub fn read_scatter(path: &Path) -> Result<Scatter, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read the scatter diagram: {e}", path.display()))?;
    parse_scatter(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn number(cell: &str, line: usize, what: &str) -> Result<f64, String> {
    let v: f64 = cell
        .trim()
        .parse()
        .map_err(|_| format!("line {line}: {what} {:?} is not a number", cell.trim()))?;
    if !v.is_finite() {
        return Err(format!("line {line}: {what} {v} is not finite"));
    }
    Ok(v)
}

/// Parses the text of a scatter diagram file (module docs).
pub fn parse_scatter(text: &str) -> Result<Scatter, String> {
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let expected = "expected a first row `Hs\\Tp, Tp_1, …, Tp_m` then rows `Hs_i, n_i1, …, n_im`";
    let (ln, head) = rows.next().ok_or_else(|| format!("no rows: {expected}"))?;
    let tp: Vec<f64> = head
        .split(',')
        .skip(1)
        .map(|c| number(c, ln, "peak period Tp"))
        .collect::<Result<_, _>>()?;
    if tp.is_empty() {
        return Err(format!("line {ln}: no peak periods; {expected}"));
    }
    let (mut hs, mut occurrence) = (Vec::new(), Vec::new());
    for (ln, row) in rows {
        let cells: Vec<&str> = row.split(',').collect();
        if cells.len() != tp.len() + 1 {
            return Err(format!(
                "line {ln}: {} cells, expected {} (Hs and one occurrence per Tp)",
                cells.len(),
                tp.len() + 1
            ));
        }
        hs.push(number(cells[0], ln, "significant height Hs")?);
        let n: Vec<f64> = cells[1..]
            .iter()
            .map(|c| number(c, ln, "occurrence"))
            .collect::<Result<_, _>>()?;
        if let Some(v) = n.iter().find(|v| **v < 0.0) {
            return Err(format!("line {ln}: occurrence {v} is negative"));
        }
        occurrence.push(n);
    }
    if hs.is_empty() {
        return Err(format!("no Hs rows; {expected}"));
    }
    if occurrence.iter().flatten().sum::<f64>() <= 0.0 {
        return Err("every occurrence is 0".into());
    }
    Ok(Scatter { hs, tp, occurrence })
}

/// The index of `x` in `xs` (equal within 1e-9 relative).
fn find(xs: &[f64], x: f64) -> Option<usize> {
    xs.iter()
        .position(|v| (v - x).abs() <= 1e-9 * x.abs().max(1.0))
}

/// The annual energy (module docs) of `power[i][j]` (W; NaN: the run failed) at (`hs[i]`,
/// `tp[j]`) over `scatter`. Err naming a sea state that occurs but is not in the sweep or whose
/// run failed.
pub fn annual_energy(
    scatter: &Scatter,
    hs: &[f64],
    tp: &[f64],
    power: &[Vec<f64>],
) -> Result<Aep, String> {
    let total: f64 = scatter.occurrence.iter().flatten().sum();
    let (mut mean, mut states) = (0.0, 0);
    for (i, &h) in scatter.hs.iter().enumerate() {
        for (j, &t) in scatter.tp.iter().enumerate() {
            let n = scatter.occurrence[i][j];
            if n == 0.0 {
                continue;
            }
            let (Some(a), Some(b)) = (find(hs, h), find(tp, t)) else {
                return Err(format!(
                    "the scatter diagram's sea state Hs {h} m, Tp {t} s (occurrence {n}) is not \
                     a point of the sweep (its Hs: {hs:?}, Tp: {tp:?})"
                ));
            };
            let p = power[a][b];
            if !p.is_finite() {
                return Err(format!(
                    "the run at Hs {h} m, Tp {t} s failed (the table says why): the annual \
                     energy needs it (occurrence {n})"
                ));
            }
            mean += n / total * p;
            states += 1;
        }
    }
    Ok(Aep {
        energy: HOURS_PER_YEAR * mean,
        mean_power: mean,
        states,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// AEP = 8766 h · Σ p P̄ by hand for a 2 × 2 diagram in percent; a missing state and bad
    /// files are named.
    #[test]
    fn test_annual_energy_and_bad_files() {
        let s = parse_scatter("# site\nHs\\Tp, 6, 8\n1.0, 25, 25\n\n2.0, 50, 0\n").unwrap();
        assert_eq!(s.tp, vec![6.0, 8.0]);
        assert_eq!(s.hs, vec![1.0, 2.0]);
        let power = vec![vec![100.0, 200.0, 999.0], vec![400.0, f64::NAN, 999.0]];
        let a = annual_energy(&s, &[1.0, 2.0], &[6.0, 8.0, 10.0], &power).unwrap();
        let mean = 0.25 * 100.0 + 0.25 * 200.0 + 0.5 * 400.0;
        assert_eq!(a.states, 3);
        assert!((a.mean_power - mean).abs() < 1e-12 * mean);
        assert!((a.energy - 8766.0 * mean).abs() < 1e-9 * a.energy);
        // a state that occurs but is not swept, and one whose run failed
        let e = annual_energy(&s, &[1.0, 3.0], &[6.0, 8.0, 10.0], &power).unwrap_err();
        assert!(e.contains("Hs 2 m, Tp 6 s"), "{e}");
        let s2 = parse_scatter("x, 6, 8\n2.0, 0, 1\n").unwrap();
        let e = annual_energy(&s2, &[1.0, 2.0], &[6.0, 8.0, 10.0], &power).unwrap_err();
        assert!(e.contains("failed"), "{e}");
        for (text, want) in [
            ("", "no rows"),
            ("x, 6, 8\n1.0, 2\n", "2 cells, expected 3"),
            ("x, 6, a\n", "\"a\" is not a number"),
            ("x, 6\n1.0, -1\n", "negative"),
            ("x, 6\n1.0, 0\n", "every occurrence is 0"),
        ] {
            let e = parse_scatter(text).unwrap_err();
            assert!(e.contains(want), "{text:?}: {e}");
        }
    }
}
