//! Impulse-response functions computed from frequency-domain coefficients, and A∞ by the
//! Kramers–Kronig (Ogilvie) relation when a file has no infinite-frequency added mass.
//!
//! Quadrature (all three transforms): the coefficient (B(ω), Re X, Im X) is taken as piecewise
//! linear between the file's frequencies and each interval is integrated **exactly** against the
//! trigonometric kernel (a Filon-type rule), so the result has no aliasing at large t however
//! coarse the frequency grid is. Truncation: the integrals run over the file's range
//! [ω_first, ω_last] only — the coefficient is taken as zero outside it (what WEC-Sim's BEMIO
//! does).
//! Below ω_first the radiation damping of a floating body vanishes; above ω_last the neglected
//! tail shows as a small ripple of period 2π/ω_last in K(t).

use super::{BemData, BemError};
use ndarray::{Array2, Array3};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Length and step of computed impulse responses.
#[derive(Clone, Debug, PartialEq)]
pub struct IrfOptions {
    /// Radiation IRF duration T_irf (s); K(t) is sampled on 0 ≤ t ≤ T_irf. Default 20 s
    /// (the sphere's kernel is below 0.1 % of K(0) after ≈ 10 s).
    pub radiation_duration: f64,
    /// Radiation IRF sampling step (s). Default 0.01 s.
    pub radiation_dt: f64,
    /// Excitation IRF half-length (s); K_e(t) is sampled on −T ≤ t ≤ T. Default 30 s.
    pub excitation_half_duration: f64,
    /// Excitation IRF sampling step (s). Default 0.05 s.
    pub excitation_dt: f64,
}

impl Default for IrfOptions {
    fn default() -> Self {
        IrfOptions {
            radiation_duration: 20.0,
            radiation_dt: 0.01,
            excitation_half_duration: 30.0,
            excitation_dt: 0.05,
        }
    }
}

impl IrfOptions {
    /// Checks that durations and steps are finite, positive and give at least 2 samples.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("radiation_duration", self.radiation_duration),
            ("radiation_dt", self.radiation_dt),
            ("excitation_half_duration", self.excitation_half_duration),
            ("excitation_dt", self.excitation_dt),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("irf.{name} must be finite and > 0, got {v}"));
            }
        }
        if self.radiation_dt > self.radiation_duration
            || self.excitation_dt > self.excitation_half_duration
        {
            return Err("irf step must not exceed the irf duration".into());
        }
        Ok(())
    }
}

/// Radiation impulse response K(t), t ≥ 0 on a uniform grid starting at 0.
#[derive(Clone, Debug)]
pub struct RadiationIrf {
    /// Sample times (s), uniform, `t[0]` = 0.
    pub t: Vec<f64>,
    /// K(t), shape (Nt, 6N, 6N): `[[n, force_dof, motion_dof]]` (N·s/m per (m/s)·s, i.e.
    /// N/(m·s)...).
    pub k: Array3<f64>,
}

/// Excitation impulse response K_e(t) on a uniform grid symmetric about 0 (non-causal).
#[derive(Clone, Debug)]
pub struct ExcitationIrf {
    /// Sample times (s), uniform, from −T to T.
    pub t: Vec<f64>,
    /// K_e(t), shape (Nt, 6N, Nβ): `[[n, force_dof, heading]]` (N/(m·s) per metre of elevation).
    pub k: Array3<f64>,
}

/// ∫_a^b (fa + s(ω−a)) cos(ωt) dω and ∫_a^b (fa + s(ω−a)) sin(ωt) dω exactly, s =
/// (fb−fa)/(b−a).
///
/// With F(ω) = fa + s(ω − a):
///   ∫ F cos(ωt) dω = [F sin(ωt)/t + s cos(ωt)/t²]_a^b,
///   ∫ F sin(ωt) dω = [−F cos(ωt)/t + s sin(ωt)/t²]_a^b.
/// For t·(b−a) < 1e-3 the closed forms lose digits to cancellation; the two-point Gauss rule
/// (error O((t(b−a))⁴)) is used there instead.
#[inline]
fn filon_interval(a: f64, b: f64, fa: f64, fb: f64, t: f64) -> (f64, f64) {
    let h = b - a;
    if (t * h).abs() < 1e-3 {
        let m = 0.5 * (a + b);
        let d = h / (2.0 * 3f64.sqrt());
        let (w1, w2) = (m - d, m + d);
        let f1 = fa + (fb - fa) * (w1 - a) / h;
        let f2 = fa + (fb - fa) * (w2 - a) / h;
        let c = 0.5 * h * (f1 * (w1 * t).cos() + f2 * (w2 * t).cos());
        let s = 0.5 * h * (f1 * (w1 * t).sin() + f2 * (w2 * t).sin());
        return (c, s);
    }
    let s = (fb - fa) / h;
    let (sa, ca) = (a * t).sin_cos();
    let (sb, cb) = (b * t).sin_cos();
    let it = 1.0 / t;
    let it2 = it * it;
    let c = (fb * sb * it + s * cb * it2) - (fa * sa * it + s * ca * it2);
    let si = (-fb * cb * it + s * sb * it2) - (-fa * ca * it + s * sa * it2);
    (c, si)
}

/// ∫ f(ω) cos(ωt) dω and ∫ f(ω) sin(ωt) dω over the grid `w`, f piecewise linear.
pub fn cos_sin_transform(w: &[f64], f: &[f64], t: f64) -> (f64, f64) {
    let mut c = 0.0;
    let mut s = 0.0;
    for i in 0..w.len() - 1 {
        let (ci, si) = filon_interval(w[i], w[i + 1], f[i], f[i + 1], t);
        c += ci;
        s += si;
    }
    (c, s)
}

fn uniform_grid(t0: f64, t1: f64, dt: f64) -> Vec<f64> {
    let n = ((t1 - t0) / dt + 1e-9).floor() as usize + 1;
    (0..n).map(|i| t0 + i as f64 * dt).collect()
}

/// Share of a diagonal kernel's peak it may still hold over the last 10 % of its record before
/// [`RadiationIrf::undecayed`] reports it.
pub const UNDECAYED_FRACTION: f64 = 0.05;

impl RadiationIrf {
    /// The kernel a run uses: computed with `opts` when given (validated first), else the
    /// file's own, else computed with [`IrfOptions::default`]. Borrowed when it is the file's.
    pub fn resolve<'a>(
        data: &'a BemData,
        opts: Option<&IrfOptions>,
    ) -> Result<std::borrow::Cow<'a, RadiationIrf>, String> {
        use std::borrow::Cow;
        Ok(match (opts, &data.radiation_irf) {
            (Some(o), _) => {
                o.validate()?;
                Cow::Owned(RadiationIrf::compute(data, o))
            }
            (None, Some(k)) => Cow::Borrowed(k),
            (None, None) => Cow::Owned(RadiationIrf::compute(data, &IrfOptions::default())),
        })
    }

    /// Diagonal kernels that have not decayed by the end of the record: (dof, r) with
    ///   r = max_{t ≥ 0.9 T} |K_ii(t)| / max_t |K_ii(t)| > [`UNDECAYED_FRACTION`].
    /// Cutting such a kernel removes a slowly ringing tail (lightly damped standing waves between
    /// bodies, sloshing): the truncated K has negative damping near the ringing frequencies'
    /// neighbours and a free decay can grow. A longer `irf_duration` is the remedy.
    pub fn undecayed(&self) -> Vec<(usize, f64)> {
        let nt = self.t.len();
        if nt < 10 {
            return Vec::new();
        }
        let from = (nt as f64 * 0.9) as usize;
        let n = self.k.shape()[1];
        (0..n)
            .filter_map(|i| {
                let peak = (0..nt)
                    .map(|m| self.k[[m, i, i]].abs())
                    .fold(0.0f64, f64::max);
                let tail = (from..nt)
                    .map(|m| self.k[[m, i, i]].abs())
                    .fold(0.0f64, f64::max);
                (peak > 0.0 && tail > UNDECAYED_FRACTION * peak).then_some((i, tail / peak))
            })
            .collect()
    }

    /// Radiation IRF (paper eq. 11):
    ///   K_ij(t) = (2/π) ∫ B_ij(ω) cos(ωt) dω,
    /// on t = 0, dt, …, T_irf (see the module doc for quadrature and truncation). Pairs whose
    /// B_ij(ω) is identically zero give K_ij ≡ 0 without any work.
    ///
    /// The per-interval Filon sums telescope: with nodes ω_k, values f_k = B_ij(ω_k) and slopes
    /// s_k on [ω_k, ω_{k+1}],
    ///   ∫ B cos(ωt) dω = (f_N sin ω_N t − f_0 sin ω_0 t)/t + (1/t²) Σ_k (s_{k−1} −
    /// s_k) cos ω_k t,
    /// (s_{−1} = s_N = 0), so the cosines of the grid are computed once per t and shared by all
    /// pairs (one dot product per pair and t instead of two sin/cos per interval). Times with
    /// t·(ω_{k+1} − ω_k) < 1e-3 for some interval (the first few samples) keep the
    /// per-interval
    /// rule with its Gauss fallback ([`cos_sin_transform`]); the two forms are the same sum.
    pub fn compute(data: &BemData, opts: &IrfOptions) -> Self {
        let t = uniform_grid(0.0, opts.radiation_duration, opts.radiation_dt);
        let n = data.n_dof();
        let w = &data.omega;
        let nw = w.len();
        let mut k = Array3::<f64>::zeros((t.len(), n, n));
        // active pairs: (i, j, values f, slope jumps d)
        let mut pairs: Vec<(usize, usize, Vec<f64>, Vec<f64>)> = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let f: Vec<f64> = (0..nw).map(|q| data.radiation_damping[[q, i, j]]).collect();
                if f.iter().all(|v| *v == 0.0) {
                    continue;
                }
                let slope = |q: usize| {
                    if q < nw - 1 {
                        (f[q + 1] - f[q]) / (w[q + 1] - w[q])
                    } else {
                        0.0
                    }
                };
                let d: Vec<f64> = (0..nw)
                    .map(|q| {
                        if q == 0 {
                            -slope(0)
                        } else {
                            slope(q - 1) - slope(q)
                        }
                    })
                    .collect();
                pairs.push((i, j, f, d));
            }
        }
        let h_min = w
            .windows(2)
            .map(|p| p[1] - p[0])
            .fold(f64::INFINITY, f64::min);
        let mut cos_w = vec![0.0; nw];
        for (m, &tm) in t.iter().enumerate() {
            if nw < 2 || !(tm * h_min >= 1e-3) {
                for (i, j, f, _) in &pairs {
                    k[[m, *i, *j]] = 2.0 / PI * cos_sin_transform(w, f, tm).0;
                }
                continue;
            }
            for (c, wk) in cos_w.iter_mut().zip(w) {
                *c = (wk * tm).cos();
            }
            let (s0, sn) = ((w[0] * tm).sin(), (w[nw - 1] * tm).sin());
            let (it, it2) = (1.0 / tm, 1.0 / (tm * tm));
            for (i, j, f, d) in &pairs {
                let dot = crate::dot::dot(d, &cos_w);
                k[[m, *i, *j]] = 2.0 / PI * ((f[nw - 1] * sn - f[0] * s0) * it + dot * it2);
            }
        }
        RadiationIrf { t, k }
    }

    /// Checks the grid (uniform from 0, ≥ 2 samples) and the shape against `n_dof`.
    pub fn validate(
        &self,
        file: &std::path::Path,
        dataset: &str,
        n_dof: usize,
    ) -> Result<(), BemError> {
        check_uniform(file, dataset, &self.t, Some(0.0))?;
        let s = self.k.shape();
        if s != [self.t.len(), n_dof, n_dof] {
            return Err(BemError::Shape {
                file: file.into(),
                dataset: dataset.into(),
                expected: format!("[{}, {n_dof}, {n_dof}]", self.t.len()),
                found: format!("{s:?}"),
            });
        }
        Ok(())
    }

    /// Sample step (s).
    pub fn dt(&self) -> f64 {
        self.t[1] - self.t[0]
    }

    /// Whether the kernel is sampled on the step `h` (to a relative 1e-9, the convolution's own
    /// on-grid test).
    pub fn on_step(&self, h: f64) -> bool {
        (self.dt() - h).abs() <= 1e-9 * h.abs()
    }

    /// The kernel on the grid τ_m = m·h, m = 0 … ⌊T/h⌋ (T the last sample time: the same
    /// length), so that a run on the fixed step h convolves on its own grid (the fast path,
    /// [`crate::forces::radiation`]) instead of interpolating the history at every evaluation.
    ///
    /// Cubic Lagrange interpolation through the four samples around τ = (n + s)Δ:
    ///
    /// ```text
    /// K(τ) = −s(s−1)(s−2)/6 K_{n−1} + (s+1)(s−1)(s−2)/2 K_n − (s+1)s(s−2)/2
    /// K_{n+1}
    ///        + (s+1)s(s−1)/6 K_{n+2},
    /// ```
    ///
    /// with K even about 0 (K_{−1} = K_1: K(t) = (2/π)∫B cos ωt dω) and extended linearly
    /// past
    /// the last sample. Exact on the samples and for cubics; the error is ≤ Δ⁴ max|K⁗|/24
    /// (1.1e-7 of the peak for e^{−t²/4} cos 3t at Δ = 0.015 s, the unit test).
    pub fn resampled(&self, h: f64) -> RadiationIrf {
        let nt = self.t.len();
        let dt = self.dt();
        let t_end = self.t[nt - 1];
        // at least two samples (a step longer than the kernel: K(0) and K = 0 past its end), so
        // the result has a step (`dt`); fuzz/regressions/*/…_longer_than_irf panicked here
        let m = ((t_end / h + 1e-9).floor() as usize + 1).max(2);
        let sh = self.k.shape();
        let (n, nj) = (sh[1], sh[2]);
        let mut k = Array3::<f64>::zeros((m, n, nj));
        let sample = |idx: isize, i: usize, j: usize| -> f64 {
            if idx < 0 {
                self.k[[(-idx) as usize, i, j]] // even about 0
            } else if idx as usize >= nt {
                let last = nt - 1; // linear past the end
                let extra = (idx as usize - last) as f64;
                self.k[[last, i, j]] + extra * (self.k[[last, i, j]] - self.k[[last - 1, i, j]])
            } else {
                self.k[[idx as usize, i, j]]
            }
        };
        for mm in 0..m {
            if mm as f64 * h > t_end * (1.0 + 1e-9) {
                continue; // past the kernel's end: K = 0
            }
            let x = mm as f64 * h / dt;
            // on a sample (to round-off of m·h/Δ): take it as it is
            let (base, s) = {
                let r = x.round();
                if (x - r).abs() < 1e-9 {
                    (r as isize, 0.0)
                } else {
                    (x.floor() as isize, x - x.floor())
                }
            };
            for i in 0..n {
                for j in 0..nj {
                    if s == 0.0 {
                        k[[mm, i, j]] = sample(base, i, j);
                        continue;
                    }
                    let (p0, p1, p2, p3) = (
                        sample(base - 1, i, j),
                        sample(base, i, j),
                        sample(base + 1, i, j),
                        sample(base + 2, i, j),
                    );
                    k[[mm, i, j]] = -s * (s - 1.0) * (s - 2.0) / 6.0 * p0
                        + (s + 1.0) * (s - 1.0) * (s - 2.0) / 2.0 * p1
                        - (s + 1.0) * s * (s - 2.0) / 2.0 * p2
                        + (s + 1.0) * s * (s - 1.0) / 6.0 * p3;
                }
            }
        }
        RadiationIrf {
            t: (0..m).map(|mm| mm as f64 * h).collect(),
            k,
        }
    }
}

impl ExcitationIrf {
    /// Excitation IRF (paper eq. 13), the inverse Fourier transform of X(ω) (e^{+iωt}):
    ///   K_e(t) = (1/π) ∫₀^∞ Re{X(ω) e^{iωt}} dω = (1/π) ∫ (Re X cos ωt − Im X sin
    /// ωt) dω,
    /// so that F(t) = ∫ K_e(τ) η(t − τ) dτ gives F = Re{X a e^{iωt}} for η = a cos ωt.
    ///
    /// Low-frequency end: unlike B(ω), X(ω) does not vanish as ω → 0 (heave: X → ρgA_wp),
    /// and
    /// cutting the integral at ω_first would leave a slowly decaying ringing sin(ω_first t)/t in
    /// K_e. The grid is therefore extended to ω = 0 with the real value X(0) := Re X(ω_first)
    /// (X(0) is real for a real kernel), linear in between.
    pub fn compute(data: &BemData, opts: &IrfOptions) -> Self {
        let t = uniform_grid(
            -opts.excitation_half_duration,
            opts.excitation_half_duration,
            opts.excitation_dt,
        );
        let n = data.n_dof();
        let nb = data.headings.len();
        let nw = data.omega.len() + 1;
        let omega: Vec<f64> = std::iter::once(0.0)
            .chain(data.omega.iter().copied())
            .collect();
        let mut k = Array3::<f64>::zeros((t.len(), n, nb));
        let mut re = vec![0.0; nw];
        let mut im = vec![0.0; nw];
        for i in 0..n {
            for b in 0..nb {
                for w in 1..nw {
                    let x: Complex64 = data.excitation[[i, b, w - 1]];
                    re[w] = x.re;
                    im[w] = x.im;
                }
                re[0] = re[1];
                im[0] = 0.0;
                if re.iter().chain(im.iter()).all(|v| *v == 0.0) {
                    continue;
                }
                for (m, &tm) in t.iter().enumerate() {
                    let c = cos_sin_transform(&omega, &re, tm).0;
                    let s = cos_sin_transform(&omega, &im, tm).1;
                    k[[m, i, b]] = (c - s) / PI;
                }
            }
        }
        ExcitationIrf { t, k }
    }

    /// Checks the grid (uniform, ≥ 2 samples) and the shape.
    pub fn validate(
        &self,
        file: &std::path::Path,
        dataset: &str,
        n_dof: usize,
        n_headings: usize,
    ) -> Result<(), BemError> {
        check_uniform(file, dataset, &self.t, None)?;
        let s = self.k.shape();
        if s != [self.t.len(), n_dof, n_headings] {
            return Err(BemError::Shape {
                file: file.into(),
                dataset: dataset.into(),
                expected: format!("[{}, {n_dof}, {n_headings}]", self.t.len()),
                found: format!("{s:?}"),
            });
        }
        Ok(())
    }
}

fn check_uniform(
    file: &std::path::Path,
    dataset: &str,
    t: &[f64],
    start: Option<f64>,
) -> Result<(), BemError> {
    if t.len() < 2 {
        return Err(BemError::invalid(
            file,
            dataset,
            format!("needs at least 2 time samples, found {}", t.len()),
        ));
    }
    if let Some(i) = t.windows(2).position(|p| !(p[1] > p[0])) {
        return Err(BemError::NotIncreasing {
            file: file.into(),
            dataset: dataset.into(),
            index: i + 1,
            prev: t[i],
            value: t[i + 1],
        });
    }
    let dt = t[1] - t[0];
    let span = t[t.len() - 1] - t[0];
    if t.windows(2)
        .any(|p| ((p[1] - p[0]) - dt).abs() > 1e-6 * span.max(1.0))
    {
        return Err(BemError::invalid(
            file,
            dataset,
            "time samples must be uniformly spaced",
        ));
    }
    if let Some(s) = start {
        if (t[0] - s).abs() > 1e-9 * span.max(1.0) {
            return Err(BemError::invalid(
                file,
                dataset,
                format!("must start at t = {s}, starts at {}", t[0]),
            ));
        }
    }
    Ok(())
}

/// A∞ from A(ω) and B(ω) by the Kramers–Kronig relation (Ogilvie 1964):
///   A(ω) = A∞ + (2/π) PV∫₀^∞ B(ν) / (ν² − ω²) dν,
/// so A∞ = A(ω) − (2/π) PV∫ B(ν)/(ν² − ω²) dν, evaluated with B piecewise linear
/// over the file's
/// range (exact logarithmic integrals per interval, see `kk_interval`) at the midpoints of the
/// intervals in the middle half of the grid, and averaged there. The neglected tail above ω_last
/// biases every estimate by ≈ (2/π)∫_{ω_last}^∞ B/ν² dν, small when B has decayed.
pub fn estimate_added_mass_inf(
    omega: &[f64],
    added_mass: &Array3<f64>,
    radiation_damping: &Array3<f64>,
) -> Array2<f64> {
    let nw = omega.len();
    let n = added_mass.shape()[1];
    let mut out = Array2::<f64>::zeros((n, n));
    let lo = nw / 4;
    let hi = (3 * nw / 4).max(lo + 1).min(nw - 1);
    let mut b = vec![0.0; nw];
    for i in 0..n {
        for j in 0..n {
            for w in 0..nw {
                b[w] = radiation_damping[[w, i, j]];
            }
            let mut sum = 0.0;
            let mut cnt = 0.0;
            for m in lo..hi {
                let wm = 0.5 * (omega[m] + omega[m + 1]);
                let am = 0.5 * (added_mass[[m, i, j]] + added_mass[[m + 1, i, j]]);
                let mut pv = 0.0;
                for q in 0..nw - 1 {
                    pv += kk_interval(omega[q], omega[q + 1], b[q], b[q + 1], wm);
                }
                sum += am - 2.0 / PI * pv;
                cnt += 1.0;
            }
            out[[i, j]] = sum / cnt;
        }
    }
    out
}

/// PV ∫_a^b (fa + s(ν − a)) / (ν² − ω²) dν, exact, with
///   1/(ν² − ω²) = (1/2ω)[1/(ν − ω) − 1/(ν + ω)],  ∫ ν/(ν² − ω²) dν = ½
/// ln|ν² − ω²|,
/// ω not a node.
fn kk_interval(a: f64, b: f64, fa: f64, fb: f64, w: f64) -> f64 {
    let s = (fb - fa) / (b - a);
    let c0 = fa - s * a; // F(ν) = c0 + s ν
    let l = |x: f64| ((x - w).abs() / (x + w)).ln() / (2.0 * w); // ∫ dν/(ν²−ω²)
    let m = |x: f64| 0.5 * (x * x - w * w).abs().ln(); // ∫ ν dν/(ν²−ω²)
    c0 * (l(b) - l(a)) + s * (m(b) - m(a))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Resampling an even, smooth kernel K(t) = e^{−t²/4} cos 3t sampled at Δ = 0.015 s onto
    /// h = 0.01 and 0.025 s: within 1e-6 of its peak of the exact values (the bound Δ⁴
    /// max|K⁗|/24
    /// is 1.7e-7); onto h = 2Δ it keeps the samples exactly; the length stays.
    #[test]
    fn test_irf_resampled_cubic() {
        let f = |t: f64| (-t * t / 4.0).exp() * (3.0 * t).cos();
        let dt = 0.015;
        let nt = 1334; // to 19.995 s
        let t: Vec<f64> = (0..nt).map(|n| n as f64 * dt).collect();
        let mut k = Array3::zeros((nt, 1, 1));
        for (n, &tn) in t.iter().enumerate() {
            k[[n, 0, 0]] = f(tn);
        }
        let irf = RadiationIrf { t, k };
        for h in [0.01, 0.025] {
            let r = irf.resampled(h);
            assert!(r.on_step(h) && !irf.on_step(h));
            assert_eq!(r.t.len(), (19.995 / h + 1e-9).floor() as usize + 1);
            let worst =
                r.t.iter()
                    .enumerate()
                    .map(|(m, &tm)| (r.k[[m, 0, 0]] - f(tm)).abs())
                    .fold(0.0, f64::max);
            eprintln!("h = {h}: largest error {worst:.2e}");
            assert!(worst < 1e-6, "h = {h}: {worst}");
        }
        let r = irf.resampled(2.0 * dt);
        for m in 0..r.t.len() {
            assert_eq!(r.k[[m, 0, 0]], irf.k[[2 * m, 0, 0]]);
        }
    }

    /// A step longer than the kernel (fuzz/regressions/*_longer_than_irf: one sample, then a
    /// panic in `dt`): two samples, K(0) and K = 0 past the end, so `dt` is the step.
    #[test]
    fn test_irf_resampled_onto_a_step_longer_than_the_kernel() {
        let t: Vec<f64> = (0..5).map(|n| n as f64).collect();
        let mut k = Array3::zeros((5, 1, 1));
        k[[0, 0, 0]] = 2.0;
        k[[4, 0, 0]] = 1.0;
        let r = RadiationIrf { t, k }.resampled(100.0);
        assert_eq!(r.t, vec![0.0, 100.0]);
        assert_eq!((r.k[[0, 0, 0]], r.k[[1, 0, 0]]), (2.0, 0.0));
        assert_eq!(r.dt(), 100.0);
    }
}
