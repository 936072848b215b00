//! The plots a sweep writes, from its table and the frequency-domain solution of its cases
//! ([`crate::frequency_domain`]):
//! - the RAO (`<case>_rao.png`) of a sweep over `waves.period` alone: amplitude / (H/2) of each
//!   `amplitude` statistic over the phase (degrees) of each column, against the period: the
//!   time domain's runs as markers, the frequency-domain solution of the same case as a line;
//! - the power matrix (`<case>_power_matrix.png`) of a sweep over `waves.Hs` and `waves.Tp`: the
//!   mean power (kW) of a `<pto>.power:mean` statistic per (Hs, Tp) as a heat map, with the
//!   annual energy in its title when a scatter diagram is given ([`super::scatter`]).

use super::stats::{Stat, StatSpec};
use super::Sweep;
use crate::frequency_domain::FrequencyDomain;
use crate::plot::Panel;
use hydrofmu::waves::WaveComponent;

/// The axes that vary (more than one value); the others only set a key for every run.
pub fn varied(sweep: &Sweep) -> Vec<usize> {
    (0..sweep.axes.len())
        .filter(|&i| sweep.axes[i].values.len() > 1)
        .collect()
}

/// The axis of an RAO sweep: the one varied axis when it is `waves.period`.
pub fn rao_axis(sweep: &Sweep) -> Option<usize> {
    match varied(sweep)[..] {
        [i] if sweep.axes[i].key == "waves.period" => Some(i),
        _ => None,
    }
}

/// The axis values as numbers (NaN for a value that is not).
fn numbers(values: &[toml::Value]) -> Vec<f64> {
    values
        .iter()
        .map(|v| {
            v.as_float()
                .or(v.as_integer().map(|i| i as f64))
                .unwrap_or(f64::NAN)
        })
        .collect()
}

/// The columns of the sweep's `amplitude` and `phase` statistics, each once, in order.
pub fn rao_columns(specs: &[StatSpec]) -> Vec<String> {
    let mut cols: Vec<String> = Vec::new();
    for s in specs {
        if matches!(s.stat, Stat::Amplitude | Stat::Phase) && !cols.contains(&s.column) {
            cols.push(s.column.clone());
        }
    }
    cols
}

/// Periods of the frequency-domain curve between the sweep's first and last (plus the sweep's
/// own).
pub const RAO_CURVE_POINTS: usize = 200;

/// The RAO plot's PNG bytes (module docs) when the sweep varies `waves.period` alone and asks
/// for an amplitude or a phase. `fd`: the frequency-domain model of the sweep's case (its period
/// replaced by each of the curve's); `height` the case's wave height H. The time domain's values
/// are markers at the sweep's periods, the frequency domain's a line over [`RAO_CURVE_POINTS`]
/// periods. Err when a frequency-domain solve or the plot fails.
pub fn rao_png(
    sweep: &Sweep,
    fd: Option<&FrequencyDomain>,
    height: f64,
) -> Option<Result<Vec<u8>, String>> {
    let axis = rao_axis(sweep)?;
    let columns = rao_columns(&sweep.stats);
    if columns.is_empty() {
        return None;
    }
    Some(rao_plot(sweep, axis, fd, height, &columns))
}

fn rao_plot(
    sweep: &Sweep,
    axis: usize,
    fd: Option<&FrequencyDomain>,
    height: f64,
    columns: &[String],
) -> Result<Vec<u8>, String> {
    let periods: Vec<f64> = sweep
        .runs
        .iter()
        .map(|r| numbers(&sweep.axes[axis].values)[r.point[axis]])
        .collect();
    let (lo, hi) = periods
        .iter()
        .filter(|p| p.is_finite() && **p > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &p| {
            (a.min(p), b.max(p))
        });
    // the x values: the sweep's periods and, with a frequency-domain model, the curve's
    let mut x: Vec<f64> = periods.clone();
    if fd.is_some() && lo < hi {
        let n = RAO_CURVE_POINTS;
        x.extend((0..n).map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64));
    }
    x.sort_by(f64::total_cmp);
    x.dedup();
    let a = 0.5 * height;
    let td =
        |column: &str, stat: Stat, scale: f64| td_values(sweep, &periods, &x, column, stat, scale);
    let curve = |fd: &FrequencyDomain, column: &str, stat: Stat, scale: f64| {
        fd_curve(fd, &x, a, column, stat, scale)
    };
    let (mut amp, mut phase) = (Vec::new(), Vec::new());
    let (mut amp_pts, mut phase_pts) = (Vec::new(), Vec::new());
    for column in columns {
        // the curve first, the runs' markers over it
        if let Some(fd) = fd {
            amp.push((
                format!("{column}, frequency domain"),
                curve(fd, column, Stat::Amplitude, 1.0 / a)?,
            ));
            amp_pts.push(false);
            phase.push((
                format!("{column}, frequency domain"),
                curve(fd, column, Stat::Phase, 1.0)?,
            ));
            phase_pts.push(false);
        }
        if let Some(v) = td(column, Stat::Amplitude, 1.0 / a) {
            amp.push((format!("{column} / (H/2)"), v));
            amp_pts.push(true);
        }
        if let Some(v) = td(column, Stat::Phase, 1.0) {
            phase.push((format!("{column} phase"), v));
            phase_pts.push(true);
        }
    }
    let panels = [
        Panel {
            title: "RAO: response amplitude / wave amplitude",
            x_label: "wave period (s)",
            t: &x,
            series: &amp,
            points: &amp_pts,
        },
        Panel {
            title: "RAO phase (deg) relative to the wave elevation at the origin",
            x_label: "wave period (s)",
            t: &x,
            series: &phase,
            points: &phase_pts,
        },
    ];
    crate::plot::stacked_png_bytes(&panels)
}

/// A time-domain statistic (× `scale`) at the sweep's `periods` among the plot's `x`, NaN
/// elsewhere; None when the sweep does not take it.
fn td_values(
    sweep: &Sweep,
    periods: &[f64],
    x: &[f64],
    column: &str,
    stat: Stat,
    scale: f64,
) -> Option<Vec<f64>> {
    let k = sweep
        .stats
        .iter()
        .position(|s| s.column == column && s.stat == stat)?;
    Some(
        x.iter()
            .map(|xi| {
                periods
                    .iter()
                    .position(|p| p == xi)
                    .and_then(|i| sweep.runs[i].stats.as_ref().ok().map(|v| v[k] * scale))
                    .unwrap_or(f64::NAN)
            })
            .collect(),
    )
}

/// The frequency-domain statistic (× `scale`) in a regular wave of amplitude `a` at each
/// period of `x`.
fn fd_curve(
    fd: &FrequencyDomain,
    x: &[f64],
    a: f64,
    column: &str,
    stat: Stat,
    scale: f64,
) -> Result<Vec<f64>, String> {
    let spec = StatSpec {
        column: column.to_string(),
        stat,
    };
    x.iter()
        .map(|&t| {
            let wave = WaveComponent {
                omega: 2.0 * std::f64::consts::PI / t,
                amplitude: a,
                phase: 0.0,
                k: f64::NAN,
            };
            Ok(fd
                .statistic_in(&spec, &[wave])?
                .map_or(f64::NAN, |v| v * scale))
        })
        .collect()
}

/// A power matrix: mean power per (Hs, Tp) of one statistic.
#[derive(Clone, Debug)]
pub struct PowerMatrix {
    /// The statistic's column (`<pto>.power`).
    pub column: String,
    /// Significant heights (m), the rows.
    pub hs: Vec<f64>,
    /// Peak periods (s), the columns.
    pub tp: Vec<f64>,
    /// Mean power (W), `power[i][j]` at (`hs[i]`, `tp[j]`); NaN where the run failed.
    pub power: Vec<Vec<f64>>,
}

/// True for the axis key of the case's `[waves] Hs` (`name` = "hs") or `Tp` ("tp").
fn is_key(key: &str, name: &str) -> bool {
    key.strip_prefix("waves.")
        .is_some_and(|k| k.eq_ignore_ascii_case(name))
}

/// The power matrices of a sweep whose varied axes are `waves.Hs` and `waves.Tp` (either order;
/// other axes of one value allowed), one per `<column>.power:mean` statistic; empty otherwise.
pub fn power_matrices(sweep: &Sweep) -> Vec<PowerMatrix> {
    let ax = &sweep.axes;
    let (ih, it) = match varied(sweep)[..] {
        [a, b] if is_key(&ax[a].key, "hs") && is_key(&ax[b].key, "tp") => (a, b),
        [a, b] if is_key(&ax[a].key, "tp") && is_key(&ax[b].key, "hs") => (b, a),
        _ => return Vec::new(),
    };
    let (hs, tp) = (numbers(&ax[ih].values), numbers(&ax[it].values));
    sweep
        .stats
        .iter()
        .enumerate()
        .filter(|(_, s)| s.stat == Stat::Mean && s.column.ends_with(".power"))
        .map(|(k, s)| {
            let mut power = vec![vec![f64::NAN; tp.len()]; hs.len()];
            for r in &sweep.runs {
                power[r.point[ih]][r.point[it]] = r.stats.as_ref().map_or(f64::NAN, |x| x[k]);
            }
            PowerMatrix {
                column: s.column.clone(),
                hs: hs.clone(),
                tp: tp.clone(),
                power,
            }
        })
        .collect()
}

/// The heat map PNG of a power matrix (kW in the cells); `aep`: the annual energy line of the
/// title, when a scatter diagram is given.
pub fn power_matrix_png(m: &PowerMatrix, aep: Option<&str>) -> Result<Vec<u8>, String> {
    let kw: Vec<Vec<f64>> = m
        .power
        .iter()
        .map(|r| r.iter().map(|p| p / 1e3).collect())
        .collect();
    let title = format!("power matrix: mean {} (kW)", m.column);
    crate::plot::heatmap::heatmap_png(
        &crate::plot::heatmap::Labels {
            title: &title,
            subtitle: aep.unwrap_or(""),
            x: "peak period Tp (s)",
            y: "Hs (m)",
            unit: "kW",
        },
        &m.tp,
        &m.hs,
        &kw,
        |v| {
            if v.abs() >= 100.0 {
                format!("{v:.0}")
            } else {
                format!("{v:.1}")
            }
        },
    )
}
