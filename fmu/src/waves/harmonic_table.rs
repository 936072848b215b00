//! One period of a sum of harmonics, tabulated by an inverse FFT, for a fixed step.
//!
//! When every component frequency is an integer multiple of Δω, ω_c = m_c Δω (the default
//! irregular grid ω_c = 2π·0.001·(c+1): harmonics 1…1000 of Δω = 2π·0.001 rad/s),
//! the sums
//!
//!   y_r(t) = Re Σ_c x_rc e^{iω_c t}
//!
//! are periodic with P = 2π/Δω. If the step h divides P, P = N h, then at the grid times
//! t_n = n h
//!
//!   y_r(t_n) = Re Σ_m Z_rm e^{2πi m n/N},   Z_rm = Σ_{c: m_c ≡ m (mod N)} x_rc,
//!
//! which is one unnormalized inverse DFT of length N per row (rustfft; rounding ~ε log N Σ|x|).
//! The table holds y_r(t_n) and y_r'(t_n) = Re Σ_c iω_c x_rc e^{iω_c t_n} (a second inverse DFT)
//! for n = 0…N−1 (2·N·rows values, independent of the run's length). A time t near a grid
//! time, δ = t − t_n, is answered by the first-order expansion y_r(t_n) + δ y_r'(t_n), whose
//! error is ≤ (ω_max δ)²/2 · Σ_c |x_rc|; [`HarmonicTable::lookup`] accepts |ω_max δ| ≤
//! 3e-6 (error ≤ 4.5e-12 Σ|x|) — times accumulated as t += h drift from n h by far less than
//! that (~1e-7 s after 10⁶ steps) — and refuses other times.

use num_complex::Complex64;
use rustfft::FftPlanner;

/// Largest table length N accepted (2^21 samples per row: 16 MB per row at most).
pub const MAX_LEN: usize = 1 << 21;
/// Largest phase offset ω_max |t − n h| (rad) accepted by [`HarmonicTable::lookup`].
const PHASE_TOLERANCE: f64 = 3e-6;

/// The tabulated period (see the module docs).
#[derive(Clone, Debug)]
pub struct HarmonicTable {
    h: f64,
    len: usize,
    rows: usize,
    omega_max: f64,
    /// `[(n * rows + r) * 2]` = y_r(t_n), `+ 1` = y_r'(t_n).
    y: Vec<f64>,
}

impl HarmonicTable {
    /// The table for frequencies `omega` (rad/s), complex amplitudes `x[r * nc + c]` (given as
    /// Re and Im parts) and step `h`; `None` when the frequencies are not integer harmonics of
    /// their spacing (within 1e-9 relative), h does not divide the period (within 1e-9), or the
    /// table would be longer than [`MAX_LEN`].
    pub fn new(omega: &[f64], xr: &[f64], xi: &[f64], rows: usize, h: f64) -> Option<Self> {
        let nc = omega.len();
        if nc < 2 || !(h > 0.0) || xr.len() != rows * nc || xi.len() != rows * nc {
            return None;
        }
        let dw = omega[1] - omega[0];
        if !(dw > 0.0) {
            return None;
        }
        let mut m = Vec::with_capacity(nc);
        for &w in omega {
            let q = w / dw;
            let k = q.round();
            if (q - k).abs() > 1e-9 * q.abs().max(1.0) || k < 0.0 {
                return None;
            }
            m.push(k as usize);
        }
        let period = 2.0 * std::f64::consts::PI / dw;
        let nf = period / h;
        let len = nf.round();
        if (nf - len).abs() > 1e-9 * nf || len < 2.0 || len > MAX_LEN as f64 {
            return None;
        }
        let len = len as usize;
        let fft = FftPlanner::<f64>::new().plan_fft_inverse(len);
        let mut y = vec![0.0; 2 * len * rows];
        let mut z = vec![Complex64::new(0.0, 0.0); len];
        for r in 0..rows {
            for deriv in 0..2 {
                z.iter_mut().for_each(|v| *v = Complex64::new(0.0, 0.0));
                for c in 0..nc {
                    let x = Complex64::new(xr[r * nc + c], xi[r * nc + c]);
                    z[m[c] % len] += if deriv == 0 {
                        x
                    } else {
                        Complex64::new(0.0, omega[c]) * x
                    };
                }
                fft.process(&mut z);
                for n in 0..len {
                    y[(n * rows + r) * 2 + deriv] = z[n].re;
                }
            }
        }
        let omega_max = omega.iter().fold(0.0f64, |a, w| a.max(w.abs()));
        Some(HarmonicTable {
            h: period / len as f64,
            len,
            rows,
            omega_max,
            y,
        })
    }

    /// The step the table was built for.
    pub fn step(&self) -> f64 {
        self.h
    }

    /// Writes the rows y_r(t) into `out` and returns true when t is within the tolerance of a
    /// grid time (see the module docs); returns false (nothing written) otherwise.
    pub fn lookup(&self, t: f64, out: &mut [f64]) -> bool {
        let n = (t / self.h).round();
        let delta = t - n * self.h;
        if !(self.omega_max * delta.abs() <= PHASE_TOLERANCE) || !n.is_finite() {
            return false;
        }
        let i = (n as i64).rem_euclid(self.len as i64) as usize;
        let y = &self.y[2 * i * self.rows..2 * (i + 1) * self.rows];
        for (o, p) in out[..self.rows].iter_mut().zip(y.chunks_exact(2)) {
            *o = p[0] + delta * p[1];
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values at times accumulated as t += 0.01 (2.5 M steps: t drifts from n h) equal the
    /// direct sum Re Σ x e^{iωt} at that t within 1e-11 of Σ|x|; off-grid times, non-harmonic
    /// frequencies and a step that does not divide the period are refused.
    #[test]
    fn test_waves_harmonic_table_equals_direct_sum() {
        let dw = 2.0 * std::f64::consts::PI * 0.001;
        let omega: Vec<f64> = (1..=300).map(|k| k as f64 * dw).collect();
        let nc = omega.len();
        let xr: Vec<f64> = (0..2 * nc)
            .map(|i| ((i * 37 % 101) as f64 - 50.0) / 50.0)
            .collect();
        let xi: Vec<f64> = (0..2 * nc)
            .map(|i| ((i * 53 % 97) as f64 - 48.0) / 48.0)
            .collect();
        let t = HarmonicTable::new(&omega, &xr, &xi, 2, 0.01).unwrap();
        let norm: f64 = xr.iter().zip(&xi).map(|(a, b)| a.hypot(*b)).sum();
        let mut tt = 0.0f64;
        let mut y = [0.0; 2];
        for k in 0..2_500_000usize {
            if k % 9973 == 0 {
                assert!(t.lookup(tt, &mut y), "grid time {tt}");
                for r in 0..2 {
                    let d: f64 = (0..nc)
                        .map(|c| {
                            xr[r * nc + c] * (omega[c] * tt).cos()
                                - xi[r * nc + c] * (omega[c] * tt).sin()
                        })
                        .sum();
                    assert!((y[r] - d).abs() <= 1e-11 * norm, "t {tt}: {} vs {d}", y[r]);
                }
            }
            tt += 0.01;
        }
        assert!(!t.lookup(0.005, &mut y), "off-grid");
        let mut bad = omega.clone();
        bad[5] += 1e-4;
        assert!(
            HarmonicTable::new(&bad, &xr, &xi, 2, 0.01).is_none(),
            "not harmonic"
        );
        assert!(
            HarmonicTable::new(&omega, &xr, &xi, 2, 0.0123456).is_none(),
            "step does not divide the period"
        );
    }
}
