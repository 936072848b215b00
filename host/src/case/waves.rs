//! `[waves]`: still water, regular or irregular waves, or a measured elevation record.

use serde::Deserialize;
use std::path::PathBuf;

use super::checks::{non_negative, positive};
use super::LoadedCase;

/// `[waves]`. Defaults: still water.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Waves {
    /// `type`: "still", "regular", "irregular" or "elevation". Default "still".
    #[serde(rename = "type", default)]
    pub kind: WaveKind,
    /// Regular: wave height H (m).
    pub height: Option<f64>,
    /// Regular: period (s).
    pub period: Option<f64>,
    /// Irregular: significant wave height (m).
    #[serde(rename = "Hs")]
    pub hs: Option<f64>,
    /// Irregular: peak period (s).
    #[serde(rename = "Tp")]
    pub tp: Option<f64>,
    /// Irregular: "PM" (default) or "JONSWAP".
    pub spectrum: Option<SpectrumName>,
    /// JONSWAP γ. Default 3.3.
    pub gamma: Option<f64>,
    /// Irregular: phase seed. Default 1.
    pub seed: Option<u64>,
    /// Wave direction (deg, toward +x at 0). Default 0.
    pub direction: Option<f64>,
    /// Ramp duration (s). Default 0 (none).
    pub ramp: Option<f64>,
    /// Elevation: the file with `t eta` (or `t : eta`) lines, relative to the case file.
    pub file: Option<PathBuf>,
    /// Irregular: number of components. Default 1000.
    pub n_frequencies: Option<usize>,
    /// Irregular: lowest component frequency (rad/s). Default 2π·0.001.
    pub omega_min: Option<f64>,
    /// Irregular: highest component frequency (rad/s). Default 2π·1.
    pub omega_max: Option<f64>,
}

/// `[waves] type`.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum WaveKind {
    /// "still": no waves. Default.
    #[default]
    Still,
    /// "regular": Airy waves of `height` and `period`.
    Regular,
    /// "irregular": a spectrum of `Hs`, `Tp` in `n_frequencies` components.
    Irregular,
    /// "elevation": a measured elevation record (`file`).
    Elevation,
}

/// `[waves] spectrum`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum SpectrumName {
    /// "PM" (also "pm", "PiersonMoskowitz"): Pierson–Moskowitz. Default.
    #[serde(alias = "pm", alias = "PiersonMoskowitz")]
    PM,
    /// "JONSWAP" (also "jonswap", "Jonswap"), with peak enhancement `gamma`.
    #[serde(alias = "jonswap", alias = "Jonswap")]
    JONSWAP,
}

/// Checks `[waves]`: regular needs height, period > 0; irregular needs Hs, Tp > 0; elevation
/// needs an existing `file`; gamma > 0; ramp ≥ 0; n_frequencies ≥ 1; 0 < omega_min < omega_max.
pub(super) fn check(case: &LoadedCase) -> Result<(), String> {
    let w = &case.case.waves;
    let need = |key: &str, v: Option<f64>| -> Result<(), String> {
        let kind = format!("{:?}", w.kind).to_lowercase();
        match v {
            None => Err(format!("[waves] type = \"{kind}\" needs `{key}`")),
            Some(v) => positive(&format!("[waves] {key}"), v),
        }
    };
    match w.kind {
        WaveKind::Still => {}
        WaveKind::Regular => {
            need("height", w.height)?;
            need("period", w.period)?;
        }
        WaveKind::Irregular => {
            need("Hs", w.hs)?;
            need("Tp", w.tp)?;
        }
        WaveKind::Elevation => match &w.file {
            None => {
                return Err(
                    "[waves] type = \"elevation\" needs `file` (the elevation time series)".into(),
                )
            }
            Some(f) => case.check_file("[waves] file", f)?,
        },
    }
    if let Some(g) = w.gamma {
        positive("[waves] gamma", g)?;
    }
    if let Some(d) = w.direction {
        if !d.is_finite() {
            return Err(format!("[waves] direction = {d}: must be finite"));
        }
    }
    if let Some(r) = w.ramp {
        non_negative("[waves] ramp", r)?;
    }
    if w.n_frequencies == Some(0) {
        return Err("[waves] n_frequencies = 0: must be ≥ 1".into());
    }
    if let Some(v) = w.omega_min {
        positive("[waves] omega_min", v)?;
    }
    if let Some(v) = w.omega_max {
        positive("[waves] omega_max", v)?;
    }
    let (lo, hi) = (
        w.omega_min.unwrap_or(2.0 * std::f64::consts::PI * 0.001),
        w.omega_max.unwrap_or(2.0 * std::f64::consts::PI),
    );
    if lo >= hi {
        return Err(format!(
            "[waves] omega_min = {lo} must be smaller than omega_max = {hi}"
        ));
    }
    Ok(())
}
