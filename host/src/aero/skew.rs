//! The skewed-wake correction of Pitt & Peters (AeroDyn's `SkewMod = 2`, the IEA 15 MW deck's):
//! in a wind that meets the rotor at an angle γ to its shaft axis (yaw, shaft tilt, platform
//! pitch), the wake leans downwind and the induction is larger on the side it leans toward,
//!
//!   a_s = a [1 + K (r/R) tan(χ/2) cos ψ′],   χ = (0.6 a + 1) γ,   K = 15π/32,
//!
//! with ψ′ the blade's azimuth from the in-plane direction of the wind at the hub
//! (cos ψ′ = e_r · ŵ, ŵ the unit in-plane part of the wind relative to the hub) and r/R the
//! section's radius over the tip radius. The section's loads then follow from a_s (a′ kept).
//! Averaged over the azimuth the correction cancels to first order; it moves load between the
//! sides of the rotor.

use nalgebra::Vector3;
use std::f64::consts::PI;

/// Pitt & Peters' K = 15π/32 (AeroDyn's `SkewModFactor` default).
pub const PITT_PETERS: f64 = 15.0 * PI / 32.0;

/// The inflow's skew at the hub (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Skew {
    /// γ (rad), the angle between the shaft axis and the wind relative to the hub.
    pub gamma: f64,
    /// ŵ, the unit in-plane direction of that wind.
    pub toward: Vector3<f64>,
}

impl Skew {
    /// The skew of the relative wind `wind` at a hub with shaft axis `n` (unit); None when the
    /// wind is along the axis (γ below 1e-6 rad) or does not blow downwind through the rotor.
    pub fn of(wind: &Vector3<f64>, n: &Vector3<f64>) -> Option<Skew> {
        let axial = wind.dot(n);
        let in_plane = wind - n * axial;
        let s = in_plane.norm();
        let gamma = s.atan2(axial);
        (axial > 0.0 && gamma > 1e-6).then(|| Skew {
            gamma,
            toward: in_plane / s,
        })
    }

    /// a_s of the module docs for the axial induction `a` of a section at radius ratio r/R on
    /// the blade whose radial direction is `er`.
    pub fn corrected(&self, a: f64, r_over_r: f64, er: &Vector3<f64>) -> f64 {
        let chi = (0.6 * a + 1.0) * self.gamma;
        a * (1.0 + PITT_PETERS * r_over_r * (0.5 * chi).tan() * er.dot(&self.toward))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No skew along the axis; a tilted shaft in a horizontal wind is skewed by its tilt, toward
    /// the wind's in-plane part; the correction raises the induction on that side, lowers it on
    /// the other by the same amount, and leaves a blade across it alone.
    #[test]
    fn test_skew_pitt_peters() {
        let n = Vector3::x();
        assert!(Skew::of(&Vector3::new(10.0, 0.0, 0.0), &n).is_none());
        let tilt = 6f64.to_radians();
        let nt = Vector3::new(tilt.cos(), 0.0, -tilt.sin());
        let s = Skew::of(&Vector3::new(10.0, 0.0, 0.0), &nt).unwrap();
        assert!((s.gamma - tilt).abs() < 1e-12);
        let up = Vector3::new(tilt.sin(), 0.0, tilt.cos());
        assert!((s.toward - up).norm() < 1e-12, "{:?}", s.toward);
        let a = 0.3;
        let k = PITT_PETERS * 0.8 * (0.5 * (0.6 * a + 1.0) * tilt).tan();
        assert!((s.corrected(a, 0.8, &up) - a * (1.0 + k)).abs() < 1e-15);
        assert!((s.corrected(a, 0.8, &-up) - a * (1.0 - k)).abs() < 1e-15);
        assert!((s.corrected(a, 0.8, &Vector3::y()) - a).abs() < 1e-15);
    }
}
