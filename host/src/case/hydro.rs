//! `[hydro]`: the BEM coefficient file, the coupling (direct or an imported FMU) and the
//! radiation force's options.

use serde::Deserialize;
use std::path::PathBuf;

use super::checks::positive;
use super::{BodySpec, LoadedCase};

/// `[hydro]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Hydro {
    /// BEM coefficient file, relative to the case file.
    pub bem: PathBuf,
    /// "direct" (in-process library, default) or "fmu" (import a packaged .fmu).
    #[serde(default)]
    pub coupling: Coupling,
    /// For `coupling = "fmu"`: the .fmu to import, relative to the case file. Default: one is
    /// packaged from `bem` into the output folder.
    pub fmu: Option<PathBuf>,
    /// Radiation IRF duration (s) to recompute K(t) from B(ω). Default: the file's IRF.
    pub irf_duration: Option<f64>,
    /// Radiation IRF step (s) to recompute K(t) from B(ω). Default: the file's IRF; when the file
    /// has none, K(t) is computed at the simulation step `dt`. When K(t) is recomputed, its
    /// length is `irf_duration`, else the file's IRF length, else 20 s.
    pub irf_dt: Option<f64>,
    /// Radiation force: "convolution" (eq. 10, default) or "state_space" (fitted modal
    /// realization, R² ≥ 0.995 per kernel; `coupling = "direct"` only).
    #[serde(default)]
    pub radiation: RadiationChoice,
    /// Hydrodynamic interaction between the bodies in the radiation force: true (default) keeps
    /// the file's off-diagonal body blocks of A(ω), A∞, B(ω) and K(t); false zeroes them, as
    /// WEC-Sim runs by default (`simu.b2b = 0`; [`hydrofmu::bem::BemData::without_body_interaction`]).
    /// The excitation is the file's either way.
    #[serde(default = "default_body_to_body")]
    pub body_to_body: bool,
}

/// `[hydro] body_to_body` default: the interaction the BEM file holds is kept.
fn default_body_to_body() -> bool {
    true
}

/// `[hydro] radiation`: how the radiation memory force is computed.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RadiationChoice {
    /// "convolution": the convolution of K(t) with the velocity history (eq. 10). Default.
    #[default]
    Convolution,
    /// "state_space": a fitted modal state-space realization of K(t).
    StateSpace,
}

/// `[hydro] coupling`: where the hydrodynamic loads are computed.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// "direct": the in-process library. Default.
    #[default]
    Direct,
    /// "fmu": an imported FMU (packaged from `bem` unless `fmu` names one).
    Fmu,
}

/// Checks `[hydro]`: required when a body has `bem_body`; `bem` (and `fmu`) must exist;
/// irf_duration, irf_dt > 0 with irf_dt ≤ irf_duration.
pub(super) fn check(case: &LoadedCase) -> Result<(), String> {
    let c = &case.case;
    let hydro_bodies: Vec<&BodySpec> = c.bodies.iter().filter(|b| b.bem_body.is_some()).collect();
    match &c.hydro {
        None => {
            if let Some(b) = hydro_bodies.first() {
                return Err(format!(
                    "[[bodies]] \"{}\" has bem_body = {} but the case has no [hydro] table (add \
                     [hydro] bem = \"file.h5\")",
                    b.name,
                    b.bem_body.unwrap()
                ));
            }
        }
        Some(h) => {
            case.check_file("[hydro] bem", &h.bem)?;
            if let Some(f) = &h.fmu {
                case.check_file("[hydro] fmu", f)?;
            }
            if let Some(d) = h.irf_duration {
                positive("[hydro] irf_duration", d)?;
            }
            if let Some(d) = h.irf_dt {
                positive("[hydro] irf_dt", d)?;
            }
            if let (Some(d), Some(dt)) = (h.irf_duration, h.irf_dt) {
                if dt > d {
                    return Err(format!(
                        "[hydro] irf_dt = {dt} is larger than irf_duration = {d}"
                    ));
                }
            }
        }
    }
    Ok(())
}
