//! One FMU instance: the lifecycle state machine, parameters, inputs, the hydrodynamic model and
//! the lazily computed outputs. No FMI pointer handling here (that is [`super::exports`]); every
//! method returns `Result<_, String>` whose error text names the variable, file or call.
//!
//! Lifecycle (FMI 2.0 co-simulation, §4.2.4):
//!
//! ```text
//! Instantiated --EnterInitializationMode--> InitializationMode
//! InitializationMode --ExitInitializationMode--> StepComplete
//! StepComplete --DoStep--> StepComplete;  StepComplete --Terminate--> Terminated
//! any --Reset--> Instantiated;  a failure that leaves the instance inconsistent --> Error
//! ```
//!
//! A rejected call (wrong state, bad argument, unknown value reference, NaN input) returns
//! fmi2Error and changes nothing — the instance stays usable, as in the Modelica Reference FMUs.
//! Only failures inside the physics (a commit that the history refuses, a panic) move it to
//! `Error`, from which only Reset, SetFMUstate, Get* and FreeInstance are accepted.
//!
//! Call semantics (docs/contracts.md): outputs are a pure function of (committed history, time,
//! current inputs); Set/Get any number of times at one communication point has no side effect.
//! `DoStep(t, h)` commits the inputs last set at t to the radiation history and advances to t + h.

use super::logger::Logger;
use super::params::Params;
use crate::bem::BemData;
use crate::model::{HydroForces, HydroModel};
use crate::waves::WaveField;
use model_description::{BodyGroup, Causality, VarId, VariableTable};
use std::collections::HashSet;
use std::ffi::CString;
use std::path::PathBuf;

/// First field of every instance: lets the C entry points reject a pointer that is not one.
pub const INSTANCE_MAGIC: u64 = 0x4859_4452_4f46_4d55; // "HYDROFMU"

/// Lifecycle states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lifecycle {
    /// After fmi2Instantiate or fmi2Reset: parameters and experiment may be set.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Stepping: after fmi2ExitInitializationMode and every fmi2DoStep.
    StepComplete,
    /// After fmi2Terminate: only Get*, Reset and FreeInstance.
    Terminated,
    /// After a failure inside the physics: only Reset, SetFMUstate, Get* and FreeInstance.
    Error,
}

impl Lifecycle {
    /// The state's byte in the serialized FMU state (0–4 in declaration order).
    pub fn code(self) -> u8 {
        match self {
            Lifecycle::Instantiated => 0,
            Lifecycle::InitializationMode => 1,
            Lifecycle::StepComplete => 2,
            Lifecycle::Terminated => 3,
            Lifecycle::Error => 4,
        }
    }
    /// The state of a serialized byte, `None` for an unknown code.
    pub fn from_code(c: u8) -> Option<Self> {
        Some(match c {
            0 => Lifecycle::Instantiated,
            1 => Lifecycle::InitializationMode,
            2 => Lifecycle::StepComplete,
            3 => Lifecycle::Terminated,
            4 => Lifecycle::Error,
            _ => return None,
        })
    }
}

/// Most elements (samples × (6N)², N bodies) the radiation kernel may have once resampled onto
/// the first fmi2DoStep's h: 2²⁴ ≈ 1.7·10⁷ (134 MB as f64; one body's 20 s kernel at
/// h = 50 µs is 1.4·10⁷, three bodies' at 1 ms 6.5·10⁶). A smaller first step is fmi2Error
/// naming h, instead of a kernel allocation that aborts the importer or a resampling that
/// outlasts it (fuzz finding `fmi_sequence/first_step_tiny_resample`: 4.2·10⁶ samples of a
/// 6×6 kernel, 1.5·10⁸ elements, ran over 300 s under ASan).
pub const MAX_KERNEL_ELEMENTS: f64 = 16_777_216.0;

/// Tolerance of the communication-point check in DoStep: |t − time| ≤ 1e-9·max(1, |t|).
pub fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// An error naming the first non-finite output (force component or η) at time `t`: outputs are
/// never handed out as NaN or ±inf with fmi2OK.
fn check_finite_outputs(f: &HydroForces, elevation: f64, t: f64) -> Result<(), String> {
    let groups = [
        ("force", &f.total),
        ("force_hydrostatic", &f.hydrostatic),
        ("force_radiation", &f.radiation),
        ("force_excitation", &f.excitation),
        ("force_viscous", &f.viscous),
    ];
    for (name, v) in groups {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "the output body[{}].{name}[{}] at t = {t} is {} (not finite): check the \
                wave parameters and the inputs",
                i / 6 + 1,
                i % 6 + 1,
                v[i]
            ));
        }
    }
    if !elevation.is_finite() {
        return Err(format!(
            "the output wave.elevation at t = {t} is {elevation} (not finite): check the \
            wave parameters"
        ));
    }
    Ok(())
}

/// An FMU instance (a heap object owned by the importer through `fmi2Component`).
pub struct Instance {
    /// Always [`INSTANCE_MAGIC`] while alive.
    pub magic: u64,
    /// The importer's logger (callback, environment, debug-logging settings).
    pub logger: Logger,
    /// fmi2Instantiate's `instanceName`.
    pub instance_name: String,
    /// The content GUID (equal to the importer's `fmuGUID`).
    pub guid: String,
    /// The `resources/` directory of the unpacked FMU.
    pub resources: PathBuf,
    /// The variable table (built from the packaged BEM file).
    pub table: VariableTable,
    /// The packaged coefficient file (name, data), read at instantiation.
    pub default_bem: (String, BemData),
    /// Coefficients of the file `bem_file` currently names, when it is not the packaged one.
    pub other_bem: Option<(String, BemData)>,
    /// The current parameter values.
    pub params: Params,
    /// The lifecycle state.
    pub lifecycle: Lifecycle,
    /// fmi2SetupExperiment's start time (s), default 0.
    pub start_time: f64,
    /// fmi2SetupExperiment's stop time (s), `None` = not defined (default).
    pub stop_time: Option<f64>,
    /// The current communication point (s).
    pub time: f64,
    /// Inputs, 6N each: positions (m, rad; default the cg, zero angles).
    pub q: Vec<f64>,
    /// Velocity inputs, 6N (m/s, rad/s; default 0).
    pub v: Vec<f64>,
    /// Acceleration inputs, 6N (m/s², rad/s²; default 0).
    pub a: Vec<f64>,
    /// The model and the parameters it was built from.
    pub model: Option<(Params, HydroModel)>,
    /// The step the radiation kernel is resampled onto (the first fmi2DoStep's h, or a restored
    /// history's grid), `None` = the coefficient file's own grid ([`Instance::ensure_model`]).
    pub radiation_step: Option<f64>,
    /// Output cache, valid when `outputs_valid`.
    pub outputs: HydroForces,
    /// Cached wave elevation η at the origin (m), valid when `outputs_valid`.
    pub elevation: f64,
    /// Whether `outputs` and `elevation` match the current inputs and time.
    pub outputs_valid: bool,
    /// Strings returned by the last fmi2GetString (valid until the next call).
    pub strings: Vec<CString>,
    /// FMU states allocated for this instance (raw `Box<FmuState>` pointers).
    pub states: HashSet<usize>,
    /// The decoded value references of the last fmi2GetReal and fmi2SetReal ([`VrCache`]).
    pub vr_cache: VrCache,
}

/// The value references of the last fmi2GetReal and of the last fmi2SetReal of body inputs, as
/// decoded and checked by those calls: an importer sends the same lists at every step (the
/// 9-body FMU 324 of them a round), and a call with the same list skips their decoding. Only a
/// list the full path accepted is kept; anything else (another list, a parameter, a value that
/// is not finite, a state that takes no inputs) goes through the full path and its errors.
#[derive(Clone, Debug, Default)]
pub struct VrCache {
    /// fmi2GetReal: the list, its variables, and whether any is a force or η.
    get: Option<(Vec<u32>, Vec<VarId>, bool)>,
    /// fmi2SetReal of inputs only: the list and where each value goes.
    set: Option<(Vec<u32>, Vec<InputSlot>)>,
}

/// Where fmi2SetReal puts an input: its group (0 position, 1 velocity, 2 acceleration) and its
/// index 6·body + dof.
type InputSlot = (u8, usize);

impl VrCache {
    /// The slots of a list of inputs the full fmi2SetReal accepted (`staged`: all of `vrs`),
    /// kept for the next call with the same list; nothing is kept for any other list.
    fn keep_inputs(&mut self, vrs: &[u32], staged: &[(VarId, f64)]) {
        let slots: Vec<InputSlot> = staged
            .iter()
            .filter_map(|(id, _)| match *id {
                VarId::Body { body, group, dof } => Some((
                    match group {
                        BodyGroup::Position => 0u8,
                        BodyGroup::Velocity => 1,
                        _ => 2,
                    },
                    6 * body + dof,
                )),
                _ => None,
            })
            .collect();
        if slots.len() == vrs.len() {
            self.set = Some((vrs.to_vec(), slots));
        }
    }
}

impl Instance {
    /// A new instance in state `Instantiated` with default parameters and start inputs.
    pub fn new(
        logger: Logger,
        instance_name: String,
        guid: String,
        resources: PathBuf,
        table: VariableTable,
        bem_name: String,
        bem: BemData,
    ) -> Self {
        let n = table.n_dof();
        let mut inst = Instance {
            magic: INSTANCE_MAGIC,
            logger,
            instance_name,
            guid,
            resources,
            params: Params::defaults(&bem_name),
            table,
            default_bem: (bem_name, bem),
            other_bem: None,
            lifecycle: Lifecycle::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            model: None,
            radiation_step: None,
            outputs: HydroForces::zeros(n),
            elevation: 0.0,
            outputs_valid: false,
            strings: Vec::new(),
            states: HashSet::new(),
            vr_cache: VrCache::default(),
        };
        inst.reset();
        inst
    }

    /// N, the number of bodies of the variable table.
    pub fn n_bodies(&self) -> usize {
        self.table.n_bodies
    }

    /// `fmi2Reset`: back to `Instantiated` with default parameters, start inputs, time 0, no
    /// stop time and an empty history. Debug-logging settings and allocated FMU states are kept.
    pub fn reset(&mut self) {
        self.params = Params::defaults(&self.default_bem.0);
        self.radiation_step = None;
        self.lifecycle = Lifecycle::Instantiated;
        self.start_time = 0.0;
        self.stop_time = None;
        self.time = 0.0;
        let nb = self.n_bodies();
        for b in 0..nb {
            let cg = self.default_bem.1.bodies[b].cg;
            for (k, x) in self.q[6 * b..6 * b + 6].iter_mut().enumerate() {
                *x = if k < 3 { cg[k] } else { 0.0 };
            }
        }
        self.v.iter_mut().for_each(|x| *x = 0.0);
        self.a.iter_mut().for_each(|x| *x = 0.0);
        self.model = None;
        self.other_bem = None;
        self.outputs_valid = false;
    }

    /// Fails unless the lifecycle is one of `allowed`.
    pub fn require(&self, call: &str, allowed: &[Lifecycle]) -> Result<(), String> {
        if allowed.contains(&self.lifecycle) {
            Ok(())
        } else {
            let names: Vec<String> = allowed.iter().map(|l| format!("{l:?}")).collect();
            Err(format!(
                "{call} is not allowed in state {:?} (allowed in: {})",
                self.lifecycle,
                names.join(", ")
            ))
        }
    }

    /// The variable of `vr`, or an error naming the value reference.
    pub fn var(&self, vr: u32) -> Result<VarId, String> {
        VarId::from_value_reference(vr, self.n_bodies()).ok_or_else(|| {
            format!(
                "unknown value reference {vr} (this FMU has {} bod{}; see modelDescription.xml)",
                self.n_bodies(),
                if self.n_bodies() == 1 { "y" } else { "ies" }
            )
        })
    }

    fn describe(&self, vr: u32, id: VarId) -> String {
        format!("{} (value reference {vr})", id.name())
    }

    /// The coefficients of the file `bem_file` names (reading it when it is not the packaged one).
    fn bem_for_params(&mut self) -> Result<BemData, String> {
        let name = self.params.bem_file.clone();
        if name == self.default_bem.0 {
            return Ok(self.default_bem.1.clone());
        }
        if let Some((n, d)) = &self.other_bem {
            if *n == name {
                return Ok(d.clone());
            }
        }
        let path = super::params::resource_file(&self.resources, "bem_file", &name)?;
        let d = BemData::read(&path)
            .map_err(|e| format!("bem_file = {name:?}: cannot read {}: {e}", path.display()))?;
        if d.n_bodies() != self.n_bodies() {
            return Err(format!(
                "bem_file = {name:?} has {} bodies, but this FMU was packaged \
                for {} (its variables are fixed)",
                d.n_bodies(),
                self.n_bodies()
            ));
        }
        self.other_bem = Some((name, d.clone()));
        Ok(d)
    }

    /// Builds the model from the current parameters unless it was built from them (and on the
    /// radiation step) already. With [`Instance::radiation_step`] h the convolution's kernel is
    /// the file's K(t) resampled onto h ([`crate::bem::irf::RadiationIrf::resampled`]), or
    /// computed on h when the file has none, so that a fixed communication step h convolves on
    /// its own grid (the fast path) instead of interpolating the history at every evaluation.
    pub fn ensure_model(&mut self) -> Result<(), String> {
        let on_step = |m: &HydroModel| {
            self.radiation_step
                .is_none_or(|h| (m.radiation().dt() - h).abs() <= 1e-9 * h)
        };
        if matches!(&self.model, Some((p, m)) if *p == self.params && on_step(m)) {
            return Ok(());
        }
        let mut bem = self.bem_for_params()?;
        let file = self.params.bem_file.clone();
        let (spec, ramp) = self.params.wave_spec(&self.resources)?;
        let waves = WaveField::new(spec, ramp, bem.water_depth, bem.g)
            .map_err(|e| format!("wave parameters: {e}"))?;
        let refs: Vec<[f64; 3]> = bem.bodies.iter().map(|b| b.cg).collect();
        let mut options = self.params.model_options(&refs)?;
        if let Some(h) = self.radiation_step {
            match &bem.radiation_irf {
                Some(k) if !k.on_step(h) => bem.radiation_irf = Some(k.resampled(h)),
                Some(_) => {}
                None => {
                    options.radiation_irf = Some(crate::bem::irf::IrfOptions {
                        radiation_dt: h,
                        ..Default::default()
                    })
                }
            }
        }
        let model = HydroModel::new(bem, waves, options)
            .map_err(|e| format!("building the hydrodynamic model from resources/{file}: {e}"))?;
        self.model = Some((self.params.clone(), model));
        self.outputs_valid = false;
        Ok(())
    }

    /// The model (built if needed).
    pub fn model_mut(&mut self) -> Result<&mut HydroModel, String> {
        self.ensure_model()?;
        Ok(&mut self.model.as_mut().expect("just built").1)
    }

    /// Computes the outputs for (history, time, inputs) when an input or the time changed.
    pub fn ensure_outputs(&mut self) -> Result<(), String> {
        if self.outputs_valid {
            return Ok(());
        }
        self.ensure_model()?;
        let (t, q, v, a) = (self.time, &self.q, &self.v, &self.a);
        let model = &mut self.model.as_mut().expect("built").1;
        model
            .evaluate(t, q, v, Some(a), &mut self.outputs)
            .map_err(|e| format!("evaluating the forces at t = {t}: {e}"))?;
        self.elevation = model.wave_elevation(0.0, 0.0, t);
        check_finite_outputs(&self.outputs, self.elevation, t)?;
        self.outputs_valid = true;
        Ok(())
    }

    // ---- lifecycle calls -------------------------------------------------------------------

    /// `fmi2SetupExperiment`: tolerance (unused), start time and stop time (s); only in
    /// `Instantiated`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), String> {
        self.require("fmi2SetupExperiment", &[Lifecycle::Instantiated])?;
        let _ = tolerance; // fixed-step convolution: no tolerance to honour
        if !start.is_finite() {
            return Err(format!(
                "fmi2SetupExperiment: startTime = {start} is not finite"
            ));
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= start) {
                return Err(format!(
                    "fmi2SetupExperiment: stopTime = {s} must be finite and >= startTime = {start}"
                ));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.outputs_valid = false;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`: `Instantiated` → `InitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<(), String> {
        self.require("fmi2EnterInitializationMode", &[Lifecycle::Instantiated])?;
        self.lifecycle = Lifecycle::InitializationMode;
        self.time = self.start_time;
        self.outputs_valid = false;
        Ok(())
    }

    /// Builds the model from the parameters (errors name the parameter or file; the instance
    /// then stays in initialization mode so the parameters can be corrected).
    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        self.require(
            "fmi2ExitInitializationMode",
            &[Lifecycle::InitializationMode],
        )?;
        self.ensure_model()?;
        self.lifecycle = Lifecycle::StepComplete;
        self.outputs_valid = false;
        Ok(())
    }

    /// `fmi2Terminate`: `StepComplete` → `Terminated`.
    pub fn terminate(&mut self) -> Result<(), String> {
        self.require("fmi2Terminate", &[Lifecycle::StepComplete])?;
        self.lifecycle = Lifecycle::Terminated;
        Ok(())
    }

    /// `fmi2DoStep(t, h)`: t must be the current time (within 1e-9·max(1, |t|)), h > 0, and
    /// t + h not past the stop time (same tolerance) when one was set. Commits the current
    /// velocities at t to the radiation history and advances to t + h.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.require("fmi2DoStep", &[Lifecycle::StepComplete])?;
        if !t.is_finite() || !same_time(t, self.time) {
            return Err(format!(
                "fmi2DoStep: currentCommunicationPoint = {t} is not the FMU's \
                current time {} (the previous step ended there)",
                self.time
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "fmi2DoStep: communicationStepSize = {h} must be finite and > 0"
            ));
        }
        if !(t + h).is_finite() {
            return Err(format!(
                "fmi2DoStep: t + h = {t} + {h} = {} is not finite",
                t + h
            ));
        }
        if let Some(stop) = self.stop_time {
            let end = t + h;
            if end > stop && !same_time(end, stop) {
                return Err(format!(
                    "fmi2DoStep: t + h = {end} is past the stop time {stop} set \
                    by fmi2SetupExperiment"
                ));
            }
        }
        self.ensure_model()?;
        // the outputs at t with the inputs being committed (cached when the importer read them,
        // as it does every step): a step from non-finite outputs is refused, not taken
        self.ensure_outputs()
            .map_err(|e| format!("fmi2DoStep: {e}"))?;
        // the first step's size is the radiation kernel's grid (resampled when the file's is
        // another): a fixed step then convolves on its own grid; a later, other step takes the
        // interpolating path (still exact to the history's linear interpolant). With the state
        // space, the kernels it cannot fit (a WEC array's) are convolved and regridded alike.
        let regrid = self.model.as_ref().is_some_and(|(_, m)| {
            m.stepping_convolution().is_some_and(|r| {
                r.committed_time() == f64::NEG_INFINITY
                    && !r.is_empty()
                    && (r.dt() - h).abs() > 1e-9 * h
            })
        });
        if regrid {
            self.check_kernel_step("fmi2DoStep: communicationStepSize", h)?;
            self.radiation_step = Some(h);
            self.ensure_model()?;
        }
        let model = &mut self.model.as_mut().expect("built").1;
        // the first step's size tabulates an irregular sea's excitation (a pure function of t
        // after this point, so state restores still replay bit for bit)
        model.prepare_excitation_table(h, t);
        if let Err(e) = model.commit(t, &self.v) {
            self.lifecycle = Lifecycle::Error;
            return Err(format!(
                "fmi2DoStep: committing the velocities at t = {t}: {e}"
            ));
        }
        self.time = t + h;
        self.outputs_valid = false;
        Ok(())
    }

    /// Checks that resampling the built model's radiation kernel onto the step `h` (s) gives
    /// at most [`MAX_KERNEL_ELEMENTS`] elements (samples × (6N)²); `what` names h in the error.
    pub fn check_kernel_step(&self, what: &str, h: f64) -> Result<(), String> {
        let Some((_, m)) = &self.model else {
            return Ok(());
        };
        let r = m.radiation();
        let span = r.dt() * r.len().saturating_sub(1) as f64;
        let samples = span / h + 1.0;
        let dof = 6.0 * self.n_bodies() as f64;
        let elements = samples * dof * dof;
        if !(h > 0.0 && elements <= MAX_KERNEL_ELEMENTS) {
            return Err(format!(
                "{what} = {h:e} s would resample the {span} s radiation kernel onto {samples:e} \
                samples of {dof}×{dof}, {elements:e} elements, more than \
                MAX_KERNEL_ELEMENTS = {MAX_KERNEL_ELEMENTS}; the smallest first step is {:e} s",
                span / (MAX_KERNEL_ELEMENTS / (dof * dof) - 1.0).max(1.0)
            ));
        }
        if h > span {
            // the convolution cannot be sampled on a step longer than K(t) itself
            return Err(format!(
                "{what} = {h} s is longer than the radiation kernel K(t) ({span} s): the \
                radiation memory cannot be sampled on it; use a step of at most {span} s"
            ));
        }
        Ok(())
    }

    // ---- Set ------------------------------------------------------------------------------

    /// Checks that `id` may be set now; returns true when it is a parameter.
    fn settable(&self, call: &str, vr: u32, id: VarId) -> Result<bool, String> {
        match id.causality() {
            Causality::Output => Err(format!(
                "{call}: {} is an output; outputs cannot be set",
                self.describe(vr, id)
            )),
            Causality::Parameter => {
                if matches!(
                    self.lifecycle,
                    Lifecycle::Instantiated | Lifecycle::InitializationMode
                ) {
                    Ok(true)
                } else {
                    Err(format!(
                        "{call}: {} is a fixed parameter; it can be set only before \
                        fmi2ExitInitializationMode (state {:?})",
                        self.describe(vr, id),
                        self.lifecycle
                    ))
                }
            }
            Causality::Input => {
                if matches!(
                    self.lifecycle,
                    Lifecycle::Instantiated
                        | Lifecycle::InitializationMode
                        | Lifecycle::StepComplete
                ) {
                    Ok(false)
                } else {
                    Err(format!(
                        "{call}: {} cannot be set in state {:?}",
                        self.describe(vr, id),
                        self.lifecycle
                    ))
                }
            }
        }
    }

    /// [`Instance::set_real`] of the inputs of the list the last call kept ([`VrCache`]): true
    /// when `vrs` is that list, the state takes inputs and every value is finite (then they are
    /// stored), false for the full path (nothing changed).
    fn set_cached_inputs(&mut self, vrs: &[u32], values: &[f64]) -> bool {
        let Some((list, slots)) = &self.vr_cache.set else {
            return false;
        };
        if list.as_slice() != vrs
            || values.len() < vrs.len()
            || !matches!(
                self.lifecycle,
                Lifecycle::Instantiated | Lifecycle::InitializationMode | Lifecycle::StepComplete
            )
            || !values[..vrs.len()].iter().all(|x| x.is_finite())
        {
            return false;
        }
        for (&(group, i), &x) in slots.iter().zip(values) {
            match group {
                0 => self.q[i] = x,
                1 => self.v[i] = x,
                _ => self.a[i] = x,
            }
        }
        self.outputs_valid = false;
        true
    }

    /// `fmi2SetReal`: all-or-nothing (every value is checked before any is stored).
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        const CALL: &str = "fmi2SetReal";
        if self.set_cached_inputs(vrs, values) {
            return Ok(());
        }
        let mut staged = Vec::new(); // grows with the values: nothing sized by nvr up front
        let mut params: Option<Params> = None; // cloned only when a parameter is set
        for (&vr, &x) in vrs.iter().zip(values) {
            let id = self.var(vr).map_err(|e| format!("{CALL}: {e}"))?;
            if id.scalar_type() != model_description::ScalarType::Real {
                return Err(format!(
                    "{CALL}: {} is not a Real variable",
                    self.describe(vr, id)
                ));
            }
            if !x.is_finite() {
                return Err(format!(
                    "{CALL}: {} = {x} is not finite",
                    self.describe(vr, id)
                ));
            }
            if !self.settable(CALL, vr, id)? {
                staged.push((id, x));
                continue;
            }
            let params = params.get_or_insert_with(|| self.params.clone());
            match id {
                VarId::Param(p) => params.set_real(p, x),
                VarId::QuadraticDrag { body, row, col } => {
                    params.set_quadratic_drag(body, row, col, x)
                }
                VarId::QuadraticDragPoint { body, dof } => {
                    params.set_quadratic_drag_point(body, dof, x)
                }
                _ => unreachable!("Real parameters are Params or drag entries"),
            }
            .map_err(|e| format!("{CALL}: {e}"))?;
        }
        // a list of inputs only, accepted: kept for the next call with the same list
        if params.is_none() && staged.len() == vrs.len() {
            self.vr_cache.keep_inputs(vrs, &staged);
        }
        for (id, x) in staged {
            if let VarId::Body { body, group, dof } = id {
                let i = 6 * body + dof;
                match group {
                    BodyGroup::Position => self.q[i] = x,
                    BodyGroup::Velocity => self.v[i] = x,
                    BodyGroup::Acceleration => self.a[i] = x,
                    _ => unreachable!("outputs rejected above"),
                }
            }
        }
        if let Some(p) = params {
            self.params = p;
        }
        self.outputs_valid = false;
        Ok(())
    }

    /// `fmi2SetInteger`: Integer parameters; all or nothing (nothing changes on an error).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), String> {
        const CALL: &str = "fmi2SetInteger";
        let mut params = self.params.clone();
        for (&vr, &x) in vrs.iter().zip(values) {
            let id = self.var(vr).map_err(|e| format!("{CALL}: {e}"))?;
            if id.scalar_type() != model_description::ScalarType::Integer {
                return Err(format!(
                    "{CALL}: {} is not an Integer variable",
                    self.describe(vr, id)
                ));
            }
            self.settable(CALL, vr, id)?;
            let VarId::Param(p) = id else {
                unreachable!("Integers are parameters")
            };
            params
                .set_integer(p, x)
                .map_err(|e| format!("{CALL}: {e}"))?;
        }
        self.params = params;
        self.outputs_valid = false;
        Ok(())
    }

    /// `fmi2SetBoolean`: Boolean parameters; all or nothing.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), String> {
        const CALL: &str = "fmi2SetBoolean";
        let mut params = self.params.clone();
        for (&vr, &x) in vrs.iter().zip(values) {
            let id = self.var(vr).map_err(|e| format!("{CALL}: {e}"))?;
            if id.scalar_type() != model_description::ScalarType::Boolean {
                return Err(format!(
                    "{CALL}: {} is not a Boolean variable",
                    self.describe(vr, id)
                ));
            }
            self.settable(CALL, vr, id)?;
            match id {
                VarId::Param(p) => params
                    .set_boolean(p, x)
                    .map_err(|e| format!("{CALL}: {e}"))?,
                VarId::QuadraticDragRelative { body } => {
                    params.set_quadratic_drag_relative(body, x)
                }
                _ => unreachable!("Boolean parameters are listed above"),
            }
        }
        self.params = params;
        self.outputs_valid = false;
        Ok(())
    }

    /// `fmi2SetString`: String parameters; all or nothing.
    pub fn set_string(&mut self, vrs: &[u32], values: &[String]) -> Result<(), String> {
        const CALL: &str = "fmi2SetString";
        let mut params = self.params.clone();
        for (&vr, x) in vrs.iter().zip(values) {
            let id = self.var(vr).map_err(|e| format!("{CALL}: {e}"))?;
            if id.scalar_type() != model_description::ScalarType::String {
                return Err(format!(
                    "{CALL}: {} is not a String variable",
                    self.describe(vr, id)
                ));
            }
            self.settable(CALL, vr, id)?;
            let VarId::Param(p) = id else {
                unreachable!("Strings are parameters")
            };
            params
                .set_string(p, x)
                .map_err(|e| format!("{CALL}: {e}"))?;
        }
        self.params = params;
        self.outputs_valid = false;
        Ok(())
    }

    // ---- Get ------------------------------------------------------------------------------

    fn require_get(&self, call: &str) -> Result<(), String> {
        self.require(
            call,
            &[
                Lifecycle::InitializationMode,
                Lifecycle::StepComplete,
                Lifecycle::Terminated,
                Lifecycle::Error,
            ],
        )
    }

    /// `fmi2GetReal`: outputs are computed (lazily) for the current time and inputs.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        const CALL: &str = "fmi2GetReal";
        self.require_get(CALL)?;
        if let Some((list, ids, needs_forces)) = self.vr_cache.get.take() {
            if list.as_slice() == vrs {
                let r = self.get_real_of(CALL, &ids, needs_forces, out);
                self.vr_cache.get = Some((list, ids, needs_forces));
                return r;
            }
        }
        let ids: Vec<VarId> = vrs
            .iter()
            .map(|&vr| self.var(vr).map_err(|e| format!("{CALL}: {e}")))
            .collect::<Result<_, _>>()?;
        for (&vr, id) in vrs.iter().zip(&ids) {
            if id.scalar_type() != model_description::ScalarType::Real {
                return Err(format!(
                    "{CALL}: {} is not a Real variable",
                    self.describe(vr, *id)
                ));
            }
        }
        let needs_forces = ids.iter().any(|id| {
            matches!(
                id,
                VarId::WaveElevation
                    | VarId::Body {
                        group: BodyGroup::Force
                            | BodyGroup::ForceHydrostatic
                            | BodyGroup::ForceRadiation
                            | BodyGroup::ForceExcitation
                            | BodyGroup::ForceViscous,
                        ..
                    }
            )
        });
        let r = self.get_real_of(CALL, &ids, needs_forces, out);
        if r.is_ok() {
            self.vr_cache.get = Some((vrs.to_vec(), ids, needs_forces));
        }
        r
    }

    /// The values of the variables `ids` (checked Real) into `out`, computing the outputs first
    /// when `needs_forces` (a force or η among them).
    fn get_real_of(
        &mut self,
        call: &str,
        ids: &[VarId],
        needs_forces: bool,
        out: &mut [f64],
    ) -> Result<(), String> {
        if needs_forces {
            self.ensure_outputs().map_err(|e| format!("{call}: {e}"))?;
        }
        let n = self.table.n_dof();
        for (o, id) in out.iter_mut().zip(ids) {
            *o = match *id {
                VarId::Param(p) => self.params.get_real(p)?,
                VarId::QuadraticDrag { body, row, col } => {
                    self.params.quadratic_drag(body, row, col)
                }
                VarId::QuadraticDragPoint { body, dof } => self.params.quadratic_drag_point(
                    body,
                    dof,
                    self.default_bem.1.bodies[body].cg[dof],
                ),
                VarId::QuadraticDragRelative { .. } => unreachable!("Booleans are refused above"),
                VarId::WaveElevation => self.elevation,
                VarId::AddedMass { row, col } => {
                    debug_assert!(row < n && col < n);
                    self.current_bem().added_mass_inf[[row, col]]
                }
                VarId::Body { body, group, dof } => {
                    let i = 6 * body + dof;
                    match group {
                        BodyGroup::Position => self.q[i],
                        BodyGroup::Velocity => self.v[i],
                        BodyGroup::Acceleration => self.a[i],
                        BodyGroup::Force => self.outputs.total[i],
                        BodyGroup::ForceHydrostatic => self.outputs.hydrostatic[i],
                        BodyGroup::ForceRadiation => self.outputs.radiation[i],
                        BodyGroup::ForceExcitation => self.outputs.excitation[i],
                        BodyGroup::ForceViscous => self.outputs.viscous[i],
                    }
                }
            };
        }
        Ok(())
    }

    /// The coefficients in use: the model's when built, else the packaged file's.
    pub fn current_bem(&self) -> &BemData {
        match &self.model {
            Some((_, m)) => m.bem(),
            None => &self.default_bem.1,
        }
    }

    /// `fmi2GetInteger`: Integer parameters into `out` (same length as `vrs`).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), String> {
        const CALL: &str = "fmi2GetInteger";
        self.require_get(CALL)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let id = self.var(vr).map_err(|e| format!("{CALL}: {e}"))?;
            let VarId::Param(p) = id else {
                return Err(format!(
                    "{CALL}: {} is not an Integer variable",
                    self.describe(vr, id)
                ));
            };
            *o = self
                .params
                .get_integer(p)
                .map_err(|e| format!("{CALL}: {e}"))?;
        }
        Ok(())
    }

    /// `fmi2GetBoolean`: Boolean parameters into `out` (same length as `vrs`).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), String> {
        const CALL: &str = "fmi2GetBoolean";
        self.require_get(CALL)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let id = self.var(vr).map_err(|e| format!("{CALL}: {e}"))?;
            *o = match id {
                VarId::Param(p) => self
                    .params
                    .get_boolean(p)
                    .map_err(|e| format!("{CALL}: {e}"))?,
                VarId::QuadraticDragRelative { body } => self.params.quadratic_drag_relative(body),
                _ => {
                    return Err(format!(
                        "{CALL}: {} is not a Boolean variable",
                        self.describe(vr, id)
                    ))
                }
            };
        }
        Ok(())
    }

    /// `fmi2GetString`: the returned strings live in the instance until the next GetString.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<CString>, String> {
        const CALL: &str = "fmi2GetString";
        self.require_get(CALL)?;
        let mut out = Vec::new();
        out.try_reserve_exact(vrs.len())
            .map_err(|e| format!("{CALL}: cannot allocate {} strings: {e}", vrs.len()))?;
        for &vr in vrs {
            let id = self.var(vr).map_err(|e| format!("{CALL}: {e}"))?;
            let VarId::Param(p) = id else {
                return Err(format!(
                    "{CALL}: {} is not a String variable",
                    self.describe(vr, id)
                ));
            };
            let s = self
                .params
                .get_string(p)
                .map_err(|e| format!("{CALL}: {e}"))?;
            out.push(CString::new(s.replace('\0', "?")).expect("NULs replaced"));
        }
        Ok(out)
    }
}
