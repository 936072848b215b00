//! The start-up ramp that brings the waves (and the excitation force) in smoothly.

use super::WaveError;
use std::f64::consts::PI;

/// WEC-Sim's cosine ramp over the first `duration` seconds (case file / FMU parameter
/// `wave.ramp`). Default: `duration = 0` (no ramp, factor 1 at every t).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ramp {
    /// Ramp duration T_r, s; finite and ≥ 0. 0 = no ramp.
    pub duration: f64,
}

impl Ramp {
    /// A ramp of duration `duration` seconds (validated by [`super::WaveField::new`]).
    pub fn new(duration: f64) -> Ramp {
        Ramp { duration }
    }

    /// No ramp (factor 1 for every t) — the default.
    pub fn none() -> Ramp {
        Ramp { duration: 0.0 }
    }

    /// `wave.ramp` must be finite and ≥ 0.
    pub fn validate(&self) -> Result<(), WaveError> {
        if self.duration.is_finite() && self.duration >= 0.0 {
            Ok(())
        } else {
            Err(WaveError::InvalidParameter {
                name: "wave.ramp",
                expected: "finite and >= 0 (s)",
                value: self.duration,
            })
        }
    }

    /// Ramp factor r(t) (WEC-Sim, `waveClass` ramp):
    ///
    /// ```text
    /// r(t) = 0                              t < 0
    /// r(t) = ½ (1 + cos(π + π t / T_r))     0 ≤ t < T_r
    /// r(t) = 1                              t ≥ T_r
    /// ```
    ///
    /// so r(0) = 0, r(T_r/2) = ½, r(T_r) = 1 with zero slope at both ends. T_r = 0: r ≡ 1
    /// (also for t < 0).
    #[inline]
    pub fn factor(&self, t: f64) -> f64 {
        let tr = self.duration;
        if tr <= 0.0 || t >= tr {
            1.0
        } else if t < 0.0 {
            0.0
        } else {
            0.5 * (1.0 + (PI + PI * t / tr).cos())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_waves_ramp_values() {
        // WEC-Sim ramp: 0 at 0, ½ at T/2, 1 at T and after, 0 before 0; monotone in between
        // with zero slope at the ends (the cos form). Tolerances: a few ε of cos.
        let r = Ramp::new(60.0);
        assert!(r.validate().is_ok());
        assert!(r.factor(0.0).abs() < 1e-15);
        assert!((r.factor(30.0) - 0.5).abs() < 1e-15);
        assert_eq!(r.factor(60.0), 1.0);
        assert_eq!(r.factor(600.0), 1.0);
        assert_eq!(r.factor(-1.0), 0.0);
        assert!((r.factor(15.0) - 0.5 * (1.0 - (PI / 4.0).cos())).abs() < 1e-15);
        let mut prev = 0.0;
        for i in 1..=600 {
            let f = r.factor(0.1 * i as f64);
            assert!(f >= prev, "ramp must be non-decreasing");
            prev = f;
        }
        // Zero slope at the start: r(δ) ≈ (π δ / 2 T)², i.e. second order in δ.
        let d = 1e-3;
        assert!((r.factor(d) / (PI * d / 120.0).powi(2) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn test_waves_ramp_none() {
        // Duration 0 = no ramp: factor 1 everywhere, including before t = 0.
        let r = Ramp::none();
        assert_eq!(r, Ramp::default());
        for &t in &[-10.0, 0.0, 1e-9, 5.0] {
            assert_eq!(r.factor(t), 1.0);
        }
        assert!(Ramp::new(-1.0).validate().is_err());
        assert!(Ramp::new(f64::NAN).validate().is_err());
    }
}
