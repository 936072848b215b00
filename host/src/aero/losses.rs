//! Prandtl's tip and hub losses: the factor F = F_tip F_hub by which the momentum balance of an
//! annulus is reduced for a rotor of B blades (Glauert's form, as AeroDyn's and CCBlade's):
//!
//! ```text
//! F_tip = (2/π) acos(exp(−B (R − r) / (2 r |sin φ|))),
//! F_hub = (2/π) acos(exp(−B (r − R_hub) / (2 R_hub |sin φ|)))
//! ```
//!
//! with r the section's radius, R the tip radius, R_hub the hub radius and φ the inflow angle.

use std::f64::consts::PI;

/// F_tip (`tip` true) times F_hub (`hub` true) at radius r and inflow angle φ; 1 without losses.
pub fn prandtl(b: f64, r: f64, r_tip: f64, r_hub: f64, phi: f64, tip: bool, hub: bool) -> f64 {
    let s = phi.sin().abs();
    let mut f = 1.0;
    if tip {
        f *= 2.0 / PI * (-(b / 2.0) * (r_tip - r) / (r * s)).exp().acos();
    }
    if hub {
        f *= 2.0 / PI * (-(b / 2.0) * (r - r_hub) / (r_hub * s)).exp().acos();
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Zero at the tip and the hub, → 1 far from both, and the tip factor's closed value at
    /// mid-span.
    #[test]
    fn test_aero_prandtl_losses() {
        let phi = 0.1f64;
        assert!(prandtl(3.0, 60.0, 60.0, 2.0, phi, true, false).abs() < 1e-12);
        assert!(prandtl(3.0, 2.0, 60.0, 2.0, phi, false, true).abs() < 1e-12);
        assert!((prandtl(3.0, 10.0, 60.0, 2.0, 0.1, true, true) - 1.0).abs() < 1e-12);
        let f = prandtl(3.0, 50.0, 60.0, 2.0, phi, true, false);
        let expect = 2.0 / PI * (-(1.5 * 10.0 / (50.0 * phi.sin()))).exp().acos();
        assert!((f - expect).abs() < 1e-15);
    }
}
