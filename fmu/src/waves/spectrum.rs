//! Wave spectra: Pierson–Moskowitz (Bretschneider form in Hs, Tp) and JONSWAP (paper eqs.
//! 15–17).
//!
//! All densities are one-sided, S(ω) in m²·s/rad, with ∫₀^∞ S dω = m₀ = Hs²/16.

use super::{check_positive, WaveError};
use std::f64::consts::PI;

/// JONSWAP spectral width below the peak, σ_a = 0.07 (ω ≤ ωp).
pub const JONSWAP_SIGMA_LOW: f64 = 0.07;
/// JONSWAP spectral width above the peak, σ_b = 0.09 (ω > ωp).
pub const JONSWAP_SIGMA_HIGH: f64 = 0.09;

/// Spectral shape of an irregular sea (case file `spectrum`,
/// FMU `wave.spectrum` 0 = PM, 1 = JONSWAP).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// Pierson–Moskowitz / Bretschneider in (Hs, Tp), eqs. 15–16.
    PiersonMoskowitz,
    /// JONSWAP, eq. 17, peak-enhancement factor γ ≥ 1 (default [`super::DEFAULT_JONSWAP_GAMMA`]
    /// = 3.3; γ = 1 is Pierson–Moskowitz exactly).
    Jonswap {
        /// Peak-enhancement factor γ.
        gamma: f64,
    },
}

/// Pierson–Moskowitz (Bretschneider form in Hs and Tp; paper eqs. 15–16), one-sided,
/// m²·s/rad:
///
/// ```text
/// S_PM(ω) = (5/16) Hs² ωp⁴ ω⁻⁵ exp(−(5/4) (ωp/ω)⁴),   ωp = 2π/Tp,
/// S_PM(ω ≤ 0) = 0
/// ```
///
/// Its peak is at ω = ωp and ∫₀^∞ S_PM dω = Hs²/16 exactly (substitute u = (ωp/ω)⁴).
/// Where exp(·) underflows to 0 (ω ≲ 0.2 ωp · …) the result is 0, never 0·∞.
#[inline]
pub fn pierson_moskowitz(omega: f64, hs: f64, tp: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = 2.0 * PI / tp;
    let q = (wp / omega).powi(4);
    let e = (-1.25 * q).exp();
    if e == 0.0 {
        return 0.0;
    }
    (5.0 / 16.0) * hs * hs * wp.powi(4) * omega.powi(-5) * e
}

/// JONSWAP peak enhancement γ^r, r = exp(−(ω − ωp)² / (2 σ² ωp²)),
/// σ = 0.07 for ω ≤ ωp and 0.09 above.
#[inline]
fn peak_enhancement(omega: f64, wp: f64, gamma: f64) -> f64 {
    let sigma = if omega <= wp {
        JONSWAP_SIGMA_LOW
    } else {
        JONSWAP_SIGMA_HIGH
    };
    let d = omega - wp;
    let r = (-(d * d) / (2.0 * sigma * sigma * wp * wp)).exp();
    gamma.powf(r)
}

/// 8-point Gauss–Legendre nodes (positive half) on [−1, 1].
const GL8_X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// 8-point Gauss–Legendre weights matching [`GL8_X`].
const GL8_W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// Composite 8-point Gauss–Legendre rule of `f` on [a, b] with `panels` equal panels
/// (exact for polynomials of degree 15 on each panel).
fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        let half = 0.5 * h;
        for j in 0..4 {
            sum += GL8_W[j] * half * (f(mid - half * GL8_X[j]) + f(mid + half * GL8_X[j]));
        }
    }
    sum
}

/// Number of Gauss–Legendre panels on each side of the peak in [`jonswap_normalisation`].
const NORMALISATION_PANELS: usize = 200;

/// JONSWAP normalisation C(γ) so that ∫₀^∞ S_J dω = Hs²/16 exactly:
///
/// ```text
/// C(γ) = (Hs²/16) / ∫₀^∞ S_PM(ω) γ^{r(ω)} dω = 1 / ∫₀¹ γ^{r(x(w))} dw,
/// x(w) = ω/ωp = (5/4 / (−ln w))^{1/4}
/// ```
///
/// (substitute x = ω/ωp, then w = exp(−(5/4) x⁻⁴): S_PM dω = (Hs²/16) dw, so the PM part
/// integrates to Hs²/16 exactly and the integrand γ^r is bounded in [1, γ]; C depends on γ
/// only, not on Hs or Tp). Quadrature: composite 8-point Gauss–Legendre with 200 panels on each
/// of [0, e^{−5/4}] and [e^{−5/4}, 1], split at the peak w = e^{−5/4} (x = 1) where σ
/// switches (the integrand's second derivative jumps there). Converged to ~1e-15 (see the tests).
/// γ = 1 returns exactly 1.0 (C·S_PM·1^r ≡ S_PM bit-for-bit).
/// Cost ≈ 3200 evaluations of exp/ln/powf: compute it once ([`SpectrumDensity`]).
pub fn jonswap_normalisation(gamma: f64) -> f64 {
    jonswap_normalisation_with(gamma, NORMALISATION_PANELS)
}

fn jonswap_normalisation_with(gamma: f64, panels: usize) -> f64 {
    if gamma == 1.0 {
        return 1.0;
    }
    let f = |w: f64| {
        let x = (1.25 / (-w.ln())).powf(0.25);
        peak_enhancement(x, 1.0, gamma)
    };
    let wp = (-1.25f64).exp();
    let integral = gauss_legendre(f, 0.0, wp, panels) + gauss_legendre(f, wp, 1.0, panels);
    1.0 / integral
}

/// The normalised JONSWAP density for a precomputed C.
#[inline]
fn jonswap_with(omega: f64, hs: f64, tp: f64, gamma: f64, c: f64) -> f64 {
    if gamma == 1.0 {
        return pierson_moskowitz(omega, hs, tp);
    }
    let pm = pierson_moskowitz(omega, hs, tp);
    if pm == 0.0 {
        return 0.0;
    }
    c * pm * peak_enhancement(omega, 2.0 * PI / tp, gamma)
}

impl Spectrum {
    /// One-sided density S(ω), m²·s/rad, for significant height `hs` (m) and peak period `tp`
    /// (s); 0 for ω ≤ 0.
    ///
    /// - PM: [`pierson_moskowitz`] (eqs. 15–16).
    /// - JONSWAP (eq. 17): S_J(ω) = C(γ) · S_PM(ω) · γ^r,
    ///   r = exp(−(ω − ωp)²/(2σ²ωp²)), σ = 0.07 for ω ≤ ωp, 0.09 above,
    ///   C(γ) from [`jonswap_normalisation`] (∫S_J = Hs²/16).
    ///   γ = 1 returns S_PM itself.
    ///
    /// Parameters are not validated here (see [`SpectrumDensity::new`]). For JONSWAP this
    /// computes C(γ) on every call; for repeated evaluation build a [`SpectrumDensity`].
    pub fn density(&self, omega: f64, hs: f64, tp: f64) -> f64 {
        match *self {
            Spectrum::PiersonMoskowitz => pierson_moskowitz(omega, hs, tp),
            Spectrum::Jonswap { gamma } => {
                jonswap_with(omega, hs, tp, gamma, jonswap_normalisation(gamma))
            }
        }
    }

    /// C(γ) for JONSWAP, 1 for PM.
    pub fn normalisation(&self) -> f64 {
        match *self {
            Spectrum::PiersonMoskowitz => 1.0,
            Spectrum::Jonswap { gamma } => jonswap_normalisation(gamma),
        }
    }

    /// `wave.gamma` must be finite and ≥ 1 for JONSWAP (γ < 1 would make a trough at the peak).
    pub fn validate(&self) -> Result<(), WaveError> {
        match *self {
            Spectrum::PiersonMoskowitz => Ok(()),
            Spectrum::Jonswap { gamma } => {
                if gamma.is_finite() && gamma >= 1.0 {
                    Ok(())
                } else {
                    Err(WaveError::InvalidParameter {
                        name: "wave.gamma",
                        expected:
                            "finite and >= 1 (JONSWAP peak enhancement; 1 = Pierson-Moskowitz)",
                        value: gamma,
                    })
                }
            }
        }
    }
}

/// A spectrum with its sea state fixed and its normalisation C(γ) computed once.
/// [`SpectrumDensity::density`] gives bit-for-bit the same values as [`Spectrum::density`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectrumDensity {
    spectrum: Spectrum,
    hs: f64,
    tp: f64,
    normalisation: f64,
}

impl SpectrumDensity {
    /// Validate (`wave.Hs` > 0, `wave.Tp` > 0, `wave.gamma` ≥ 1, all finite) and compute C(γ).
    pub fn new(spectrum: Spectrum, hs: f64, tp: f64) -> Result<SpectrumDensity, WaveError> {
        check_positive("wave.Hs", hs)?;
        check_positive("wave.Tp", tp)?;
        spectrum.validate()?;
        Ok(SpectrumDensity {
            spectrum,
            hs,
            tp,
            normalisation: spectrum.normalisation(),
        })
    }

    /// S(ω), m²·s/rad (formulas at [`Spectrum::density`]).
    #[inline]
    pub fn density(&self, omega: f64) -> f64 {
        match self.spectrum {
            Spectrum::PiersonMoskowitz => pierson_moskowitz(omega, self.hs, self.tp),
            Spectrum::Jonswap { gamma } => {
                jonswap_with(omega, self.hs, self.tp, gamma, self.normalisation)
            }
        }
    }

    /// C(γ) (1 for PM).
    pub fn normalisation(&self) -> f64 {
        self.normalisation
    }

    /// Peak frequency ωp = 2π/Tp, rad/s.
    pub fn peak_frequency(&self) -> f64 {
        2.0 * PI / self.tp
    }

    /// The spectral shape.
    pub fn spectrum(&self) -> Spectrum {
        self.spectrum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫₀^∞ S dω by an independent rule: composite Simpson in ω on (0, 40 ωp] with 400 000
    /// intervals, plus the analytic ω⁻⁵ tail beyond (S ≈ C (5/16)Hs²ωp⁴ω⁻⁵ there,
    /// γ^r = 1).
    fn integral(s: impl Fn(f64) -> f64, hs: f64, wp: f64, c: f64) -> f64 {
        let b = 40.0 * wp;
        let n = 400_000;
        let h = b / n as f64;
        let mut sum = s(0.0) + s(b);
        for i in 1..n {
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * s(i as f64 * h);
        }
        let tail = c * (5.0 / 16.0) * hs * hs * wp.powi(4) / (4.0 * b.powi(4));
        sum * h / 3.0 + tail
    }

    #[test]
    fn test_waves_spectrum_integral_is_hs2_over_16() {
        // m₀ = ∫S dω = Hs²/16 (definition of Hs = 4√m₀): within 0.5 % (the brief's
        // tolerance; the rule above actually gets ~1e-9) for PM and JONSWAP over several sea
        // states.
        for &(hs, tp) in &[(2.0, 12.0), (2.5, 8.0), (1.0, 4.0)] {
            let wp = 2.0 * PI / tp;
            let m0 = hs * hs / 16.0;
            for spec in [
                Spectrum::PiersonMoskowitz,
                Spectrum::Jonswap { gamma: 1.0 },
                Spectrum::Jonswap { gamma: 3.3 },
                Spectrum::Jonswap { gamma: 7.0 },
            ] {
                let d = SpectrumDensity::new(spec, hs, tp).unwrap();
                let m = integral(|w| d.density(w), hs, wp, d.normalisation());
                assert!(
                    ((m - m0) / m0).abs() < 5e-3,
                    "{spec:?} Hs={hs} Tp={tp}: m0={m} expected {m0}"
                );
                assert!(
                    ((m - m0) / m0).abs() < 1e-7,
                    "{spec:?}: the normalisation is exact, got {m} vs {m0}"
                );
            }
        }
    }

    #[test]
    fn test_waves_spectrum_normalisation_converged() {
        // C(γ) with 200 panels equals 800 panels to 1e-13 (the quadrature is converged), and is
        // close to Goda's fit C ≈ 1 − 0.287 ln γ (DNV-RP-C205 eq. 3.5.5.4; ~1 % fit) for
        // γ = 3.3.
        for &g in &[1.5, 3.3, 7.0, 20.0] {
            let c1 = jonswap_normalisation_with(g, 200);
            let c2 = jonswap_normalisation_with(g, 800);
            assert!((c1 - c2).abs() < 1e-13, "gamma={g}: {c1} vs {c2}");
            assert!(c1 < 1.0 && c1 > 1.0 / g);
        }
        let c = jonswap_normalisation(3.3);
        eprintln!(
            "C(3.3) = {c:.12}, Goda fit 1 - 0.287 ln 3.3 = {:.6}",
            1.0 - 0.287 * 3.3f64.ln()
        );
        assert!(
            (c / (1.0 - 0.287 * 3.3f64.ln()) - 1.0).abs() < 0.02,
            "C(3.3) = {c}"
        );
        // The Gauss–Legendre rule is exact for degree 15: ∫₋₁¹ x¹⁴ dx = 2/15.
        let q = gauss_legendre(|x| x.powi(14), -1.0, 1.0, 1);
        assert!((q - 2.0 / 15.0).abs() < 1e-15);
    }

    #[test]
    fn test_waves_spectrum_peak() {
        // Both spectra peak at ωp = 2π/Tp (dS/dω = 0 there for the Bretschneider form), and the
        // JONSWAP/PM ratio at the peak is C(γ)·γ (r(ωp) = 1). Tolerances: float rounding.
        let (hs, tp) = (2.5, 8.0);
        let wp = 2.0 * PI / tp;
        let gamma = 3.3;
        let j = SpectrumDensity::new(Spectrum::Jonswap { gamma }, hs, tp).unwrap();
        let p = SpectrumDensity::new(Spectrum::PiersonMoskowitz, hs, tp).unwrap();
        let ratio = j.density(wp) / p.density(wp);
        assert!(
            (ratio / (j.normalisation() * gamma) - 1.0).abs() < 1e-14,
            "ratio {ratio}"
        );
        for d in [&j, &p] {
            let sp = d.density(wp);
            for &f in &[0.98, 0.99, 0.999, 1.001, 1.01, 1.02] {
                assert!(
                    d.density(f * wp) < sp,
                    "{:?} not maximal at wp",
                    d.spectrum()
                );
            }
        }
        // PM peak value: (5/16) Hs² ωp⁻¹ e^{−5/4}.
        let peak = 5.0 / 16.0 * hs * hs / wp * (-1.25f64).exp();
        assert!((p.density(wp) / peak - 1.0).abs() < 1e-14);
        // Spectrum::density (C recomputed) is bit-for-bit SpectrumDensity::density. The inputs
        // pass through black_box: with constant arguments LLVM may fold one call's exp/powf at
        // compile time (its own libm evaluation, last bits apart from glibc's at run time) and
        // not the other's — seen at ω = 0.3 once the crate's inlining changed.
        use std::hint::black_box;
        let jb = SpectrumDensity::new(
            Spectrum::Jonswap {
                gamma: black_box(gamma),
            },
            black_box(hs),
            black_box(tp),
        )
        .unwrap();
        for &w in &[0.3, wp, 1.7] {
            let (w, hs, tp) = (black_box(w), black_box(hs), black_box(tp));
            let g = black_box(gamma);
            assert_eq!(
                Spectrum::Jonswap { gamma: g }.density(w, hs, tp),
                jb.density(w)
            );
        }
        // Zero (not NaN) at and below 0 and where exp underflows.
        for &w in &[-1.0, 0.0, 1e-80, 1e-3] {
            assert_eq!(j.density(w), 0.0);
            assert_eq!(p.density(w), 0.0);
        }
    }

    #[test]
    fn test_waves_spectrum_jonswap_gamma_one_is_pm() {
        // JONSWAP with γ = 1 ≡ PM bit-for-bit (C special-cased to exactly 1).
        assert_eq!(jonswap_normalisation(1.0), 1.0);
        let j = SpectrumDensity::new(Spectrum::Jonswap { gamma: 1.0 }, 2.0, 12.0).unwrap();
        let p = SpectrumDensity::new(Spectrum::PiersonMoskowitz, 2.0, 12.0).unwrap();
        for i in 0..2000 {
            let w = 0.001 * i as f64 * 3.0;
            assert_eq!(j.density(w).to_bits(), p.density(w).to_bits());
        }
    }
}
