//! Wave excitation force (paper eqs. 12–18).
//!
//! Regular and irregular waves (components ω_c, a_c, φ_c, k_c of the [`WaveField`]):
//!   F_i(t) = r(t) Σ_c Re{ X_i(ω_c, β) a_c e^{i(ω_c t + φ_c − k_c [(x−x0) cos β +
//!   (y−y0) sin β])} },
//! X interpolated linearly (re, im) in ω — held at the end values outside the file's range —
//! and in heading β (periodically when the file's headings cover the full circle). X is referenced
//! to the body at its equilibrium (x0, y0) = cg, so the extra phase k·Δx uses the horizontal
//! displacement of the body's reference point from there. r(t) is the ramp.
//!
//! Fast path (same sum, no per-component sin/cos per evaluation): with the unit phasors
//! E_c(t) = e^{iω_c t} advanced by recurrence ([`Phasors`]: exact rotation per step,
//! re-synchronized every 1000 steps),
//!   F_i(t) = r(t) Σ_c [Re(X_i a_c e^{iφ_c}) Re E_c − Im(X_i a_c e^{iφ_c}) Im E_c],
//! a dot product over the components of the dof rows whose X is not zero, computed once per
//! distinct t and cached (Newton iterations at one t reuse it). It is used for a body whose phase
//! offset is negligible, k_max·|d| ≤ 1e-12 rad with d = (x−x0) cos β + (y−y0) sin β — a
//! body held at its equilibrium x, y (heave-only joints, or exactly at rest), where the dropped
//! factor e^{−ik_c d} changes the force by at most 1e-12 of Σ_c |X a|. A body that moves
//! horizontally gets the direct sum above (one sin/cos per component and evaluation). Variable
//! steps are handled by the recurrence too (new rotations when the step changes). The wave
//! elevation at the origin η(0, 0, t) comes from the same phasors
//! ([`Excitation::elevation_at_origin`]).
//!
//! Fixed steps on a harmonic frequency grid (the default irregular grid): once the same step h
//! has been seen for max(1000, N/10) consecutive times, N = 2π/(Δω h) the period in steps, one
//! period of all rows is tabulated by inverse FFT ([`HarmonicTable`], 2·N·(rows+1) values and
//! derivatives — 22 MB for RM3 at dt 0.01, independent of the run's length) and grid times are
//! looked up; any other time still takes the recurrence. The wait keeps short runs from paying for
//! the table.
//!
//! Imported elevation η(t) at the origin (eq. 12):
//!   F_i(t) = ∫_{−T}^{T} K_e,i(τ) η(t − τ) dτ,
//! trapezoid rule on the excitation IRF's own grid, η linearly interpolated from the record
//! (ramped, zero outside the record). This form takes the body at its equilibrium (the BEM phase
//! reference): a horizontal displacement does not shift the phase (it is not a pure time shift for
//! dispersive waves).

use crate::bem::irf::{ExcitationIrf, IrfOptions};
use crate::bem::{bracket, BemData};
use crate::waves::{HarmonicTable, Phasors, WaveField};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Excitation set-up errors.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExcitationError {
    /// The wave direction β lies outside the headings of the BEM file, and the headings do not
    /// cover the full circle (which would allow periodic interpolation).
    #[error(
        "{file}: wave direction {dir_deg:.3}° is outside the headings of the file ({headings}); \
         add the heading to the BEM run or change waves.direction"
    )]
    HeadingOutOfRange {
        /// The BEM file ([`BemData::source`]).
        file: String,
        /// The wave direction β (degrees, as the message prints it; `waves.direction` is in rad).
        dir_deg: f64,
        /// The file's headings in degrees, `"0.000°, 45.000°"`.
        headings: String,
    },
    /// A heading of the BEM data is NaN or infinite (the file readers refuse such a heading;
    /// a [`BemData`] built in code may still carry one).
    #[error("{file}: wave heading #{index} = {value} rad is not a finite number")]
    NonFiniteHeading {
        /// The BEM file ([`BemData::source`]).
        file: String,
        /// Zero-based index into [`BemData::headings`].
        index: usize,
        /// The heading's value (rad).
        value: f64,
    },
    /// The excitation IRF options given for an imported elevation are invalid (the message of
    /// [`IrfOptions::validate`]).
    #[error("{0}")]
    Options(String),
}

/// Heading interpolation: index pairs and weights into the file's headings.
#[derive(Clone, Copy, Debug)]
struct HeadingWeights {
    i0: usize,
    i1: usize,
    s: f64,
}

/// X_i(ω, β) of dof `i` (6N), interpolated linearly (re, im) in ω — held at the end values
/// outside the file's range — and in heading with the weights `hw` (module docs).
fn coefficient(bem: &BemData, hw: &HeadingWeights, omega: f64, i: usize) -> Complex64 {
    let (wi, ws) = bem.omega_bracket(omega);
    let x =
        |b: usize| (1.0 - ws) * bem.excitation[[i, b, wi]] + ws * bem.excitation[[i, b, wi + 1]];
    (1.0 - hw.s) * x(hw.i0) + hw.s * x(hw.i1)
}

/// The excitation coefficients X_i(ω, β) (6N; N/m and N·m/m per metre of wave amplitude,
/// referenced to the wave at the origin) the time-domain force sums for a wave component of
/// frequency `omega` (rad/s) from direction `beta` (rad): the same interpolation in ω and
/// heading (module docs). For frequency-domain solutions of the same model.
pub fn excitation_coefficients(
    bem: &BemData,
    omega: f64,
    beta: f64,
) -> Result<Vec<Complex64>, ExcitationError> {
    let hw = heading_weights(bem, beta)?;
    Ok((0..bem.n_dof())
        .map(|i| coefficient(bem, &hw, omega, i))
        .collect())
}

fn heading_weights(bem: &BemData, beta: f64) -> Result<HeadingWeights, ExcitationError> {
    let h = &bem.headings;
    let err = || ExcitationError::HeadingOutOfRange {
        file: bem.source.display().to_string(),
        dir_deg: beta.to_degrees(),
        headings: h
            .iter()
            .map(|x| format!("{:.3}°", x.to_degrees()))
            .collect::<Vec<_>>()
            .join(", "),
    };
    // the readers refuse non-finite headings; BemData built in code may still carry one
    if let Some(index) = h.iter().position(|x| !x.is_finite()) {
        return Err(ExcitationError::NonFiniteHeading {
            file: bem.source.display().to_string(),
            index,
            value: h[index],
        });
    }
    let norm = |a: f64| a.rem_euclid(2.0 * PI);
    if h.len() == 1 {
        let d = norm(beta - h[0]);
        if d.min(2.0 * PI - d) < 1e-6 {
            return Ok(HeadingWeights {
                i0: 0,
                i1: 0,
                s: 0.0,
            });
        }
        return Err(err());
    }
    // sort indices by heading (a total order: it cannot panic, whatever the values)
    let mut idx: Vec<usize> = (0..h.len()).collect();
    idx.sort_by(|a, b| h[*a].total_cmp(&h[*b]));
    let hs: Vec<f64> = idx.iter().map(|&i| h[i]).collect();
    let lo = hs[0];
    let hi = hs[hs.len() - 1];
    let step = (hi - lo) / (hs.len() - 1) as f64;
    let full_circle = (hi - lo + step - 2.0 * PI).abs() < 1e-3;
    // try beta shifted by multiples of 2π into [lo, hi]
    for shift in [0.0, 2.0 * PI, -2.0 * PI] {
        let b = beta + shift;
        if b >= lo - 1e-9 && b <= hi + 1e-9 {
            let (k, s) = bracket(&hs, b);
            return Ok(HeadingWeights {
                i0: idx[k],
                i1: idx[k + 1],
                s,
            });
        }
    }
    if full_circle {
        // between the last heading and the first + 2π
        let b = lo + norm(beta - lo);
        let s = (b - hi) / (lo + 2.0 * PI - hi);
        return Ok(HeadingWeights {
            i0: idx[hs.len() - 1],
            i1: idx[0],
            s,
        });
    }
    Err(err())
}

/// One wave component with X interpolated for every dof: X_i(ω_c, β)·a_c·e^{iφ_c}.
#[derive(Clone, Debug)]
struct Component {
    omega: f64,
    k: f64,
    /// Per dof (6N), complex amplitude X_i a e^{iφ}.
    xa: Vec<Complex64>,
}

/// Largest table [`Excitation::prepare_table`] builds (values and derivatives of every row over
/// one period): 64 MiB; a longer one (fine steps, many rows) leaves the FMU on the direct sum.
pub const FMU_TABLE_BYTES: usize = 64 << 20;

/// What of the fast path a solver checkpoint keeps ([`Excitation::fast_path_state`]): the step
/// watch that decides when the fixed-step table is built, and the table's step. The phasors
/// are not kept: both sides of a checkpoint restart them ([`Excitation::reset_phasors`]).
#[derive(Clone, Debug, PartialEq)]
pub struct FastPathState {
    /// The step the watch counts (s; NaN: none yet).
    pub last_h: f64,
    /// Consecutive evaluations on `last_h`.
    pub same_steps: u64,
    /// A step whose table could not be built (NaN: none).
    pub refused_h: f64,
    /// The table's step, when one exists.
    pub table_step: Option<f64>,
    /// [`Excitation::prepare_table`] has run.
    pub table_tried: bool,
    /// The time it ran at (∞: never).
    pub table_from: f64,
}

/// Largest phase offset k_max·|d| (rad) for which a body takes the fast path.
pub const FAST_PHASE_TOLERANCE: f64 = 1e-12;

/// The fast path's data: the components' phasors and the complex amplitudes as real rows.
#[derive(Clone, Debug)]
struct Fast {
    phasors: Phasors,
    /// Dof rows with a non-zero X, and row `n_rows` = the elevation a_c e^{iφ_c}.
    rows: Vec<usize>,
    /// Re and Im of X_i a_c e^{iφ_c}, `[r * n_comp + c]`.
    xr: Vec<f64>,
    xi: Vec<f64>,
    /// Largest wavenumber (rad/m).
    k_max: f64,
    /// Cached result for time `t`: 6N forces (without ramp) and the elevation (without ramp).
    t: f64,
    f: Vec<f64>,
    eta: f64,
    /// Fixed-step table and the step detection that triggers it (module docs).
    table: Option<HarmonicTable>,
    last_h: f64,
    same_steps: usize,
    refused_h: f64,
    scratch: Vec<f64>,
    /// [`Excitation::prepare_table`] has run (it builds a table at most once), and the time it
    /// ran at: [`Excitation::force_tabulated`] uses the table only after it.
    table_tried: bool,
    table_from: f64,
}

impl Fast {
    fn new(comps: &[Component], amp: &[Complex64], n: usize) -> Self {
        let nc = comps.len();
        let rows: Vec<usize> = (0..n)
            .filter(|&i| comps.iter().any(|c| c.xa[i] != Complex64::new(0.0, 0.0)))
            .collect();
        let mut xr = Vec::with_capacity((rows.len() + 1) * nc);
        let mut xi = Vec::with_capacity((rows.len() + 1) * nc);
        for &i in &rows {
            xr.extend(comps.iter().map(|c| c.xa[i].re));
            xi.extend(comps.iter().map(|c| c.xa[i].im));
        }
        xr.extend(amp.iter().map(|a| a.re));
        xi.extend(amp.iter().map(|a| a.im));
        let k_max = comps.iter().fold(0.0f64, |m, c| m.max(c.k.abs()));
        let scratch_len = rows.len() + 1;
        Fast {
            phasors: Phasors::new(comps.iter().map(|c| c.omega).collect()),
            rows,
            xr,
            xi,
            k_max,
            t: f64::NAN,
            f: vec![0.0; n],
            eta: 0.0,
            table: None,
            last_h: f64::NAN,
            same_steps: 0,
            refused_h: f64::NAN,
            scratch: vec![0.0; scratch_len],
            table_tried: false,
            table_from: f64::INFINITY,
        }
    }

    /// Counts equal steps and builds the table when due (module docs).
    fn watch_step(&mut self, t: f64) {
        let h = t - self.t;
        if !(h > 0.0) {
            self.same_steps = 0;
            return;
        }
        if (h - self.last_h).abs() <= 1e-9 * h {
            self.same_steps += 1;
        } else {
            self.same_steps = 0;
            self.last_h = h;
        }
        let nc = self.phasors.len();
        if nc < 2
            || self
                .table
                .as_ref()
                .is_some_and(|tb| (tb.step() - h).abs() <= 1e-9 * h)
            || (self.refused_h - h).abs() <= 1e-9 * h
        {
            return;
        }
        let dw = self.phasors.omega()[1] - self.phasors.omega()[0];
        let period_steps = 2.0 * std::f64::consts::PI / (dw * h);
        if (self.same_steps as f64) < (period_steps / 10.0).max(1000.0) {
            return;
        }
        match HarmonicTable::new(
            self.phasors.omega(),
            &self.xr,
            &self.xi,
            self.rows.len() + 1,
            h,
        ) {
            Some(tb) => self.table = Some(tb),
            None => self.refused_h = h,
        }
    }

    /// The table's rows at t into `f` and `eta` when t is on its grid (a pure function of t:
    /// no phasor or step-watch state is read or changed); false otherwise.
    fn lookup(&mut self, t: f64) -> bool {
        let Some(tb) = &self.table else { return false };
        if !tb.lookup(t, &mut self.scratch) {
            return false;
        }
        let nr = self.rows.len();
        for (r, &i) in self.rows.iter().enumerate() {
            self.f[i] = self.scratch[r];
        }
        self.eta = self.scratch[nr];
        // the phasor cache no longer holds t's values
        self.t = f64::NAN;
        true
    }

    /// Σ_c Re(x_c E_c) for every row, at t (cached per t).
    fn update(&mut self, t: f64) {
        if t == self.t {
            return;
        }
        self.watch_step(t);
        if let Some(tb) = &self.table {
            if tb.lookup(t, &mut self.scratch) {
                let nr = self.rows.len();
                for (r, &i) in self.rows.iter().enumerate() {
                    self.f[i] = self.scratch[r];
                }
                self.eta = self.scratch[nr];
                self.t = t;
                return;
            }
        }
        let nc = self.phasors.len();
        let (er, ei) = self.phasors.at(t);
        for r in 0..=self.rows.len() {
            let v =
                dot(&self.xr[r * nc..(r + 1) * nc], er) - dot(&self.xi[r * nc..(r + 1) * nc], ei);
            if r < self.rows.len() {
                self.f[self.rows[r]] = v;
            } else {
                self.eta = v;
            }
        }
        self.t = t;
    }
}

use crate::dot::dot;

/// Which evaluation [`Excitation`]'s force takes for a body held at its equilibrium x, y.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Path {
    /// Phasor recurrence or fixed-step table (stateful: depends on the evaluation sequence).
    Fast,
    /// The direct sum.
    Direct,
    /// The table of [`Excitation::prepare_table`] at its grid times, else the direct sum (pure).
    Tabulated,
}

#[derive(Clone, Debug)]
enum Kind {
    Still,
    Components(Vec<Component>, Box<Fast>),
    Convolution {
        /// K_e(τ_m) for this heading, pre-weighted by the trapezoid weights: `[m * n + i]`.
        kw: Vec<f64>,
        tau: Vec<f64>,
    },
}

/// Excitation force for N bodies in one wave field.
#[derive(Clone, Debug)]
pub struct Excitation {
    n: usize,
    kind: Kind,
    cos_b: f64,
    sin_b: f64,
    /// Per body: equilibrium (x0, y0).
    x0: Vec<[f64; 2]>,
}

impl Excitation {
    /// Prepares the excitation of `bem`'s bodies in `waves`. For an imported elevation the
    /// excitation IRF of the file is used, or computed with `irf` (default [`IrfOptions::default`])
    /// when the file has none or when `irf` is given.
    pub fn new(
        bem: &BemData,
        waves: &WaveField,
        irf: Option<&IrfOptions>,
    ) -> Result<Self, ExcitationError> {
        let n = bem.n_dof();
        let beta = waves.direction();
        let x0 = bem.bodies.iter().map(|b| [b.cg[0], b.cg[1]]).collect();
        let kind = if waves.is_still() {
            Kind::Still
        } else if waves.elevation_record().is_some() {
            let hw = heading_weights(bem, beta)?;
            let computed;
            let e: &ExcitationIrf = match (irf, &bem.excitation_irf) {
                (Some(o), _) => {
                    o.validate().map_err(ExcitationError::Options)?;
                    computed = ExcitationIrf::compute(bem, o);
                    &computed
                }
                (None, Some(f)) => f,
                (None, None) => {
                    computed = ExcitationIrf::compute(bem, &IrfOptions::default());
                    &computed
                }
            };
            let m = e.t.len();
            let dt = e.t[1] - e.t[0];
            let mut kw = vec![0.0; m * n];
            for s in 0..m {
                let w = if s == 0 || s == m - 1 { 0.5 * dt } else { dt };
                for i in 0..n {
                    let k = (1.0 - hw.s) * e.k[[s, i, hw.i0]] + hw.s * e.k[[s, i, hw.i1]];
                    kw[s * n + i] = w * k;
                }
            }
            Kind::Convolution {
                kw,
                tau: e.t.clone(),
            }
        } else {
            let hw = heading_weights(bem, beta)?;
            let kept: Vec<_> = waves
                .components()
                .iter()
                .filter(|c| c.amplitude != 0.0)
                .collect();
            let amp: Vec<Complex64> = kept
                .iter()
                .map(|c| Complex64::from_polar(c.amplitude, c.phase))
                .collect();
            let comps: Vec<Component> = kept
                .iter()
                .map(|c| {
                    let rot = Complex64::from_polar(c.amplitude, c.phase);
                    let xa = (0..n)
                        .map(|i| coefficient(bem, &hw, c.omega, i) * rot)
                        .collect();
                    Component {
                        omega: c.omega,
                        k: c.k,
                        xa,
                    }
                })
                .collect();
            let fast = Box::new(Fast::new(&comps, &amp, n));
            Kind::Components(comps, fast)
        };
        Ok(Excitation {
            n,
            kind,
            cos_b: beta.cos(),
            sin_b: beta.sin(),
            x0,
        })
    }

    /// Excitation force at time t for bodies at positions `q` (6N; only x, y are used), written
    /// into `out` (6N). `waves` must be the field this excitation was built with (its ramp and,
    /// for imported elevation, its record are used). Regular and irregular waves take the fast
    /// path per body when its phase offset is negligible (module docs), else the direct sum.
    pub fn force(&mut self, waves: &WaveField, t: f64, q: &[f64], out: &mut [f64]) {
        self.force_with(waves, t, q, out, Path::Fast)
    }

    /// Restarts the fast path's phasor recurrence ([`Phasors::reset`]) and forgets its cached
    /// time, so that the next evaluation neither reuses a value of the old recurrence nor counts
    /// a step since it (the step watch starts its count again); no effect on the other kinds.
    pub fn reset_phasors(&mut self) {
        if let Kind::Components(_, fast) = &mut self.kind {
            fast.phasors.reset();
            fast.t = f64::NAN;
        }
    }

    /// The fast path's state that the phasor restart ([`Excitation::reset_phasors`]) keeps: the
    /// step watch and which table exists ([`FastPathState`]); None for the other kinds.
    pub fn fast_path_state(&self) -> Option<FastPathState> {
        match &self.kind {
            Kind::Components(_, fast) => Some(FastPathState {
                last_h: fast.last_h,
                same_steps: fast.same_steps as u64,
                refused_h: fast.refused_h,
                table_step: fast.table.as_ref().map(HarmonicTable::step),
                table_tried: fast.table_tried,
                table_from: fast.table_from,
            }),
            _ => None,
        }
    }

    /// Puts back a [`Excitation::fast_path_state`] of the same excitation, rebuilding its table
    /// on the saved step (a pure function of the components and the step: the same bits as the
    /// table it replaces). Errors name what does not fit: another kind, or a table that cannot
    /// be built here.
    pub fn restore_fast_path_state(&mut self, s: &FastPathState) -> Result<(), String> {
        let Kind::Components(_, fast) = &mut self.kind else {
            return Err("the excitation has no wave components (another case?)".into());
        };
        fast.table = match s.table_step {
            Some(h) => Some(
                HarmonicTable::new(
                    fast.phasors.omega(),
                    &fast.xr,
                    &fast.xi,
                    fast.rows.len() + 1,
                    h,
                )
                .ok_or_else(|| format!("the excitation table on the step {h} s cannot be built"))?,
            ),
            None => None,
        };
        fast.last_h = s.last_h;
        fast.same_steps = s.same_steps as usize;
        fast.refused_h = s.refused_h;
        fast.table_tried = s.table_tried;
        fast.table_from = s.table_from;
        Ok(())
    }

    /// The step of the fixed-step table in use (module docs), if one has been built.
    pub fn table_step(&self) -> Option<f64> {
        match &self.kind {
            Kind::Components(_, fast) => fast.table.as_ref().map(|t| t.step()),
            _ => None,
        }
    }

    /// Tabulates one period of the irregular excitation on the step h (or h/k, k ≤ 16, so that
    /// the step divides the period) now (at time `from`), when the components lie on a harmonic
    /// grid ([`HarmonicTable`]) and the table fits in [`FMU_TABLE_BYTES`]; at most once (later
    /// calls do nothing). For the FMU: [`Excitation::force_tabulated`] then answers
    /// every time after `from` on that grid from the table. Times up to `from` keep the direct
    /// sum, so an FMU state saved before the table existed replays exactly what it gave then.
    pub fn prepare_table(&mut self, h: f64, from: f64) {
        if let Kind::Components(_, fast) = &mut self.kind {
            if fast.table_tried
                || fast.table.is_some()
                || fast.phasors.len() < 2
                || !(h > 0.0)
                || !from.is_finite()
            {
                return;
            }
            fast.table_tried = true;
            fast.table_from = from;
            // the table step h/k for the smallest k = 1..16 that divides the period (h = 0.015 s
            // and the default 1000 s period: k = 3), within FMU_TABLE_BYTES
            let omega = fast.phasors.omega();
            let period = 2.0 * PI / (omega[1] - omega[0]);
            let rows = fast.rows.len() + 1;
            for k in 1..=16u32 {
                let step = h / k as f64;
                if period / step * rows as f64 * 16.0 > FMU_TABLE_BYTES as f64 {
                    break;
                }
                if let Some(tb) = HarmonicTable::new(omega, &fast.xr, &fast.xi, rows, step) {
                    fast.table = Some(tb);
                    break;
                }
            }
        }
    }

    /// The excitation as a pure function of (t, q): from the table of
    /// [`Excitation::prepare_table`] for a body held at its equilibrium x, y (as the fast path)
    /// at a time on the table's grid, else the direct sum. No state depends on the sequence of
    /// calls, so an FMU state restore replays bit for bit; the table equals the direct sum to
    /// ~1e-11 of Σ|X a| ([`HarmonicTable`]).
    pub fn force_tabulated(&mut self, waves: &WaveField, t: f64, q: &[f64], out: &mut [f64]) {
        self.force_with(waves, t, q, out, Path::Tabulated)
    }

    /// η(0, 0, t) (ramp included) from the table of [`Excitation::prepare_table`] when t is on
    /// its grid after the time it was built; `None` otherwise (use [`WaveField::elevation`]).
    /// A pure function of t, like [`Excitation::force_tabulated`].
    pub fn elevation_tabulated(&mut self, waves: &WaveField, t: f64) -> Option<f64> {
        match &mut self.kind {
            Kind::Components(_, fast) => {
                if fast.table.is_some() && t > fast.table_from && fast.lookup(t) {
                    Some(waves.ramp().factor(t) * fast.eta)
                } else {
                    None
                }
            }
            _ => None,
        }
    }

    /// [`Excitation::force`] with the direct sum for every body (the reference of the fast path).
    pub fn force_direct(&mut self, waves: &WaveField, t: f64, q: &[f64], out: &mut [f64]) {
        self.force_with(waves, t, q, out, Path::Direct)
    }

    /// η(0, 0, t) (ramp included) from the fast path's phasors, for regular and irregular
    /// waves; `None` for still water and imported elevation (use [`WaveField::elevation`]).
    pub fn elevation_at_origin(&mut self, waves: &WaveField, t: f64) -> Option<f64> {
        match &mut self.kind {
            Kind::Components(_, fast) => {
                let r = waves.ramp().factor(t);
                if r == 0.0 {
                    return Some(0.0);
                }
                fast.update(t);
                Some(r * fast.eta)
            }
            _ => None,
        }
    }

    fn force_with(&mut self, waves: &WaveField, t: f64, q: &[f64], out: &mut [f64], path: Path) {
        out[..self.n].iter_mut().for_each(|f| *f = 0.0);
        match &mut self.kind {
            Kind::Still => {}
            Kind::Components(comps, fast) => {
                let r = waves.ramp().factor(t);
                if r == 0.0 {
                    return;
                }
                // the tabulated path answers from the table only at its grid times after `from`
                let on_table = path == Path::Tabulated
                    && fast.table.is_some()
                    && t > fast.table_from
                    && fast.lookup(t);
                let nb = self.n / 6;
                for b in 0..nb {
                    let dx = q[6 * b] - self.x0[b][0];
                    let dy = q[6 * b + 1] - self.x0[b][1];
                    let d = dx * self.cos_b + dy * self.sin_b;
                    let held = fast.k_max * d.abs() <= FAST_PHASE_TOLERANCE;
                    if held && (path == Path::Fast || on_table) {
                        if path == Path::Fast {
                            fast.update(t);
                        }
                        out[6 * b..6 * b + 6].copy_from_slice(&fast.f[6 * b..6 * b + 6]);
                        continue;
                    }
                    for c in comps.iter() {
                        let (s, co) = (c.omega * t - c.k * d).sin_cos();
                        let e = Complex64::new(co, s);
                        for i in 6 * b..6 * b + 6 {
                            out[i] += (c.xa[i] * e).re;
                        }
                    }
                }
                for f in out[..self.n].iter_mut() {
                    *f *= r;
                }
            }
            Kind::Convolution { kw, tau } => {
                for (s, &ts) in tau.iter().enumerate() {
                    let eta = waves.elevation(0.0, 0.0, t - ts);
                    if eta == 0.0 {
                        continue;
                    }
                    let row = &kw[s * self.n..(s + 1) * self.n];
                    for (o, k) in out[..self.n].iter_mut().zip(row) {
                        *o += k * eta;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bem::BemBody;
    use ndarray::{Array2, Array3};

    fn bem_with_headings(headings: Vec<f64>) -> BemData {
        let nb = headings.len();
        BemData {
            source: "h.h5".into(),
            code: "test".into(),
            rho: 1000.0,
            g: 9.81,
            water_depth: None,
            omega: vec![0.5, 1.0],
            headings,
            bodies: vec![BemBody {
                name: "b".into(),
                cg: [0.0, 0.0, 0.0],
                cb: None,
                disp_vol: 1.0,
                k_hs: Array2::zeros((6, 6)),
            }],
            added_mass: Array3::zeros((2, 6, 6)),
            added_mass_inf: Array2::zeros((6, 6)),
            radiation_damping: Array3::zeros((2, 6, 6)),
            excitation: Array3::zeros((6, nb, 2)),
            radiation_irf: None,
            excitation_irf: None,
            warnings: Vec::new(),
        }
    }

    /// A NaN heading (possible in a BemData built in code; the readers refuse it) is refused
    /// with an error naming the heading, never a panic in the heading sort.
    #[test]
    fn test_excitation_nan_heading_is_an_error() {
        for headings in [
            vec![0.0, f64::NAN, PI / 2.0],
            vec![f64::NAN],
            vec![f64::NAN, f64::NAN],
            vec![0.0, f64::INFINITY],
        ] {
            let bem = bem_with_headings(headings.clone());
            let got = std::panic::catch_unwind(|| heading_weights(&bem, 0.3));
            let err = got
                .expect("no panic")
                .expect_err("non-finite heading refused");
            let index = headings.iter().position(|x| !x.is_finite()).unwrap();
            match &err {
                ExcitationError::NonFiniteHeading { file, index: i, .. } => {
                    assert_eq!((file.as_str(), *i), ("h.h5", index));
                }
                e => panic!("unexpected error {e}"),
            }
            assert!(err
                .to_string()
                .contains(&format!("wave heading #{index} = ")));
        }
        // finite headings still interpolate: 0.3 rad between 0 and π/2
        let hw = heading_weights(&bem_with_headings(vec![PI / 2.0, 0.0]), 0.3).unwrap();
        assert_eq!((hw.i0, hw.i1), (1, 0));
        assert!((hw.s - 0.3 / (PI / 2.0)).abs() < 1e-15);
    }
}
