//! `HydroModel`: the sum of the hydrodynamic forces for N bodies (paper eq. 8),
//!
//!   F_h = F_hs + F_rad + F_exc (+ F_visc, quadratic drag and Morison members when given),
//!
//! and the 6N×6N infinite-frequency added mass A∞ that the solver puts into its mass matrix
//! (paper eq. 7: (M + A∞) q̈ + Φ_qᵀλ = Q + F_h). No FMI types in here.
//!
//! Call semantics (the FMU contract): [`HydroModel::evaluate`] is a pure function of (committed
//! history, t, current inputs) — call it as often as needed at one time; [`HydroModel::commit`]
//! appends the velocities at t to the radiation history.

use crate::bem::irf::IrfOptions;
use crate::bem::BemData;
use crate::forces::state_space::StateSpaceRadiation;
use crate::forces::viscous::{Member, ViscousDrag};
use crate::forces::{
    Excitation, ExcitationError, Hydrostatics, Radiation, RadiationError, RadiationHistory,
};
use crate::waves::{Stretching, WaveField};
use ndarray::Array2;

/// Model choices (defaults stated on each field).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HydroModelOptions {
    /// Radiation IRF: recompute from B(ω) with these settings. Default `None` = the file's IRF,
    /// or [`IrfOptions::default`] when the file has none.
    pub radiation_irf: Option<IrfOptions>,
    /// Excitation IRF for imported elevation: recompute from X(ω) with these settings. Default
    /// `None` = the file's IRF, or [`IrfOptions::default`] when the file has none.
    pub excitation_irf: Option<IrfOptions>,
    /// Radiation force by convolution (eq. 10, default) or by the fitted state-space
    /// realization ([`crate::forces::state_space`]).
    pub radiation_method: RadiationMethod,
    /// Include −A∞ q̈ in the total force (for importers that cannot take an added-mass matrix;
    /// explicit, so only stable for light added mass). Default `false`.
    pub added_mass_in_force: bool,
    /// Evaluate regular/irregular excitation (and η at the origin) by the direct sum at every
    /// call instead of the fast path of [`crate::forces::excitation`]. The fast path's phasor
    /// recurrence and fixed-step table depend on the sequence of evaluation times, so after an
    /// FMU state restore they agree with an uninterrupted run only to ~1e-12 relative; the FMU
    /// sets this so restored runs are bit-identical (the FMU contract). With it, a table built by
    /// [`HydroModel::prepare_excitation_table`] answers the times on its grid — also a pure
    /// function of t. Default `false`.
    pub excitation_direct: bool,
    /// Relative rest threshold of the convolution's motion-dof skipping
    /// ([`crate::forces::radiation::RadiationOptions::rest_relative`]). Default 0 (off: the FMU,
    /// whose restores must replay bit for bit); the host's direct coupling uses
    /// [`crate::forces::radiation::REST_RELATIVE`].
    pub radiation_rest_relative: f64,
    /// Per body, a quadratic drag matrix and its point (HydroDyn's `AddBQuad`,
    /// [`crate::forces::viscous`]); missing entries or `None` = none. Default none.
    pub quadratic_drag: Vec<Option<crate::forces::viscous::QuadraticDrag>>,
    /// Morison drag members on the bodies ([`crate::forces::viscous::Member`]). Default none.
    pub members: Vec<Member>,
    /// Water kinematics above the mean level for the viscous loads. Default none (zero above
    /// z = 0).
    pub stretching: Stretching,
}

/// How the radiation memory force is computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RadiationMethod {
    /// Direct convolution with the sampled K(t) (default).
    #[default]
    Convolution,
    /// Fitted modal state-space realization ([`crate::forces::state_space`]: R² ≥ 0.9999 per
    /// kernel, or the absolute bound for small cross kernels).
    StateSpace,
}

/// Errors of model construction and evaluation.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// Building or stepping the radiation convolution failed (kernel, history, time order).
    #[error(transparent)]
    Radiation(#[from] RadiationError),
    /// Building the excitation failed (missing coefficients, elevation record, kernel).
    #[error(transparent)]
    Excitation(#[from] ExcitationError),
    /// An input vector has the wrong length.
    #[error("{what} has {got} values, expected 6 per body × {bodies} bodies = {want}")]
    Length {
        /// Which input: "positions", "velocities" or "accelerations".
        what: &'static str,
        /// Its length.
        got: usize,
        /// The expected length 6N.
        want: usize,
        /// N, the number of bodies.
        bodies: usize,
    },
    /// An input value is NaN or infinite.
    #[error("{what}[{index}] = {value} is not finite")]
    NonFinite {
        /// Which input vector.
        what: &'static str,
        /// The global dof index (6·body + dof, 0-based).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The evaluation time (s) is NaN or infinite.
    #[error("time t = {0} is not finite")]
    Time(f64),
    /// The state-space radiation realization failed or does not fit a restored history.
    #[error("state-space radiation: {0}")]
    StateSpace(String),
}

/// The force components of one evaluation, each 6N long (global dof order).
#[derive(Clone, Debug, PartialEq)]
pub struct HydroForces {
    /// F_h, the sum of the components below (minus A∞ q̈ with `added_mass_in_force`) (N, N·m).
    pub total: Vec<f64>,
    /// F_hs, the linear hydrostatic restoring −K_hs (q − q0) plus the buoyancy ρgV in heave
    /// (paper eq. 9) (N, N·m).
    pub hydrostatic: Vec<f64>,
    /// F_rad, the radiation memory force (paper eqs. 10–11) (N, N·m).
    pub radiation: Vec<f64>,
    /// F_exc, the wave excitation (paper eqs. 12–18) (N, N·m).
    pub excitation: Vec<f64>,
    /// Quadratic drag and Morison members ([`crate::forces::viscous`]); zero without them.
    pub viscous: Vec<f64>,
}

impl HydroForces {
    /// All components zero, each `n_dof` = 6N long.
    pub fn zeros(n_dof: usize) -> Self {
        HydroForces {
            total: vec![0.0; n_dof],
            hydrostatic: vec![0.0; n_dof],
            radiation: vec![0.0; n_dof],
            excitation: vec![0.0; n_dof],
            viscous: vec![0.0; n_dof],
        }
    }
}

/// Hydrodynamics of N bodies in one wave field.
#[derive(Clone, Debug)]
pub struct HydroModel {
    bem: BemData,
    waves: WaveField,
    options: HydroModelOptions,
    hydrostatics: Hydrostatics,
    radiation: Radiation,
    /// Present when `radiation_method` is `StateSpace`; then it replaces the convolution.
    state_space: Option<StateSpaceRadiation>,
    /// With `StateSpace`: the convolution of the kernels the state space cannot fit
    /// ([`crate::forces::state_space::Partition`]), None when it fits them all.
    ss_rest: Option<Radiation>,
    /// Scratch for `ss_rest`'s force (6N).
    rest_buf: Vec<f64>,
    excitation: Excitation,
    /// η(0, 0, t) at the time of the last evaluation (fast path), see
    /// [`HydroModel::wave_elevation`].
    eta_cache: Option<(f64, f64)>,
    /// [`HydroModel::undecayed_kernels`].
    undecayed: (Vec<(usize, f64)>, f64),
    /// Quadratic drag and members, `None` when the options give none.
    viscous: Option<ViscousDrag>,
}

impl HydroModel {
    /// Builds the model. `waves` must have been built with the file's depth and g
    /// (see [`WaveField::new`]).
    pub fn new(
        bem: BemData,
        waves: WaveField,
        options: HydroModelOptions,
    ) -> Result<Self, ModelError> {
        let hydrostatics = Hydrostatics::new(&bem);
        let n_dof = bem.n_dof();
        // K(t) computed once (when the options ask for it or the file has none) for the
        // convolution, the state-space fit and the undecayed-kernel check
        let irf = crate::bem::irf::RadiationIrf::resolve(&bem, options.radiation_irf.as_ref())
            .map_err(crate::forces::radiation::RadiationError::Options)?;
        let mut radiation = Radiation::from_irf(&irf, bem.n_dof());
        radiation.set_rest_relative(options.radiation_rest_relative);
        let undecayed = (irf.undecayed(), irf.t.last().copied().unwrap_or(0.0));
        let excitation = Excitation::new(&bem, &waves, options.excitation_irf.as_ref())?;
        let (state_space, ss_rest) = match options.radiation_method {
            RadiationMethod::Convolution => (None, None),
            RadiationMethod::StateSpace => {
                Self::hybrid(&irf, bem.n_dof(), options.radiation_rest_relative)
            }
        };
        let refs: Vec<[f64; 3]> = bem.bodies.iter().map(|b| b.cg).collect();
        let viscous = ViscousDrag::new(
            &refs,
            options.quadratic_drag.clone(),
            &options.members,
            bem.rho,
            options.stretching,
        );
        let viscous = if viscous.is_empty() {
            None
        } else {
            Some(viscous)
        };
        Ok(HydroModel {
            bem,
            waves,
            options,
            hydrostatics,
            radiation,
            state_space,
            ss_rest,
            rest_buf: vec![0.0; n_dof],
            excitation,
            eta_cache: None,
            undecayed,
            viscous,
        })
    }

    /// `radiation_method = StateSpace`: the realization of every kernel the fit represents
    /// ([`crate::forces::state_space::fit_partition`]) and, when some kernel cannot be fitted
    /// (the delayed, dispersive body-to-body kernels of a WEC array), the convolution of those
    /// kernels only — exact for them, as `Convolution` is for all; None when every kernel fits,
    /// and then the model is the pure state space it always was.
    fn hybrid(
        irf: &crate::bem::irf::RadiationIrf,
        n: usize,
        rest_relative: f64,
    ) -> (Option<StateSpaceRadiation>, Option<Radiation>) {
        let part = crate::forces::state_space::fit_partition(irf, n);
        let rest = if part.unfitted.is_empty() {
            None
        } else {
            let pairs: Vec<(usize, usize)> = part.unfitted.iter().map(|u| (u.i, u.j)).collect();
            let mut r = Radiation::from_irf_pairs(irf, n, Some(&pairs));
            r.set_rest_relative(rest_relative);
            Some(r)
        };
        (Some(StateSpaceRadiation::from_fits(part.fits, n)), rest)
    }

    /// With `radiation_method = StateSpace`: the number of kernels left to the convolution
    /// because no state space fits them (the hybrid of `HydroModel::new`); 0 otherwise.
    pub fn convolved_kernels(&self) -> usize {
        self.ss_rest.as_ref().map_or(0, |r| r.active_pairs())
    }

    /// The convolution that steps the radiation: all kernels with `Convolution`, the ones the
    /// state space leaves with `StateSpace` (None when it leaves none).
    pub fn stepping_convolution(&self) -> Option<&Radiation> {
        match &self.state_space {
            None => Some(&self.radiation),
            Some(_) => self.ss_rest.as_ref(),
        }
    }

    /// The diagonal kernels of the K(t) in use that have not decayed by its end
    /// ([`crate::bem::irf::RadiationIrf::undecayed`]), and that end (s).
    pub fn undecayed_kernels(&self) -> (&[(usize, f64)], f64) {
        (&self.undecayed.0, self.undecayed.1)
    }

    /// The coefficients the model was built from.
    pub fn bem(&self) -> &BemData {
        &self.bem
    }
    /// The wave field of the excitation.
    pub fn waves(&self) -> &WaveField {
        &self.waves
    }
    /// The options the model was built with.
    pub fn options(&self) -> &HydroModelOptions {
        &self.options
    }
    /// The radiation convolution (its kernel and history; unused for stepping when
    /// `radiation_method` is `StateSpace`).
    pub fn radiation(&self) -> &Radiation {
        &self.radiation
    }
    /// The state-space realization, when `radiation_method` is `StateSpace`.
    pub fn state_space(&self) -> Option<&StateSpaceRadiation> {
        self.state_space.as_ref()
    }
    /// N, the number of bodies.
    pub fn n_bodies(&self) -> usize {
        self.bem.n_bodies()
    }
    /// True when the model has viscous loads (quadratic drag or members).
    pub fn has_viscous(&self) -> bool {
        self.viscous.is_some()
    }
    /// The viscous loads' damping Jacobian R = −∂F/∂V (6×6) of body `b` at the last
    /// [`HydroModel::evaluate`]; zero without viscous loads.
    pub fn viscous_damping(&self, b: usize) -> [[f64; 6]; 6] {
        self.viscous
            .as_ref()
            .map(|v| v.damping(Some(&self.waves), b))
            .unwrap_or([[0.0; 6]; 6])
    }
    /// 6N, the length of every input and force vector.
    pub fn n_dof(&self) -> usize {
        self.bem.n_dof()
    }

    /// Equilibrium position of body `b` (0-based): reference point `cg`, zero angles.
    pub fn equilibrium(&self, b: usize) -> [f64; 6] {
        self.hydrostatics.equilibrium(b)
    }

    /// Equilibrium positions of all bodies, 6N.
    pub fn equilibrium_positions(&self) -> Vec<f64> {
        (0..self.n_bodies())
            .flat_map(|b| self.equilibrium(b))
            .collect()
    }

    /// A∞ (6N×6N, kg, kg·m, kg·m²) with its full body-to-body blocks — for the mass matrix.
    pub fn added_mass(&self) -> &Array2<f64> {
        &self.bem.added_mass_inf
    }

    /// Wave elevation η(x, y, t) of the model's wave field (m), ramp included. At the origin
    /// and the time of the last [`HydroModel::evaluate`] it is the value computed there (from
    /// the excitation's phasors: the same sum within rounding, see [`crate::forces::excitation`]).
    pub fn wave_elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        match self.eta_cache {
            Some((tc, eta)) if x == 0.0 && y == 0.0 && tc == t => eta,
            _ => self.waves.elevation(x, y, t),
        }
    }

    fn check(&self, what: &'static str, v: &[f64]) -> Result<(), ModelError> {
        let want = self.n_dof();
        if v.len() != want {
            return Err(ModelError::Length {
                what,
                got: v.len(),
                want,
                bodies: self.n_bodies(),
            });
        }
        if let Some((index, value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(ModelError::NonFinite {
                what,
                index,
                value: *value,
            });
        }
        Ok(())
    }

    /// All force components at time t for positions `q`, velocities `v` and (used only with
    /// `added_mass_in_force`) accelerations `a`, each 6N long, world frame, about each body's
    /// reference point. `total` = hydrostatic + radiation + excitation (− A∞ a when
    /// `added_mass_in_force`). No side effect on the history.
    pub fn evaluate(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: Option<&[f64]>,
        out: &mut HydroForces,
    ) -> Result<(), ModelError> {
        if !t.is_finite() {
            return Err(ModelError::Time(t));
        }
        self.check("position", q)?;
        self.check("velocity", v)?;
        if let Some(a) = a {
            self.check("acceleration", a)?;
        }
        let n = self.n_dof();
        for buf in [
            &mut out.total,
            &mut out.hydrostatic,
            &mut out.radiation,
            &mut out.excitation,
            &mut out.viscous,
        ] {
            buf.resize(n, 0.0);
        }
        self.hydrostatics.force(q, &mut out.hydrostatic);
        match &mut self.state_space {
            Some(ss) => {
                ss.force(t, v, &mut out.radiation)
                    .map_err(ModelError::StateSpace)?;
                if let Some(rest) = &mut self.ss_rest {
                    rest.force(t, v, &mut self.rest_buf)?;
                    for (f, r) in out.radiation.iter_mut().zip(&self.rest_buf) {
                        *f += r;
                    }
                }
            }
            None => self.radiation.force(t, v, &mut out.radiation)?,
        }
        if self.options.excitation_direct {
            // the direct sum, or the table of `prepare_excitation_table` on its grid: both pure
            // functions of (t, q)
            self.excitation
                .force_tabulated(&self.waves, t, q, &mut out.excitation);
            self.eta_cache = self
                .excitation
                .elevation_tabulated(&self.waves, t)
                .map(|eta| (t, eta));
        } else {
            self.excitation
                .force(&self.waves, t, q, &mut out.excitation);
            self.eta_cache = self
                .excitation
                .elevation_at_origin(&self.waves, t)
                .map(|eta| (t, eta));
        }
        for i in 0..n {
            out.total[i] = out.hydrostatic[i] + out.radiation[i] + out.excitation[i];
        }
        if let Some(vd) = &mut self.viscous {
            vd.force(Some(&self.waves), t, q, v, &mut out.viscous);
            for i in 0..n {
                out.total[i] += out.viscous[i];
            }
        }
        if self.options.added_mass_in_force {
            if let Some(a) = a {
                let am = &self.bem.added_mass_inf;
                for i in 0..n {
                    let mut f = 0.0;
                    for j in 0..n {
                        f -= am[[i, j]] * a[j];
                    }
                    out.total[i] += f;
                }
            }
        }
        Ok(())
    }

    /// With `excitation_direct` (the FMU): tabulates the irregular excitation on the step h,
    /// used for the times after t on its grid (see [`Excitation::prepare_table`]); once per
    /// model, later calls do nothing. Without `excitation_direct` the fast path builds its own.
    pub fn prepare_excitation_table(&mut self, h: f64, t: f64) {
        if self.options.excitation_direct {
            self.excitation.prepare_table(h, t);
        }
    }

    /// Appends the velocities `v` (6N) at time t to the radiation history.
    pub fn commit(&mut self, t: f64, v: &[f64]) -> Result<(), ModelError> {
        self.check("velocity", v)?;
        match &mut self.state_space {
            Some(ss) => {
                ss.commit(t, v).map_err(ModelError::StateSpace)?;
                if let Some(rest) = &mut self.ss_rest {
                    rest.commit(t, v)?;
                }
            }
            None => self.radiation.commit(t, v)?,
        }
        Ok(())
    }

    /// A snapshot of the model's only time-dependent state, the radiation history (the
    /// convolution ring, or the state-space mode states), for FMU state save/restore.
    pub fn history(&self) -> RadiationHistory {
        // the ring of the convolution that steps (the hybrid's rest, else the model's own)
        let mut h = self.ss_rest.as_ref().unwrap_or(&self.radiation).history();
        if let Some(ss) = &self.state_space {
            let (x, t_c, v_c, once) = ss.snapshot();
            (h.state_space, h.t_c, h.v_c, h.committed_once) = (x, t_c, v_c, once);
        }
        h
    }

    /// Restores a snapshot taken with [`HydroModel::history`] from a model built from the same
    /// coefficients and radiation method; errors (state unchanged) when it does not fit.
    pub fn set_history(&mut self, h: &RadiationHistory) -> Result<(), ModelError> {
        match &mut self.state_space {
            Some(ss) => {
                if h.state_space.is_empty() && !ss.fits().is_empty() {
                    return Err(ModelError::StateSpace(
                        "the saved radiation history is a convolution ring; this model uses \
                         radiation.method = state_space"
                            .into(),
                    ));
                }
                if let Some(rest) = &mut self.ss_rest {
                    // the ring first: it checks its shape, so a refused one leaves all unchanged
                    let before = rest.history();
                    rest.set_history(h)?;
                    if let Err(e) = ss.restore(&h.state_space, h.t_c, &h.v_c, h.committed_once) {
                        rest.set_history(&before)?;
                        return Err(ModelError::StateSpace(e));
                    }
                    return Ok(());
                }
                ss.restore(&h.state_space, h.t_c, &h.v_c, h.committed_once)
                    .map_err(ModelError::StateSpace)?;
            }
            None => {
                if !h.state_space.is_empty() {
                    return Err(ModelError::StateSpace(
                        "the saved radiation history holds state-space mode states; this model \
                         uses radiation.method = convolution"
                            .into(),
                    ));
                }
                self.radiation.set_history(h)?;
            }
        }
        Ok(())
    }

    /// Restarts the arithmetic that depends on the sequence of evaluation times, not on the
    /// state — the wave phasors' recurrence and the elevation cache — so that a run continued
    /// from a checkpoint and the run that wrote it compute the same bits from there on (the
    /// host's checkpoints call it on both sides). The forces change by at most the recurrence's
    /// drift, ~1e-13 relative.
    pub fn restart_recurrences(&mut self) {
        self.excitation.reset_phasors();
        self.eta_cache = None;
    }

    /// The excitation's fast-path state for a checkpoint
    /// ([`crate::forces::excitation::Excitation::fast_path_state`]); None without wave
    /// components.
    pub fn excitation_state(&self) -> Option<crate::forces::excitation::FastPathState> {
        self.excitation.fast_path_state()
    }

    /// Puts back an [`HydroModel::excitation_state`] of a model built from the same case.
    pub fn restore_excitation_state(
        &mut self,
        s: &crate::forces::excitation::FastPathState,
    ) -> Result<(), String> {
        self.excitation.restore_fast_path_state(s)
    }

    /// Forgets the radiation history.
    pub fn reset(&mut self) {
        self.radiation.reset();
        if let Some(ss) = &mut self.state_space {
            ss.reset();
        }
        if let Some(rest) = &mut self.ss_rest {
            rest.reset();
        }
    }
}
