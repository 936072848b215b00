//! Imported wave elevation: a measured or generated record η(t) at the origin.
//!
//! At the origin (and on the crest line through it, x cos β + y sin β = 0) the record is used
//! directly, linearly interpolated ([`interpolate`]); this is what the excitation-IRF convolution
//! (paper eqs. 12–13) consumes. To carry the record to other points it is decomposed into linear
//! components by a discrete Fourier transform ([`fft_components`]), each travelling with its own
//! wavenumber.

use super::{wavenumber, WaveComponent, WaveError};
use num_complex::Complex;
use rustfft::FftPlanner;
use std::f64::consts::PI;

/// Relative tolerance on the sample spacing under which a record counts as uniformly sampled
/// (|t_j − (t₀ + j Δt)| ≤ 1e-9 Δt for all j): such a record is transformed as it is.
pub const UNIFORM_TOLERANCE: f64 = 1e-9;

/// Check an imported record: same length, ≥ 2 samples, all finite, times strictly increasing.
pub fn validate(times: &[f64], eta: &[f64]) -> Result<(), WaveError> {
    if times.len() != eta.len() {
        return Err(WaveError::RecordLengthMismatch {
            times: times.len(),
            eta: eta.len(),
        });
    }
    if times.len() < 2 {
        return Err(WaveError::RecordTooShort(times.len()));
    }
    for (name, v) in [("times", times), ("eta", eta)] {
        if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(WaveError::RecordNotFinite { name, index, value });
        }
    }
    for index in 1..times.len() {
        if times[index] <= times[index - 1] {
            return Err(WaveError::RecordNotIncreasing {
                index,
                prev: times[index - 1],
                next: times[index],
            });
        }
    }
    Ok(())
}

/// Linear interpolation of the record at t (no allocation, O(log n) by bisection):
///
/// ```text
/// η(t) = (1 − w) η_j + w η_{j+1},   w = (t − t_j)/(t_{j+1} − t_j),
///                                   t_j ≤ t ≤ t_{j+1}
/// ```
///
/// so η(t_j) = η_j exactly (w = 0 or 1). Outside [t_first, t_last] the elevation is 0 (a record
/// says nothing about the sea before or after it; the caller also checks this).
#[inline]
pub fn interpolate(times: &[f64], eta: &[f64], t: f64) -> f64 {
    let n = times.len();
    if !(t >= times[0] && t <= times[n - 1]) {
        return 0.0;
    }
    // First index with times[i] > t, clamped so that j + 1 ≤ n − 1.
    let j = times.partition_point(|&ti| ti <= t).clamp(1, n - 1) - 1;
    let w = (t - times[j]) / (times[j + 1] - times[j]);
    (1.0 - w) * eta[j] + w * eta[j + 1]
}

/// The record on a uniform grid of the same number of samples, t_j = t₀ + j Δt,
/// Δt = (t_last − t₀)/(n − 1): the record itself if it is already uniform (within
/// [`UNIFORM_TOLERANCE`]), else its linear interpolation at the t_j. Returns (t₀, Δt, samples).
pub fn uniform_samples(times: &[f64], eta: &[f64]) -> (f64, f64, Vec<f64>) {
    let n = times.len();
    let t0 = times[0];
    let dt = (times[n - 1] - t0) / (n - 1) as f64;
    let uniform = times
        .iter()
        .enumerate()
        .all(|(j, &t)| (t - (t0 + j as f64 * dt)).abs() <= UNIFORM_TOLERANCE * dt);
    let samples = if uniform {
        eta.to_vec()
    } else {
        (0..n)
            .map(|j| {
                if j == n - 1 {
                    eta[n - 1]
                } else {
                    interpolate(times, eta, t0 + j as f64 * dt)
                }
            })
            .collect()
    };
    (t0, dt, samples)
}

/// Linear components of the record from its discrete Fourier transform (rustfft, complex
/// transform of the real samples; the half spectrum is kept). With the N uniform samples
/// η_j = η(t₀ + j Δt) of [`uniform_samples`] and X_m = Σ_j η_j e^{−2πi jm/N}:
///
/// ```text
/// η_j = Σ_{m=0}^{⌊N/2⌋} a_m cos(ω_m (t_j − t₀) + arg X_m),    ω_m = 2π m / (N Δt)
/// a_0 = |X_0|/N,   a_m = 2|X_m|/N (0 < m < N/2),   a_{N/2} = |X_{N/2}|/N (N even)
/// ```
///
/// returned as components (ω_m, a_m, φ_m = arg X_m − ω_m t₀, k_m from the dispersion
/// relation), so Σ a cos(ω t − k s + φ) reproduces the uniform samples at s = 0 (to rounding)
/// and carries each frequency at its own speed elsewhere. The record is treated as one period of
/// length N Δt. The m = 0 term is the record's mean (k = 0: the same everywhere).
pub fn fft_components(
    times: &[f64],
    eta: &[f64],
    depth: Option<f64>,
    g: f64,
) -> Vec<WaveComponent> {
    let (t0, dt, samples) = uniform_samples(times, eta);
    let n = samples.len();
    let mut buf: Vec<Complex<f64>> = samples.iter().map(|&x| Complex::new(x, 0.0)).collect();
    FftPlanner::<f64>::new()
        .plan_fft_forward(n)
        .process(&mut buf);
    let period = n as f64 * dt;
    (0..=n / 2)
        .map(|m| {
            let x = buf[m];
            let omega = 2.0 * PI * m as f64 / period;
            let scale = if m == 0 || 2 * m == n { 1.0 } else { 2.0 };
            WaveComponent {
                omega,
                amplitude: scale * x.norm() / n as f64,
                phase: x.arg() - omega * t0,
                k: wavenumber(omega, depth, g),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::{sum_components, Ramp, WaveField, WaveSpec};
    use super::*;

    const G: f64 = 9.81;

    /// A deterministic test record: three incommensurate sinusoids plus an offset, dt = 0.05 s.
    fn record(n: usize, t0: f64) -> (Vec<f64>, Vec<f64>) {
        let times: Vec<f64> = (0..n).map(|j| t0 + 0.05 * j as f64).collect();
        let eta = times
            .iter()
            .map(|&t| {
                0.02 + 0.8 * (0.61 * t + 0.3).cos()
                    + 0.35 * (1.37 * t - 1.1).sin()
                    + 0.1 * (2.9 * t).cos()
            })
            .collect();
        (times, eta)
    }

    fn std_dev(v: &[f64]) -> f64 {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64).sqrt()
    }

    #[test]
    fn test_waves_imported_record_reproduced_at_origin() {
        // The record is reproduced exactly at the origin at its sample times (linear
        // interpolation, w = 0 or 1 → 1e-12 is generous), interpolated linearly between them, and
        // 0 outside [t_first, t_last]. Also for a non-uniform record.
        let (times, eta) = record(2001, 3.0);
        let f = WaveField::new(
            WaveSpec::Elevation {
                times: times.clone(),
                eta: eta.clone(),
                direction: 0.2,
            },
            Ramp::none(),
            None,
            G,
        )
        .unwrap();
        for (t, e) in times.iter().zip(&eta) {
            assert!((f.elevation_at_origin(*t) - e).abs() < 1e-12);
        }
        let tm = 0.5 * (times[10] + times[11]);
        assert!((f.elevation(0.0, 0.0, tm) - 0.5 * (eta[10] + eta[11])).abs() < 1e-12);
        assert_eq!(f.elevation(0.0, 0.0, 2.99), 0.0);
        assert_eq!(f.elevation(0.0, 0.0, times[2000] + 1e-9), 0.0);
        assert_eq!(f.elevation(50.0, 0.0, 2.99), 0.0);
        let (rt, re) = f.elevation_record().unwrap();
        assert_eq!((rt, re), (times.as_slice(), eta.as_slice()));

        let nt: Vec<f64> = (0..500)
            .map(|j| 0.1 * j as f64 + 0.002 * (j as f64).sin())
            .collect();
        let ne: Vec<f64> = nt.iter().map(|t| (0.7 * t).cos()).collect();
        let f = WaveField::new(
            WaveSpec::Elevation {
                times: nt.clone(),
                eta: ne.clone(),
                direction: 0.0,
            },
            Ramp::none(),
            Some(30.0),
            G,
        )
        .unwrap();
        for (t, e) in nt.iter().zip(&ne) {
            assert!((f.elevation_at_origin(*t) - e).abs() < 1e-12);
        }
    }

    #[test]
    fn test_waves_imported_fft_reconstruction() {
        // The FFT components summed at s = 0 reproduce the record at its (uniform) sample times
        // within 1e-6 of the record's standard deviation (the inverse DFT is exact up to
        // rounding, ~1e-13 here), for even and odd N and a record not starting at t = 0.
        for &n in &[2000usize, 2001] {
            let (times, eta) = record(n, 3.0);
            let f = WaveField::new(
                WaveSpec::Elevation {
                    times: times.clone(),
                    eta: eta.clone(),
                    direction: 0.0,
                },
                Ramp::none(),
                None,
                G,
            )
            .unwrap();
            assert_eq!(f.components().len(), n / 2 + 1);
            let sd = std_dev(&eta);
            let mut max_err: f64 = 0.0;
            for (t, e) in times.iter().zip(&eta) {
                max_err = max_err.max((sum_components(f.components(), 0.0, *t) - e).abs());
            }
            eprintln!(
                "imported N={n}: max |FFT sum − record| / std = {:.2e}",
                max_err / sd
            );
            assert!(max_err < 1e-6 * sd);
        }
    }

    #[test]
    fn test_waves_imported_propagation() {
        // A record holding one sinusoid with a whole number of periods in N Δt (T = 10 s, N Δt =
        // 100 s) is a regular wave: off the origin the FFT components give a cos(ωt − kx + φ)
        // with k from the dispersion relation, i.e. x = λ/4 lags by T/4, also between samples.
        let n = 1000;
        let times: Vec<f64> = (0..n).map(|j| 0.1 * j as f64).collect();
        let w = 2.0 * PI / 10.0;
        let eta: Vec<f64> = times.iter().map(|t| 0.5 * (w * t + 0.4).cos()).collect();
        let depth = Some(20.0);
        let f = WaveField::new(
            WaveSpec::Elevation {
                times,
                eta,
                direction: 0.0,
            },
            Ramp::none(),
            depth,
            G,
        )
        .unwrap();
        let k = wavenumber(w, depth, G);
        let lambda = 2.0 * PI / k;
        for i in 0..100 {
            let t = 20.0 + 0.173 * i as f64;
            let exact = 0.5 * (w * t - k * lambda / 4.0 + 0.4).cos();
            assert!(
                (f.elevation(lambda / 4.0, 0.0, t) - exact).abs() < 1e-9,
                "t={t}"
            );
            assert!(
                (f.elevation(lambda / 4.0, 0.0, t + 2.5) - 0.5 * (w * t + 0.4).cos()).abs() < 1e-9
            );
        }
        // On the crest line through the origin (perpendicular to β) the record itself is used.
        assert_eq!(f.elevation(0.0, 7.0, 12.3), f.elevation_at_origin(12.3));
    }

    #[test]
    fn test_waves_imported_reference_record() {
        // HydroChrono's eta_import_timeseries.txt (reference/timeseries/sphere; 40001 samples,
        // dt 0.015 s, 0–600 s): reproduced at the origin to 1e-12 and its FFT sum matches the
        // record within 1e-6·std at 400 sample times spread over the record.
        let dir = std::env::var("HYDRO_REFERENCE_DIR")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|_| {
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference")
            });
        let path = dir.join("timeseries/sphere/eta_import_timeseries.txt");
        let Ok(text) = std::fs::read_to_string(&path) else {
            eprintln!("skipped: reference record {} not found", path.display());
            return;
        };
        let (mut times, mut eta) = (Vec::new(), Vec::new());
        for line in text.lines().filter(|l| !l.trim().is_empty()) {
            let mut it = line.split(':');
            times.push(it.next().unwrap().trim().parse::<f64>().unwrap());
            eta.push(it.next().unwrap().trim().parse::<f64>().unwrap());
        }
        assert_eq!(times.len(), 40001);
        let f = WaveField::new(
            WaveSpec::Elevation {
                times: times.clone(),
                eta: eta.clone(),
                direction: 0.0,
            },
            Ramp::none(),
            None,
            G,
        )
        .unwrap();
        for (t, e) in times.iter().zip(&eta) {
            assert!((f.elevation_at_origin(*t) - e).abs() < 1e-12);
        }
        let sd = std_dev(&eta);
        let mut max_err: f64 = 0.0;
        for j in (0..times.len()).step_by(100) {
            max_err = max_err.max((sum_components(f.components(), 0.0, times[j]) - eta[j]).abs());
        }
        eprintln!(
            "reference record: std {sd:.4} m, max |FFT sum − record| / std = {:.2e}",
            max_err / sd
        );
        assert!(max_err < 1e-6 * sd);
    }
}
