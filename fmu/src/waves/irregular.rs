//! Irregular long-crested seas: a spectrum discretised into equally spaced components with
//! seeded random phases (paper eq. 18).

use super::{wavenumber, Rng, Spectrum, SpectrumDensity, WaveComponent, WaveError};
use std::f64::consts::PI;

/// Components of an irregular sea:
///
/// ```text
/// Δω  = (ω_max − ω_min) / (n − 1)
/// ω_i = ω_min + i Δω,            i = 0 … n−1   (both ends included)
/// a_i = √(2 S(ω_i) Δω)           (eq. 18; Σ a_i²/2 ≈ ∫S dω = Hs²/16)
/// φ_i = 2π U_i,                  U_i = Rng::new(seed).uniform(),
///                                drawn in component order i = 0, 1, …
/// k_i from ω_i² = g k_i tanh(k_i h)
/// ```
///
/// One phase is drawn for every component (also where S = 0) so the phase of component i
/// depends only on (seed, i). The sea repeats with period 2π/Δω (1000 s for the defaults).
/// Validates `wave.Hs`, `wave.Tp`, `wave.gamma`, `wave.n_frequencies` (≥ 2),
/// `wave.omega_min` (finite, ≥ 0), `wave.omega_max` (finite, > omega_min).
#[allow(clippy::too_many_arguments)]
pub fn components(
    spectrum: Spectrum,
    hs: f64,
    tp: f64,
    seed: u64,
    n_frequencies: usize,
    omega_min: f64,
    omega_max: f64,
    depth: Option<f64>,
    g: f64,
) -> Result<Vec<WaveComponent>, WaveError> {
    let density = SpectrumDensity::new(spectrum, hs, tp)?;
    if n_frequencies < 2 {
        return Err(WaveError::TooFewFrequencies(n_frequencies));
    }
    if !(omega_min.is_finite() && omega_min >= 0.0) {
        return Err(WaveError::InvalidParameter {
            name: "wave.omega_min",
            expected: "finite and >= 0 (rad/s)",
            value: omega_min,
        });
    }
    if !(omega_max.is_finite() && omega_max > 0.0) {
        return Err(WaveError::InvalidParameter {
            name: "wave.omega_max",
            expected: "finite and > 0 (rad/s)",
            value: omega_max,
        });
    }
    if omega_min >= omega_max {
        return Err(WaveError::FrequencyRange {
            omega_min,
            omega_max,
        });
    }
    let dw = (omega_max - omega_min) / (n_frequencies - 1) as f64;
    let mut rng = Rng::new(seed);
    let comps = (0..n_frequencies)
        .map(|i| {
            let omega = omega_min + i as f64 * dw;
            let amplitude = (2.0 * density.density(omega) * dw).sqrt();
            let phase = 2.0 * PI * rng.uniform();
            WaveComponent {
                omega,
                amplitude,
                phase,
                k: wavenumber(omega, depth, g),
            }
        })
        .collect();
    Ok(comps)
}

#[cfg(test)]
mod tests {
    use super::super::{Ramp, WaveField, WaveSpec, DEFAULT_OMEGA_MAX, DEFAULT_OMEGA_MIN};
    use super::*;

    const G: f64 = 9.81;

    /// Variance of η(0, 0, t) sampled every 0.1 s over one repeat period 2π/Δω (= 1000 s for
    /// the defaults: 10 000 samples). The default ω_i = 2π·0.001·(i+1) are harmonics 1…1000
    /// of that period and 0.1 s is well under the Nyquist limit (1 Hz max), so the sampled variance
    /// equals Σ a_i²/2 up to rounding.
    fn sampled_variance(f: &WaveField) -> f64 {
        let c = f.components();
        let dw = c[1].omega - c[0].omega;
        let period = 2.0 * PI / dw;
        let n = (period / 0.1).round() as usize;
        let (mut s1, mut s2) = (0.0, 0.0);
        for i in 0..n {
            let e = f.elevation(0.0, 0.0, i as f64 * 0.1);
            s1 += e;
            s2 += e * e;
        }
        let mean = s1 / n as f64;
        s2 / n as f64 - mean * mean
    }

    #[test]
    fn test_waves_irregular_variance_pm() {
        // PM, Hs = 2 m, Tp = 12 s (HydroChrono's Task 10 irregular case: 1000 frequencies
        // 0.001–1 Hz): var(η) = Hs²/16 = 0.25 m² within 3 % (the brief's tolerance; the error
        // is the Riemann sum of S over the grid, ~1e-4 here).
        let f = WaveField::new(
            WaveSpec::irregular(Spectrum::PiersonMoskowitz, 2.0, 12.0, 0.0, 1),
            Ramp::none(),
            None,
            G,
        )
        .unwrap();
        let var = sampled_variance(&f);
        let m0 = 2.0f64 * 2.0 / 16.0;
        eprintln!(
            "PM Hs=2 Tp=12: var(eta) = {var:.6} m^2, Hs^2/16 = {m0}, rel {:.2e}",
            var / m0 - 1.0
        );
        assert!((var / m0 - 1.0).abs() < 0.03);
        let sum: f64 = f
            .components()
            .iter()
            .map(|c| 0.5 * c.amplitude * c.amplitude)
            .sum();
        assert!(
            (var / sum - 1.0).abs() < 1e-9,
            "sampled variance = sum a^2/2 (orthogonality)"
        );
    }

    #[test]
    fn test_waves_irregular_variance_jonswap() {
        // JONSWAP γ = 3.3, Hs = 2.5 m, Tp = 8 s: var(η) = Hs²/16 = 0.390625 m² within 3 %.
        let f = WaveField::new(
            WaveSpec::irregular(Spectrum::Jonswap { gamma: 3.3 }, 2.5, 8.0, 0.4, 2024),
            Ramp::none(),
            Some(200.0),
            G,
        )
        .unwrap();
        let var = sampled_variance(&f);
        let m0 = 2.5f64 * 2.5 / 16.0;
        eprintln!(
            "JONSWAP g=3.3 Hs=2.5 Tp=8: var(eta) = {var:.6} m^2, Hs^2/16 = {m0}, rel {:.2e}",
            var / m0 - 1.0
        );
        assert!((var / m0 - 1.0).abs() < 0.03);
    }

    #[test]
    fn test_waves_irregular_grid_and_phases() {
        // Frequency grid ω_i = ω_min + iΔω with both ends, a_i = √(2 S(ω_i) Δω), phases in
        // [0, 2π) drawn from Rng::new(seed) in order.
        let seed = 99;
        let f = WaveField::new(
            WaveSpec::irregular(Spectrum::PiersonMoskowitz, 2.0, 12.0, 0.0, seed),
            Ramp::none(),
            Some(50.0),
            G,
        )
        .unwrap();
        let c = f.components();
        assert_eq!(c.len(), 1000);
        let dw = (DEFAULT_OMEGA_MAX - DEFAULT_OMEGA_MIN) / 999.0;
        assert_eq!(c[0].omega, DEFAULT_OMEGA_MIN);
        assert!((c[999].omega - DEFAULT_OMEGA_MAX).abs() < 1e-12);
        let d = SpectrumDensity::new(Spectrum::PiersonMoskowitz, 2.0, 12.0).unwrap();
        let mut rng = Rng::new(seed);
        for (i, ci) in c.iter().enumerate() {
            assert_eq!(ci.omega, DEFAULT_OMEGA_MIN + i as f64 * dw);
            assert_eq!(ci.amplitude, (2.0 * d.density(ci.omega) * dw).sqrt());
            assert_eq!(ci.phase, 2.0 * PI * rng.uniform());
            assert!((0.0..2.0 * PI).contains(&ci.phase));
            assert_eq!(ci.k, wavenumber(ci.omega, Some(50.0), G));
        }
    }

    #[test]
    fn test_waves_irregular_seed_reproducible() {
        // Same seed → identical series (bit-for-bit); different seed → a different series with
        // the same spectrum (same amplitudes).
        let build = |seed| {
            WaveField::new(
                WaveSpec::irregular(Spectrum::Jonswap { gamma: 3.3 }, 2.5, 8.0, 0.0, seed),
                Ramp::new(60.0),
                None,
                G,
            )
            .unwrap()
        };
        let (a, b, c) = (build(1), build(1), build(2));
        assert_eq!(a.components(), b.components());
        let mut max_diff: f64 = 0.0;
        for i in 0..2000 {
            let t = 0.3 * i as f64;
            assert_eq!(
                a.elevation(5.0, 1.0, t).to_bits(),
                b.elevation(5.0, 1.0, t).to_bits()
            );
            max_diff = max_diff.max((a.elevation(5.0, 1.0, t) - c.elevation(5.0, 1.0, t)).abs());
        }
        assert!(
            max_diff > 0.1,
            "different seeds must give different seas (max diff {max_diff})"
        );
        for (x, y) in a.components().iter().zip(c.components()) {
            assert_eq!(x.amplitude, y.amplitude);
        }
    }

    #[test]
    fn test_waves_irregular_jonswap_gamma_one_components_are_pm() {
        // JONSWAP γ = 1 gives bit-for-bit the PM components (C(1) ≡ 1, γ^r ≡ 1).
        let build = |spectrum| {
            WaveField::new(
                WaveSpec::irregular(spectrum, 2.0, 12.0, 0.0, 5),
                Ramp::none(),
                None,
                G,
            )
            .unwrap()
        };
        let j = build(Spectrum::Jonswap { gamma: 1.0 });
        let p = build(Spectrum::PiersonMoskowitz);
        for (a, b) in j.components().iter().zip(p.components()) {
            assert_eq!(a.amplitude.to_bits(), b.amplitude.to_bits());
            assert_eq!(a.phase.to_bits(), b.phase.to_bits());
            assert_eq!(a.omega.to_bits(), b.omega.to_bits());
        }
    }
}
