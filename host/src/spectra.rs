//! Response spectra of an irregular-sea run: the one-sided power spectral density of the wave
//! elevation at the origin, with the sea state's target spectrum, and of the first hydrodynamic
//! body's surge, heave and pitch, drawn as `<case>_spectra.png` by `hydrofmu run`.
//!
//! **Welch's estimate** of a record y_n sampled at Δt: segments of L samples overlapping by
//! half, each with its mean removed and a Hann window w_n = ½ (1 − cos(2π n / L)) applied,
//!
//! ```text
//! Y_k = Σ_n w_n y_n e^{−2πi kn/L},   P_k = 2 Δt |Y_k|² / Σ_n w_n²
//!   (k = 1 … L/2 − 1; ½ that at 0, L/2),
//! ```
//!
//! averaged over the segments, at f_k = k / (L Δt) (Hz); Σ_k P_k Δf is the record's variance
//! (Parseval), so 4 √(Σ P Δf) is the significant wave height of the elevation.
//!
//! **Target**: S_η(f) = 2π S(ω = 2πf) from the sea state's density (Pierson–Moskowitz or
//! JONSWAP, `hydrofmu::waves::SpectrumDensity`).
//!
//! Defaults, set in [`SpectraOptions::default`]: the first `skip` seconds left out (the wave ramp,
//! at least 10 % of the record: the start-up transient), segments of 2¹² samples or an eighth of
//! what is left, whichever is shorter, frequencies plotted up to 0.3 Hz (wave periods above
//! 3.3 s, and every rigid-body mode of a floating platform).

use std::f64::consts::PI;

/// How the spectra are estimated and drawn (module docs).
#[derive(Clone, Debug)]
pub struct SpectraOptions {
    /// Seconds left out at the start. Default: max(ramp, 10 % of the duration) (set by the caller).
    pub skip: f64,
    /// Largest segment length (samples). Default 4096.
    pub max_segment: usize,
    /// Highest frequency plotted (Hz). Default 0.3.
    pub f_max: f64,
}

impl Default for SpectraOptions {
    fn default() -> Self {
        SpectraOptions {
            skip: 0.0,
            max_segment: 4096,
            f_max: 0.3,
        }
    }
}

/// Welch's one-sided PSD of `y` sampled at `dt` with segments of `len` samples (module docs):
/// (frequencies in Hz, density in units²/Hz). Errors: fewer than `len` samples, `len` < 8.
pub fn welch_psd(y: &[f64], dt: f64, len: usize) -> Result<(Vec<f64>, Vec<f64>), String> {
    if len < 8 || y.len() < len {
        return Err(format!(
            "spectrum: {} samples are too few for segments of {len}",
            y.len()
        ));
    }
    let w: Vec<f64> = (0..len)
        .map(|n| 0.5 * (1.0 - (2.0 * PI * n as f64 / len as f64).cos()))
        .collect();
    let w2: f64 = w.iter().map(|x| x * x).sum();
    let half = len / 2;
    let mut psd = vec![0.0; half + 1];
    let fft = rustfft::FftPlanner::<f64>::new().plan_fft_forward(len);
    let mut buf = vec![rustfft::num_complex::Complex64::new(0.0, 0.0); len];
    let mut segments = 0;
    let mut start = 0;
    while start + len <= y.len() {
        let mean = y[start..start + len].iter().sum::<f64>() / len as f64;
        for (n, b) in buf.iter_mut().enumerate() {
            *b = rustfft::num_complex::Complex64::new((y[start + n] - mean) * w[n], 0.0);
        }
        fft.process(&mut buf);
        for (k, p) in psd.iter_mut().enumerate() {
            let one_sided = if k == 0 || 2 * k == len { 1.0 } else { 2.0 };
            *p += one_sided * dt * buf[k].norm_sqr() / w2;
        }
        segments += 1;
        start += len / 2;
    }
    psd.iter_mut().for_each(|p| *p /= segments as f64);
    let f = (0..=half).map(|k| k as f64 / (len as f64 * dt)).collect();
    Ok((f, psd))
}

/// The segment length for `n` samples (module docs): a power of two ≤ `max_segment` and ≤ n/8
/// (at least 64).
pub fn segment_length(n: usize, max_segment: usize) -> usize {
    let cap = (n / 8).min(max_segment).max(64);
    let mut len = 64;
    while len * 2 <= cap {
        len *= 2;
    }
    len
}

/// The spectra plot's bytes: each `(name, samples)` series (sampled at `dt`, the first
/// `opts.skip` seconds already removed) as a PSD, and the `target` density S_η(f) if given.
pub fn spectra_png(
    title: &str,
    dt: f64,
    series: &[(String, Vec<f64>)],
    target: Option<&dyn Fn(f64) -> f64>,
    opts: &SpectraOptions,
) -> Result<Vec<u8>, String> {
    let n = series.iter().map(|(_, v)| v.len()).min().unwrap_or(0);
    let len = segment_length(n, opts.max_segment);
    let mut freqs = Vec::new();
    let mut curves = Vec::new();
    for (name, y) in series {
        let (f, p) = welch_psd(&y[..n], dt, len).map_err(|e| format!("{name}: {e}"))?;
        let keep = f.iter().take_while(|&&x| x <= opts.f_max).count();
        freqs = f[..keep].to_vec();
        curves.push((format!("{name} PSD"), p[..keep].to_vec()));
    }
    if let Some(s) = target {
        curves.push((
            "target S(f)".to_string(),
            freqs.iter().map(|&f| s(f)).collect(),
        ));
    }
    crate::plot::png_bytes_log_y(
        title,
        "frequency (Hz); density (unit^2/Hz, log scale)",
        &freqs,
        &curves,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sine of amplitude a at a bin frequency puts its variance a²/2 into the PSD (Parseval)
    /// at that frequency; white noise of variance σ² has the flat density 2σ²Δt.
    #[test]
    fn test_spectra_welch_parseval_and_peak() {
        let dt = 0.1;
        let len = 1024;
        let f0 = 50.0 / (len as f64 * dt);
        let y: Vec<f64> = (0..8 * len)
            .map(|n| 1.5 * (2.0 * PI * f0 * n as f64 * dt).sin() + 0.3)
            .collect();
        let (f, p) = welch_psd(&y, dt, len).unwrap();
        let df = f[1] - f[0];
        let var: f64 = p.iter().sum::<f64>() * df;
        assert!(
            (var - 1.5 * 1.5 / 2.0).abs() < 1e-3 * 1.125,
            "variance {var}"
        );
        let k = p
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0;
        assert!((f[k] - f0).abs() < 1e-12, "peak at {} vs {f0}", f[k]);
        // white noise (a fixed-seed LCG, uniform on ±½: σ² = 1/12)
        let mut s: u64 = 12345;
        let y: Vec<f64> = (0..64 * len)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect();
        let (_, p) = welch_psd(&y, dt, len).unwrap();
        let mid = p[len / 8..3 * len / 8].iter().sum::<f64>() / (len / 4) as f64;
        let flat = 2.0 * dt / 12.0;
        assert!((mid - flat).abs() < 0.03 * flat, "{mid} vs {flat}");
        assert!(welch_psd(&y[..10], dt, 16).is_err());
        assert_eq!(segment_length(100_000, 4096), 4096);
        assert_eq!(segment_length(10_000, 4096), 1024);
    }
}
