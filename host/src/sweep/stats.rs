//! Statistics of one run's time series for a sweep table: `--stat COLUMN:STAT`.
//!
//! Every statistic is taken over the window t ≥ t₀ = ramp + transient (the case's wave ramp
//! plus the sweep's `--transient`, default [`DEFAULT_TRANSIENT`]), on the recorded rows:
//! - `mean`, `std` (population, about the mean), `max`, `min`;
//! - `significant` = 4σ (the significant height of a Gaussian record, 4·std);
//! - `amplitude` and `phase` at the regular wave's frequency ω = 2π/T: the least-squares fit
//!   y(t) ≈ c + a cos ωt + b sin ωt over the window, amplitude √(a² + b²) and phase φ of
//!   y ≈ c + A cos(ωt + φ), φ = atan2(−b, a) in degrees, relative to cos ωt — the regular
//!   wave's elevation at the origin (phase 0), so φ is the response's lead on η(0, t).
//!   Only for regular waves (else the statistic is refused).
//!
//! `mean` of a `<pto>.power` column is the mean absorbed power.

/// Transient skipped after the wave ramp when `--transient` is not given (s).
pub const DEFAULT_TRANSIENT: f64 = 50.0;

/// One statistic of a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stat {
    /// Mean over the window.
    Mean,
    /// Standard deviation about the mean.
    Std,
    /// Largest value.
    Max,
    /// Smallest value.
    Min,
    /// 4σ.
    Significant,
    /// Amplitude at the wave frequency (least squares).
    Amplitude,
    /// Phase at the wave frequency (degrees, relative to cos ωt).
    Phase,
}

/// The names `--stat` accepts, in the order of [`Stat`].
pub const NAMES: [&str; 7] = [
    "mean",
    "std",
    "max",
    "min",
    "significant",
    "amplitude",
    "phase",
];

impl Stat {
    /// The statistic called `name` ([`NAMES`]).
    pub fn parse(name: &str) -> Option<Self> {
        use Stat::*;
        [Mean, Std, Max, Min, Significant, Amplitude, Phase]
            .into_iter()
            .zip(NAMES)
            .find(|(_, n)| *n == name)
            .map(|(s, _)| s)
    }
    /// Its name in [`NAMES`].
    pub fn name(self) -> &'static str {
        NAMES[self as usize]
    }
    /// True for the statistics that need the wave frequency.
    pub fn harmonic(self) -> bool {
        matches!(self, Stat::Amplitude | Stat::Phase)
    }
}

/// A `--stat COLUMN:STAT` request.
#[derive(Clone, Debug, PartialEq)]
pub struct StatSpec {
    /// The output column (`sphere.z`, `pto.power`, …).
    pub column: String,
    /// The statistic.
    pub stat: Stat,
}

/// Parses `--stat COLUMN:STAT` (the column may itself hold no `:`).
pub fn parse_stat(arg: &str) -> Result<StatSpec, String> {
    let (column, stat) = arg.rsplit_once(':').ok_or_else(|| {
        format!(
            "--stat {arg:?}: expected COLUMN:STAT, STAT one of {}",
            NAMES.join(", ")
        )
    })?;
    let stat = Stat::parse(stat.trim()).ok_or_else(|| {
        format!(
            "--stat {arg:?}: unknown statistic {stat:?}; expected one of {}",
            NAMES.join(", ")
        )
    })?;
    if column.trim().is_empty() {
        return Err(format!("--stat {arg:?}: no column"));
    }
    Ok(StatSpec {
        column: column.trim().to_string(),
        stat,
    })
}

/// The statistic of `y` (sampled at `t`) over t ≥ `t0`; `omega` (rad/s) for the harmonic ones.
/// Errors when the window holds fewer than 3 samples.
pub fn compute(
    stat: Stat,
    t: &[f64],
    y: &[f64],
    t0: f64,
    omega: Option<f64>,
) -> Result<f64, String> {
    let w: Vec<(f64, f64)> = t
        .iter()
        .zip(y)
        .filter(|(t, _)| **t >= t0)
        .map(|(a, b)| (*a, *b))
        .collect();
    if w.len() < 3 {
        return Err(format!(
            "{} of the window t ≥ {t0} s holds {} samples: the run ends before the ramp and \
             transient are over",
            stat.name(),
            w.len()
        ));
    }
    let n = w.len() as f64;
    let mean = w.iter().map(|p| p.1).sum::<f64>() / n;
    let std = (w.iter().map(|p| (p.1 - mean).powi(2)).sum::<f64>() / n).sqrt();
    Ok(match stat {
        Stat::Mean => mean,
        Stat::Std => std,
        Stat::Max => w.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
        Stat::Min => w.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
        Stat::Significant => 4.0 * std,
        Stat::Amplitude | Stat::Phase => {
            let omega = omega.ok_or_else(|| {
                format!(
                    "{} needs regular waves (a single wave frequency)",
                    stat.name()
                )
            })?;
            let (a, b) = harmonic_fit(&w, omega);
            if stat == Stat::Amplitude {
                a.hypot(b)
            } else {
                (-b).atan2(a).to_degrees()
            }
        }
    })
}

/// Least squares of y ≈ c + a cos ωt + b sin ωt over the samples `w` = (t, y): the 3 × 3 normal
/// equations, solved by Cramer's rule (well conditioned over whole periods); returns (a, b).
fn harmonic_fit(w: &[(f64, f64)], omega: f64) -> (f64, f64) {
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for &(t, y) in w {
        let f = [1.0, (omega * t).cos(), (omega * t).sin()];
        for i in 0..3 {
            r[i] += f[i] * y;
            for j in 0..3 {
                m[i][j] += f[i] * f[j];
            }
        }
    }
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let col = |k: usize| {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = r[i];
        }
        det(&mk) / d
    };
    (col(1), col(2))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y = 1 + 2 cos(ωt + 30°): mean 1, amplitude 2, phase 30°, std 2/√2, 4σ, max 3, min −1
    /// (whole periods; the extrema to the sampling), and the window drops the early samples.
    #[test]
    fn test_stats_of_a_known_signal() {
        let omega = 2.0 * std::f64::consts::PI / 4.0;
        let t: Vec<f64> = (0..=8000).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 40.0 {
                    1e6 // the transient: outside the window
                } else {
                    1.0 + 2.0 * (omega * t + 30f64.to_radians()).cos()
                }
            })
            .collect();
        let s = |k: Stat| compute(k, &t, &y, 40.0, Some(omega)).unwrap();
        assert!((s(Stat::Mean) - 1.0).abs() < 1e-3);
        assert!((s(Stat::Amplitude) - 2.0).abs() < 1e-9);
        assert!((s(Stat::Phase) - 30.0).abs() < 1e-7);
        assert!((s(Stat::Std) - 2.0 / 2f64.sqrt()).abs() < 1e-3);
        assert!((s(Stat::Significant) - 4.0 * s(Stat::Std)).abs() < 1e-12);
        // the extrema fall between samples (t = 4k − 1/3 s): 2(1 − cos(ω·0.01/3)) ≈ 2.7e-5 short
        assert!((s(Stat::Max) - 3.0).abs() < 1e-4 && (s(Stat::Min) + 1.0).abs() < 1e-4);
        let e = compute(Stat::Phase, &t, &y, 40.0, None).unwrap_err();
        assert!(e.contains("regular waves"), "{e}");
        let e = compute(Stat::Mean, &t, &y, 1e4, None).unwrap_err();
        assert!(e.contains("0 samples"), "{e}");
        assert!(parse_stat("sphere.z:amp")
            .unwrap_err()
            .contains("amplitude"));
        assert_eq!(parse_stat("pto.power:mean").unwrap().stat, Stat::Mean);
    }
}
