//! The free wind of a run: a uniform direction (+x, the waves' direction 0), a hub-height speed
//! that is steady or steps in time, and a power-law shear profile
//!
//!   U(z, t) = U_ref(t) (z / z_ref)^α   (z > 0, height above the mean sea level or the ground;
//!   0 at and below it),
//!
//! with U_ref(t) = `speeds[k]` for `times[k]` ≤ t < `times[k+1]` (`[wind] type = "steps"`;
//! before `times[0]` the first speed). No turbulence, no tower shadow (AeroDyn's TwrPotent,
//! TwrShadow are not modelled).

use nalgebra::Vector3;

/// The hub-height speed against time.
#[derive(Clone, Debug, PartialEq)]
pub enum WindHistory {
    /// A constant speed U_ref (m/s; `[wind] type = "steady"`).
    Steady(f64),
    /// (times, speeds), times increasing.
    Steps(Vec<f64>, Vec<f64>),
}

/// The wind field (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Wind {
    /// The speed U_ref(t) at the reference height against time.
    pub history: WindHistory,
    /// z_ref (m) and α.
    pub reference_height: f64,
    /// The power-law shear exponent α (dimensionless; 0: uniform in height, also below the
    /// surface).
    pub shear: f64,
}

impl Wind {
    /// U_ref(t) (m/s).
    pub fn reference_speed(&self, t: f64) -> f64 {
        match &self.history {
            WindHistory::Steady(u) => *u,
            WindHistory::Steps(times, speeds) => {
                let k = times.partition_point(|&x| x <= t);
                speeds[k.saturating_sub(1)]
            }
        }
    }

    /// The wind velocity at the world point p at time t (module docs).
    pub fn at(&self, t: f64, p: &Vector3<f64>) -> Vector3<f64> {
        let u = self.reference_speed(t);
        let u = if self.shear == 0.0 {
            u
        } else if p.z > 0.0 {
            u * (p.z / self.reference_height).powf(self.shear)
        } else {
            0.0
        };
        Vector3::new(u, 0.0, 0.0)
    }
}
