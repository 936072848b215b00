//! # Waves — linear (Airy) wave kinematics for the time-domain excitation force
//!
//! A [`WaveField`] is built once from a [`WaveSpec`] (what the user asked for), a [`Ramp`], the
//! water depth and g. It reduces every wave kind to a set of [`WaveComponent`]s so that the
//! free-surface elevation is, for a long-crested sea travelling toward direction β (radians,
//! 0 = toward +x, counter-clockwise seen from above, z up),
//!
//! ```text
//! η(x, y, t) = r(t) · Σ_i a_i cos(ω_i t − k_i (x cos β + y sin β) + φ_i)
//! ```
//!
//! with r(t) the ramp ([`ramp`]), k_i from the dispersion relation ω² = g k tanh(k h)
//! ([`dispersion`]). The excitation force (elsewhere) uses the same components:
//! F(t) = r(t) Σ_i Re{X(ω_i, β) a_i e^{i(ω_i t + φ_i)}} at the body (paper eq. 18).
//!
//! | kind | file | components |
//! |---|---|---|
//! | [`WaveSpec::Still`] | — | none; η ≡ 0 |
//! | [`WaveSpec::Regular`] | [`regular`] | one, a = H/2, φ = 0 (crest at the origin at t = 0) |
//! | [`WaveSpec::Irregular`] | [`irregular`] | n equally spaced ω, a_i = √(2 S(ω_i) Δω) (1) |
//! | [`WaveSpec::Elevation`] | [`imported`] | real FFT of the record (2) |
//!
//! (1) with seeded random phases ([`spectrum`], [`rng`]). (2) The record itself is used on the
//! crest line through the origin.
//!
//! Equation numbers refer to Ogden et al., "HydroChrono", EWTEC 2023.
//!
//! Evaluation ([`WaveField::elevation`], [`WaveField::kinematics`]: particle velocity and
//! acceleration, [`kinematics`]) never allocates: it is called every time step.

pub mod dispersion;
pub mod harmonic_table;
pub mod imported;
pub mod irregular;
pub mod kinematics;
pub mod phasors;
pub mod ramp;
pub mod regular;
pub mod rng;
pub mod spectrum;

pub use dispersion::wavenumber;
pub use harmonic_table::HarmonicTable;
pub use kinematics::{Kinematics, Stretching};
pub use phasors::Phasors;
pub use ramp::Ramp;
pub use rng::Rng;
pub use spectrum::{jonswap_normalisation, pierson_moskowitz, Spectrum, SpectrumDensity};

use std::f64::consts::PI;

/// Default lowest frequency of an irregular sea: ω_min = 2π · 0.001 rad/s (0.001 Hz), as in
/// HydroChrono's IEA Task 10 irregular-wave reference (1000 frequencies, 0.001–1 Hz).
pub const DEFAULT_OMEGA_MIN: f64 = 2.0 * PI * 0.001;
/// Default highest frequency of an irregular sea: ω_max = 2π · 1.0 rad/s (1 Hz), as in
/// HydroChrono's IEA Task 10 irregular-wave reference.
pub const DEFAULT_OMEGA_MAX: f64 = 2.0 * PI * 1.0;
/// Default number of irregular-wave components: 1000 (HydroChrono's Task 10 reference). With the
/// default range this gives Δω = 2π · 0.001 rad/s, i.e. a repeat period of 1000 s.
pub const DEFAULT_N_FREQUENCIES: usize = 1000;
/// Default JONSWAP peak-enhancement factor γ = 3.3 (the North Sea value of Hasselmann et al.
/// 1973).
pub const DEFAULT_JONSWAP_GAMMA: f64 = 3.3;

/// Why a wave description was rejected. Every message names the parameter (with the FMU / case
/// file name where there is one, e.g. `wave.Hs`) and the form that was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WaveError {
    /// A scalar parameter is not finite or out of its range.
    #[error("{name} must be {expected}, got {value}")]
    InvalidParameter {
        /// Parameter name, e.g. `wave.Hs`.
        name: &'static str,
        /// Expected form, e.g. `finite and > 0`.
        expected: &'static str,
        /// The value that was given.
        value: f64,
    },
    /// The irregular-sea frequency range is empty or reversed.
    #[error(
        "wave.omega_min must be < wave.omega_max (rad/s), \
         got omega_min = {omega_min} and omega_max = {omega_max}"
    )]
    FrequencyRange {
        /// Lowest frequency given (rad/s).
        omega_min: f64,
        /// Highest frequency given (rad/s).
        omega_max: f64,
    },
    /// Too few irregular-sea components for an equally spaced grid with both ends included.
    #[error(
        "wave.n_frequencies must be >= 2 (equally spaced from omega_min to omega_max), got {0}"
    )]
    TooFewFrequencies(usize),
    /// An imported elevation record has different numbers of times and η values.
    #[error(
        "imported wave elevation: times and eta must have the same length, \
         got {times} times and {eta} eta values"
    )]
    RecordLengthMismatch {
        /// Number of time samples.
        times: usize,
        /// Number of elevation samples.
        eta: usize,
    },
    /// An imported elevation record is too short.
    #[error("imported wave elevation: the record needs at least 2 samples, got {0}")]
    RecordTooShort(usize),
    /// An imported elevation record has a non-finite time or η.
    #[error("imported wave elevation: {name}[{index}] must be finite, got {value}")]
    RecordNotFinite {
        /// `times` or `eta`.
        name: &'static str,
        /// Zero-based sample index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Imported elevation times are not strictly increasing.
    #[error(
        "imported wave elevation: times must be strictly increasing, \
         got times[{index}] = {next} after times[{prev_index}] = {prev}",
        prev_index = .index - 1
    )]
    RecordNotIncreasing {
        /// Zero-based index of the sample that is not later than its predecessor.
        index: usize,
        /// `times[index − 1]` (s).
        prev: f64,
        /// `times[index]` (s).
        next: f64,
    },
}

/// Check that `value` is finite and > 0.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<f64, WaveError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(WaveError::InvalidParameter {
            name,
            expected: "finite and > 0",
            value,
        })
    }
}

/// Check that `value` is finite (directions, in radians).
pub(crate) fn check_direction(name: &'static str, value: f64) -> Result<f64, WaveError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(WaveError::InvalidParameter {
            name,
            expected: "finite (radians)",
            value,
        })
    }
}

/// What the user asks for. Directions are in **radians** here (degrees only in files and FMU
/// parameters); β = 0 travels toward +x, β = π/2 toward +y.
#[derive(Debug, Clone, PartialEq)]
pub enum WaveSpec {
    /// Still water: η ≡ 0, no excitation.
    Still,
    /// Regular (Airy) wave of height H = 2a (m) and period T (s).
    Regular {
        /// Wave height H (crest to trough), m; > 0.
        height: f64,
        /// Period T, s; > 0.
        period: f64,
        /// Direction β, rad.
        direction: f64,
    },
    /// Irregular long-crested sea from a spectrum (paper eqs. 15–18).
    Irregular {
        /// Spectral shape.
        spectrum: Spectrum,
        /// Significant wave height Hs, m; > 0.
        hs: f64,
        /// Peak period Tp, s; > 0.
        tp: f64,
        /// Direction β, rad.
        direction: f64,
        /// Seed of the phase generator ([`Rng`]); the same seed gives the same sea everywhere.
        seed: u64,
        /// Number of components n ≥ 2 (default [`DEFAULT_N_FREQUENCIES`] = 1000).
        n_frequencies: usize,
        /// Lowest component frequency, rad/s, ≥ 0 (default [`DEFAULT_OMEGA_MIN`] = 2π·0.001).
        omega_min: f64,
        /// Highest component frequency, rad/s, > omega_min
        /// (default [`DEFAULT_OMEGA_MAX`] = 2π·1).
        omega_max: f64,
    },
    /// Imported elevation record η(t) at the origin (paper eqs. 12–13 use it directly).
    Elevation {
        /// Sample times, s; strictly increasing, ≥ 2 samples.
        times: Vec<f64>,
        /// Elevation at the origin at those times, m; finite.
        eta: Vec<f64>,
        /// Direction β, rad (used to carry the record to points off the origin's crest line).
        direction: f64,
    },
}

impl WaveSpec {
    /// An irregular sea with the defaults: [`DEFAULT_N_FREQUENCIES`] components from
    /// [`DEFAULT_OMEGA_MIN`] to [`DEFAULT_OMEGA_MAX`].
    pub fn irregular(spectrum: Spectrum, hs: f64, tp: f64, direction: f64, seed: u64) -> WaveSpec {
        WaveSpec::Irregular {
            spectrum,
            hs,
            tp,
            direction,
            seed,
            n_frequencies: DEFAULT_N_FREQUENCIES,
            omega_min: DEFAULT_OMEGA_MIN,
            omega_max: DEFAULT_OMEGA_MAX,
        }
    }
}

/// One linear wave component: a cos(ω t − k (x cos β + y sin β) + φ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveComponent {
    /// Angular frequency ω, rad/s.
    pub omega: f64,
    /// Amplitude a, m.
    pub amplitude: f64,
    /// Phase φ, rad.
    pub phase: f64,
    /// Wavenumber k from ω² = g k tanh(k h), rad/m.
    pub k: f64,
}

/// Σ_i a_i cos(ω_i t − k_i s + φ_i), s = x cos β + y sin β (no ramp, no allocation).
#[inline]
pub(crate) fn sum_components(components: &[WaveComponent], s: f64, t: f64) -> f64 {
    components
        .iter()
        .map(|c| c.amplitude * (c.omega * t - c.k * s + c.phase).cos())
        .sum()
}

/// A validated wave description, ready to evaluate. Build with [`WaveField::new`].
#[derive(Debug, Clone)]
pub struct WaveField {
    spec: WaveSpec,
    ramp: Ramp,
    depth: Option<f64>,
    g: f64,
    direction: f64,
    cos_dir: f64,
    sin_dir: f64,
    components: Vec<WaveComponent>,
    /// An upper bound of |η| anywhere and at any time: Σ |a_i| (and the imported record's
    /// largest |η|), [`WaveField::elevation_bound`].
    eta_bound: f64,
}

impl WaveField {
    /// Validate `spec`, `ramp`, `depth` and `g` and build the components.
    ///
    /// - `depth`: water depth h (m), `None` = infinite depth (k = ω²/g); `Some(h)` needs h finite
    ///   and > 0.
    /// - `g`: gravitational acceleration (m/s²), finite and > 0 (BEM files carry 9.81 or 9.80665).
    /// - `ramp`: duration finite and ≥ 0 (0 = no ramp).
    ///
    /// Errors name the offending parameter ([`WaveError`]).
    pub fn new(
        spec: WaveSpec,
        ramp: Ramp,
        depth: Option<f64>,
        g: f64,
    ) -> Result<WaveField, WaveError> {
        check_positive("g", g)?;
        if let Some(h) = depth {
            if !(h.is_finite() && h > 0.0) {
                return Err(WaveError::InvalidParameter {
                    name: "depth",
                    expected: "finite and > 0 (use None for infinite depth)",
                    value: h,
                });
            }
        }
        ramp.validate()?;
        let (direction, components) = match &spec {
            WaveSpec::Still => (0.0, Vec::new()),
            WaveSpec::Regular {
                height,
                period,
                direction,
            } => {
                let d = check_direction("wave.direction", *direction)?;
                (d, vec![regular::component(*height, *period, depth, g)?])
            }
            WaveSpec::Irregular {
                spectrum,
                hs,
                tp,
                direction,
                seed,
                n_frequencies,
                omega_min,
                omega_max,
            } => {
                let d = check_direction("wave.direction", *direction)?;
                let comps = irregular::components(
                    *spectrum,
                    *hs,
                    *tp,
                    *seed,
                    *n_frequencies,
                    *omega_min,
                    *omega_max,
                    depth,
                    g,
                )?;
                (d, comps)
            }
            WaveSpec::Elevation {
                times,
                eta,
                direction,
            } => {
                let d = check_direction("wave.direction", *direction)?;
                imported::validate(times, eta)?;
                (d, imported::fft_components(times, eta, depth, g))
            }
        };
        // |η| ≤ r Σ |a_i| with the ramp r ≤ 1; an imported record at the origin is
        // interpolated
        let mut eta_bound: f64 = components.iter().map(|c| c.amplitude.abs()).sum();
        if let WaveSpec::Elevation { eta, .. } = &spec {
            eta_bound = eta.iter().fold(eta_bound, |m, v| m.max(v.abs()));
        }
        Ok(WaveField {
            spec,
            ramp,
            depth,
            g,
            direction,
            cos_dir: direction.cos(),
            sin_dir: direction.sin(),
            components,
            eta_bound,
        })
    }

    /// An upper bound of |η| (m) over all points and times: a point deeper than it is under
    /// water whatever the wave (its elevation need not be computed).
    pub fn elevation_bound(&self) -> f64 {
        self.eta_bound
    }

    /// The linear components (empty for still water). For the imported kind these are the FFT
    /// components of the (uniformly resampled) record, see [`imported`].
    pub fn components(&self) -> &[WaveComponent] {
        &self.components
    }

    /// Wave direction β, rad (0 for still water).
    pub fn direction(&self) -> f64 {
        self.direction
    }

    /// The ramp applied to the elevation (and to the excitation force built from it).
    pub fn ramp(&self) -> &Ramp {
        &self.ramp
    }

    /// The specification this field was built from.
    pub fn spec(&self) -> &WaveSpec {
        &self.spec
    }

    /// Water depth, m (`None` = infinite).
    pub fn depth(&self) -> Option<f64> {
        self.depth
    }

    /// Gravitational acceleration used for the dispersion relation, m/s².
    pub fn g(&self) -> f64 {
        self.g
    }

    /// True for still water (η ≡ 0, no excitation).
    pub fn is_still(&self) -> bool {
        matches!(self.spec, WaveSpec::Still)
    }

    /// Free-surface elevation η(x, y, t), m, ramp included. No allocation.
    ///
    /// - Still: 0.
    /// - Regular, irregular: r(t) Σ_i a_i cos(ω_i t − k_i s + φ_i), s = x cos β + y sin β,
    ///   for all t.
    /// - Elevation (imported): 0 outside [t_first, t_last] (at every point). Inside, on the crest
    ///   line through the origin (s = 0 exactly, which includes x = y = 0) it is r(t) times the
    ///   record linearly interpolated, so the record is reproduced exactly at its sample times;
    ///   elsewhere it is r(t) times the FFT component sum. The two agree at the uniform-grid
    ///   times; between them they differ by the difference between linear and trigonometric
    ///   interpolation of the record.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        let s = x * self.cos_dir + y * self.sin_dir;
        match &self.spec {
            WaveSpec::Still => 0.0,
            WaveSpec::Regular { .. } | WaveSpec::Irregular { .. } => {
                let r = self.ramp.factor(t);
                if r == 0.0 {
                    0.0
                } else {
                    r * sum_components(&self.components, s, t)
                }
            }
            WaveSpec::Elevation { times, eta, .. } => {
                if !(t >= times[0] && t <= times[times.len() - 1]) {
                    return 0.0;
                }
                let r = self.ramp.factor(t);
                if r == 0.0 {
                    0.0
                } else if s == 0.0 {
                    r * imported::interpolate(times, eta, t)
                } else {
                    r * sum_components(&self.components, s, t)
                }
            }
        }
    }

    /// η(0, 0, t), m, ramp included (the FMU output `wave.elevation`).
    pub fn elevation_at_origin(&self, t: f64) -> f64 {
        self.elevation(0.0, 0.0, t)
    }

    /// The imported record (times, η) for [`WaveSpec::Elevation`], `None` otherwise. Used by the
    /// excitation-IRF convolution (paper eqs. 12–13). The ramp is not applied to it.
    pub fn elevation_record(&self) -> Option<(&[f64], &[f64])> {
        match &self.spec {
            WaveSpec::Elevation { times, eta, .. } => Some((times.as_slice(), eta.as_slice())),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    fn err_msg(r: Result<WaveField, WaveError>) -> String {
        r.expect_err("expected a WaveError").to_string()
    }

    #[test]
    fn test_waves_error_messages_name_the_parameter() {
        // Each WaveError path, with its message: the parameter name and the expected form (the
        // field's own parameters and regular waves here; irregular and imported: the next two).
        let reg = |h: f64, p: f64, d: f64| WaveSpec::Regular {
            height: h,
            period: p,
            direction: d,
        };
        let m = err_msg(WaveField::new(
            reg(1.0, 8.0, 0.0),
            Ramp::none(),
            None,
            -9.81,
        ));
        assert_eq!(m, "g must be finite and > 0, got -9.81");
        let m = err_msg(WaveField::new(
            reg(1.0, 8.0, 0.0),
            Ramp::none(),
            Some(0.0),
            G,
        ));
        assert_eq!(
            m,
            "depth must be finite and > 0 (use None for infinite depth), got 0"
        );
        let m = err_msg(WaveField::new(reg(1.0, 8.0, 0.0), Ramp::new(-5.0), None, G));
        assert_eq!(m, "wave.ramp must be finite and >= 0 (s), got -5");
        let m = err_msg(WaveField::new(reg(0.0, 8.0, 0.0), Ramp::none(), None, G));
        assert_eq!(m, "wave.height must be finite and > 0, got 0");
        let m = err_msg(WaveField::new(
            reg(1.0, f64::NAN, 0.0),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(m, "wave.period must be finite and > 0, got NaN");
        let m = err_msg(WaveField::new(
            reg(1.0, 8.0, f64::INFINITY),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(m, "wave.direction must be finite (radians), got inf");
    }

    /// The irregular-sea WaveError paths, with their messages.
    #[test]
    fn test_waves_error_messages_irregular() {
        let irr = |spectrum: Spectrum, hs: f64, tp: f64, n: usize, wmin: f64, wmax: f64| {
            WaveSpec::Irregular {
                spectrum,
                hs,
                tp,
                direction: 0.0,
                seed: 1,
                n_frequencies: n,
                omega_min: wmin,
                omega_max: wmax,
            }
        };
        let pm = Spectrum::PiersonMoskowitz;
        let m = err_msg(WaveField::new(
            irr(pm, -1.0, 12.0, 10, 0.1, 2.0),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(m, "wave.Hs must be finite and > 0, got -1");
        let m = err_msg(WaveField::new(
            irr(pm, 2.0, 0.0, 10, 0.1, 2.0),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(m, "wave.Tp must be finite and > 0, got 0");
        let js = Spectrum::Jonswap { gamma: 0.5 };
        let m = err_msg(WaveField::new(
            irr(js, 2.0, 8.0, 10, 0.1, 2.0),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(
            m,
            "wave.gamma must be finite and >= 1 \
             (JONSWAP peak enhancement; 1 = Pierson-Moskowitz), got 0.5"
        );
        let m = err_msg(WaveField::new(
            irr(pm, 2.0, 8.0, 1, 0.1, 2.0),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(
            m,
            "wave.n_frequencies must be >= 2 (equally spaced from omega_min to omega_max), got 1"
        );
        let m = err_msg(WaveField::new(
            irr(pm, 2.0, 8.0, 10, 2.0, 2.0),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(
            m,
            "wave.omega_min must be < wave.omega_max (rad/s), got omega_min = 2 and omega_max = 2"
        );
        let m = err_msg(WaveField::new(
            irr(pm, 2.0, 8.0, 10, -0.1, 2.0),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(
            m,
            "wave.omega_min must be finite and >= 0 (rad/s), got -0.1"
        );
        let m = err_msg(WaveField::new(
            irr(pm, 2.0, 8.0, 10, 0.1, f64::INFINITY),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(m, "wave.omega_max must be finite and > 0 (rad/s), got inf");
    }

    /// SpectrumDensity validates on its own as well.
    #[test]
    fn test_waves_error_messages_spectrum_density() {
        let e = SpectrumDensity::new(Spectrum::Jonswap { gamma: f64::NAN }, 2.0, 8.0).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("wave.gamma must be finite and >= 1"),
            "{e}"
        );
    }

    /// The imported-elevation WaveError paths, with their messages.
    #[test]
    fn test_waves_error_messages_elevation() {
        let el = |times: Vec<f64>, eta: Vec<f64>| WaveSpec::Elevation {
            times,
            eta,
            direction: 0.0,
        };
        let m = err_msg(WaveField::new(
            el(vec![0.0, 1.0], vec![0.0]),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(
            m,
            "imported wave elevation: times and eta must have the same length, \
             got 2 times and 1 eta values"
        );
        let m = err_msg(WaveField::new(
            el(vec![0.0], vec![0.0]),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(
            m,
            "imported wave elevation: the record needs at least 2 samples, got 1"
        );
        let m = err_msg(WaveField::new(
            el(vec![0.0, f64::NAN], vec![0.0, 0.0]),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(
            m,
            "imported wave elevation: times[1] must be finite, got NaN"
        );
        let m = err_msg(WaveField::new(
            el(vec![0.0, 1.0, 2.0], vec![0.0, 0.0, f64::INFINITY]),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(m, "imported wave elevation: eta[2] must be finite, got inf");
        let m = err_msg(WaveField::new(
            el(vec![0.0, 1.0, 1.0], vec![0.0; 3]),
            Ramp::none(),
            None,
            G,
        ));
        assert_eq!(
            m,
            "imported wave elevation: times must be strictly increasing, \
             got times[2] = 1 after times[1] = 1"
        );
        let bad_dir = WaveSpec::Elevation {
            times: vec![0.0, 1.0],
            eta: vec![0.0; 2],
            direction: f64::NAN,
        };
        let m = err_msg(WaveField::new(bad_dir, Ramp::none(), None, G));
        assert_eq!(m, "wave.direction must be finite (radians), got NaN");
    }

    #[test]
    fn test_waves_elevation_bound_holds() {
        // |η| ≤ Σ|a_i| (the bound a mooring line uses to skip η at its deep points), and it is
        // reached by the regular wave's crest: H/2; an irregular sea's η over 2000 samples stays
        // under it; still water has the bound 0.
        let reg = WaveField::new(
            WaveSpec::Regular {
                height: 2.0,
                period: 7.0,
                direction: 0.3,
            },
            Ramp::none(),
            Some(50.0),
            G,
        )
        .unwrap();
        assert_eq!(reg.elevation_bound(), 1.0);
        let irr = WaveField::new(
            WaveSpec::irregular(Spectrum::Jonswap { gamma: 3.3 }, 2.0, 9.0, 0.0, 7),
            Ramp::none(),
            Some(200.0),
            G,
        )
        .unwrap();
        let b = irr.elevation_bound();
        let worst = (0..2000)
            .map(|i| irr.elevation(0.37 * i as f64, -1.1, 1.7 * i as f64).abs())
            .fold(0.0, f64::max);
        assert!(worst > 0.0 && worst <= b, "{worst} vs {b}");
        assert_eq!(
            WaveField::new(WaveSpec::Still, Ramp::none(), None, G)
                .unwrap()
                .elevation_bound(),
            0.0
        );
    }

    #[test]
    fn test_waves_still_water_is_flat() {
        // Still water: η ≡ 0 everywhere, no components, no record (definition of wave.type = 0).
        let f = WaveField::new(WaveSpec::Still, Ramp::new(10.0), Some(50.0), G).unwrap();
        assert!(f.is_still());
        assert!(f.components().is_empty());
        assert!(f.elevation_record().is_none());
        for &t in &[-1.0, 0.0, 5.0, 100.0] {
            assert_eq!(f.elevation(3.0, -2.0, t), 0.0);
        }
    }

    #[test]
    fn test_waves_ramp_scales_elevation() {
        // η with a ramp = r(t) · η without it (the ramp multiplies the whole sum): checked at
        // t = T_r/2 where r = 1/2, and 0 before t = 0.
        let spec = WaveSpec::Regular {
            height: 2.0,
            period: 7.0,
            direction: 0.3,
        };
        let plain = WaveField::new(spec.clone(), Ramp::none(), None, G).unwrap();
        let ramped = WaveField::new(spec, Ramp::new(20.0), None, G).unwrap();
        let (x, y) = (4.0, 1.0);
        assert!((ramped.elevation(x, y, 10.0) - 0.5 * plain.elevation(x, y, 10.0)).abs() < 1e-15);
        assert_eq!(ramped.elevation(x, y, -1.0), 0.0);
        assert_eq!(ramped.elevation(x, y, 25.0), plain.elevation(x, y, 25.0));
        assert!(plain.elevation(x, y, -1.0) != 0.0);
    }
}
