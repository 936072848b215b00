//! FMU state snapshots (`fmi2GetFMUstate` / `fmi2SetFMUstate`).
//!
//! A snapshot holds everything that makes the instance's future outputs what they are: the
//! lifecycle state, time, start and stop time, parameters, inputs and the radiation history
//! (the only time-dependent state of the physics). The model itself is not copied: it is a
//! deterministic function of the parameters and the coefficient file, so restoring rebuilds it
//! when the parameters differ and then puts the history back — restored runs are bit-identical.

use super::instance::{same_time, Instance, Lifecycle};
use super::params::Params;
use crate::forces::RadiationHistory;

/// First field of every state: lets the entry points reject a foreign pointer.
pub const STATE_MAGIC: u64 = 0x5354_4154_4548_464d; // "STATEHFM"

/// One snapshot (a heap object handed to the importer as `fmi2FMUstate`).
#[derive(Clone, Debug, PartialEq)]
pub struct FmuState {
    /// [`STATE_MAGIC`] while alive (zeroed when freed).
    pub magic: u64,
    /// GUID of the FMU the state belongs to.
    pub guid: String,
    /// The lifecycle state at capture.
    pub lifecycle: Lifecycle,
    /// fmi2SetupExperiment's start time (s).
    pub start_time: f64,
    /// fmi2SetupExperiment's stop time (s), `None` when not defined.
    pub stop_time: Option<f64>,
    /// The communication point (s).
    pub time: f64,
    /// All parameter values.
    pub params: Params,
    /// Position inputs, 6N (m, rad).
    pub q: Vec<f64>,
    /// Velocity inputs, 6N (m/s, rad/s).
    pub v: Vec<f64>,
    /// Acceleration inputs, 6N (m/s², rad/s²).
    pub a: Vec<f64>,
    /// Radiation history; `None` = nothing committed (before ExitInitializationMode).
    pub history: Option<RadiationHistory>,
}

impl FmuState {
    /// The consistency a state taken by [`Instance::capture`] always has, checked before a
    /// state from outside (fmi2DeSerializeFMUstate, fmi2SetFMUstate) is used: start ≤ time ≤
    /// stop time, a radiation history only in a lifecycle state that has stepped, its last
    /// commit not after the time and its step finite and > 0. (The parameters were checked by
    /// the same setters as fmi2Set*.) The error names the field.
    pub fn check(&self) -> Result<(), String> {
        let (t, t0) = (self.time, self.start_time);
        if t < t0 && !same_time(t, t0) {
            return Err(format!("FMU state: time {t} is before the start time {t0}"));
        }
        if let Some(stop) = self.stop_time {
            if stop < t0 || (t > stop && !same_time(t, stop)) {
                return Err(format!(
                    "FMU state: stop time {stop} is before the start time {t0} or the time {t}"
                ));
            }
        }
        let Some(h) = &self.history else {
            return Ok(());
        };
        if !matches!(
            self.lifecycle,
            Lifecycle::StepComplete | Lifecycle::Terminated | Lifecycle::Error
        ) {
            return Err(format!(
                "FMU state: a radiation history in lifecycle state {:?}, which has not stepped",
                self.lifecycle
            ));
        }
        if h.committed_once && h.t_c > t && !same_time(h.t_c, t) {
            return Err(format!(
                "FMU state: the last committed communication time {} is after the time {t}",
                h.t_c
            ));
        }
        if !(h.dt.is_finite() && h.dt > 0.0) {
            return Err(format!(
                "FMU state: radiation history step {} must be finite and > 0",
                h.dt
            ));
        }
        Ok(())
    }
}

impl Instance {
    /// A snapshot of the instance.
    pub fn capture(&self) -> FmuState {
        let history = match (&self.model, self.lifecycle) {
            (Some((p, m)), Lifecycle::StepComplete | Lifecycle::Terminated | Lifecycle::Error)
                if *p == self.params =>
            {
                Some(m.history())
            }
            _ => None,
        };
        FmuState {
            magic: STATE_MAGIC,
            guid: self.guid.clone(),
            lifecycle: self.lifecycle,
            start_time: self.start_time,
            stop_time: self.stop_time,
            time: self.time,
            params: self.params.clone(),
            q: self.q.clone(),
            v: self.v.clone(),
            a: self.a.clone(),
            history,
        }
    }

    /// Puts a snapshot back. The model is rebuilt when the snapshot's parameters differ from
    /// the ones it was built with. On error nothing but (possibly) the cached model changed.
    pub fn restore(&mut self, s: &FmuState) -> Result<(), String> {
        s.check()?;
        if s.guid != self.guid {
            return Err(format!(
                "the FMU state belongs to an FMU with GUID {}, this instance has GUID {}",
                s.guid, self.guid
            ));
        }
        let n = self.table.n_dof();
        if s.q.len() != n || s.v.len() != n || s.a.len() != n {
            return Err(format!(
                "the FMU state has {} inputs per kind, this FMU has {n}",
                s.q.len()
            ));
        }
        let old = std::mem::replace(&mut self.params, s.params.clone());
        let r = (|| -> Result<(), String> {
            match &s.history {
                Some(h) => {
                    // a history on another grid than the model's: the kernel resampled onto it
                    // (the instance it was taken from stepped with that h first)
                    self.ensure_model()?;
                    // (the convolution that steps: all kernels, or the ones a state space
                    // leaves; a pure state space keeps no ring to regrid)
                    let m = &self.model.as_ref().expect("built").1;
                    let dt = m.stepping_convolution().map(|r| r.dt());
                    if dt.is_some_and(|dt| h.dt.to_bits() != dt.to_bits()) {
                        self.check_kernel_step("the FMU state's radiation history step", h.dt)?;
                        self.radiation_step = Some(h.dt);
                        self.ensure_model()?;
                    }
                    let m = &mut self.model.as_mut().expect("built").1;
                    m.set_history(h)
                        .map_err(|e| format!("restoring the radiation history: {e}"))
                }
                None => {
                    if let Some((_, m)) = &mut self.model {
                        m.reset();
                    }
                    Ok(())
                }
            }
        })();
        if let Err(e) = r {
            self.params = old;
            return Err(e);
        }
        self.lifecycle = s.lifecycle;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.time = s.time;
        self.q.copy_from_slice(&s.q);
        self.v.copy_from_slice(&s.v);
        self.a.copy_from_slice(&s.a);
        self.outputs_valid = false;
        Ok(())
    }
}
