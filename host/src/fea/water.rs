//! The water the lines are in: density, depth, the wave field (the same one the hydrodynamics
//! use, so η and the particle kinematics agree with the excitation) and the stretching rule above
//! the mean level.

use hydrofmu::waves::{Kinematics, Stretching, WaveField};
use std::sync::Arc;

/// Water properties and waves for line loads.
#[derive(Clone, Debug)]
pub struct Water {
    /// Density ρ (kg/m³).
    pub rho: f64,
    /// Water depth (m); `None` = infinite (no seabed).
    pub depth: Option<f64>,
    /// The wave field; `None` = still water.
    pub waves: Option<Arc<WaveField>>,
    /// Kinematics above the mean level (default: none, HydroDyn's `WaveStMod = 0`).
    pub stretching: Stretching,
}

impl Water {
    /// Still water of density `rho` and depth `depth`.
    pub fn still(rho: f64, depth: Option<f64>) -> Water {
        Water {
            rho,
            depth,
            waves: None,
            stretching: Stretching::None,
        }
    }

    /// Free-surface elevation η at (x, y) and t (m); 0 in still water or in a static solve.
    #[inline]
    pub fn elevation(&self, x: f64, y: f64, t: f64, statics: bool) -> f64 {
        match (&self.waves, statics) {
            (Some(w), false) => w.elevation(x, y, t),
            _ => 0.0,
        }
    }

    /// True when a point at height `z` is under the surface whatever the wave (below the wave
    /// field's bound of |η|; in still water or a static solve: below 0).
    #[inline]
    pub fn surely_submerged(&self, z: f64, statics: bool) -> bool {
        match (&self.waves, statics) {
            (Some(w), false) => z < -w.elevation_bound(),
            _ => z < 0.0,
        }
    }

    /// Water velocity and acceleration at a point (zero in still water or a static solve).
    #[inline]
    pub fn kinematics(&self, p: [f64; 3], t: f64, statics: bool) -> Kinematics {
        match (&self.waves, statics) {
            (Some(w), false) => w.kinematics(p[0], p[1], p[2], t, self.stretching),
            _ => Kinematics::default(),
        }
    }
}
