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
    /// Newton iteration limit per step, 1 to [`MAX_ITERATIONS`]. Default 20.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Gravitational acceleration (m/s²). Default: the BEM file's g, else 9.81.
    pub gravity: Option<f64>,
}

/// Largest `[simulation] max_iterations`: 1000 (a step that has not converged in 1000 Newton
/// iterations will not; with more, one step of a stiff case could run for hours).
pub const MAX_ITERATIONS: usize = 1000;
/// Smallest `[simulation] tolerance`: 1e-15, about f64's resolution of a scaled residual (a
/// smaller one can never be met, and every step would run to `max_iterations` and fail).
pub const MIN_TOLERANCE: f64 = 1e-15;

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
/// tolerance ≥ [`MIN_TOLERANCE`]; 1 ≤ max_iterations ≤ [`MAX_ITERATIONS`]; gravity finite
/// ≥ 0.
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
    if s.tolerance < MIN_TOLERANCE {
        return Err(format!(
            "[simulation] tolerance = {:e}: must be at least {MIN_TOLERANCE:e} (a scaled residual \
             below that is under f64's resolution and can never be met)",
            s.tolerance
        ));
    }
    if s.max_iterations == 0 {
        return Err("[simulation] max_iterations = 0: must be ≥ 1".into());
    }
    if s.max_iterations > MAX_ITERATIONS {
        return Err(format!(
            "[simulation] max_iterations = {}: must be at most {MAX_ITERATIONS}",
            s.max_iterations
        ));
    }
    if let Some(g) = s.gravity {
        non_negative("[simulation] gravity", g)?;
    }
    Ok(())
}
