//! Buoyancy of a submerged line: the weight of the displaced water, per unit unstretched length
//!
//!   f_b = ρ g A ẑ,   A = π d²/4  (d the volume-equivalent diameter),
//!
//! on the part of the line below the instantaneous free surface η(x, y, t) (zero above it).
//! With the line's own weight in air −m g ẑ ([`super::cable`]) this gives the submerged weight
//! w = (m − ρA) g of the catenary equations. Constant where the line is submerged, so it has no
//! Jacobian.

use std::f64::consts::PI;

/// The buoyancy per unit length (N/m, upward) of a line of diameter `d` in water of density
/// `rho` under gravity `g`, at a point `z_below_surface` = η − z (> 0 submerged).
#[inline]
pub fn buoyancy_per_length(rho: f64, g: f64, d: f64, z_below_surface: f64) -> f64 {
    if z_below_surface > 0.0 {
        rho * g * PI * d * d / 4.0
    } else {
        0.0
    }
}
