//! Regular (monochromatic, Airy) waves.

use super::{check_positive, wavenumber, WaveComponent, WaveError};
use std::f64::consts::PI;

/// The single component of a regular wave of height H (m) and period T (s):
///
/// ```text
/// η(x, y, t) = r(t) · (H/2) cos(ω t − k (x cos β + y sin β)),
/// ω = 2π/T,   ω² = g k tanh(k h)
/// ```
///
/// a = H/2, φ = 0: a crest passes the origin at t = 0. Validates `wave.height` and
/// `wave.period` (finite and > 0).
pub fn component(
    height: f64,
    period: f64,
    depth: Option<f64>,
    g: f64,
) -> Result<WaveComponent, WaveError> {
    check_positive("wave.height", height)?;
    check_positive("wave.period", period)?;
    let omega = 2.0 * PI / period;
    Ok(WaveComponent {
        omega,
        amplitude: 0.5 * height,
        phase: 0.0,
        k: wavenumber(omega, depth, g),
    })
}

#[cfg(test)]
mod tests {
    use super::super::{Ramp, WaveField, WaveSpec};
    use super::*;

    const G: f64 = 9.81;

    #[test]
    fn test_waves_regular_quarter_wavelength_lags_quarter_period() {
        // Airy wave travelling toward +x: η(λ/4, t) = η(0, t − T/4) (the crest reaches
        // x = λ/4 a quarter period later), λ = 2π/k from the dispersion relation. Depth 10.9 m
        // (OSWEC) and infinite. Tolerance: rounding of a cos of arguments up to ~100 rad.
        let (h_wave, period) = (1.5, 9.0);
        for depth in [Some(10.9), None] {
            let f = WaveField::new(
                WaveSpec::Regular {
                    height: h_wave,
                    period,
                    direction: 0.0,
                },
                Ramp::none(),
                depth,
                G,
            )
            .unwrap();
            let c = f.components()[0];
            assert_eq!(f.components().len(), 1);
            assert_eq!(c.amplitude, 0.75);
            assert_eq!(c.k, wavenumber(2.0 * PI / period, depth, G));
            let lambda = 2.0 * PI / c.k;
            // Crest at the origin at t = 0.
            assert!((f.elevation(0.0, 0.0, 0.0) - 0.75).abs() < 1e-15);
            for i in 0..50 {
                let t = 0.37 * i as f64;
                let lag = f.elevation(lambda / 4.0, 0.0, t + period / 4.0);
                assert!((lag - f.elevation(0.0, 0.0, t)).abs() < 1e-12, "t={t}");
                // Half a wavelength away the surface is in antiphase.
                let anti = f.elevation(lambda / 2.0, 0.0, t);
                assert!((anti + f.elevation(0.0, 0.0, t)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn test_waves_regular_direction() {
        // β = π/2 travels toward +y: η(0, y, t) equals the β = 0 wave's η(y, 0, t), and the
        // surface does not vary along x (long-crested). Tolerance: cos(π/2) ≈ 6e-17 ≠ 0.
        let spec = |d: f64| WaveSpec::Regular {
            height: 2.0,
            period: 6.0,
            direction: d,
        };
        let f0 = WaveField::new(spec(0.0), Ramp::none(), Some(50.0), G).unwrap();
        let f90 = WaveField::new(spec(PI / 2.0), Ramp::none(), Some(50.0), G).unwrap();
        assert_eq!(f90.direction(), PI / 2.0);
        for i in 0..20 {
            let t = 0.5 * i as f64;
            assert!((f90.elevation(0.0, 13.0, t) - f0.elevation(13.0, 0.0, t)).abs() < 1e-12);
            assert!((f90.elevation(25.0, 13.0, t) - f90.elevation(-40.0, 13.0, t)).abs() < 1e-12);
        }
    }
}
