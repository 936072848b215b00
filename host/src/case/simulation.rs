//! `[simulation]`: the run's duration and step, the generalized-α integrator's and Newton's
//! settings, and gravity.

use serde::Deserialize;

use super::checks::{non_negative, positive};

/// `[simulation]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated time (s), required.
    pub duration: f64,
    /// Time step (s), required.
    pub dt: f64,
    /// Spectral radius at infinite frequency of the generalized-α integrator, 0 ≤ ρ∞ ≤ 1
    /// (1 = no numerical dissipation). Default 0.9.
    #[serde(default = "default_rho_inf")]
    pub rho_inf: f64,
    /// Newton tolerance on the scaled residual. Default 1e-10.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Newton iteration limit per step. Default 20.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Gravitational acceleration (m/s²). Default: the BEM file's g, else 9.81.
    pub gravity: Option<f64>,
}

/// Default of `[simulation] rho_inf`: 0.9.
pub fn default_rho_inf() -> f64 {
    0.9
}
/// Default of `[simulation] tolerance`: 1e-10.
pub fn default_tolerance() -> f64 {
    1e-10
}
/// Default of `[simulation] max_iterations`: 20.
pub fn default_max_iterations() -> usize {
    20
}

/// Checks `[simulation]`: duration, dt finite > 0, dt ≤ duration; 0 ≤ rho_inf ≤ 1;
/// tolerance > 0; max_iterations ≥ 1; gravity finite ≥ 0.
pub(super) fn check(s: &Simulation) -> Result<(), String> {
    positive("[simulation] duration", s.duration)?;
    positive("[simulation] dt", s.dt)?;
    if s.dt > s.duration {
        return Err(format!(
            "[simulation] dt = {} is larger than duration = {}",
            s.dt, s.duration
        ));
    }
    if !(s.rho_inf >= 0.0 && s.rho_inf <= 1.0) {
        return Err(format!(
            "[simulation] rho_inf = {}: must be in [0, 1]",
            s.rho_inf
        ));
    }
    positive("[simulation] tolerance", s.tolerance)?;
    if s.max_iterations == 0 {
        return Err("[simulation] max_iterations = 0: must be ≥ 1".into());
    }
    if let Some(g) = s.gravity {
        non_negative("[simulation] gravity", g)?;
    }
    Ok(())
}
